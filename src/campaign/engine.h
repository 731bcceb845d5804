// The trial engine: runs jobs of a campaign in parallel (OpenMP, dynamic schedule, one
// TrialWorker per thread) and hands each result on in completion order. It knows nothing of
// files, signals or progress: callers give it a sink for the records and a cancel flag
// (runner.h writes records to a result file; the tuner scores them; mpi_runner.h
// distributes the same contract over MPI ranks).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "sim/trial.h"

namespace uamc {

/// Which trials a process runs: index % count == index_of_shard.
struct Shard {
  std::int64_t index = 0;
  std::int64_t count = 1;
  bool contains(std::int64_t trial) const { return trial % count == index; }
};

/// One job's result as the engine hands it on (in completion order). The engine's unit is
/// the job (Campaign::n_jobs): trial `c.job_trial(index)` flown by controller
/// `c.job_controller(index)`; for a single-controller campaign the job is the trial.
struct TrialRecord {
  std::int64_t index = 0;  // job index
  TrialResult result;
  std::vector<double> params;
  std::vector<double> series;  // selected time series (S x width), empty if not selected
};
using RecordSink = std::function<void(TrialRecord&&)>;

/// How every job's scenario is changed before it runs (e.g. a tuning candidate's gains):
/// `apply` in this process, and `payload`, the same change as bytes from which the other MPI
/// ranks rebuild it (mpi_runner.h: JobDecoder; unused in one process). Empty: no change.
struct ScenarioChange {
  std::function<void(Scenario&)> apply;
  std::string payload;
};

/// Runs jobs [given indices] of a campaign and hands each result to `sink` (called under a
/// lock, in completion order). `run_trials` below is the single-process one; the MPI engine
/// (mpi_runner.h: Cluster::executor) distributes the same contract over MPI ranks. Every
/// caller (run, worst-k replay, sequential stopping, tune, held-out) goes through one.
using TrialExecutor = std::function<void(const Campaign& c, const std::vector<std::int64_t>& indices, int threads,
                                         const std::function<bool(std::int64_t)>& series_for, const RecordSink& sink,
                                         const std::atomic<bool>* cancel, const ScenarioChange& change)>;

/// Runs the jobs with `exec`, or with run_trials in this process when `exec` is empty.
void execute(const TrialExecutor& exec, const Campaign& c, const std::vector<std::int64_t>& indices, int threads,
             const std::function<bool(std::int64_t)>& series_for, const RecordSink& sink, const std::atomic<bool>* cancel,
             const ScenarioChange& change = {});

/// Time grid, signals and row width of the selected series of one controller's table.
struct SeriesLayout {
  std::vector<double> t;
  std::vector<SignalSpec> signals;  // the selected signals this controller's trace has
  std::vector<int> offsets;         // per signal: its column in this controller's full trace row
  int row_width = 0;                // sum of the signals' widths
};
/// The layout of controller k's series (k = 0 for a single-controller campaign): the
/// signals of `timeseries.signals` that controller k's trace has, in that order (`telemetry`
/// expanded to that controller's telemetry, each signal once), at their
/// columns in controller k's own trace (sim/trace_sink.h: the trial's signals around that
/// controller's telemetry). A controller without a signal (a_hat for px4_cascade) stores none.
SeriesLayout series_layout(const Campaign& c, std::int64_t controller);

/// Runs jobs [given indices] of a campaign in parallel and hands each result to `sink`
/// (called under a lock, in completion order). Shared by run, tune and replay.
/// `series_for(j)` tells whether job j records its selected time series. A job in flight
/// when `cancel` becomes true is abandoned (no record).
void run_trials(const Campaign& c, const std::vector<std::int64_t>& indices, int threads,
                const std::function<bool(std::int64_t)>& series_for, const RecordSink& sink,
                const std::atomic<bool>* cancel, const std::function<void(Scenario&)>& modify = {});

/// One thread's trial engine, as run_trials uses it (and the MPI engine's ranks): builds
/// job `index`'s scenario (its trial, its controller), runs it (with the selected series
/// when `series`), fills `rec`. Returns false when the trial was cancelled (not a result).
class TrialWorker {
 public:
  explicit TrialWorker(const Campaign& c);
  bool run(std::int64_t index, bool series, const std::function<void(Scenario&)>& modify,
           const std::atomic<bool>* cancel, TrialRecord& rec);

 private:
  const Campaign& c_;
  std::vector<SeriesLayout> L_;  // per controller
  TrialFactory factory_;
  TrialRunner runner_;
};

}  // namespace uamc
