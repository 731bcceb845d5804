// Statistics of per-trial metrics used by `uamc check` and the tuner's objectives. The
// definitions match analysis/stats.py (numpy's default "linear" percentile).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace uamc {

double mean_of(const std::vector<double>& x);
double std_of(const std::vector<double>& x);  // sample standard deviation (n - 1)
/// Percentile q in [0, 100], linear interpolation between order statistics (numpy default).
double percentile_of(std::vector<double> x, double q);
/// Conditional value at risk at level a in (0, 1) of the upper tail (large = bad), the
/// Rockafellar-Uryasev estimator: VaR_a + mean(max(x − VaR_a, 0)) / (1 − a).
double cvar_of(const std::vector<double>& x, double a);

/// A statistic by name: mean, median, std, min, max, pNN (e.g. p95, p99.9), cvarNN (e.g.
/// cvar90 = CVaR at 0.90), worst (= max). nullopt when the name is unknown.
std::optional<double> statistic(const std::string& name, const std::vector<double>& x);
/// True when `name` is a statistic statistic() understands.
bool is_statistic_name(const std::string& name);

}  // namespace uamc
