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
  const double nrec = std::max<double>(1.0, static_cast<double>(s.record_messages));
  const double nplain = std::max<double>(1.0, static_cast<double>(s.record_messages - s.series_records));
  std::fprintf(stderr,
               "mpi: %d ranks: %lld trials (%lld on rank 0, %lld on the others) in %.3f s\n"
               "mpi:   record messages %lld: %.0f B each without series, %.0f B with (%lld); MPI_Isend %.1f us/record\n"
               "mpi:   work requests %lld (%.2f per distributed trial, %.0f B each way on average), round trip %.1f us\n"
               "mpi:   rank 0 per received record: receive+decode %.1f us, sink %.1f us\n"
               "mpi:   CPU of the communication threads: %.2f ms per distributed trial on the workers, %.2f ms on rank 0;"
               " worker compute %.2f ms per trial (communication %.3f%% of it)\n",
               size, static_cast<long long>(s.trials_root + s.trials_workers), static_cast<long long>(s.trials_root),
               static_cast<long long>(s.trials_workers), s.wall_s, static_cast<long long>(s.record_messages),
               static_cast<double>(s.record_bytes - s.series_bytes) / nplain,
               s.series_records ? static_cast<double>(s.series_bytes) / static_cast<double>(s.series_records) : 0.0,
               static_cast<long long>(s.series_records), 1e6 * s.worker_send_s / nrec, static_cast<long long>(s.work_requests),
               static_cast<double>(s.work_requests) / nrec,
               static_cast<double>(s.work_bytes) / std::max(1.0, 2.0 * static_cast<double>(s.work_requests)),
               1e6 * s.worker_wait_s / std::max(1.0, static_cast<double>(s.work_requests)), 1e6 * s.root_recv_s / nrec,
               1e6 * s.root_sink_s / nrec, 1e3 * s.worker_comm_cpu_s / nrec, 1e3 * s.root_comm_cpu_s / nrec,
               1e3 * s.worker_compute_s / nrec, s.worker_compute_s > 0 ? 100.0 * s.worker_comm_cpu_s / s.worker_compute_s : 0.0);
}

}  // namespace uamc
