#include "stats/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "config/number.h"

namespace uamc {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A level written as digits with at most one decimal point ("95", "99.9"): no sign, no
/// exponent (p1e1 is not p10), read by the one number parser.
std::optional<double> parse_level(const std::string& s) {
  if (s.empty() || s.find_first_not_of("0123456789.") != std::string::npos) return std::nullopt;
  if (std::count(s.begin(), s.end(), '.') > 1 || s.front() == '.' || s.back() == '.') return std::nullopt;
  return config::parse_finite(s);
}
}  // namespace

double mean_of(const std::vector<double>& x) {
  if (x.empty()) return kNaN;
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

double std_of(const std::vector<double>& x) {
  if (x.size() < 2) return kNaN;
  const double m = mean_of(x);
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size() - 1));
}

double percentile_of(std::vector<double> x, double q) {
  if (x.empty()) return kNaN;
  std::sort(x.begin(), x.end());
  const double pos = q / 100.0 * static_cast<double>(x.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, x.size() - 1);
  const double frac = pos - static_cast<double>(lo);
  // The guard changes no finite result (x + 0 * d == x); it keeps an order statistic that
  // is +inf (a censored value in its upper version, censoring.h) from giving inf * 0 = NaN.
  if (frac == 0 || x[lo] == x[hi]) return x[lo];
  return x[lo] + (x[hi] - x[lo]) * frac;
}

double cvar_tail_mass(double a, std::size_t n) {
  double tail = (1.0 - a) * static_cast<double>(n);
  const double r = std::round(tail);
  if (std::abs(tail - r) <= 1e-9 * std::max(1.0, tail)) tail = r;
  return tail;
}

double cvar_of(std::vector<double> x, double a) {
  if (x.empty() || !(a > 0 && a < 1)) return kNaN;
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  const double tail = cvar_tail_mass(a, n);
  // VaR = X_(m), m = ceil(a n) = n - floor((1 - a) n) (1-based), at least 1.
  const std::size_t m = n - std::min(n - 1, static_cast<std::size_t>(std::floor(tail)));
  const double var = x[m - 1];
  if (std::isinf(var)) return var;
  double excess = 0;
  for (std::size_t i = m; i < n; ++i) excess += x[i] - var;  // ascending: one summation order
  return std::min(var + excess / tail, x[n - 1]);  // the min only absorbs rounding
}

std::optional<double> statistic(const std::string& name, const std::vector<double>& x) {
  if (name == "mean") return mean_of(x);
  if (name == "median") return percentile_of(x, 50);
  if (name == "std") return std_of(x);
  if (name == "min") return x.empty() ? kNaN : *std::min_element(x.begin(), x.end());
  if (name == "max" || name == "worst") return x.empty() ? kNaN : *std::max_element(x.begin(), x.end());
  if (name.size() > 1 && name[0] == 'p') {
    const auto q = parse_level(name.substr(1));
    if (q && *q >= 0 && *q <= 100) return percentile_of(x, *q);
  }
  if (name.rfind("cvar", 0) == 0) {
    const auto q = parse_level(name.substr(4));
    if (q && *q > 0 && *q < 100) return cvar_of(x, *q / 100.0);
  }
  return std::nullopt;
}

bool is_statistic_name(const std::string& name) { return statistic(name, {1.0, 2.0}).has_value(); }

}  // namespace uamc
