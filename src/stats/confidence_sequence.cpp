#include "stats/confidence_sequence.h"

#include <cmath>
#include <limits>

#include <boost/math/special_functions/beta.hpp>
#include <boost/math/special_functions/gamma.hpp>

namespace uamc {

double mixture_log_martingale(std::int64_t k, std::int64_t n, double x) {
  const double a = static_cast<double>(k) + 1, b = static_cast<double>(n - k) + 1;
  const double lbeta = boost::math::lgamma(a) + boost::math::lgamma(b) - boost::math::lgamma(a + b);
  const double ib = boost::math::ibeta(a, b, x);
  if (ib <= 0) return -std::numeric_limits<double>::infinity();
  return lbeta + std::log(ib) - a * std::log(x) - (b - 1) * std::log1p(-x);
}

double cs_proportion_upper(std::int64_t k, std::int64_t n, double c) {
  if (n <= 0 || k < 0 || k > n) return n == 0 ? 1.0 : std::numeric_limits<double>::quiet_NaN();
  if (k == n) return 1.0;
  const double target = -std::log1p(-c);  // log(1/a)
  // M_n(x) <= 1 at the MLE x = k/n (a mixture of likelihood ratios against the maximum), and
  // M_n increases to +inf as x -> 1: bisect for the crossing of 1/a. 200 halvings reach the
  // resolution of a double (the bracket stops shrinking first).
  double lo = static_cast<double>(k) / static_cast<double>(n), hi = 1.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (mixture_log_martingale(k, n, mid) < target) lo = mid;
    else hi = mid;
  }
  return hi;  // the smallest representable x found with M_n(x) >= 1/a: sup of {M_n < 1/a}
}

double cs_proportion_lower(std::int64_t k, std::int64_t n, double c) {
  if (n <= 0) return 0.0;
  return 1.0 - cs_proportion_upper(n - k, n, c);
}

std::int64_t cs_max_count(std::int64_t n, double x, double c) {
  const double target = -std::log1p(-c);
  if (n <= 0 || !(mixture_log_martingale(0, n, x) >= target)) return -1;
  std::int64_t lo = 0, hi = n;  // M_n(lo) >= 1/a; M_n decreases in k
  while (lo < hi) {
    const std::int64_t mid = (lo + hi + 1) / 2;
    if (mixture_log_martingale(mid, n, x) >= target) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

QuantileRanks cs_quantile_ranks(std::int64_t n, double q, double c) {
  QuantileRanks r;
  const std::int64_t ku = q < 1 ? cs_max_count(n, 1.0 - q, c) : -1;
  const std::int64_t kl = q > 0 ? cs_max_count(n, q, c) : -1;
  r.upper = ku < 0 ? n + 1 : n - ku;
  r.lower = kl < 0 ? 0 : kl + 1;
  return r;
}

}  // namespace uamc
