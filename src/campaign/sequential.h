// Sequential stopping (`uamc run CAMPAIGN --until EXPR`): the campaign runs in stages, each a
// prefix of its fixed trial sequence, trials [0, N_k) with N_k = min_trials + k * check_every
// (capped at the campaign's trial count, the maximum), until every requirement holds on the
// prefix (stat_expr.h) or the maximum is reached. Each stage is a whole prefix and the rule is
// evaluated on it alone, so the stopping point N is a pure function of the campaign: the same
// for any thread count, MPI rank count, interruption and resume.
//
// The result file is the fixed-N run's: `uamc run CAMPAIGN --trials N` gives the same trial
// records bit for bit and the same resolved campaign (its root attributes add until_*, below).
// While it runs, OUT.part holds the campaign at its maximum trial count; an interrupted run
// resumes from it with --resume. Designs whose trial i depends on the trial count (latin_hypercube,
// saltelli) and shards are refused.
//
// What a met rule guarantees. upperNN/lowerNN of the failure rate or of a quantile are
// anytime-valid (confidence_sequence.h): the bound holds at every checkpoint at once with
// probability >= NN %, so stopping at the first checkpoint where it is met keeps the level,
// however many checkpoints there are. halfwidthNN targets use the fixed-n interval at the
// stopping point: a fixed-width rule in the sense of Chow and Robbins (1965), whose coverage
// tends to NN % as the target width goes to 0 and is not guaranteed at a finite width (the
// width at stopping depends on the data). A bound of a mean has no anytime-valid version and
// is refused; point statistics (p95(...) < x) carry no confidence statement.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "campaign/runner.h"
#include "stats/stat_expr.h"

namespace uamc {

struct StoppingRule {
  std::vector<Requirement> until;  // all must hold
  std::int64_t check_every = 100;
  std::int64_t min_trials = 0;     // first check (0: check_every)
};

struct SequentialSummary {
  RunSummary run;                  // as run_campaign's; total = the trials of the final file
  std::int64_t stopped_at = 0;     // N, when complete
  bool met = false;                // the rule held at N (else N is the maximum)
  std::vector<std::string> lines;  // the requirements' values at N: "p95(rms_pos_err) = ... < ..."
};

/// Checks that a campaign may be run sequentially (InputError otherwise).
void validate_sequential(const Campaign& c, const RunOptions& opt, const StoppingRule& rule);

/// Runs a campaign with sequential stopping; `run` runs one stage (run_campaign, or the MPI
/// engine's rank-0 run with the trials distributed).
SequentialSummary run_campaign_until(const Campaign& c, const RunOptions& opt, const StoppingRule& rule,
                                     const std::function<RunSummary(const Campaign&, const RunOptions&)>& run = run_campaign);

/// The requirement values on the trials [0, n) of a campaign file's table, with the
/// anytime-valid bounds (RequirementSample::anytime).
std::vector<TermValue> evaluate_on_prefix(const std::string& path, const std::vector<Requirement>& reqs, std::int64_t n);

/// "p_fail < x at 95 %" (zero failures, one-sided Clopper-Pearson) or "p_fail = k/n [lo, hi] at 95 %",
/// then the anytime-valid 95 % upper bound (valid after a sequential stop).
std::string failure_probability_text(std::int64_t failures, std::int64_t n);

}  // namespace uamc
