#include "tune/compare.h"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

#include "sampling/sampling.h"
#include "stats/statistics.h"

namespace uamc::tune {

PairedT paired_t(const std::vector<double>& d, double confidence) {
  PairedT r;
  r.n = static_cast<std::int64_t>(d.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (r.n == 0) {
    r.mean = r.sd = r.lo = r.hi = nan;
    return r;
  }
  r.mean = mean_of(d);
  if (r.n < 2) {
    r.sd = r.lo = r.hi = nan;
    return r;
  }
  r.sd = std_of(d);
  const boost::math::students_t dist(static_cast<double>(r.n - 1));
  const double t = boost::math::quantile(boost::math::complement(dist, (1.0 - confidence) / 2.0));
  const double half = t * r.sd / std::sqrt(static_cast<double>(r.n));
  r.lo = r.mean - half;
  r.hi = r.mean + half;
  return r;
}

BootstrapCI paired_bootstrap(const TrialSet& start, const TrialSet& tuned, const std::function<double(const TrialSet&)>& g,
                             std::int64_t resamples, std::uint64_t seed, double confidence) {
  BootstrapCI r;
  r.estimate = g(start) - g(tuned);
  r.resamples = resamples;
  const std::size_t n = start.size();
  if (resamples <= 0 || n == 0) {
    r.lo = r.hi = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  const auto stream = static_cast<std::uint32_t>(RandomStream::kFirstUser) + 11;
  std::vector<double> diffs;
  diffs.reserve(static_cast<std::size_t>(resamples));
  std::vector<std::size_t> rows(n);
  for (std::int64_t b = 0; b < resamples; ++b) {
    for (std::size_t k = 0; k < n; ++k) {
      const double u = uniform01(seed, static_cast<std::uint64_t>(b), static_cast<std::uint32_t>(k), stream);
      rows[k] = std::min(n - 1, static_cast<std::size_t>(u * static_cast<double>(n)));
    }
    diffs.push_back(g(start.subset(rows)) - g(tuned.subset(rows)));
  }
  const double a = (1.0 - confidence) / 2.0;
  r.lo = percentile_of(diffs, 100.0 * a);
  r.hi = percentile_of(diffs, 100.0 * (1.0 - a));
  return r;
}

std::vector<double> paired_differences(const TrialSet& start, const TrialSet& tuned, int metric) {
  std::vector<double> d;
  for (std::size_t i = 0; i < start.size() && i < tuned.size(); ++i)
    if (start.outcome[i] == 0 && tuned.outcome[i] == 0) d.push_back(start.metrics[i][metric] - tuned.metrics[i][metric]);
  return d;
}

}  // namespace uamc::tune
