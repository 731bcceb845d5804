#include "stats/intervals.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/students_t.hpp>

#include "stats/statistics.h"

namespace uamc {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
double tail(double c, bool two_sided) { return two_sided ? (1.0 - c) / 2.0 : 1.0 - c; }
}  // namespace

ConfidenceInterval clopper_pearson(std::int64_t k, std::int64_t n, double c, bool two_sided) {
  if (n <= 0 || k < 0 || k > n) return {kNaN, kNaN};
  const double a = tail(c, two_sided);
  const double kk = static_cast<double>(k), nn = static_cast<double>(n);
  ConfidenceInterval r{0.0, 1.0};
  if (k > 0) r.lower = boost::math::quantile(boost::math::beta_distribution<double>(kk, nn - kk + 1), a);
  if (k < n) r.upper = boost::math::quantile(boost::math::complement(boost::math::beta_distribution<double>(kk + 1, nn - kk), a));
  return r;
}

QuantileRanks quantile_ranks(std::int64_t n, double q, double c, bool two_sided) {
  if (n <= 0) return {0, 1};
  const double a = tail(c, two_sided);
  const boost::math::binomial_distribution<double> bin(static_cast<double>(n), q);
  auto F = [&](std::int64_t j) { return j < 0 ? 0.0 : j >= n ? 1.0 : boost::math::cdf(bin, static_cast<double>(j)); };
  // F is non-decreasing: binary searches for l = max{j in 1..n : F(j-1) <= a} and
  // u = min{j in 1..n : F(j-1) >= 1-a} (order statistics 1-based).
  std::int64_t lo = 0, hi = n;  // invariant: F(lo-1) <= a (lo = 0 means none), F(hi-1) > a or hi = n
  while (lo < hi) {
    const std::int64_t mid = (lo + hi + 1) / 2;
    if (F(mid - 1) <= a) lo = mid;
    else hi = mid - 1;
  }
  const std::int64_t l = lo;
  lo = 1, hi = n + 1;  // u = n + 1 means none
  while (lo < hi) {
    const std::int64_t mid = (lo + hi) / 2;
    if (F(mid - 1) >= 1.0 - a) hi = mid;
    else lo = mid + 1;
  }
  return {l, lo};
}

ConfidenceInterval interval_at_ranks(const std::vector<double>& lower_sorted, const std::vector<double>& upper_sorted,
                                     const QuantileRanks& r) {
  const std::int64_t n = static_cast<std::int64_t>(lower_sorted.size());
  if (n == 0) return {kNaN, kNaN};
  return {r.lower >= 1 ? lower_sorted[r.lower - 1] : -kInf, r.upper <= n ? upper_sorted[r.upper - 1] : kInf};
}

ConfidenceInterval quantile_interval(std::vector<double> x, double q, double c, bool two_sided) {
  std::sort(x.begin(), x.end());
  return interval_at_ranks(x, x, quantile_ranks(static_cast<std::int64_t>(x.size()), q, c, two_sided));
}

ConfidenceInterval mean_interval(const std::vector<double>& x, double c, bool two_sided) {
  if (x.empty()) return {kNaN, kNaN};
  const double m = mean_of(x);
  if (x.size() < 2) return {-kInf, kInf};
  const boost::math::students_t t(static_cast<double>(x.size() - 1));
  const double h = boost::math::quantile(boost::math::complement(t, tail(c, two_sided))) * std_of(x) /
                   std::sqrt(static_cast<double>(x.size()));
  return {m - h, m + h};
}

}  // namespace uamc
