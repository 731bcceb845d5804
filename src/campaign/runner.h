// `uamc run`: runs (or resumes) a campaign into its result file (one trial table per
// controller of a paired campaign). Orchestrates the pieces:
// the output policy (output_file.h: refuse, overwrite or resume; the .part file), the file
// layout (result_file.h), the trial engine (engine.h, or the MPI engine through
// RunOptions::executor), batching and flushing of completed trials, and the progress line
// (progress.h). Survives interruption (the cancel flag, set by SIGINT/SIGTERM in the CLI:
// abandon the trials in flight, close cleanly; kill -9: the file stays consistent as of its
// last flush) and resumes (`--resume`) by running only the missing trials.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "campaign/campaign.h"
#include "campaign/engine.h"
#include "campaign/interrupt.h"
#include "campaign/output_file.h"
#include "campaign/result_file.h"
#include "campaign/verify.h"

namespace uamc {

struct RunOptions {
  std::string output;
  bool overwrite = false;
  bool resume = false;
  bool lock = true;  // false: --no-lock (no lock on the output; docs/CLUSTER.md)
  /// The caller holds the output's lock already (run --until, across its stages and until its
  /// final file is in place): run_campaign takes none.
  bool lock_held = false;
  int threads = 0;          // 0 = OpenMP default
  Shard shard;
  bool progress = true;     // progress display on stderr
  std::string campaign_format = "uamc-campaign";
  /// When it becomes true, the trials in flight are abandoned and the file is closed as
  /// resumable (the CLI passes interrupt_flag()); nullptr: never.
  const std::atomic<bool>* cancel = nullptr;
  /// Called after each batch of rows reaches the file, with the number of trials done so
  /// far (tests use it to interrupt or kill a run at a known point).
  std::function<void(std::int64_t done)> on_flush;
  /// Completed trials are written at least this often (seconds), and at every batch of
  /// max(8, 4 x threads x ranks) trials. Tests that need batches independent of speed raise it.
  double flush_period_s = 2.0;
  /// How trials are run (empty: run_trials in this process). The MPI engine passes its own.
  TrialExecutor executor;
  int ranks = 1;            // recorded in the file's `ranks` attribute
  /// Run only the missing trials with index < prefix (-1: all). The file is complete, and
  /// renamed, only when every trial is done (sequential stopping runs prefixes, sequential.h).
  std::int64_t prefix = -1;
  /// After the last trial (unsharded): fly the verification (campaign/verify.h).
  VerifyOptions verify;
};

struct RunSummary {
  std::int64_t total = 0;      // trials of this shard
  std::int64_t done = 0;       // done in the file now
  std::int64_t ran = 0;        // run by this invocation
  std::int64_t failures = 0;   // failed outcomes among done
  double wall_time = 0;        // s, this invocation
  double write_time = 0;       // s of it spent writing results to the file
  bool interrupted = false;
  bool complete = false;
  bool already_complete = false;  // --resume of a complete file: nothing was run or written
  std::string final_path;      // where the file is now
};

/// Runs (or resumes) a campaign. Returns a summary; throws InputError for refused
/// outputs (existing file without --overwrite/--resume, a partial file of another campaign).
RunSummary run_campaign(const Campaign& c, const RunOptions& opt);

}  // namespace uamc
