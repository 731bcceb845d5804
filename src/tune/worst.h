// Worst-case search (`uamc worst CAMPAIGN -o worst.yaml`): maximises a per-trial metric over
// a campaign's dispersion box with an NLopt global method, then refines the best point with a
// local one, under a budget of trials; and, for comparison, runs plain Monte Carlo on the
// same budget (the trials of `uamc run CAMPAIGN --trials BUDGET`).
//
// The box is the design's unit cube u in [0, 1]^d: every dispersion maps its u's to values by
// its quantile function (distributions.h), so the box is each bounded distribution's support.
// Unbounded dimensions (normal, truncated_normal with an infinite bound) are searched over
// u in [Phi(-3), Phi(3)], i.e. mean +- 3 sd. A `choice` dimension is piecewise constant.
//
// The score of a trial is the metric when it succeeds. A failed trial scores
// kFailureScore + (1 - failure_time / duration): above every success, earlier failures higher,
// so the search looks for failures first.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "stats/subset_simulation.h"
#include "sim/trial.h"

namespace uamc::tune {

inline constexpr double kFailureScore = 1e6;

enum class GlobalMethod { kDirectL, kCrs2, kIsres };

struct BoxSearchOptions {
  GlobalMethod method = GlobalMethod::kDirectL;
  std::int64_t budget = 200;     // evaluations, global and local together
  double local_fraction = 0.25;  // of the budget left for the local refinement (BOBYQA)
  std::uint64_t seed = 1;        // CRS2 and ISRES are randomised (nlopt_srand)
};

struct BoxMaximum {
  std::vector<double> x;
  double value = 0;
  std::int64_t evaluations_global = 0, evaluations_local = 0;
  double value_global = 0;  // the best before refinement
};

/// Maximises f over the box [lo, hi] (deterministic for a given seed). Never evaluates f
/// more than budget times.
BoxMaximum maximise_in_box(const std::function<double(const std::vector<double>&)>& f, const std::vector<double>& lo,
                           const std::vector<double>& hi, const BoxSearchOptions& opt);

struct WorstOptions {
  std::string metric = "rms_pos_err";
  BoxSearchOptions search;
  int threads = 0;  // for the Monte Carlo comparison
};

struct WorstResult {
  BoxMaximum search;
  Scenario scenario;           // of the worst point found
  TrialResult trial;           // its result
  std::vector<std::string> param_names;
  std::vector<double> params;  // its parameter values (the campaign's param columns)
  double mc_worst = 0;         // the worst score of the Monte Carlo trials (budget of them)
  std::int64_t mc_worst_trial = -1, mc_trials = 0;
  // Both answers flown again under the reference integration (campaign/verify.h), and their
  // scores there: which method found the worse case is decided on these.
  TrialResult verified, mc_verified;
  double verified_score = 0, mc_verified_score = 0;
};

/// Score of a trial result (see above).
double worst_score(const TrialResult& r, int metric, double duration);

/// The box of a campaign's design dimensions (see above).
void design_box(const Campaign& c, std::vector<double>& lo, std::vector<double>& hi);

/// Runs the search and the Monte Carlo comparison. `cancel` stops both (then throws nothing;
/// the result is incomplete and the caller reports the interruption).
WorstResult find_worst(const Campaign& c, const WorstOptions& opt, const std::atomic<bool>* cancel = nullptr);

/// The comparison of the search with plain Monte Carlo on the same budget, one sentence:
/// both worst scores, the Monte Carlo trial, their difference and which found the worse case.
std::string worst_comparison(const WorstOptions& opt, const WorstResult& r);

/// The scenario file `uamc sim` replays: the worst scenario, resolved, with a comment header
/// naming the campaign, the search and its result.
std::string worst_scenario_text(const Campaign& c, const WorstOptions& opt, const WorstResult& r);

}  // namespace uamc::tune

namespace uamc::tune {

struct RareOptions {
  std::string metric = "rms_pos_err";
  double threshold = 0;  // failure: a failed trial, or metric > threshold
  SubsetOptions subset;
  int threads = 0;
  std::int64_t verify = 10;  // points flown again under the reference (0: none), see below
};

/// The answer of `uamc rare` checked under the reference integration (campaign/verify.h):
/// the `verify` evaluated points nearest the failure boundary (|g| smallest, where an
/// integration error can change a point's class) and `verify` others at random. `flips`
/// counts those whose class (g <= 0 or not) differs under the reference.
struct RareVerification {
  std::int64_t points = 0, nearest = 0, flips = 0;  // verified, of them nearest the boundary, class changed
  double max_metric_disagreement = 0;  // of the metric, over the successes of both
};

/// Subset simulation (stats/subset_simulation.h) of P(trial fails or metric > threshold)
/// over a campaign's dispersions: z standard normal maps to the design's u = Phi(z), so the
/// scenarios have the campaign's distribution. g = threshold - metric for a success, and
/// -1 - (1 - failure_time / duration) for a failed trial. Trials of a batch run in parallel.
SubsetResult rare_failure(const Campaign& c, const RareOptions& opt, const std::atomic<bool>* cancel = nullptr,
                          RareVerification* verification = nullptr);

}  // namespace uamc::tune
