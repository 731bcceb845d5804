// `uamc merge`: combines the shard files of a sharded campaign (`uamc run --shard I/N`, e.g.
// one Slurm array task per shard) into one result file whose trial records are identical,
// bit for bit, to those of the unsharded run of the same campaign (docs/CLUSTER.md).
//
// Refuses (InputError, naming the files, nothing written):
//   * inputs that are not campaign result files;
//   * shards of different campaigns or seeds (their record fingerprints differ, result_file.h:
//     the differing keys are named, e.g. scenario.run.duration);
//   * shards of different splits (shard_count differs);
//   * overlapping shards (the same shard index twice);
//   * missing shards (names the missing indices);
//   * incomplete shards (a shard whose own trials are not all done; resume it first) and
//     shard files holding trials of another shard.
// The merged file is a complete, unsharded campaign file (shard 0/1, complete = 1): trial
// rows copied from the shards, every_nth time series rows copied from the shard that ran
// each trial, the worst_k rows replayed after merging exactly as an unsharded run does
// (replay_worst_k, result_file.h). Written under a temporary name and renamed when complete.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "campaign/verify.h"

namespace uamc {

struct MergeOptions {
  std::vector<std::string> inputs;
  std::string output;
  bool overwrite = false;
  int threads = 0;  // for the worst_k replay and the verification; 0 = OpenMP default
  VerifyOptions verify;  // flown on the merged file (campaign/verify.h)
  /// When it becomes true during the worst_k replay, nothing is written (nullptr: never).
  const std::atomic<bool>* cancel = nullptr;
};

struct MergeSummary {
  std::int64_t shards = 0;
  std::int64_t trials = 0;
  std::int64_t failures = 0;
  double wall_time = 0;      // s, this merge (including the worst_k replay)
  bool interrupted = false;  // SIGINT/SIGTERM during the replay: nothing written
  /// Shards written by different uamc revisions (same record version: merged, but said).
  std::vector<std::string> warnings;
};

MergeSummary merge_shards(const MergeOptions& opt);

}  // namespace uamc
