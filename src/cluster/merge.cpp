#include "cluster/merge.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>

#include "campaign/output_file.h"
#include "campaign/replay.h"
#include "campaign/result_file.h"
#include "storage/file_header.h"
#include "storage/row_array.h"
#include "storage/trial_table.h"

namespace uamc {

namespace {

using Clock = std::chrono::steady_clock;

struct ShardInfo {
  std::string path;
  std::string fingerprint;
  std::int64_t seed = 0, index = 0, count = 0, n_trials = 0;
  bool complete_attr = false;
  std::int64_t own_total = 0, own_done = 0, foreign_done = 0;
  double wall_time = 0, write_time = 0;
  std::int64_t threads = 0, ranks = 1;
  std::string version, revision, record_version;  // uamc_version, git_revision, the fingerprint's record_version
};

/// The value of `key` in a record fingerprint ("key: value" lines), "" if absent.
std::string fingerprint_value(const std::string& fp, const std::string& key) {
  const std::string k = key + ": ";
  for (std::size_t i = 0; i < fp.size();) {
    const std::size_t j = std::min(fp.find('\n', i), fp.size());
    if (fp.compare(i, k.size(), k) == 0) return fp.substr(i + k.size(), j - i - k.size());
    i = j + 1;
  }
  return "";
}

InputProblem problem(const std::string& file, const std::string& what) { return InputProblem{{file, 0, 0}, "", "", what}; }

std::string shard_name(std::int64_t i, std::int64_t n) { return std::to_string(i) + "/" + std::to_string(n); }

/// Reads what merge checks of one input; nullopt (with a problem) when it is no campaign file.
std::optional<ShardInfo> inspect(const std::string& path, std::vector<InputProblem>& problems,
                                 std::vector<std::string>& unreadable) {
  ShardInfo s;
  s.path = path;
  try {
    storage::H5File f = storage::H5File::open_ro(path);
    const std::string fmt = f.has_attr("/", "format") ? f.get_attr_string("/", "format") : "";
    if (fmt != "uamc-campaign" || !(f.has("/trials") || f.has("/controllers")) || !f.has("/campaign_resolved")) {
      problems.push_back(problem(path, "not a campaign result file (written by uamc run --shard I/N)"));
      return std::nullopt;
    }
    if (!f.has("/record_fingerprint")) {
      problems.push_back(problem(path, "has no record fingerprint (written by an older uamc): re-run the shard"));
      return std::nullopt;
    }
    verify_result_file(f);  // DamagedFile (exit 1) passes the catch below
    s.fingerprint = f.read_string("/record_fingerprint");
    s.record_version = fingerprint_value(s.fingerprint, "record_version");
    s.version = f.has_attr("/", "uamc_version") ? f.get_attr_string("/", "uamc_version") : "?";
    s.revision = f.has_attr("/", "git_revision") ? f.get_attr_string("/", "git_revision") : "?";
    s.seed = f.get_attr_int64("/", "seed");
    s.index = f.get_attr_int64("/", "shard_index");
    s.count = f.get_attr_int64("/", "shard_count");
    s.n_trials = f.get_attr_int64("/", "n_trials");
    s.complete_attr = f.get_attr_int64("/", "complete") != 0;
    s.wall_time = f.has_attr("/", "wall_time_s") ? f.get_attr_double("/", "wall_time_s") : 0.0;
    s.write_time = f.has_attr("/", "write_time_s") ? f.get_attr_double("/", "write_time_s") : 0.0;
    s.threads = f.has_attr("/", "threads") ? f.get_attr_int64("/", "threads") : 0;
    s.ranks = f.has_attr("/", "ranks") ? f.get_attr_int64("/", "ranks") : 1;
    std::vector<std::string> groups{"/trials"};
    if (f.has_attr("/", "controllers")) {
      groups.clear();
      for (const auto& name : f.get_attr_strings("/", "controllers")) groups.push_back("/controllers/" + name + "/trials");
    }
    const Shard sh{s.index, std::max<std::int64_t>(s.count, 1)};
    for (const auto& g : groups) {
      const storage::TrialTable t = storage::TrialTable::open(f, g);
      const std::vector<std::uint8_t> st = t.status();
      for (std::size_t i = 0; i < st.size(); ++i) {
        const bool own = sh.contains(static_cast<std::int64_t>(i));
        s.own_total += own;
        s.own_done += own && st[i];
        s.foreign_done += !own && st[i];
      }
    }
  } catch (const storage::StorageError& e) {
    // Damaged or unreadable (not bad input): exit 1, as every command does.
    unreadable.push_back(path + ": cannot read it as a campaign result file: " + e.what());
    return std::nullopt;
  }
  return s;
}

}  // namespace

MergeSummary merge_shards(const MergeOptions& opt) {
  const auto t0 = Clock::now();
  MergeSummary sum;
  if (opt.inputs.empty()) throw InputError(problem("uamc merge", "expected the shard files to merge"));

  // ---- validate every input before writing anything
  std::vector<InputProblem> problems;
  std::vector<ShardInfo> shards;
  std::vector<std::string> unreadable;
  for (const auto& p : opt.inputs)
    if (auto s = inspect(p, problems, unreadable)) shards.push_back(std::move(*s));
  if (!unreadable.empty()) throw std::runtime_error(join(unreadable, "; "));
  if (!problems.empty()) throw InputError(problems);

  for (const auto& s : shards)
    if (s.record_version != std::to_string(kRecordVersion))
      problems.push_back(problem(s.path, "its records are of record version " + s.record_version + " (uamc " + s.version + ", " +
                                             s.revision + "); this uamc computes version " + std::to_string(kRecordVersion) +
                                             ": records of different versions cannot be merged; re-run the shard with this uamc"));
  if (!problems.empty()) throw InputError(problems);
  const ShardInfo& ref = shards.front();
  const std::int64_t N = ref.count;
  for (std::size_t k = 1; k < shards.size(); ++k) {
    const ShardInfo& s = shards[k];
    if (s.record_version != ref.record_version)
      problems.push_back(problem(s.path, "its records are of record version " + s.record_version + " (uamc " + s.version + ", " +
                                             s.revision + "), " + ref.path + "'s of version " + ref.record_version + " (uamc " +
                                             ref.version + ", " + ref.revision +
                                             "): records of different versions cannot be merged; re-run the older shards"));
    else if (s.seed != ref.seed)
      problems.push_back(problem(s.path, "seed " + std::to_string(s.seed) + " differs from " + ref.path + "'s seed " +
                                             std::to_string(ref.seed) + ": shards of different seeds cannot be merged"));
    else if (const auto d = fingerprint_differences(ref.fingerprint, ref.path, s.fingerprint, s.path); !d.empty()) {
      std::string list;
      for (std::size_t i = 0; i < std::min<std::size_t>(d.size(), 10); ++i) list += "\n  " + d[i];
      if (d.size() > 10) list += "\n  ... and " + std::to_string(d.size() - 10) + " more";
      problems.push_back(problem(s.path, "its records were computed with other settings than " + ref.path + "'s (" +
                                             std::to_string(d.size()) + " differ): shards of different campaigns cannot be merged:" + list));
    }
    else if (s.count != N)
      problems.push_back(problem(s.path, "is shard " + shard_name(s.index, s.count) + " but " + ref.path + " is shard " +
                                             shard_name(ref.index, N) + ": shards of different splits cannot be merged"));
  }
  if (!problems.empty()) throw InputError(problems);
  for (const auto& s : shards)
    if (s.revision != ref.revision)
      sum.warnings.push_back("warning: " + s.path + " was written by uamc " + s.version + " (" + s.revision + "), " + ref.path +
                             " by uamc " + ref.version + " (" + ref.revision + "); their records are of the same version (" +
                             s.record_version + ") and are merged");

  std::map<std::int64_t, std::string> by_index;
  for (const auto& s : shards) {
    if (s.index < 0 || s.index >= N) {
      problems.push_back(problem(s.path, "shard index " + shard_name(s.index, s.count) + " is out of range"));
      continue;
    }
    const auto [it, fresh] = by_index.emplace(s.index, s.path);
    if (!fresh)
      problems.push_back(problem(s.path, "overlapping shards: shard " + shard_name(s.index, N) + " is also in " + it->second));
  }
  std::vector<std::int64_t> missing;
  for (std::int64_t i = 0; i < N; ++i)
    if (!by_index.count(i)) missing.push_back(i);
  if (!missing.empty()) {
    std::string list;
    for (const auto i : missing) list += (list.empty() ? "" : ", ") + shard_name(i, N);
    problems.push_back(problem("uamc merge", "missing shard" + std::string(missing.size() > 1 ? "s " : " ") + list +
                                                 " of this campaign: no input file holds " +
                                                 (missing.size() > 1 ? "them" : "it") +
                                                 " (an interrupted shard is left as OUT.part: complete it with "
                                                 "`uamc run CAMPAIGN --shard I/N -o OUT --resume`)"));
  }
  for (const auto& s : shards) {
    if (s.own_done != s.own_total || !s.complete_attr)
      problems.push_back(problem(s.path, "shard " + shard_name(s.index, N) + " is incomplete (" + std::to_string(s.own_done) +
                                             " of " + std::to_string(s.own_total) +
                                             " trials done): complete it with `uamc run CAMPAIGN --shard " +
                                             shard_name(s.index, N) + " -o OUT --resume` first"));
    if (s.foreign_done > 0)
      problems.push_back(problem(s.path, "holds " + std::to_string(s.foreign_done) + " trials outside its shard " +
                                             shard_name(s.index, N) + ": not a file written by uamc run --shard"));
  }
  if (!problems.empty()) throw InputError(problems);

  // ---- the campaign, as stored (and as a resumed run checks it)
  const Campaign c = campaign_from_results(ref.path);
  if (record_fingerprint(c) != ref.fingerprint)
    throw InputError(problem(ref.path, "its stored campaign does not resolve to its stored record fingerprint with this "
                                       "version of uamc; re-run the shards with one version"));

  AtomicOutput out(opt.output, opt.overwrite);
  const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  double wall_shards = 0, write_shards = 0;
  std::int64_t max_threads = 0, ranks = 0;
  try {
    const auto t_copy = Clock::now();
    storage::H5File f = storage::H5File::create(out.temp_path(), true);
    create_campaign_layout(f, c, "uamc-campaign", Shard{0, 1});
    const std::int64_t K = c.n_controllers();
    for (std::int64_t i = 0; i < N; ++i) {
      const ShardInfo& s = *std::find_if(shards.begin(), shards.end(), [&](const ShardInfo& x) { return x.index == i; });
      wall_shards += s.wall_time;
      write_shards += s.write_time;
      max_threads = std::max(max_threads, s.threads);
      ranks += s.ranks;
      storage::H5File src = storage::H5File::open_ro(s.path);
      std::int64_t copied = 0;
      for (std::int64_t k = 0; k < K; ++k) {
        storage::TrialTable table = storage::TrialTable::open(f, c.trials_group(k));
        const storage::TrialTable st = storage::TrialTable::open(src, c.trials_group(k));
        const storage::MergeReport rep = table.merge_from(st);
        if (!rep.conflicting.empty() || rep.identical != 0)
          throw InputError(problem(s.path, "its trial rows overlap another shard's"));
        copied += rep.copied;
        const std::string sg = c.timeseries_group(k);
        if (!f.has(sg) || !src.has(sg)) continue;
        // every_nth rows of the trials this shard ran (the worst_k rows are replayed below).
        const Shard sh{s.index, N};
        SeriesRows dst(f, c, k);
        const SeriesRows from(src, c, k);
        for (std::int64_t t = 0; t < c.n_trials; ++t) {
          const std::int64_t row = every_nth_row(c, t);
          if (row >= 0 && sh.contains(t)) dst.copy_row(from, row);
        }
      }
      if (copied != s.own_total) throw InputError(problem(s.path, "its trial rows overlap another shard's"));
    }
    f.flush();
    const double copy_time = std::chrono::duration<double>(Clock::now() - t_copy).count();
    sum.trials = c.n_trials;
    sum.failures = 0;
    for (std::int64_t k = 0; k < K; ++k) {
      const std::vector<std::int32_t> oc = storage::TrialTable::open(f, c.trials_group(k)).read_outcome();
      sum.failures += std::count_if(oc.begin(), oc.end(), [](std::int32_t o) { return o != 0; });
    }

    if (!replay_worst_k(f, c, threads, opt.cancel) || !verify_campaign(f, c, opt.verify, threads, opt.cancel)) {
      sum.interrupted = true;
      return sum;  // AtomicOutput removes the temporary file
    }
    sum.wall_time = std::chrono::duration<double>(Clock::now() - t0).count();
    f.set_attr("/", "wall_time_s", wall_shards + sum.wall_time);
    f.set_attr("/", "write_time_s", write_shards + copy_time);
    f.set_attr("/", "threads", max_threads);
    f.set_attr("/", "ranks", ranks);
    f.set_attr("/", "merged_shards", N);
    std::vector<std::string> versions;  // which uamc wrote each shard (docs/FORMAT.md)
    for (std::int64_t i = 0; i < N; ++i) {
      const ShardInfo& s = *std::find_if(shards.begin(), shards.end(), [&](const ShardInfo& x) { return x.index == i; });
      versions.push_back("shard " + shard_name(i, N) + ": uamc " + s.version + " (" + s.revision + "), record version " +
                         s.record_version);
    }
    f.set_attr("/", "shard_versions", versions);
    f.set_attr("/", "complete", std::int8_t{1});
    storage::seal_root_attributes(f);
    f.flush();
    f.close();
  } catch (const storage::StorageError& e) {
    out.rethrow(e);
  }
  out.commit();
  sum.shards = N;
  return sum;
}

}  // namespace uamc
