// The parts of `uamc tune` (tuner.h), one file per concern:
//   tune_file.cpp   the uamc-tune file: its layout, the /evaluations table (docs/FORMAT.md)
//   search.cpp      a candidate on a trial set, and the NLopt search over candidates
//   heldout.cpp     the held-out trials of the start and best gains and their comparison
//   tune_report.cpp the text report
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
/// Runs every trial of `c` with the gains; nullopt when interrupted.
std::optional<TrialSet> run_set(const Campaign& c, const TuneSpec& spec, const std::vector<double>& gains, int threads,
                                const TrialExecutor& executor);
/// The search: fills sum.evaluations, best, ran, reused, start_results, stop_reason,
/// interrupted; evaluations stored in the file (`stored`) are taken instead of simulated.
void run_search(const TuneSpec& spec, const TuneOptions& opt, storage::AppendTable& table, std::vector<Evaluation> stored,
                TuneSummary& sum);

// ---- heldout.cpp
/// Runs (or completes) the held-out trials of the start and best gains into /heldout and
/// writes their comparison into `sum.heldout` and the file; false when interrupted.
bool run_heldout(storage::H5File& f, const TuneSpec& spec, TuneSummary& sum, const TuneOptions& opt);

}  // namespace uamc::tune::detail
