// Statistics of per-trial metrics used by `uamc check` and the tuner's objectives. The
// definitions match analysis/stats.py (numpy's default "linear" percentile; the exact
// empirical CVaR), which computes them in the same order (a test compares the bits).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace uamc {

double mean_of(const std::vector<double>& x);
double std_of(const std::vector<double>& x);  // sample standard deviation (n - 1)
/// Percentile q in [0, 100], linear interpolation between order statistics (numpy default).
double percentile_of(std::vector<double> x, double q);
/// Conditional value at risk of the upper tail (large = bad) at level a in (0, 1), exact on
/// the sample's empirical distribution: the minimum over c of Rockafellar and Uryasev's
///   F(c) = c + sum_i (x_i - c)_+ / ((1 - a) n)
/// (Rockafellar and Uryasev 2002, "Conditional value-at-risk for general loss distributions",
/// J. Banking & Finance 26, Thm. 10), attained at VaR = X_(m), m = ceil(a n) (the lower
/// a-quantile of the empirical distribution, not an interpolated percentile):
///   CVaR = X_(m) + sum_{i > m} (X_(i) - X_(m)) / ((1 - a) n)
///        = [ (m - a n) X_(m) + sum_{i > m} X_(i) ] / ((1 - a) n),
/// the mean of the worst (1 - a) n trials with the fractional atom of X_(m) weighted
/// exactly; so min <= VaR <= CVaR <= max, and it is the mean of the top k when (1 - a) n = k.
/// (1 - a) n within 1e-9 (relative) of an integer is taken as that integer (cvar_tail_mass:
/// a = 0.95 is not exact in binary). analysis/stats.py computes the same in the same order.
double cvar_of(std::vector<double> x, double a);
/// (1 - a) n, snapped to an integer within 1e-9 relative.
double cvar_tail_mass(double a, std::size_t n);

/// A statistic by name: mean, median, std, min, max, pNN (e.g. p95, p99.9), cvarNN (e.g.
/// cvar90 = CVaR at 0.90), worst (= max). nullopt when the name is unknown.
std::optional<double> statistic(const std::string& name, const std::vector<double>& x);
/// True when `name` is a statistic statistic() understands.
bool is_statistic_name(const std::string& name);

}  // namespace uamc
