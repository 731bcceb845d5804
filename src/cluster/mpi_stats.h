// Communication statistics of the MPI campaign engine (UAMC_MPI_STATS=1 prints them).
// No MPI here: the single-process build reports empty statistics through the same type.
#pragma once

#include <cstdint>

namespace uamc {

/// Communication statistics of one distributed job, as rank 0 saw them.
struct DistributedStats {
  std::int64_t trials_root = 0, trials_workers = 0;  // records computed on rank 0 / received
  std::int64_t record_messages = 0, record_bytes = 0;
  std::int64_t series_records = 0, series_bytes = 0;  // those of them carrying time series
  std::int64_t work_requests = 0, work_bytes = 0;    // REQ + WORK messages and their bytes
  double worker_send_s = 0;       // summed over workers: time in MPI_Isend of records
  double worker_wait_s = 0;       // summed over workers: request round trips (REQ -> WORK)
  double worker_compute_s = 0;    // summed over worker threads: time running trials
  double root_recv_s = 0;         // rank 0: receiving and decoding records
  double root_sink_s = 0;         // rank 0: the sink (writing) for received records
  double worker_comm_cpu_s = 0;   // summed over workers: CPU time of their communication threads
  double root_comm_cpu_s = 0;     // rank 0: CPU time of its communication thread
  double wall_s = 0;
};

/// What a worker reports with its DONE message (fixed layout: the same binary on every rank).
struct WorkerStats {
  double records = 0, record_bytes = 0, send_s = 0, wait_s = 0, requests = 0, work_bytes = 0, compute_s = 0, comm_cpu_s = 0;
};

/// Adds a worker's report to rank 0's statistics.
void add_worker_stats(DistributedStats& s, const WorkerStats& w);

/// Prints the statistics of a job over `ranks` ranks on stderr (UAMC_MPI_STATS=1).
void print_stats(const DistributedStats& s, int ranks);

/// Whether UAMC_MPI_STATS asks for the statistics.
bool stats_requested();

}  // namespace uamc
