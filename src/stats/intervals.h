// Confidence intervals of the statistics `uamc run --until` and `uamc check` gate on
// (halfwidthNN(...), upperNN(...), lowerNN(...) in stat_expr.h). Level c in (0, 1), e.g. 0.95.
//
// Methods (each exact or distribution-free where one exists):
//   failure rate   Clopper-Pearson (1934): the exact binomial interval. With k failures in
//                  n trials, lower = B^-1(a; k, n-k+1), upper = B^-1(1-a; k+1, n-k)
//                  (B = the beta distribution), a = (1-c)/2 for the two-sided interval and
//                  a = 1-c for a one-sided bound. k = 0 gives upper = 1 - (1-c)^(1/n)
//                  one-sided: "p_fail < x at 95 %".
//   quantile pNN   the distribution-free order-statistic interval (e.g. Hahn and Meeker,
//   and median     Statistical Intervals, 1991, sec. 5.2): [X_(l), X_(u)] with
//                  l = max{j : F(j-1) <= a}, u = min{j : F(j-1) >= 1-a}, F the
//                  Binomial(n, q) CDF; coverage >= c for any continuous distribution.
//                  When n is too small for such an l (or u) the bound is -inf (+inf):
//                  a two-sided 95 % interval of p95 needs n >= 72, of p99 n >= 368.
//   mean           Student's t: mean ± t_{1-a, n-1} s / sqrt(n) (n >= 2, else ±inf).
//                  Exact for normal data only: no interval of a mean has a guaranteed
//                  coverage over all distributions of unbounded support (Bahadur and
//                  Savage 1956); for skewed data it covers less (test_interval_coverage).
// These are fixed-n intervals: valid for a sample size fixed in advance. `run --until`
// bounds use the anytime-valid versions of confidence_sequence.h.
#pragma once

#include <cstdint>
#include <vector>

namespace uamc {

struct ConfidenceInterval {
  double lower = 0, upper = 0;
  double halfwidth() const { return (upper - lower) / 2; }
};

/// Clopper-Pearson interval of a proportion k/n. `two_sided` false gives the one-sided
/// bounds at level c (lower from one interval, upper from the other).
ConfidenceInterval clopper_pearson(std::int64_t k, std::int64_t n, double c, bool two_sided = true);
/// 1-based ranks of the order-statistic interval [X_(lower), X_(upper)] of the q-quantile
/// of a sample of n (lower 0: -inf; upper n + 1: +inf). The ranks depend on n, q and c only.
struct QuantileRanks {
  std::int64_t lower = 0, upper = 0;
};
QuantileRanks quantile_ranks(std::int64_t n, double q, double c, bool two_sided = true);
/// [X_(lower), X_(upper)] from two sorted copies of one sample: the lower end from
/// `lower_sorted`, the upper from `upper_sorted` (the same data, or, for a censored metric,
/// censored values at their bound and at +inf: a valid interval for the uncensored values).
ConfidenceInterval interval_at_ranks(const std::vector<double>& lower_sorted, const std::vector<double>& upper_sorted,
                                     const QuantileRanks& r);
/// Order-statistic interval of the q-quantile (q in [0, 1]) of a sample.
ConfidenceInterval quantile_interval(std::vector<double> x, double q, double c, bool two_sided = true);
/// Student-t interval of the mean.
ConfidenceInterval mean_interval(const std::vector<double>& x, double c, bool two_sided = true);

}  // namespace uamc
