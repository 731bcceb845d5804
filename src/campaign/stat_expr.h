// Requirement expressions over a campaign's trials, shared by `uamc run --until` and
// `uamc check --require` (docs in README "Using uamc in your CI" and "Sequential stopping").
//
//   requirement := term OP (NUMBER | term)   OP: < <= > >= == !=
//   term        := COUNT [@CTRL]             failure_rate | failures | trials
//                | STAT "(" METRIC [@CTRL] ")"  STAT: mean median std min max pNN cvarNN
//                                            (statistics.h), over the successful trials
//                | verify_error "(" METRIC [@CTRL] ")"  the largest disagreement of the
//                                            metric under the reference integration
//                                            (`uamc run --verify`, campaign/verify.h)
//                | BOUND "(" inner ")"       BOUND: halfwidthNN upperNN lowerNN, NN the
//                                            confidence in percent (e.g. halfwidth95)
//   inner       := failure_rate [@CTRL] | mean(METRIC [@CTRL]) | median(...) | pNN(...)
//
// @CTRL names one controller of a campaign that names several (docs/CAMPAIGN.md): each term
// is evaluated on that controller's table, so `p95(rms_pos_err@a) < p95(rms_pos_err@b)`
// compares two controllers on the same trials. A term on the right compares two terms.
//
// upperNN/lowerNN are one-sided NN % confidence bounds, halfwidthNN half the width of the
// two-sided NN % interval, by the methods of intervals.h (Clopper-Pearson for the failure
// rate, order statistics for quantiles, Student t for the mean). An unbounded interval (too
// few trials) has halfwidth +inf, so a --until target is then not met.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace uamc {

struct StatTerm {
  std::string bound;      // "", "halfwidth", "upper" or "lower"
  double confidence = 0;  // of the bound, in (0, 1)
  std::string stat;       // failure_rate, failures, trials, or a statistic name
  std::string metric;     // empty for the counts
  std::string controller; // "@NAME": a controller of a paired campaign ("" = the only one)
  std::string text() const;
};

struct Requirement {
  std::string text;  // as given
  StatTerm term;
  std::string op;
  double bound = 0;
  std::optional<StatTerm> rhs;     // a term on the right instead of a number
  bool holds(double value) const;  // value OP bound; false for NaN
};

/// Parses one requirement; `where` names its source in messages (e.g. "--until"). Throws
/// InputError with the column of the problem.
Requirement parse_requirement(const std::string& text, const std::string& where);

/// The trials a requirement is evaluated on.
struct TrialSample {
  std::int64_t done = 0, failures = 0;
  /// The values of a metric over the successful trials.
  std::function<std::vector<double>(const std::string& metric)> successful;
  /// The largest disagreement of a metric over the verified trials (campaign/verify.h);
  /// empty where no verification is known (the term is then NaN).
  std::function<double(const std::string& metric)> verify_error;
};

/// The value of a term (NaN when undefined, e.g. a statistic of no successful trials).
double evaluate(const StatTerm& t, const TrialSample& s);

}  // namespace uamc
