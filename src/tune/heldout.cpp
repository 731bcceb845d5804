#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <limits>

#include "campaign/runner.h"
#include "sim/outcome.h"
#include "storage/trial_table.h"
#include "tune/mpi_tune.h"
#include "tune/tuner_parts.h"

namespace uamc::tune::detail {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TrialSet read_set(const storage::TrialTable& t) {
  TrialSet s;
  s.outcome = t.read_outcome();
  s.metrics.resize(s.outcome.size());
  for (int m = 0; m < kNumMetrics; ++m) {
    const auto col = t.read_metric(kMetricDefs[m].name);
    for (std::size_t i = 0; i < col.size(); ++i) s.metrics[i][m] = col[i];
  }
  return s;
}

/// Runs the missing held-out trials of one candidate into its table; nullopt when interrupted.
std::optional<TrialSet> run_heldout_arm(storage::H5File& f, const std::string& group, const std::string& label, const TuneSpec& spec,
                                        const std::vector<double>& gains, std::int64_t evaluation, const TuneOptions& opt) {
  const Campaign& c = *spec.heldout_campaign;
  require_valid_gains(spec.free, gains, c.base, c.base_origins, spec.file);
  const std::string tpath = group + "/trials";
  if (f.has(group)) {
    const auto stored = f.get_attr_doubles(group, "gains");
    if (bits_of(stored) != bits_of(gains))
      throw InputError(InputProblem{{opt.output, 0, 0}, "", "", "cannot resume: the held-out " + label + " gains of the file differ from this run's; start over with --overwrite"});
  } else {
    f.create_group(group);
    std::vector<std::string> names;
    for (const auto& g : spec.free) names.push_back(g.name);
    f.set_attr(group, "gain_names", names);
    f.set_attr(group, "gains", gains);
    f.set_attr(group, "evaluation", evaluation);
    create_trial_table(f, tpath, c);
  }
  storage::TrialTable t = storage::TrialTable::open(f, tpath);
  const auto status = t.status();
  std::vector<std::int64_t> todo;
  for (std::int64_t i = 0; i < c.n_trials; ++i)
    if (!status[i]) todo.push_back(i);
  const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  std::vector<storage::TrialRow> batch;
  auto last = Clock::now(), t0 = Clock::now();
  std::int64_t done = c.n_trials - static_cast<std::int64_t>(todo.size());
  auto flush = [&] {
    if (batch.empty()) return;
    t.write_rows(batch);
    batch.clear();
    last = Clock::now();
  };
  if (!todo.empty() && !(opt.cancel && opt.cancel->load())) {
    if (opt.progress) std::fprintf(stderr, "tune: held-out %s gains: %zu trials to run\n", label.c_str(), todo.size());
    auto last_print = Clock::now();
    execute(  // over every MPI rank under mpirun (mpi_tune.h: the payload), else run_trials
        opt.executor, c, todo, threads, {},
        [&](TrialRecord&& r) {
          storage::TrialRow row;
          row.index = r.index;
          row.outcome = static_cast<std::int32_t>(r.result.outcome.code);
          row.failure_time = r.result.outcome.time;
          row.params = r.params;
          row.metrics.assign(r.result.metrics.values.begin(), r.result.metrics.values.end());
          batch.push_back(std::move(row));
          ++done;
          if (batch.size() >= static_cast<std::size_t>(std::max(8, 4 * threads)) || seconds_since(last) > 2.0) flush();
          if (opt.progress && (seconds_since(last_print) > 10.0 || done == c.n_trials)) {
            std::fprintf(stderr, "tune: held-out %s: %lld/%lld trials  %.1f s\n", label.c_str(), static_cast<long long>(done),
                         static_cast<long long>(c.n_trials), seconds_since(t0));
            last_print = Clock::now();
          }
        },
        opt.cancel, {[&](Scenario& s) { apply_gains(spec.free, gains, s); }, trial_job(spec, c, gains)});
    flush();
  }
  if (t.n_done() != c.n_trials) return std::nullopt;
  return read_set(t);
}

void write_comparison(storage::H5File& f, const TuneSpec& spec, const TuneSummary& sum, const HeldoutComparison& h,
                      const TrialSet& ts_start, const TrialSet& ts_best) {
  // Attributes are named STAT.FIELD (the Python report groups them by STAT).
  const std::string g = "/heldout/comparison";
  if (f.has(g)) f.remove(g);
  f.create_group(g);
  f.set_attr(g, "confidence", h.confidence);
  f.set_attr(g, "n_trials", h.start.n_trials);
  f.set_attr(g, "improvement", std::string("start - best (positive: the tuned gains are better)"));
  const Evaluation& e0 = sum.evaluations.front();
  const Evaluation& eb = sum.evaluations[sum.best];
  auto four = [&](const std::string& name, double a, double b, double c, double d) {
    f.set_attr(g, name + ".in_sample_start", a);
    f.set_attr(g, name + ".in_sample_best", b);
    f.set_attr(g, name + ".heldout_start", c);
    f.set_attr(g, name + ".heldout_best", d);
  };
  four("objective", e0.value.objective, eb.value.objective, h.start.value.objective, h.best.value.objective);
  const auto rs = spec.recorded_stats();
  for (std::size_t i = 0; i < rs.size(); ++i) four(rs[i].name(), e0.value.stats[i], eb.value.stats[i], h.start.value.stats[i], h.best.value.stats[i]);
  for (std::size_t i = 0; i < spec.constraints.size(); ++i)
    four("constraint_" + spec.constraints[i].name(), e0.value.constraints[i], eb.value.constraints[i], h.start.value.constraints[i],
         h.best.value.constraints[i]);
  auto boot = [&](const std::string& name, const BootstrapCI& b) {
    f.set_attr(g, name + ".improvement", b.estimate);
    f.set_attr(g, name + ".improvement_ci", std::vector<double>{b.lo, b.hi});
    f.set_attr(g, name + ".ci_method", "paired bootstrap, " + std::to_string(b.resamples) + " resamples, percentile interval");
  };
  boot("objective", h.objective);
  boot("p95_rms_pos_err", h.p95_rms_pos_err);
  auto paired = [&](const std::string& metric, const PairedT& p) {
    const std::string n = "paired_" + metric;
    f.set_attr(g, n + ".n", p.n);
    f.set_attr(g, n + ".mean_improvement", p.mean);
    f.set_attr(g, n + ".sd", p.sd);
    f.set_attr(g, n + ".improvement_ci", std::vector<double>{p.lo, p.hi});
    f.set_attr(g, n + ".ci_method", std::string("Student t on per-trial differences, trials where both succeeded"));
  };
  paired("rms_pos_err", h.rms_pos_err);
  paired("effort_torque", h.effort_torque);
  paired("effort_thrust", h.effort_thrust);
  const int m = metric_column(&MetricValues::rms_pos_err);
  std::vector<double> d(ts_start.size(), kNaN);
  for (std::size_t i = 0; i < d.size(); ++i)
    if (ts_start.outcome[i] == 0 && ts_best.outcome[i] == 0) d[i] = ts_start.metrics[i][m] - ts_best.metrics[i][m];
  f.write_array<double>(g + "/rms_pos_err_improvement", d,
                        {"m", "per held-out trial: rms_pos_err(start) - rms_pos_err(best); NaN when either failed", "", ""});
}

HeldoutComparison compare(const TuneSpec& spec, const TrialSet& a, const TrialSet& b) {
  HeldoutComparison h;
  h.confidence = spec.heldout.confidence;
  h.start.value = evaluate_trials(spec, a);
  h.best.value = evaluate_trials(spec, b);
  h.start.n_trials = h.best.n_trials = static_cast<std::int64_t>(a.size());
  h.rms_pos_err = paired_t(paired_differences(a, b, metric_column(&MetricValues::rms_pos_err)), h.confidence);
  h.effort_torque = paired_t(paired_differences(a, b, metric_column(&MetricValues::effort_torque)), h.confidence);
  h.effort_thrust = paired_t(paired_differences(a, b, metric_column(&MetricValues::effort_thrust)), h.confidence);
  const double nsv = spec.objective.no_success_value;
  h.p95_rms_pos_err = paired_bootstrap(
      a, b, [&](const TrialSet& t) { return stat_value({"rms_pos_err", "p95"}, t, nsv); }, spec.heldout.bootstrap, spec.heldout.seed, h.confidence);
  h.objective = paired_bootstrap(
      a, b, [&](const TrialSet& t) { return objective_value(spec, t); }, spec.heldout.bootstrap, spec.heldout.seed, h.confidence);
  return h;
}

}  // namespace

bool run_heldout(storage::H5File& f, const TuneSpec& spec, TuneSummary& sum, const TuneOptions& opt) {
  const Evaluation& e0 = sum.evaluations.front();
  const Evaluation& eb = sum.evaluations[sum.best];
  f.create_group("/heldout");
  if (!f.has("/heldout/campaign_resolved"))
    f.write_string("/heldout/campaign_resolved", emit_campaign_resolved(*spec.heldout_campaign), {"1", "the resolved held-out campaign", "", ""});
  auto a = run_heldout_arm(f, "/heldout/start", "start", spec, e0.gains, 0, opt);
  std::optional<TrialSet> b;
  if (a) b = run_heldout_arm(f, "/heldout/best", "best", spec, eb.gains, eb.index, opt);
  if (!a || !b) return false;
  sum.heldout = compare(spec, *a, *b);
  write_comparison(f, spec, sum, *sum.heldout, *a, *b);
  return true;
}

}  // namespace uamc::tune::detail
