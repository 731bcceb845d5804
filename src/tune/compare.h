// Paired comparison of two candidates on the same trials (common random numbers).
// Improvement = start - tuned: positive means the tuned gains are better (lower).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "tune/evaluation.h"

namespace uamc::tune {

/// Student-t confidence interval of the mean of paired differences d_i.
struct PairedT {
  std::int64_t n = 0;        // pairs
  double mean = 0, sd = 0;   // of d (sd: n - 1)
  double lo = 0, hi = 0;     // mean -+ t_{(1+c)/2, n-1} sd / sqrt(n); NaN when n < 2
};
PairedT paired_t(const std::vector<double>& d, double confidence);

/// Paired bootstrap of a statistic difference g(start) - g(tuned): B resamples of the trial
/// indices with replacement (the same rows for both candidates), a percentile interval.
/// Resample b draws row k as floor(u n), u = uniform01(seed, b, k, stream kFirstUser + 11):
/// deterministic, and independent of the thread count.
struct BootstrapCI {
  double estimate = 0;   // on the full sample
  double lo = 0, hi = 0; // percentile interval; NaN when B = 0
  std::int64_t resamples = 0;
};
BootstrapCI paired_bootstrap(const TrialSet& start, const TrialSet& tuned,
                             const std::function<double(const TrialSet&)>& g, std::int64_t resamples,
                             std::uint64_t seed, double confidence);

/// Per-trial differences start - tuned of a metric over the trials where both succeeded.
std::vector<double> paired_differences(const TrialSet& start, const TrialSet& tuned, int metric);

}  // namespace uamc::tune
