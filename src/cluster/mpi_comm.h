// The MPI transport of the campaign engine (MPI build only; used by mpi_runner.cpp,
// mpi_root.cpp and mpi_worker.cpp, never included by code that builds without MPI).
//
// MpiComm owns the engine's communicator, a duplicate of MPI_COMM_WORLD, so that no other
// MPI user's messages can match the engine's tags, and sends and receives byte messages on
// it. Only each rank's main thread calls it (MPI_THREAD_FUNNELED). Backoff and the clocks
// are the polling helpers of the communication threads.
#pragma once

#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1
#endif
#ifndef MPICH_SKIP_MPICXX
#define MPICH_SKIP_MPICXX 1
#endif
#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace uamc::mpi {

class MpiComm {
 public:
  /// Duplicates MPI_COMM_WORLD (collective; MPI must be initialised).
  MpiComm();
  /// Frees the communicator (before MPI_Finalize).
  ~MpiComm();
  MpiComm(const MpiComm&) = delete;
  MpiComm& operator=(const MpiComm&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  /// Blocking send of n bytes.
  void send(const void* data, std::size_t n, int dest, int tag) const;
  /// Non-blocking send of `buf` (which must outlive the request).
  MPI_Request isend(const std::vector<char>& buf, int dest, int tag) const;
  /// Whether a message from `source` (or MPI_ANY_SOURCE) with `tag` (or MPI_ANY_TAG) waits.
  bool probe(int source, int tag, MPI_Status& st) const;
  /// Receives the probed message into `buf` (resized to the message's size).
  void recv(const MPI_Status& st, std::vector<char>& buf) const;
  /// Collective: every rank's `value`, in rank order.
  std::vector<int> allgather(int value) const;

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
};

/// Monotonic wall clock (s).
double now_s();
/// CPU time of the calling thread (s): what the communication threads take from the compute.
double thread_cpu_s();

/// Polling without spinning: the communication threads sleep from 20 us up to a maximum
/// when idle (a blocking MPI receive would busy-wait a core in OpenMPI). Each wake-up costs
/// some microseconds of CPU in MPI's progress engine, so the maximum follows the trials'
/// length (1/100 of a mean trial, 0.2 to 5 ms): prefetching hides that latency, and the
/// communication threads stay well below 1% of a core.
class Backoff {
 public:
  explicit Backoff(long max_us = 500) : max_us_(max_us) {}
  void reset() { us_ = 20; }
  void wait();
  /// Sets the maximum from the mean trial time so far (s).
  void follow_trials(double total_s, std::int64_t n);

 private:
  long us_ = 20, max_us_;
};

}  // namespace uamc::mpi
