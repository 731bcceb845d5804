// `uamc tune`: NLopt searches the free gains of a tuning file (tune_spec.h) on the trials of
// its campaign, every candidate on the same trials (common random numbers), each
// evaluation's trials in parallel with the campaign engine (run_trials). Every evaluation is
// appended to the output as it completes; an interrupted tuning resumes from its `.part`
// file by re-running the optimiser from the start and taking each evaluation whose
// normalised coordinates match (bit for bit) the stored evaluation of the same sequence
// number from the file instead of simulating it, which reproduces the uninterrupted
// sequence exactly. After the search the start and the best gains are both run on the
// held-out trials and compared pairwise. File layout `uamc-tune`: docs/FORMAT.md.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "campaign/engine.h"
#include "tune/compare.h"
#include "tune/evaluation.h"
#include "tune/tune_spec.h"

namespace uamc::tune {

struct TuneOptions {
  std::string output;
  bool overwrite = false;
  bool resume = false;
  bool lock = true;  // false: --no-lock (no lock on the output; docs/CLUSTER.md)
  int threads = 0;        // 0 = OpenMP default
  bool progress = true;   // progress lines on stderr
  /// Called after each evaluation is stored or reused (its sequence number). Tests use it to
  /// interrupt (they set *cancel).
  std::function<void(std::int64_t)> on_evaluation;
  /// Set (e.g. by SIGINT): the trials in flight are abandoned, the evaluations so far stay
  /// stored, and the summary says `interrupted` (the file resumes). The CLI passes
  /// interrupt_flag() after installing its handlers; nullptr: never.
  const std::atomic<bool>* cancel = nullptr;
  /// How each candidate's trials, and the held-out trials, are run (empty: run_trials in this
  /// process). Under mpirun the CLI passes Cluster::executor (cluster/mpi_runner.h), which
  /// distributes them over every rank with the payload of tune/mpi_tune.h.
  TrialExecutor executor;
};

/// One candidate evaluated on the evaluation trials.
struct Evaluation {
  std::int64_t index = 0;      // sequence number
  std::int64_t start = 0;      // multi-start number
  std::vector<double> x;       // normalised coordinates
  std::vector<double> gains;   // physical gains (spec.free order)
  EvalStats value;
  double wall_time = 0;        // s
  bool feasible = true;
  bool reused = false;         // taken from the file on resume
};

/// Values of one candidate on one trial set, by recorded statistic name.
struct CandidateReport {
  EvalStats value;
  std::int64_t n_trials = 0;
};

struct HeldoutComparison {
  CandidateReport start, best;
  PairedT rms_pos_err;            // paired t of per-trial rms_pos_err differences (both succeeded)
  PairedT effort_torque, effort_thrust;
  BootstrapCI p95_rms_pos_err;    // paired bootstrap of p95(rms_pos_err) start - best
  BootstrapCI objective;          // paired bootstrap of the objective start - best
  double confidence = 0.95;
};

/// One point of a Pareto front (docs/TUNE.md, "Pareto front"): a candidate of sweep run
/// `run` (-1: of the main search), its error and effort statistics on the evaluation trials.
struct ParetoPoint {
  std::int64_t run = 0, evaluation = 0;  // sweep run (-1: main search), evaluation index within it
  double weight = 0;                     // the run's effort weight or epsilon (NaN for the main search)
  std::vector<double> x, gains;
  double error = 0, effort = 0;
};

struct ParetoResult {
  std::vector<double> weights;                // each run's effort weight, or its epsilon
  std::vector<std::vector<Evaluation>> runs;  // each run's evaluations (its objective's values)
  std::vector<ParetoPoint> front;             // non-dominated, by increasing effort
  std::int64_t candidates = 0;                // feasible evaluations without a failed trial (runs and main search)
  std::int64_t ran = 0, reused = 0;
};

/// The indices of the non-dominated points of (error, effort) pairs, both minimised: no
/// other point is <= in both and < in one. Of points with equal values only the first is
/// kept. Ordered by increasing effort (then error, then index).
std::vector<std::size_t> non_dominated(const std::vector<std::pair<double, double>>& points);

/// The race of algorithm grid (successive halving, docs/TUNE.md "Racing").
struct RaceRung {
  std::int64_t n_trials = 0;  // trials per candidate at this rung (a prefix of the evaluation trials)
  std::int64_t alive = 0;     // candidates evaluated at this rung
};
struct RaceResult {
  bool racing = false;                  // false: every candidate on every trial
  std::int64_t candidates = 0;          // the start and the grid points
  std::int64_t trial_simulations = 0;   // trials simulated (start included)
  std::int64_t full_trial_simulations = 0;  // candidates x evaluation trials
  std::vector<RaceRung> rungs;
};

struct TuneSummary {
  std::vector<Evaluation> evaluations;
  std::int64_t best = -1;          // index into evaluations
  std::int64_t ran = 0, reused = 0;
  std::vector<std::string> start_results;  // NLopt result of each start ("xtol_reached", ...)
  std::string stop_reason;
  bool interrupted = false, complete = false;
  std::optional<HeldoutComparison> heldout;
  std::optional<ParetoResult> pareto;  // with `pareto:`
  std::optional<RaceResult> race;      // with algorithm.name: grid
  double wall_time = 0;
  std::string final_path;
};

/// Runs (or resumes) a tuning. InputError for refused outputs (an existing file without
/// --overwrite/--resume, a partial file of another tuning).
TuneSummary run_tune(const TuneSpec& spec, const TuneOptions& opt);

/// The report table (in-sample and held-out values of start and best, improvement and CIs).
std::string format_report(const TuneSpec& spec, const TuneSummary& s);

/// The Pareto front table (run, weight, evaluation, error, effort, gains).
std::string format_pareto(const TuneSpec& spec, const ParetoResult& p);

/// The scenario file of the tuned gains (`uamc tune --export-scenario`): the base scenario of
/// the held-out campaign (of the evaluation campaign when there is none) with the best gains
/// set, resolved at full precision, under a comment naming the tuning, the gains and the
/// held-out result. `uamc sim` of it flies exactly that scenario, undispersed.
std::string tuned_scenario_text(const TuneSpec& spec, const TuneSummary& s);

/// Value of a recorded statistic of an evaluation by name (NaN when not recorded).
double recorded(const TuneSpec& spec, const EvalStats& v, const std::string& name);

}  // namespace uamc::tune
