// The MPI transport of the campaign engine (mpi_comm.h).
#include "cluster/mpi_comm.h"

#include <time.h>

#include <algorithm>
#include <chrono>

namespace uamc::mpi {

MpiComm::MpiComm() {
  MPI_Comm_dup(MPI_COMM_WORLD, &comm_);
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
}

MpiComm::~MpiComm() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized && comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
}

void MpiComm::send(const void* data, std::size_t n, int dest, int tag) const {
  MPI_Send(const_cast<void*>(data), static_cast<int>(n), MPI_BYTE, dest, tag, comm_);
}

MPI_Request MpiComm::isend(const std::vector<char>& buf, int dest, int tag) const {
  MPI_Request r = MPI_REQUEST_NULL;
  MPI_Isend(const_cast<char*>(buf.data()), static_cast<int>(buf.size()), MPI_BYTE, dest, tag, comm_, &r);
  return r;
}

bool MpiComm::probe(int source, int tag, MPI_Status& st) const {
  int flag = 0;
  MPI_Iprobe(source, tag, comm_, &flag, &st);
  return flag != 0;
}

void MpiComm::recv(const MPI_Status& st, std::vector<char>& buf) const {
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  buf.resize(static_cast<std::size_t>(n));
  MPI_Recv(buf.empty() ? nullptr : buf.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, comm_, MPI_STATUS_IGNORE);
}

std::vector<int> MpiComm::allgather(int value) const {
  std::vector<int> all(static_cast<std::size_t>(size_), 0);
  MPI_Allgather(&value, 1, MPI_INT, all.data(), 1, MPI_INT, comm_);
  return all;
}

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void Backoff::wait() {
  timespec ts{0, us_ * 1000L};
  nanosleep(&ts, nullptr);
  us_ = std::min(us_ * 2, max_us_);
}

void Backoff::follow_trials(double total_s, std::int64_t n) {
  if (n > 0) max_us_ = std::clamp(static_cast<long>(1e6 * total_s / static_cast<double>(n) / 100.0), 200L, 5000L);
}

}  // namespace uamc::mpi
