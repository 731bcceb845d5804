#include "tune/tuner.h"

#include <omp.h>

#include <cstring>
#include <filesystem>
#include <limits>

#include "campaign/output_file.h"
#include "campaign/result_file.h"
#include "config/scenario_yaml.h"
#include "storage/file_header.h"
#include "tune/tuner_parts.h"

namespace uamc::tune {

namespace fs = std::filesystem;
using detail::Clock;
using detail::seconds_since;

namespace detail {

std::vector<std::uint64_t> bits_of(const std::vector<double>& x) {
  std::vector<std::uint64_t> b(x.size());
  std::memcpy(b.data(), x.data(), x.size() * sizeof(double));
  return b;
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace detail

double recorded(const TuneSpec& spec, const EvalStats& v, const std::string& name) {
  const auto rs = spec.recorded_stats();
  for (std::size_t i = 0; i < rs.size() && i < v.stats.size(); ++i)
    if (rs[i].name() == name) return v.stats[i];
  return std::numeric_limits<double>::quiet_NaN();
}

TuneSummary run_tune(const TuneSpec& spec, const TuneOptions& opt) {
  const auto t0 = Clock::now();
  TuneSummary sum;
  const OutputFile out = choose_output_file(opt.output, opt.overwrite, opt.resume, "tuning", opt.lock);
  const std::string resolved = emit_tune_resolved(spec);
  std::string path = out.path;
  const bool fresh = out.fresh;

  if (!fresh) require_openable(path);
  if (fresh) create_whole(path, [&](storage::H5File& nf) { detail::create_layout(nf, spec, resolved); });
  storage::H5File f = storage::H5File::open_rw(path);
  const OwnedFile owned(path);  // renamed only while it is still this file
  if (!fresh) {
    const std::string fmt = f.has_attr("/", "format") ? f.get_attr_string("/", "format") : "";
    if (fmt != "uamc-tune") throw InputError(InputProblem{{path, 0, 0}, "format", fmt, "cannot resume: not a uamc-tune file"});
    verify_result_file(f);  // evaluations, held-out trials, texts, root attributes: DamagedFile (exit 1)
    if (f.read_string("/tune_resolved") != resolved || f.read_string("/base_scenario") != emit_scenario(spec.campaign.base))
      throw InputError(InputProblem{{path, 0, 0}, "", "",
                                    "cannot resume: this file was written by a different tuning (its resolved tuning file, campaign or "
                                    "scenario differ); start over with --overwrite"});
  }
  storage::AppendTable table = storage::AppendTable::open(f, "/evaluations", detail::eval_columns(spec));
  std::vector<Evaluation> stored = detail::read_evals(spec, table);

  // After every evaluation: the .part is still this tuning's (a removed or replaced one stops
  // it there, not at the end).
  TuneOptions checked = opt;
  checked.on_evaluation = [&](std::int64_t k) {
    owned.require_still_mine("tuning");
    if (opt.on_evaluation) opt.on_evaluation(k);
  };
  if (spec.algorithm.name == Algorithm::kGrid) detail::run_grid(f, spec, checked, table, stored, sum);
  else detail::run_search(spec, checked, table, std::move(stored), sum);
  f.set_attr("/", "n_evaluations", static_cast<std::int64_t>(sum.evaluations.size()));
  f.set_attr("/", "best_evaluation", sum.best);
  f.set_attr("/", "stop_reason", sum.stop_reason);
  storage::seal_root_attributes(f);
  f.flush();

  bool complete = !sum.interrupted && sum.best >= 0;
  if (complete && spec.pareto.enabled && !detail::run_pareto(f, spec, opt, sum)) {
    sum.interrupted = true;
    complete = false;
  }
  if (complete && spec.heldout_campaign && !detail::run_heldout(f, spec, sum, opt)) {
    sum.interrupted = true;
    complete = false;
  }
  const double wall = seconds_since(t0);
  const double before = f.has_attr("/", "wall_time_s") ? f.get_attr_double("/", "wall_time_s") : 0.0;
  f.set_attr("/", "wall_time_s", before + wall);
  f.set_attr("/", "threads", static_cast<std::int64_t>(opt.threads > 0 ? opt.threads : omp_get_max_threads()));
  f.set_attr("/", "complete", static_cast<std::int8_t>(complete ? 1 : 0));
  if (complete && sum.best >= 0) {
    std::vector<std::string> names;
    for (const auto& g : spec.free) names.push_back(g.name);
    f.set_attr("/", "best_gain_names", names);
    f.set_attr("/", "best_gains", sum.evaluations[sum.best].gains);
    f.set_attr("/", "start_gains", sum.evaluations.front().gains);
  }
  storage::seal_root_attributes(f);
  f.flush();
  { storage::AppendTable drop = std::move(table); }
  f.close();
  sum.complete = complete;
  sum.wall_time = wall;
  if (complete && path != opt.output) owned.rename_to(opt.output, "tuning");
  else owned.require_still_mine("tuning");
  sum.final_path = complete ? opt.output : path;
  return sum;
}

}  // namespace uamc::tune
