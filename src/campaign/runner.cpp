#include "campaign/runner.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "campaign/progress.h"
#include "storage/file_header.h"
#include "storage/trial_table.h"

namespace uamc {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

/// Refuses a damaged file, a file of other records or of another shard (resume).
void require_resumable(storage::H5File& f, const Campaign& c, const Shard& shard) {
  verify_result_file(f);
  require_same_records(f, c, "cannot resume");
  if (f.get_attr_int64("/", "shard_index") != shard.index || f.get_attr_int64("/", "shard_count") != shard.count)
    throw InputError(InputProblem{{f.path(), 0, 0}, "", "", "cannot resume: this file holds another shard"});
}

/// Counts the jobs of this shard that are done (and failed) in the file's tables.
struct Done {
  std::int64_t total = 0, done = 0, failures = 0;
};
Done count_done(const std::vector<storage::TrialTable>& tables, const Campaign& c, const Shard& shard,
                std::vector<std::vector<std::uint8_t>>* status_out = nullptr) {
  Done d;
  for (std::size_t k = 0; k < tables.size(); ++k) {
    const std::vector<std::uint8_t> status = tables[k].status();
    const std::vector<std::int32_t> outcome = tables[k].read_outcome();
    for (std::int64_t i = 0; i < c.n_trials; ++i)
      if (shard.contains(i)) {
        ++d.total;
        d.done += status[i] != 0;
        d.failures += status[i] != 0 && outcome[i] != 0;
      }
    if (status_out) status_out->push_back(status);
  }
  return d;
}

std::vector<storage::TrialTable> open_tables(storage::H5File& f, const Campaign& c) {
  std::vector<storage::TrialTable> tables;
  for (std::int64_t k = 0; k < c.n_controllers(); ++k) tables.push_back(storage::TrialTable::open(f, c.trials_group(k)));
  return tables;
}

/// `--resume` of a complete output: checks it is this campaign's and complete, writes nothing.
RunSummary already_complete(const Campaign& c, const RunOptions& opt) {
  RunSummary sum;
  require_openable(opt.output);
  storage::H5File f = storage::H5File::open_ro(opt.output);
  require_resumable(f, c, opt.shard);
  const Done d = count_done(open_tables(f, c), c, opt.shard);
  sum.total = d.total;
  sum.done = d.done;
  sum.failures = d.failures;
  if (f.get_attr_int64("/", "complete") != 1 || sum.done != sum.total)
    throw std::runtime_error(opt.output + ": marked complete by its name but holds " + std::to_string(sum.done) + " of " +
                             std::to_string(sum.total) + " trials; rename it to " + in_progress_path(opt.output) +
                             " to resume it");
  sum.complete = true;
  sum.already_complete = true;
  sum.final_path = opt.output;
  return sum;
}

}  // namespace

RunSummary run_campaign(const Campaign& c, const RunOptions& opt) {
  const auto t0 = Clock::now();
  RunSummary sum;
  const OutputFile out = choose_output_file(opt.output, opt.overwrite, opt.resume, "run", opt.lock, opt.lock_held);
  const std::string& path = out.path;
  if (!out.fresh && path == opt.output) return already_complete(c, opt);
  if (!out.fresh) require_openable(path);
  if (out.fresh) create_whole(path, [&](storage::H5File& nf) { create_campaign_layout(nf, c, opt.campaign_format, opt.shard); });
  const OwnedFile owned(path);  // renamed only while it is still this file
  storage::H5File f = storage::H5File::open_rw(path);
  if (!out.fresh) require_resumable(f, c, opt.shard);
  const std::int64_t K = c.n_controllers();
  std::vector<storage::TrialTable> tables = open_tables(f, c);
  std::vector<SeriesRows> series;
  for (std::int64_t k = 0; k < K; ++k) series.emplace_back(f, c, k);

  // Jobs (trial, controller) of this shard still to run; every controller of a trial is in
  // the trial's shard.
  std::vector<std::vector<std::uint8_t>> status;
  const Done before = count_done(tables, c, opt.shard, &status);
  sum.total = before.total;
  std::vector<std::int64_t> todo;
  for (std::int64_t i = 0; i < c.n_trials; ++i)
    if (opt.shard.contains(i) && (opt.prefix < 0 || i < opt.prefix))
      for (std::int64_t k = 0; k < K; ++k)
        if (!status[k][i]) todo.push_back(c.job_of(i, k));

  static const std::atomic<bool> never{false};
  const std::atomic<bool>& stop = opt.cancel ? *opt.cancel : never;
  Progress progress(sum.total, before.done, opt.progress);
  std::vector<std::vector<storage::TrialRow>> batch(static_cast<std::size_t>(K));
  std::size_t batched = 0;
  auto last_flush = Clock::now();
  std::int64_t failures = before.failures;
  double write_time = 0;  // wall time spent writing results (HDF5 and its flushes)
  auto flush = [&] {
    if (batched == 0) return;
    owned.require_still_mine("run");  // a removed or replaced .part stops the run here, not at the end
    const auto w0 = Clock::now();
    for (std::int64_t k = 0; k < K; ++k)
      if (!batch[k].empty()) {
        tables[k].write_rows(batch[k]);  // data, flush, status, flush
        batch[k].clear();
      }
    batched = 0;
    write_time += std::chrono::duration<double>(Clock::now() - w0).count();
    last_flush = Clock::now();
    if (opt.on_flush) opt.on_flush(before.done + sum.ran);
  };
  const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  // Batches bounded by the thread count keep memory independent of the number of trials;
  // under MPI (opt.ranks > 1) every rank's threads fill them, so that the file's flushes do
  // not grow with the ranks: rank 0's writing is then a small cost per trial
  // (docs/CLUSTER.md "Scaling").
  const std::size_t max_batch = static_cast<std::size_t>(std::max(8, 4 * threads * std::max(opt.ranks, 1)));
  execute(
      opt.executor, c, todo, threads,
      [&](std::int64_t job) { return !series[c.job_controller(job)].empty() && every_nth_row(c, c.job_trial(job)) >= 0; },
      [&](TrialRecord&& rec) {
        const std::int64_t k = c.job_controller(rec.index);
        if (!rec.series.empty()) {
          const auto w0 = Clock::now();
          series[k].write(every_nth_row(c, c.job_trial(rec.index)), rec.series);
          write_time += std::chrono::duration<double>(Clock::now() - w0).count();
        }
        const bool failed = rec.result.outcome.code != Outcome::kSuccess;
        failures += failed;
        batch[k].push_back(to_row(c, rec));
        ++batched;
        ++sum.ran;
        progress.add(failed);
        if (batched >= max_batch || std::chrono::duration<double>(Clock::now() - last_flush).count() > opt.flush_period_s) flush();
      },
      &stop);
  flush();
  progress.finish();

  sum.done = before.done + sum.ran;
  sum.failures = failures;
  sum.interrupted = stop.load() && sum.done < sum.total;
  sum.complete = sum.done == sum.total;

  // Unsharded: replay the worst k now (a merge of shards does it after merging). A replay
  // interrupted before every row was written leaves the file incomplete; resume redoes it.
  if (sum.complete && opt.shard.count == 1 && !replay_worst_k(f, c, threads, &stop, opt.executor)) {
    sum.complete = false;
    sum.interrupted = true;
  }
  // The verification, last (a resume of a run interrupted there redoes it whole).
  if (sum.complete && opt.shard.count == 1 && !verify_campaign(f, c, opt.verify, threads, &stop)) {
    sum.complete = false;
    sum.interrupted = true;
  }
  // The end-of-run attributes exist from creation (create_campaign_layout): these updates
  // are in place and allocate nothing, so a full disk cannot fail them.
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  f.set_attr("/", "wall_time_s", f.get_attr_double("/", "wall_time_s") + wall);
  f.set_attr("/", "write_time_s", f.get_attr_double("/", "write_time_s") + write_time);
  sum.write_time = write_time;
  f.set_attr("/", "threads", static_cast<std::int64_t>(threads));
  f.set_attr("/", "ranks", static_cast<std::int64_t>(opt.ranks));
  f.set_attr("/", "complete", static_cast<std::int8_t>(sum.complete ? 1 : 0));
  storage::seal_root_attributes(f);
  f.flush();
  f.close();
  // Destroy the objects holding the file before renaming it.
  series.clear();
  tables.clear();
  sum.wall_time = wall;
  if (sum.complete && path != opt.output) owned.rename_to(opt.output, "run");
  else owned.require_still_mine("run");
  sum.final_path = sum.complete ? opt.output : path;
  return sum;
}

}  // namespace uamc
