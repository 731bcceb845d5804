// The parts of `uamc tune` (tuner.h), one file per concern:
//   tune_file.cpp   the uamc-tune file: its layout, the /evaluations table (docs/FORMAT.md)
//   search.cpp      a candidate on a trial set, and the NLopt search over candidates
//   heldout.cpp     the held-out trials of the start and best gains and their comparison
//   tune_report.cpp the text report
//   pareto.cpp      the weighted sweep of NLopt runs and its non-dominated front
//   racing.cpp      algorithm grid: every grid candidate, or successive halving over them
//   tuner.cpp       run_tune: the file, the search, the held-out run, in that order
// Internal to src/tune; not part of its interface.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "storage/append_table.h"
#include "storage/h5file.h"
#include "tune/tuner.h"

namespace uamc::tune::detail {

using Clock = std::chrono::steady_clock;

std::vector<std::uint64_t> bits_of(const std::vector<double>& x);
double seconds_since(Clock::time_point t0);

// ---- tune_file.cpp
/// The columns of /evaluations.
std::vector<storage::AppendColumn> eval_columns(const TuneSpec& spec);
void append_eval(storage::AppendTable& t, const Evaluation& e);
std::vector<Evaluation> read_evals(const TuneSpec& spec, const storage::AppendTable& t);
/// Header, sources, /free and an empty /evaluations of a new tuning file.
void create_layout(storage::H5File& f, const TuneSpec& spec, const std::string& resolved);

// ---- search.cpp
/// Runs trials first .. first + count - 1 of `c` with the gains (count < 0: up to the last
/// trial) through `executor` (every MPI rank under mpirun, else run_trials); nullopt when
/// `cancel` (TuneOptions::cancel; may be null) is set before or while they run.
std::optional<TrialSet> run_set(const Campaign& c, const TuneSpec& spec, const std::vector<double>& gains, int threads,
                                const TrialExecutor& executor, const std::atomic<bool>* cancel, std::int64_t first = 0,
                                std::int64_t count = -1);
/// Better-than for the best evaluation: feasible first, then lower violation, then lower
/// objective (false on ties, so the earlier one stays best).
bool better(const Evaluation& a, const Evaluation& b);
/// The search: fills sum.evaluations, best, ran, reused, start_results, stop_reason,
/// interrupted; evaluations stored in the file (`stored`) are taken instead of simulated.
void run_search(const TuneSpec& spec, const TuneOptions& opt, storage::AppendTable& table, std::vector<Evaluation> stored,
                TuneSummary& sum);

// ---- pareto.cpp
/// Runs (or resumes) the sweep's NLopt runs into /pareto and writes the front; fills
/// sum.pareto; false when interrupted.
bool run_pareto(storage::H5File& f, const TuneSpec& spec, const TuneOptions& opt, TuneSummary& sum);

// ---- racing.cpp
/// algorithm grid: every candidate of the grid on the evaluation trials, or raced by
/// successive halving (spec.racing); the fully evaluated ones go to /evaluations (stored
/// rows are checked, bit for bit, on resume), the race to /racing. Fills the same fields of
/// `sum` as run_search, and sum.race.
void run_grid(storage::H5File& f, const TuneSpec& spec, const TuneOptions& opt, storage::AppendTable& table,
              const std::vector<Evaluation>& stored, TuneSummary& sum);

// ---- heldout.cpp
/// Runs (or completes) the held-out trials of the start and best gains into /heldout and
/// writes their comparison into `sum.heldout` and the file; false when interrupted.
bool run_heldout(storage::H5File& f, const TuneSpec& spec, TuneSummary& sum, const TuneOptions& opt);

}  // namespace uamc::tune::detail
