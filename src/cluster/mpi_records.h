// Trial records on the wire of the MPI campaign engine: one serialized TrialRecord, and a
// batch of them (one REC message). No MPI here, so the layouts are compiled and tested in
// every build (tests/cluster/test_mpi_records.cpp); the engine is in mpi_protocol.h.
//
// A serving rank sends the records its threads finish in batches (mpi_worker.cpp: up to
// RecordBatcher's bounds) instead of one message per trial: rank 0's cost per message
// (probe, receive, wake-up) is then shared by the records of a batch (docs/CLUSTER.md
// "Scaling": the model of rank 0's capacity).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "campaign/engine.h"

namespace uamc::mpi {

/// Appends one record (index, outcome, failure time, reason, params, metrics, optional
/// series) to `out`, native layout (the same uamc binary on every rank).
void append_record(std::vector<char>& out, const TrialRecord& r);
/// The records of a batch message, in the order they were appended, each given to `take`;
/// throws (before giving any record) on a malformed or truncated message.
void decode_batch(const std::vector<char>& b, const std::function<void(TrialRecord&&)>& take);

/// When a serving rank sends the records it holds: when they reach `max_records` or
/// `max_bytes` (a batch of time series is large), when the oldest has waited `max_age_s`,
/// or at once when told the job's tail has come (flush_now).
class RecordBatcher {
 public:
  RecordBatcher(std::size_t max_records, std::size_t max_bytes, double max_age_s)
      : max_records_(max_records), max_bytes_(max_bytes), max_age_s_(max_age_s) {}
  /// Adds an encoded record at time `now` (s).
  void add(const std::vector<char>& record, double now);
  bool empty() const { return count_ == 0; }
  std::size_t count() const { return count_; }
  /// Whether the batch should go out at `now`.
  bool due(double now) const;
  /// The batch's bytes (the REC message); the batcher is empty afterwards.
  std::vector<char> take();

 private:
  std::size_t max_records_, max_bytes_;
  double max_age_s_;
  std::vector<char> bytes_;
  std::size_t count_ = 0;
  double oldest_ = 0;
};

}  // namespace uamc::mpi
