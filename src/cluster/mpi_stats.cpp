// Communication statistics of the MPI campaign engine (mpi_stats.h).
#include "cluster/mpi_stats.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace uamc {

void add_worker_stats(DistributedStats& s, const WorkerStats& w) {
  s.worker_send_s += w.send_s;
  s.worker_wait_s += w.wait_s;
  s.worker_compute_s += w.compute_s;
  s.worker_comm_cpu_s += w.comm_cpu_s;
}

bool stats_requested() {
  const char* e = std::getenv("UAMC_MPI_STATS");
  return e && *e && *e != '0';
}

void print_stats(const DistributedStats& s, int size) {
  const double nmsg = std::max<double>(1.0, static_cast<double>(s.record_messages));
  const double ntr = std::max<double>(1.0, static_cast<double>(s.trials_workers));
  const double nreq = std::max<double>(1.0, static_cast<double>(s.work_requests));
  const double root_cpu = s.root_comm_cpu_s / ntr;   // rank 0's CPU per distributed trial
  // Rank 0 saturates when its communication thread is never idle: its CPU time handling
  // messages per trial bounds the trial rate (the wall time also counts the thread's waits
  // for a core on a shared machine).
  const double root_busy = s.root_busy_cpu_s / ntr;
  const double trial_s = s.worker_compute_s / ntr;   // a worker thread's time per trial
  std::fprintf(stderr,
               "mpi: %d ranks: %lld trials (%lld on rank 0, %lld on the others) in %.3f s\n"
               "mpi:   record messages %lld: %.1f records each, %.0f B per record; %lld records with time series"
               " (%.0f B of series each); MPI_Isend %.1f us per message\n"
               "mpi:   work requests %lld (%.3f per distributed trial, %.0f B each way on average), round trip %.1f us\n"
               "mpi:   rank 0 per distributed trial: communication thread %.1f us CPU, of which receive+decode %.1f us,"
               " sink %.1f us (wall: %.1f us, %.1f us); handling messages %.1f us wall, %.1f us CPU\n"
               "mpi:   workers per trial: %.2f ms of compute, %.1f us CPU of their communication threads (%.3f%%)\n"
               "mpi:   rank 0 saturates at about %.0f worker threads for trials of this length (docs/CLUSTER.md \"Scaling\")\n",
               size, static_cast<long long>(s.trials_root + s.trials_workers), static_cast<long long>(s.trials_root),
               static_cast<long long>(s.trials_workers), s.wall_s, static_cast<long long>(s.record_messages),
               static_cast<double>(s.trials_workers) / nmsg, static_cast<double>(s.record_bytes) / ntr,
               static_cast<long long>(s.series_records),
               s.series_records ? static_cast<double>(s.series_bytes) / static_cast<double>(s.series_records) : 0.0,
               1e6 * s.worker_send_s / nmsg, static_cast<long long>(s.work_requests),
               static_cast<double>(s.work_requests) / ntr, static_cast<double>(s.work_bytes) / (2.0 * nreq),
               1e6 * s.worker_wait_s / nreq, 1e6 * root_cpu, 1e6 * s.root_recv_cpu_s / ntr, 1e6 * s.root_sink_cpu_s / ntr,
               1e6 * s.root_recv_s / ntr, 1e6 * s.root_sink_s / ntr, 1e6 * s.root_busy_s / ntr, 1e6 * s.root_busy_cpu_s / ntr,
               1e3 * trial_s, 1e6 * s.worker_comm_cpu_s / ntr,
               s.worker_compute_s > 0 ? 100.0 * s.worker_comm_cpu_s / s.worker_compute_s : 0.0,
               root_busy > 0 ? trial_s / root_busy : 0.0);
}

}  // namespace uamc
