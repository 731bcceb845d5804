// Anytime-valid confidence bounds (confidence sequences) for `uamc run --until`: bounds that
// hold simultaneously at every trial count, so a rule checked after every batch of trials
// keeps its level however often it is looked at.
//
// Failure probability p (k failures in n trials). The test of H0: p >= x is the one-sided
// beta-binomial mixture martingale (Robbins 1970, "Statistical methods related to the law of
// the iterated logarithm"; Howard, Ramdas, McAuliffe and Sekhon 2021, "Time-uniform,
// nonparametric, nonasymptotic confidence sequences", sec. 3.3), the likelihood ratio of the
// alternatives p' < x mixed with a uniform density on [0, x]:
//   M_n(x) = (1/x) int_0^x (p'/x)^k ((1-p')/(1-x))^(n-k) dp'
//          = B(k+1, n-k+1) I_x(k+1, n-k+1) / (x^(k+1) (1-x)^(n-k))
// (I the regularised incomplete beta function). For every p >= x it is a nonnegative
// supermartingale with M_0 = 1, so by Ville's inequality P(exists n: M_n(x) >= 1/a) <= a.
// M_n(x) increases with x and decreases with k, so the upper bound
//   U_n = sup {x : M_n(x) < 1/a}
// satisfies P(exists n: p > U_n) <= a: a one-sided (1 - a) confidence sequence. The lower
// bound is the upper bound of the success probability: L_n(k) = 1 - U_n(n - k).
//
// Quantile xi_q of a metric (Howard and Ramdas 2022, "Sequential estimation of quantiles
// with applications to A/B-testing and best-arm identification", Bernoulli 28(3)): the
// indicators 1{X <= c} and 1{X >= c} are Bernoulli, so the same test on their counts gives
// order-statistic bounds valid at every n:
//   upper: X_(n - k*), k* = max {k : M_n(k; 1 - q) >= 1/a}  (+inf when there is none)
//   lower: X_(k* + 1), k* = max {k : M_n(k; q) >= 1/a}       (-inf when there is none)
// (1-based order statistics). Proof of the upper one: if xi_q > X_(n-k*), at most k*
// observations are >= xi_q, and their probability is >= 1 - q, so M_n >= 1/a.
#pragma once

#include <cstdint>
#include <vector>

#include "stats/intervals.h"

namespace uamc {

/// log M_n(x) above, for k failures in n trials and 0 < x < 1.
double mixture_log_martingale(std::int64_t k, std::int64_t n, double x);

/// One-sided anytime-valid upper bound U_n of a proportion at level c (e.g. 0.95); 1 when k = n.
double cs_proportion_upper(std::int64_t k, std::int64_t n, double c);
/// One-sided anytime-valid lower bound: 1 - cs_proportion_upper(n - k, n, c).
double cs_proportion_lower(std::int64_t k, std::int64_t n, double c);

/// k* = max {k in 0..n : M_n(k; x) >= 1/(1-c)}, or -1 when there is none.
std::int64_t cs_max_count(std::int64_t n, double x, double c);

/// 1-based ranks of the anytime-valid one-sided quantile bounds of a sample of n: the
/// lower bound is X_(lower) (0: -inf), the upper X_(upper) (n + 1: +inf).
QuantileRanks cs_quantile_ranks(std::int64_t n, double q, double c);

}  // namespace uamc
