// The work distribution protocol of the MPI campaign engine (MPI build only). The messages
// and their order are described in mpi_runner.h; this header holds their tags and binary
// layouts (the same uamc binary on every rank: native layout) and the two sides of a job:
// rank 0's (run_root_job, mpi_root.cpp) and a serving rank's (run_worker_job, mpi_worker.cpp).
// Every piece of state of a job lives in these functions' frames; the transport is passed.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "campaign/engine.h"
#include "cluster/mpi_comm.h"
#include "cluster/mpi_stats.h"

namespace uamc {
struct DistributedJob;
}

namespace uamc::mpi {

enum Tag : int { kCtl = 101, kReq, kWork, kStop, kFin, kRec, kErr, kDone };
enum WorkStatus : std::int64_t { kItems = 0, kNoMore = 1, kAskWhenIdle = 2 };

/// One job handed out: its index and whether it records its time series. On the wire in a
/// WORK message as index*2 + series flag.
struct Item {
  std::int64_t index;
  bool series;
};
inline std::int64_t encode_item(const Item& it) { return it.index * 2 + (it.series ? 1 : 0); }
inline Item decode_item(std::int64_t v) { return {v >> 1, (v & 1) != 0}; }

/// A trial record as a REC message: index, outcome, failure time, reason, params, metrics,
/// optional series.
std::vector<char> encode_record(const TrialRecord& r);
/// Decodes a REC message into `r`, whose metrics vector has the campaign's size already;
/// throws on a malformed message.
void decode_record(const std::vector<char>& b, TrialRecord& r);

/// Rank 0's side of one job: hands out `indices` to the serving ranks and its own compute
/// threads, gives every record to `sink` (under one lock, in completion order), stops
/// everyone on `cancel` or an error (rethrown here). Returns the job's statistics.
DistributedStats run_root_job(const MpiComm& comm, const Campaign& c, const std::vector<std::int64_t>& indices, int threads,
                              const std::function<bool(std::int64_t)>& series_for, const RecordSink& sink,
                              const std::atomic<bool>* cancel, const ScenarioChange& change);

/// A serving rank's side of one job: asks rank 0 for work, runs it on `threads` compute
/// threads, sends back the records, until rank 0 sends FIN. `decode_error`, when not empty,
/// is reported to rank 0 instead of running anything (the job could not be rebuilt).
void run_worker_job(const MpiComm& comm, const DistributedJob& job, int threads, const std::atomic<bool>* cancel,
                    const std::string& decode_error);

}  // namespace uamc::mpi
