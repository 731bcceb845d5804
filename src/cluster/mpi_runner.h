// The MPI campaign engine (built with -DUAMC_WITH_MPI=ON; docs/CLUSTER.md).
//
// `mpirun -np N uamc run CAMPAIGN -o OUT` distributes the trials over N ranks, each running
// them with its OpenMP threads, into one result file that only rank 0 opens (serial HDF5).
// Every trial is a pure function of (campaign, index), so the file is bit-identical in every
// trial record to the single-process run of the same campaign.
//
// Protocol (master/worker, rank 0 computing too; only each rank's main thread calls MPI,
// MPI_THREAD_FUNNELED). For each *job* (one call of Cluster::executor() on rank 0):
//   rank 0 -> worker   CTL   "J" + job payload (workers rebuild the campaign and the
//                            scenario modification from it, see JobDecoder), or "E": end
//   worker -> rank 0   REQ   {threads, idle threads, items wanted}
//   rank 0 -> worker   WORK  {status, items...}: status 0 = items follow (index*2 + series
//                            flag), 1 = no more work in this job, 2 = none now, ask again
//                            when a thread is idle (the tail of the job: no prefetching)
//   worker -> rank 0   REC   one serialized TrialRecord (index, outcome, failure time,
//                            reason, params, metrics, optional series), MPI_Isend
//   worker -> rank 0   ERR   an error text (the job stops; rank 0 rethrows it)
//   rank 0 -> worker   STOP  stop now (SIGINT/SIGTERM on rank 0, or an error): trials in
//                            flight are abandoned, as in a single-process run
//   worker -> rank 0   DONE  the worker's statistics; it holds no more work
//   rank 0 -> worker   FIN   the job is over (nothing more will arrive for it)
// Work is handed out dynamically in small guided chunks, so trials of unequal length (a
// failed trial ends early) balance; a worker that leaves a job early (its own signal) has
// its unfinished indices handed to the others. Rank 0 gives each received record to the
// job's sink, under the same lock as its own threads' records: run_campaign writes them
// through its usual batching and flushing path (RunOptions::executor), so the MPI file is
// written by the single-process writer (runner.cpp, result_file.cpp, output_file.cpp), and
// the tuner's evaluations and held-out trials likewise (TuneOptions::executor).
//
// The pieces (MPI build): mpi_comm.h (the communicator and byte messages), mpi_protocol.h
// (message layouts; rank 0's side of a job in mpi_root.cpp, a serving rank's in
// mpi_worker.cpp), mpi_stats.h (statistics), mpi_runner.cpp (Cluster). No global state: the
// communicator, whether the serving ranks were released and the last job's statistics belong
// to the Cluster that main() creates and passes to the commands.
//
// In the non-MPI build Cluster is this process alone (cluster_local.cpp: rank 0 of 1, an
// empty executor, i.e. run_trials), so callers need no #ifdef; no MPI code is compiled.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "campaign/engine.h"
#include "cluster/mpi_stats.h"
#include "campaign/runner.h"

namespace uamc {

/// What a serving rank needs to run a job's trials: the campaign and the modification of
/// each trial's scenario (ScenarioChange::apply of the job rank 0 runs).
struct DistributedJob {
  const Campaign* campaign = nullptr;
  std::function<void(Scenario&)> modify;
};
/// Rebuilds a job on a serving rank from the payload rank 0 sent with it
/// (ScenarioChange::payload).
using JobDecoder = std::function<DistributedJob(const std::string& payload)>;

/// Thrown on ranks that must exit with `code` without printing (another rank reports).
struct SilentExit : std::runtime_error {
  explicit SilentExit(int c) : std::runtime_error("silent exit"), code(c) {}
  int code;
};

/// The processes a command runs on: MPI's world in the MPI build (a singleton without
/// mpirun), this process alone otherwise. Created once, in main(), and passed to the
/// commands that distribute their trials (run, tune).
class Cluster {
 public:
  /// MPI build: MPI_Init_thread(MPI_THREAD_FUNNELED) and the engine's communicator;
  /// MPI_Finalize at destruction. Otherwise nothing.
  Cluster(int& argc, char**& argv);
  ~Cluster();
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;

  int rank() const;
  int size() const;
  bool is_root() const { return rank() == 0; }

  /// Refuses (InputError) a launch of several processes by mpirun/mpiexec that do not form
  /// one MPI world of that size: a build without MPI, or an MPI library other than the
  /// launcher's. Each process would otherwise run the whole campaign into the same output.
  void refuse_unconnected_launch() const;

  /// Collective agreement after a step every rank does (e.g. loading the campaign): returns
  /// when no rank failed; otherwise one rank rethrows its error (rank 0's if it failed) and
  /// the others throw SilentExit(2).
  void agree_or_throw(std::exception_ptr local_error) const;

  /// Rank 0: the executor that distributes a job's trials over every rank (the other ranks
  /// must be in serve(), whose decoder rebuilds ScenarioChange::apply from its payload); with
  /// one rank, empty (run_trials in this process). Valid while this Cluster lives.
  TrialExecutor executor();
  /// Ranks other than 0: runs the jobs rank 0 sends until it calls end().
  void serve(const JobDecoder& decode, int threads, const std::atomic<bool>* cancel);
  /// Rank 0: releases the serving ranks (idempotent; a no-op with one rank). No job after it.
  void end();
  /// Communication statistics of the last distributed job on rank 0.
  const DistributedStats& last_stats() const;

  /// Collective: rank 0 calls `body` with `opt` whose executor distributes the trials over
  /// all ranks (any number of campaign runs of `c`: e.g. the stages of sequential stopping),
  /// then releases the others; they serve jobs of `c` until then.
  void run(const Campaign& c, const RunOptions& opt, const std::function<void(const RunOptions&)>& body);
  /// Collective: rank 0 runs run_campaign with the trials distributed; the other ranks serve.
  /// The summary is meaningful on rank 0 only.
  RunSummary run_campaign(const Campaign& c, const RunOptions& opt);

 private:
  struct State;  // MPI build: the communicator, whether end() was called, the last statistics
  std::unique_ptr<State> state_;
};

}  // namespace uamc
