#include "campaign/sequential.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "stats/censoring.h"
#include "stats/confidence_sequence.h"
#include "stats/intervals.h"
#include "campaign/output_file.h"
#include "storage/file_header.h"
#include "storage/row_array.h"
#include "storage/trial_table.h"

namespace uamc {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> rule_texts(const StoppingRule& rule) {
  std::vector<std::string> v;
  for (const auto& r : rule.until) v.push_back(r.text);
  return v;
}

std::int64_t first_check(const StoppingRule& rule) { return rule.min_trials > 0 ? rule.min_trials : rule.check_every; }

/// The rule's record in a file's root attributes (the in-progress file, then the result).
void write_rule_attrs(storage::H5File& f, const StoppingRule& rule, std::int64_t max_trials) {
  f.set_attr("/", "until", rule_texts(rule));
  f.set_attr("/", "until_check_every", rule.check_every);
  f.set_attr("/", "until_min_trials", first_check(rule));
  f.set_attr("/", "until_max_trials", max_trials);
  storage::seal_root_attributes(f);
}

/// Refuses to resume an in-progress file written under another stopping rule.
void check_rule_attrs(const std::string& path, const StoppingRule& rule, std::int64_t max_trials) {
  storage::H5File f = storage::H5File::open_ro(path);
  if (!f.has_attr("/", "until"))
    throw InputError(InputProblem{{path, 0, 0}, "--until", "", "cannot resume: this file was not written with --until"});
  if (f.get_attr_strings("/", "until") != rule_texts(rule) || f.get_attr_int64("/", "until_check_every") != rule.check_every ||
      f.get_attr_int64("/", "until_min_trials") != first_check(rule) || f.get_attr_int64("/", "until_max_trials") != max_trials)
    throw InputError(InputProblem{{path, 0, 0}, "--until", "",
                                  "cannot resume: this file was written with another stopping rule (--until, --check-every, "
                                  "--min-trials or --trials differ); repeat the original ones"});
}

/// Writes the fixed-N result file (trials [0, n) of the in-progress file, their every_nth
/// series, the worst_k replayed) under `output`. False when interrupted.
bool write_prefix_file(const Campaign& c, const RunOptions& opt, const std::string& pool, std::int64_t n,
                       const StoppingRule& rule, const std::vector<std::string>& lines, RunSummary& sum) {
  Campaign cn = c;
  cn.n_trials = n;
  AtomicOutput out(opt.output, /*overwrite=*/true);  // run_campaign already applied the output policy
  const auto t0 = std::chrono::steady_clock::now();
  const int threads = opt.threads > 0 ? opt.threads : 0;
  {
    storage::H5File src = storage::H5File::open_ro(pool);
    storage::H5File f = storage::H5File::create(out.temp_path(), true);
    create_campaign_layout(f, cn, opt.campaign_format, Shard{});
    {
      const storage::TrialTable st = storage::TrialTable::open(src, "/trials");
      storage::TrialTable dt = storage::TrialTable::open(f, "/trials");
      const auto index = st.read_index();
      const auto outcome = st.read_outcome();
      const auto ft = st.read_failure_time();
      std::vector<std::vector<double>> params, metrics;
      for (const auto& p : dt.param_names()) params.push_back(st.read_param(p));
      for (const auto& m : dt.metric_names()) metrics.push_back(st.read_metric(m));
      std::vector<storage::TrialRow> rows(static_cast<std::size_t>(n));
      for (std::int64_t i = 0; i < n; ++i) {
        auto& r = rows[i];
        r.index = index[i];
        r.outcome = outcome[i];
        r.failure_time = ft[i];
        for (const auto& col : params) r.params.push_back(col[i]);
        for (const auto& col : metrics) r.metrics.push_back(col[i]);
      }
      dt.write_rows(rows);
    }
    if (f.has("/timeseries") && src.has("/timeseries")) {
      SeriesRows da(f, cn, 0);
      const SeriesRows ra(src, c, 0);
      for (std::int64_t t = 0; t < n; ++t) {
        const std::int64_t row = every_nth_row(cn, t);
        if (row >= 0) da.copy_row(ra, row);
      }
      f.flush();
    }
    if (!replay_worst_k(f, cn, threads, opt.cancel, opt.executor)) return false;
    if (!verify_campaign(f, cn, opt.verify, threads, opt.cancel)) return false;
    const double own = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    f.set_attr("/", "wall_time_s", src.get_attr_double("/", "wall_time_s") + own);
    f.set_attr("/", "write_time_s", src.get_attr_double("/", "write_time_s"));
    f.set_attr("/", "threads", src.get_attr_int64("/", "threads"));
    f.set_attr("/", "ranks", src.get_attr_int64("/", "ranks"));
    write_rule_attrs(f, rule, c.n_trials);
    f.set_attr("/", "until_stopped_at", n);
    f.set_attr("/", "until_met", std::int8_t{1});
    f.set_attr("/", "until_values", lines);
    f.set_attr("/", "complete", std::int8_t{1});
    storage::seal_root_attributes(f);
    f.flush();
    f.close();
    sum.wall_time += own;
  }
  out.commit();
  fs::remove(pool);
  return true;
}

bool holds(const Requirement& r, const TermValue& v) {
  TermValue b;
  b.value = b.upper = r.bound;
  return r.holds(v, b);
}

std::vector<std::string> value_lines(const std::vector<Requirement>& reqs, const std::vector<TermValue>& values) {
  std::vector<std::string> lines;
  for (std::size_t k = 0; k < reqs.size(); ++k) {
    std::ostringstream os;
    os.precision(6);
    const StatTerm& t = reqs[k].term;
    os << (holds(reqs[k], values[k]) ? "met    " : "unmet  ") << t.text() << " = " << values[k].value << ' ' << reqs[k].op
       << ' ' << reqs[k].bound;
    if (t.bound == "upper" || t.bound == "lower") os << " (anytime-valid confidence sequence)";
    if (!values[k].note().empty()) os << " (" << values[k].note() << ")";
    lines.push_back(os.str());
  }
  return lines;
}

}  // namespace

void validate_sequential(const Campaign& c, const RunOptions& opt, const StoppingRule& rule) {
  std::vector<InputProblem> problems;
  if (c.design == CampaignDesign::kLatinHypercube || c.design == CampaignDesign::kSaltelli)
    problems.push_back({{c.file, 0, 0}, "design", design_name(c.design),
                        "--until needs a design whose trial i does not depend on the trial count (random or sobol): a "
                        "prefix of a " + design_name(c.design) + " design is not a design of that length"});
  if (opt.shard.count != 1)
    problems.push_back({{"--shard", 0, 0}, "", "", "--until decides on the whole prefix; it cannot run a shard"});
  if (rule.check_every < 1) problems.push_back({{"--check-every", 0, 0}, "", std::to_string(rule.check_every), "expected at least 1"});
  if (rule.min_trials < 0) problems.push_back({{"--min-trials", 0, 0}, "", std::to_string(rule.min_trials), "expected at least 1"});
  if (rule.until.empty()) problems.push_back({{"--until", 0, 0}, "", "", "expected at least one requirement"});
  if (!c.controllers.empty())
    problems.push_back({{c.file, 0, 0}, "controllers", "", "--until stops a campaign of one controller; this one names several "
                                                            "(gate the paired file with uamc check instead)"});
  for (const auto& r : rule.until) {
    if (r.rhs || !r.term.controller.empty())
      problems.push_back({{"--until", 0, 0}, "", r.text, "expected a statistic compared with a number (@CONTROLLER terms are for uamc check)"});
    else if (r.term.stat == "mean" && (r.term.bound == "upper" || r.term.bound == "lower"))
      problems.push_back({{"--until", 0, 0}, "", r.text,
                          "a bound of a mean has no anytime-valid version (a metric's distribution is unbounded): use a "
                          "quantile's bound (e.g. upper95(p95(METRIC))) or halfwidthNN(mean(METRIC))"});
    else if (r.term.stat == "verify_error")
      problems.push_back({{"--until", 0, 0}, "", r.text,
                          "verify_error is known only after the last trial (--verify): gate it with uamc check"});
  }
  if (!problems.empty()) throw InputError(problems);
}

std::vector<TermValue> evaluate_on_prefix(const std::string& path, const std::vector<Requirement>& reqs, std::int64_t n) {
  storage::H5File f = storage::H5File::open_ro(path);
  const storage::TrialTable t = storage::TrialTable::open(f, "/trials");
  const auto status = t.status();
  const auto outcome = t.read_outcome();
  RequirementSample s;
  s.anytime = true;
  for (std::int64_t i = 0; i < n; ++i) {
    if (!status[i]) throw std::logic_error("evaluate_on_prefix: trial " + std::to_string(i) + " is not done");
    ++s.done;
    s.failures += outcome[i] != 0;
  }
  s.successful = [&](const std::string& metric) {
    const auto col = t.read_metric(metric);
    std::vector<double> ok;
    for (std::int64_t i = 0; i < n; ++i)
      if (outcome[i] == 0) ok.push_back(col[i]);
    return ok;
  };
  s.censored = [&](const std::string& metric) {
    const std::string b = censoring_bound(f, "/trials", metric);
    const auto col = t.read_metric(metric);
    const auto bound = b.empty() ? std::vector<double>{} : t.read_metric(b);
    std::vector<std::uint8_t> flag;
    for (std::int64_t i = 0; i < n; ++i)
      if (outcome[i] == 0) flag.push_back(!bound.empty() && is_censored(col[i], bound[i]));
    return flag;
  };
  std::vector<TermValue> v;
  for (const auto& r : reqs) v.push_back(evaluate_term(r.term, s));
  return v;
}

std::string failure_probability_text(std::int64_t failures, std::int64_t n) {
  std::ostringstream os;
  os.precision(3);
  if (failures == 0) {
    os << "p_fail < " << clopper_pearson(0, n, 0.95, false).upper << " at 95 % (no failures in " << n
       << " trials; one-sided Clopper-Pearson)";
  } else {
    const ConfidenceInterval iv = clopper_pearson(failures, n, 0.95);
    os << "p_fail = " << static_cast<double>(failures) / static_cast<double>(n) << " (" << failures << " of " << n
       << "), 95 % Clopper-Pearson interval [" << iv.lower << ", " << iv.upper << "]";
  }
  // After a stop that depended on the data, the fixed-n bound above is approximate; the
  // anytime-valid one holds whatever the stopping point (confidence_sequence.h).
  os << "; anytime-valid 95 % upper bound " << cs_proportion_upper(failures, n, 0.95);
  return os.str();
}

SequentialSummary run_campaign_until(const Campaign& c, const RunOptions& opt, const StoppingRule& rule,
                                     const std::function<RunSummary(const Campaign&, const RunOptions&)>& run) {
  validate_sequential(c, opt, rule);
  const std::string pool = in_progress_path(opt.output);
  if (opt.resume && fs::exists(pool)) check_rule_attrs(pool, rule, c.n_trials);
  if (opt.resume && !fs::exists(pool) && fs::exists(opt.output))
    throw InputError(InputProblem{{opt.output, 0, 0}, "", "", "nothing to resume: this run is complete"});
  SequentialSummary s;
  bool first = true;
  for (std::int64_t n = std::min(first_check(rule), c.n_trials);; n = std::min(n + rule.check_every, c.n_trials)) {
    RunOptions o = opt;
    o.prefix = n;
    if (!first) {
      o.resume = true;
      o.overwrite = false;
    }
    const RunSummary r = run(c, o);
    s.run.ran += r.ran;
    s.run.wall_time += r.wall_time;
    s.run.write_time += r.write_time;
    s.run.done = r.done;
    s.run.failures = r.failures;
    s.run.final_path = r.final_path;
    if (r.interrupted || (n == c.n_trials && !r.complete)) {
      s.run.interrupted = true;
      s.run.total = c.n_trials;
      return s;
    }
    if (first) {  // record the rule in the in-progress file
      storage::H5File f = storage::H5File::open_rw(r.final_path);
      if (!f.has_attr("/", "until")) write_rule_attrs(f, rule, c.n_trials);
    }
    first = false;
    const std::vector<TermValue> v = evaluate_on_prefix(r.final_path, rule.until, n);
    bool met = true;
    for (std::size_t k = 0; k < v.size(); ++k) met &= holds(rule.until[k], v[k]);
    s.lines = value_lines(rule.until, v);
    if (n == c.n_trials) {  // the maximum: run_campaign completed the file of all trials
      storage::H5File f = storage::H5File::open_rw(r.final_path);
      f.set_attr("/", "until_stopped_at", n);
      f.set_attr("/", "until_met", static_cast<std::int8_t>(met));
      f.set_attr("/", "until_values", s.lines);
      storage::seal_root_attributes(f);
      s.met = met;
      s.stopped_at = n;
      s.run.total = n;
      s.run.complete = true;
      return s;
    }
    if (met) {
      s.met = true;
      s.stopped_at = n;
      s.run.total = n;
      s.run.done = n;
      if (!write_prefix_file(c, opt, pool, n, rule, s.lines, s.run)) {
        s.run.interrupted = true;
        s.run.total = c.n_trials;
        s.run.final_path = pool;
        return s;
      }
      s.run.failures = 0;
      {
        storage::H5File f = storage::H5File::open_ro(opt.output);
        const auto oc = storage::TrialTable::open(f, "/trials").read_outcome();
        for (auto x : oc) s.run.failures += x != 0;
      }
      s.run.complete = true;
      s.run.final_path = opt.output;
      return s;
    }
  }
}

}  // namespace uamc
