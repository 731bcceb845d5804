// Gain tuning: tuning-file validation, the gain map, the objective, the paired comparison,
// and the properties of the search users rely on (it improves a poor start, the same seed
// gives the same evaluations, an interrupted tuning resumes to the uninterrupted result).
// Small problems: the nominal plant, 4 s, 1 ms step, 4 trials per candidate.
// Past 500 lines because the cases share one fixture of small tuning files and readers of
// the evaluation log (the anonymous namespace below); the heldout, Pareto and worst-case
// suites are files of their own.
#include <catch2/catch.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "campaign/runner.h"
#include "config/scenario_yaml.h"
#include "storage/append_table.h"
#include "storage/trial_table.h"
#include "tune/tuner.h"
#include "tune_fixture.h"

using namespace uamc;
using namespace uamc::tune;
namespace fs = std::filesystem;
using namespace uamc::tune::testing;

namespace {

bool has_problem(const std::vector<InputProblem>& ps, const std::string& key, const std::string& expected_part, int line = -1) {
  for (const auto& p : ps)
    if (p.key == key && p.expected.find(expected_part) != std::string::npos && (line < 0 || p.where.line == line)) return true;
  return false;
}

std::string dump(const std::vector<InputProblem>& ps) {
  std::string s;
  for (const auto& p : ps) s += p.format() + "\n";
  return s;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

/// Every column of /evaluations except the wall times, as raw values.
struct EvalBytes {
  std::vector<std::vector<double>> f;
  std::vector<std::vector<std::int64_t>> i;
  std::int64_t rows = 0;
  bool operator==(const EvalBytes& o) const {
    if (rows != o.rows || f.size() != o.f.size() || i != o.i) return false;
    for (std::size_t k = 0; k < f.size(); ++k)
      if (!same_bits(f[k], o.f[k])) return false;
    return true;
  }
};

EvalBytes read_evals(const std::string& path) {
  storage::H5File f = storage::H5File::open_ro(path);
  storage::AppendTable t = storage::AppendTable::open(f, "/evaluations");
  EvalBytes b;
  b.rows = t.rows();
  for (const auto& c : t.float_columns())
    if (c != "wall_time_s") b.f.push_back(t.read_float(c));
  for (const auto& c : t.int_columns()) b.i.push_back(t.read_int(c));
  return b;
}

std::vector<std::vector<double>> read_trials(const std::string& path, const std::string& group) {
  storage::H5File f = storage::H5File::open_ro(path);
  storage::TrialTable t = storage::TrialTable::open(f, group);
  std::vector<std::vector<double>> cols;
  for (const auto& m : t.metric_names()) cols.push_back(t.read_metric(m));
  std::vector<double> oc;
  for (auto o : t.read_outcome()) oc.push_back(o);
  cols.push_back(oc);
  return cols;
}

const char* kPoorStart = R"(campaign: c.yaml
free:
  - {path: controller.k1, lo: 0.05, hi: 3, log: true, start: 0.08}
  - {path: controller.k4, lo: 1, hi: 40, log: true, start: 1.5}
objective:
  terms: [{metric: rms_pos_err, statistic: p95}]
algorithm: {name: bobyqa, max_evaluations: 30}
heldout: {seed: 12, trials: 6}
)";

}  // namespace

// ---------------------------------------------------------------------------------------
// Tuning files

TEST_CASE("a valid tuning file resolves its campaign and defaults", "[tune][spec]") {
  Problem p(R"(campaign: c.yaml
trials: 3
free:
  - {path: controller.k4, lo: 1, hi: 30, log: true}
  - {path: controller.gamma, lo: 1.0e-4, hi: 0.1, log: true, scalar: true}
  - {path: joints.kp, lo: 1, hi: 50}
objective: {terms: [{metric: rms_pos_err, statistic: p95}, {metric: effort_torque, statistic: mean, weight: 0.01}]}
constraints:
  - {metric: max_tilt, statistic: p95, max: 0.6}
  - {failure_rate: {max: 0}}
)");
  const TuneSpec s = p.spec();
  CHECK(s.campaign.n_trials == 3);
  CHECK(s.campaign.seed == 11);
  REQUIRE(s.free.size() == 4);  // k4, gamma as one scalar, kp[0], kp[1]
  CHECK(s.free[0].start == 7.0);
  CHECK(s.free[1].name == "controller.gamma");
  CHECK(s.free[1].targets.size() == 6);
  CHECK(s.free[1].start == 0.001);
  CHECK(s.free[2].name == "joints.kp[0]");
  CHECK(s.free[3].name == "joints.kp[1]");
  CHECK(s.free[3].start == 10.0);
  REQUIRE(s.constraints.size() == 2);
  CHECK(s.constraints[1].stat.is_failure_rate());
  CHECK(s.heldout.trials == 12);  // default: 4x the evaluation trials
  CHECK(s.heldout.seed == 12);    // default: evaluation seed + 1
  REQUIRE(s.heldout_campaign.has_value());
  CHECK(s.heldout_campaign->n_trials == 12);
  CHECK(s.algorithm.name == Algorithm::kBobyqa);
  // The resolved text is a pure function of the file.
  CHECK(emit_tune_resolved(s) == emit_tune_resolved(p.spec()));
}

TEST_CASE("bad tuning files name file line column key value and a suggestion", "[tune][spec]") {
  const auto ps = problems_of(R"(campaign: c.yaml
algoritm: {name: bobyqa}
free:
  - {path: controller.gama, lo: 1, hi: 2}
  - {path: controller.k4, lo: 5, hi: 2}
  - {path: controller.k1, lo: 0, hi: 2, log: true}
  - {path: controller.k2, lo: 1, hi: 2, start: 3}
  - {path: vehicle.mass, lo: 1, hi: 2}
  - {path: controller.k3, lo: 1, hi: 2}
objective:
  terms: [{metric: rms_pos_error, statistic: p95}, {metric: max_tilt, statistic: p959x}]
constraints:
  - {failure_rate: {max: 2}}
heldout: {seed: 11}
)");
  INFO(dump(ps));
  CHECK(has_problem(ps, "algoritm", "did you mean 'algorithm'?", 2));
  CHECK(has_problem(ps, "free[0].path", "did you mean 'controller.gamma'?", 4));
  CHECK(has_problem(ps, "free[1].hi", "expected hi > lo", 5));
  CHECK(has_problem(ps, "free[2].lo", "lo > 0 for a log-scale gain", 6));
  CHECK(has_problem(ps, "free[3].start", "outside [lo, hi]", 7));
  CHECK(has_problem(ps, "free[4].path", "not a controller or joint gain", 8));
  CHECK(has_problem(ps, "free[5].path", "the scenario's controller.k3", 9));  // start 0.5 outside [1, 2]
  CHECK(has_problem(ps, "objective.terms[0].metric", "did you mean 'rms_pos_err'?", 11));
  CHECK(has_problem(ps, "objective.terms[1].statistic", "unknown statistic", 11));
  CHECK(has_problem(ps, "constraints[0].failure_rate.max", "expected a finite number in [0, 1]", 13));
  CHECK(has_problem(ps, "heldout.seed", "different from the evaluation seed", 14));
  for (const auto& p : ps) {
    CHECK(p.where.file.find("t.yaml") != std::string::npos);
    CHECK(p.where.column > 0);
  }
  // The formatted message has the file:line:col form.
  REQUIRE_FALSE(ps.empty());
  CHECK(ps.front().format().find("t.yaml:2:1") != std::string::npos);
}

TEST_CASE("docs TUNE.md's key table is the one generated from tune_keys", "[tune][docs]") {
  std::ifstream in(std::string(UAMC_SOURCE_DIR) + "/docs/TUNE.md");
  REQUIRE(in);
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string generated = keys::with_generated_block(doc, tune_keys());
  REQUIRE_FALSE(generated.empty());  // the markers are there
  INFO("docs/TUNE.md is stale: run `uamc_key_doc tuning --update docs/TUNE.md`");
  CHECK(generated == doc);
}

TEST_CASE("the tuning key table's checks name file line column key and expectation", "[tune][spec]") {
  // An unknown key in a nested map, a wrong type, and values out of the table's ranges.
  const auto ps = problems_of(R"(campaign: c.yaml
free: [{path: controller.k4, lo: 1, hi: 30, sclar: true}]
objective: {terms: [{metric: rms_pos_err, statistic: p95}], failure_penalty: -1}
algorithm: {max_evaluations: many, initial_step: 2}
heldout: {confidence: 1.5}
racing: {eta: 1}
)");
  INFO(dump(ps));
  auto at = [&](const std::string& key, int line, int col, const std::string& text) {
    for (const auto& p : ps)
      if (p.key == key && p.where.line == line && p.where.column == col && p.expected.find(text) != std::string::npos &&
          p.format().find("t.yaml:" + std::to_string(line) + ":" + std::to_string(col)) != std::string::npos)
        return true;
    return false;
  };
  CHECK(at("free[0].sclar", 2, 45, "did you mean 'scalar'?"));
  CHECK(at("objective.failure_penalty", 3, 78, "expected a finite number >= 0"));
  CHECK(at("algorithm.max_evaluations", 4, 30, "expected an integer >= 1"));
  CHECK(at("algorithm.initial_step", 4, 50, "expected a finite number in (0, 1]"));
  CHECK(at("heldout.confidence", 5, 23, "expected a finite number in (0, 1)"));
  CHECK(at("racing.eta", 6, 15, "expected an integer in [2, 64]"));
}

TEST_CASE("a campaign path the file system refuses is a located input error, not a crash", "[tune][spec]") {
  // 5,000 characters: longer than any path the OS takes (ENAMETOOLONG), as a fuzzer found.
  const std::string name(5000, 'c');
  const auto ps = problems_of("campaign: " + name + "\nfree: [{path: controller.k4, lo: 1, hi: 30}]\n"
                              "objective: {terms: [{metric: rms_pos_err, statistic: mean}]}\n"
                              "heldout: {campaign: " + name + "}\n");
  INFO(dump(ps));
  CHECK(has_problem(ps, "campaign", "cannot read the campaign file", 1));
  CHECK(has_problem(ps, "heldout.campaign", "cannot read the campaign file", 4));
}

TEST_CASE("algorithm names and a missing campaign are checked", "[tune][spec]") {
  auto ps = problems_of(R"(campaign: c.yml
free: [{path: controller.k4, lo: 1, hi: 30}]
objective: {terms: [{metric: rms_pos_err, statistic: mean}]}
algorithm: {name: bobyqua, max_evaluations: 0, multistart: 2}
)");
  INFO(dump(ps));
  CHECK(has_problem(ps, "campaign", "did you mean 'c.yaml'?", 1));
  CHECK(has_problem(ps, "algorithm.name", "did you mean 'bobyqa'?", 4));
  CHECK(has_problem(ps, "algorithm.max_evaluations", "integer >= 1", 4));
  ps = problems_of(R"(campaign: c.yaml
free: [{path: controller.k4, lo: 1, hi: 30}]
objective: {terms: [{metric: rms_pos_err, statistic: mean}]}
algorithm: {name: sbplx, local: bobyqa}
)");
  CHECK(has_problem(ps, "algorithm.local", "only auglag and mlsl", 4));
  // auglag_bobyqa names its local algorithm.
  Problem ok(R"(campaign: c.yaml
free: [{path: controller.k4, lo: 1, hi: 30}]
objective: {terms: [{metric: rms_pos_err, statistic: mean}]}
algorithm: {name: auglag_sbplx}
)");
  const TuneSpec s = ok.spec();
  CHECK(s.algorithm.name == Algorithm::kAuglag);
  CHECK(s.algorithm.local == Algorithm::kSbplx);
}

TEST_CASE("the uamc binary exits 2 on a bad tuning file and writes nothing", "[tune][cli]") {
  const std::string exe = std::string(UAMC_BINARY_DIR) + "/uamc";
  REQUIRE(fs::exists(exe));
  Problem p(R"(campaign: c.yaml
free: [{path: controller.k44, lo: 1, hi: 30}]
objective: {terms: [{metric: rms_pos_err, statistic: p95}]}
)");
  const std::string out = p.out("out.h5"), err = p.out("err.txt");
  const int rc = std::system((exe + " tune " + p.dir + "/t.yaml -o " + out + " 2> " + err).c_str());
  REQUIRE(WIFEXITED(rc));
  CHECK(WEXITSTATUS(rc) == 2);
  CHECK_FALSE(fs::exists(out));
  CHECK_FALSE(fs::exists(in_progress_path(out)));
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  CHECK(ss.str().find("t.yaml:2:") != std::string::npos);
  CHECK(ss.str().find("did you mean 'controller.k4'?") != std::string::npos);
}

// ---------------------------------------------------------------------------------------
// Gains, objective, comparison

TEST_CASE("every gain path writes the scenario value get_numeric reads", "[tune][gains]") {
  for (const auto& path : gain_paths()) {
    const auto targets = resolve_gain_path(path);
    REQUIRE_FALSE(targets.empty());
    for (const auto& t : targets) {
      INFO(t.path);
      REQUIRE_FALSE(check_path(t.path).has_value());
      Scenario s;
      FreeGain g;
      g.targets = {t};
      apply_gains({g}, {123.25}, s);
      CHECK(get_numeric(s, t.path).value() == 123.25);
      CHECK(read_target(t, s) == 123.25);
      // Nothing else changed.
      const std::vector<std::string> diff = differing_fields(Scenario{}, s);
      REQUIRE(diff.size() == 1);
      CHECK(t.path.rfind(diff.front(), 0) == 0);
    }
  }
}

TEST_CASE("every controller kind's gains are tunable by their scenario paths", "[tune][gains]") {
  // gain_paths() is derived from the schema: a gain of any law (controller.geometric.*,
  // controller.px4.*) is free-able as soon as it is a scenario key; vectors resolve per component.
  const std::vector<std::string> paths = gain_paths();
  for (const char* p : {"controller.k1", "controller.gamma", "controller.geometric.k_x", "controller.geometric.k_omega",
                        "controller.geometric.k_i", "controller.px4.xy_p", "controller.px4.xy_vel_p",
                        "controller.px4.att_p", "controller.px4.rate_p", "joints.kp"}) {
    INFO(p);
    CHECK(std::find(paths.begin(), paths.end(), p) != paths.end());
  }
  CHECK(resolve_gain_path("controller.px4.att_p").size() == 3);
  CHECK(resolve_gain_path("controller.px4.att_p[2]").size() == 1);
  CHECK(std::find(paths.begin(), paths.end(), "controller.kind") == paths.end());  // a word, not a gain
}

TEST_CASE("normalised coordinates span the bounds and map the start exactly", "[tune][gains]") {
  FreeGain g;
  g.lo = 0.1;
  g.hi = 10;
  g.log = true;
  g.start = 0.7;
  g.x0 = g.to_unit(g.start);
  CHECK(g.to_physical(0.0) == Approx(0.1));
  CHECK(g.to_physical(1.0) == Approx(10.0));
  CHECK(g.to_physical(0.5) == Approx(1.0));  // geometric middle
  CHECK(g.to_physical(g.x0) == 0.7);         // bit for bit
  CHECK(g.to_physical(1.5) == Approx(10.0)); // clamped
  FreeGain l = g;
  l.log = false;
  l.x0 = l.to_unit(l.start);
  CHECK(l.to_physical(0.5) == Approx(5.05));
  CHECK(l.to_unit(5.05) == Approx(0.5));
}

TEST_CASE("the objective charges failures and ignores their partial metrics", "[tune][objective]") {
  Problem p(R"(campaign: c.yaml
free: [{path: controller.k4, lo: 1, hi: 30}]
objective:
  terms: [{metric: rms_pos_err, statistic: max, weight: 2}, {metric: effort_torque, statistic: mean, weight: 0.5}]
  failure_penalty: 10
constraints: [{metric: max_tilt, statistic: p95, max: 0.5}, {failure_rate: {max: 0.2}}]
)");
  const TuneSpec s = p.spec();
  TrialSet t;
  auto trial = [&](int outcome, double rms, double effort, double tilt) {
    std::array<double, kNumMetrics> m{};
    m[metric_index("rms_pos_err")] = rms;
    m[metric_index("effort_torque")] = effort;
    m[metric_index("max_tilt")] = tilt;
    t.outcome.push_back(outcome);
    t.metrics.push_back(m);
  };
  trial(0, 0.1, 1.0, 0.2);
  trial(0, 0.3, 3.0, 0.4);
  trial(2, 99.0, 99.0, 1.3);  // failed: its metrics must not count
  trial(0, 0.2, 2.0, 0.3);
  const EvalStats e = evaluate_trials(s, t);
  CHECK(e.n_failed == 1);
  CHECK(e.objective == Approx(2 * 0.3 + 0.5 * 2.0 + 10 * 0.25));
  REQUIRE(e.constraints.size() == 2);
  CHECK(e.constraints[0] == Approx(0.39 - 0.5));  // p95 of {0.2, 0.4, 0.3} = 0.39
  CHECK(e.constraints[1] == Approx(0.25 - 0.2));
  CHECK(e.max_violation() == Approx(0.05));
  CHECK(recorded(s, e, "failure_rate") == Approx(0.25));
  // No success at all: every statistic takes no_success_value (1000).
  for (auto& o : t.outcome) o = 2;
  CHECK(objective_value(s, t) == Approx(2 * 1000 + 0.5 * 1000 + 10));
}

TEST_CASE("paired t interval and paired bootstrap have the textbook values", "[tune][compare]") {
  const PairedT t = paired_t({1, 2, 3, 4, 5}, 0.95);
  CHECK(t.n == 5);
  CHECK(t.mean == Approx(3.0));
  CHECK(t.sd == Approx(std::sqrt(2.5)));
  const double half = 2.7764451051977987 * std::sqrt(2.5) / std::sqrt(5.0);  // t_{0.975, 4}
  CHECK(t.lo == Approx(3.0 - half));
  CHECK(t.hi == Approx(3.0 + half));
  CHECK(std::isnan(paired_t({1.0}, 0.95).lo));

  TrialSet a, b;
  for (int i = 0; i < 40; ++i) {
    std::array<double, kNumMetrics> m{};
    m[0] = 1.0 + 0.01 * i;
    a.outcome.push_back(0);
    a.metrics.push_back(m);
    m[0] -= 0.25;  // b better by exactly 0.25 on every trial
    b.outcome.push_back(0);
    b.metrics.push_back(m);
  }
  auto p95 = [](const TrialSet& s) { return stat_value({"rms_pos_err", "p95"}, s, 0); };
  const BootstrapCI ci = paired_bootstrap(a, b, p95, 500, 99, 0.95);
  CHECK(ci.estimate == Approx(0.25));
  CHECK(ci.lo == Approx(0.25));  // a constant shift: every resample gives 0.25
  CHECK(ci.hi == Approx(0.25));
  const BootstrapCI again = paired_bootstrap(a, b, p95, 500, 99, 0.95);
  CHECK(again.lo == ci.lo);
  // A noisy difference gives an interval around the estimate that depends on the seed.
  for (int i = 0; i < 40; ++i) b.metrics[i][0] += 0.1 * std::sin(1.7 * i);
  auto mean = [](const TrialSet& s) { return stat_value({"rms_pos_err", "mean"}, s, 0); };
  const BootstrapCI n1 = paired_bootstrap(a, b, mean, 500, 1, 0.95), n2 = paired_bootstrap(a, b, mean, 500, 2, 0.95);
  CHECK(n1.lo < n1.estimate);
  CHECK(n1.hi > n1.estimate);
  CHECK(n1.lo != n2.lo);
}

// ---------------------------------------------------------------------------------------
// The search

TEST_CASE("the tuner improves a deliberately poor start by a clear margin", "[tune][search]") {
  Problem p(kPoorStart);
  const TuneSpec s = p.spec();
  const TuneSummary r = tune_to(s, p.out("tune.h5"));
  REQUIRE(r.complete);
  REQUIRE(fs::exists(p.out("tune.h5")));
  CHECK_FALSE(fs::exists(in_progress_path(p.out("tune.h5"))));
  REQUIRE(r.evaluations.size() <= 30);
  const double f0 = r.evaluations.front().value.objective, fb = r.evaluations[r.best].value.objective;
  INFO("start " << f0 << " best " << fb << " after " << r.evaluations.size() << " evaluations");
  CHECK(r.evaluations.front().gains == std::vector<double>{0.08, 1.5});  // exactly the start
  CHECK(fb < 0.85 * f0);
  // Held-out: the same improvement on trials the search never saw, with a CI above zero.
  REQUIRE(r.heldout.has_value());
  CHECK(r.heldout->start.n_trials == 6);
  CHECK(r.heldout->best.value.objective < 0.85 * r.heldout->start.value.objective);
  CHECK(r.heldout->p95_rms_pos_err.estimate > 0);
  CHECK(r.heldout->rms_pos_err.lo > 0);
  // The file: complete, the best recorded, the comparison written.
  storage::H5File f = storage::H5File::open_ro(p.out("tune.h5"));
  CHECK(f.get_attr_string("/", "format") == "uamc-tune");
  CHECK(f.get_attr_int64("/", "complete") == 1);
  CHECK(f.get_attr_int64("/", "best_evaluation") == r.best);
  CHECK(f.get_attr_int64("/", "n_evaluations") == static_cast<std::int64_t>(r.evaluations.size()));
  CHECK(f.get_attr_double("/heldout/comparison", "p95_rms_pos_err.heldout_best") == recorded(s, r.heldout->best.value, "p95_rms_pos_err"));
  CHECK(f.get_attr_doubles("/heldout/comparison", "paired_rms_pos_err.improvement_ci") ==
        std::vector<double>{r.heldout->rms_pos_err.lo, r.heldout->rms_pos_err.hi});
  CHECK(f.get_attr_double("/evaluations/gains/controller.k4", "start") == 1.5);
  CHECK(f.dims("/heldout/comparison/rms_pos_err_improvement") == storage::Dims{6});
  CHECK(storage::TrialTable::open(f, "/heldout/best/trials").n_done() == 6);
  // Every dataset carries a unit: gains the schema's, statistics their metric's.
  std::vector<std::string> todo{"/"}, missing;
  while (!todo.empty()) {
    const std::string g = todo.back();
    todo.pop_back();
    for (const auto& name : f.list(g)) {
      const std::string path = (g == "/" ? "" : g) + "/" + name;
      if (f.is_group(path)) todo.push_back(path);
      else if (f.read_meta(path).unit.empty()) missing.push_back(path);
    }
  }
  std::string listed;
  for (const auto& m : missing) listed += m + " ";
  INFO("datasets without a unit: " << listed);
  CHECK(missing.empty());
  CHECK(f.read_meta("/evaluations/gains/controller.k4").unit == *unit_of_path("controller.k4"));
  CHECK(f.read_meta("/evaluations/objective").unit == "m");
  CHECK(f.read_meta("/evaluations/stats/p95_rms_pos_err").unit == "m");
  CHECK(f.read_meta("/evaluations/stats/failure_rate").unit == "1");
  CHECK(f.read_meta("/heldout/best/trials/params/vehicle.mass").unit == "kg");
  // Refuses to overwrite without --overwrite.
  CHECK_THROWS_AS(tune_to(s, p.out("tune.h5")), InputError);
}

TEST_CASE("the same seed gives the same sequence of evaluations", "[tune][search]") {
  auto text = [](int seed) {
    return std::string(R"(campaign: c.yaml
trials: 3
free:
  - {path: controller.k1, lo: 0.05, hi: 3, log: true}
  - {path: controller.k4, lo: 1, hi: 40, log: true}
objective: {terms: [{metric: rms_pos_err, statistic: p95}]}
algorithm: {name: crs2, max_evaluations: 12, population: 6, seed: )") + std::to_string(seed) + R"(}
heldout: {trials: 0}
)";
  };
  Problem p(text(5));
  const TuneSpec s = p.spec();
  const TuneSummary a = tune_to(s, p.out("a.h5"), false, 1);
  const TuneSummary b = tune_to(s, p.out("b.h5"), false, 2);
  REQUIRE(a.complete);
  REQUIRE(b.complete);
  REQUIRE(a.evaluations.size() == 12);
  const EvalBytes ea = read_evals(p.out("a.h5")), eb = read_evals(p.out("b.h5"));
  CHECK(ea.rows == 12);
  CHECK(ea == eb);  // 1 and 2 threads, two runs: the same bits
  // Another seed: another sequence (the seed reaches NLopt's random population).
  write(p.dir + "/t.yaml", text(6));
  const TuneSummary c = tune_to(p.spec(), p.out("c.h5"), false, 2);
  REQUIRE(c.complete);
  CHECK_FALSE(read_evals(p.out("c.h5")) == ea);
  CHECK(same_bits(a.evaluations[0].x, c.evaluations[0].x));  // both begin at the start gains
}

TEST_CASE("an interrupted tuning resumes to the result of an uninterrupted run", "[tune][resume]") {
  Problem p(R"(campaign: c.yaml
trials: 3
free:
  - {path: controller.k1, lo: 0.05, hi: 3, log: true, start: 0.1}
  - {path: controller.k4, lo: 1, hi: 40, log: true, start: 2}
objective:
  terms: [{metric: rms_pos_err, statistic: p95}, {metric: effort_torque, statistic: mean, weight: 0.01}]
constraints: [{metric: max_tilt, statistic: p95, max: 0.5}]
algorithm: {name: cobyla, max_evaluations: 14, multistart: 2, seed: 3}
heldout: {seed: 77, trials: 4}
)");
  const TuneSpec s = p.spec();
  const TuneSummary full = tune_to(s, p.out("full.h5"));
  REQUIRE(full.complete);
  REQUIRE(full.evaluations.size() == 14);
  REQUIRE(full.start_results.size() == 2);

  const std::string out = p.out("int.h5");
  // 1. Interrupted during the search (as SIGINT does: the evaluation in flight is abandoned).
  interrupt_flag().store(false);
  const TuneSummary i1 = tune_to(s, out, false, 2, [](std::int64_t k) {
    if (k == 4) interrupt_flag().store(true);
  });
  interrupt_flag().store(false);
  REQUIRE(i1.interrupted);
  REQUIRE_FALSE(i1.complete);
  CHECK(i1.evaluations.size() == 5);
  REQUIRE(fs::exists(in_progress_path(out)));
  REQUIRE_FALSE(fs::exists(out));
  CHECK_THROWS_AS(tune_to(s, out), InputError);  // neither --resume nor --overwrite
  // 2. Resumed, and interrupted again after the last evaluation: before the held-out trials.
  const TuneSummary i2 = tune_to(s, out, true, 1, [](std::int64_t k) {
    if (k == 13) interrupt_flag().store(true);
  });
  interrupt_flag().store(false);
  REQUIRE(i2.interrupted);
  CHECK(i2.reused == 5);
  CHECK(i2.ran == 9);
  // 3. Resumed to the end: nothing re-simulated, held-out run.
  const TuneSummary i3 = tune_to(s, out, true);
  REQUIRE(i3.complete);
  CHECK(i3.reused == 14);
  CHECK(i3.ran == 0);
  REQUIRE(fs::exists(out));
  CHECK_FALSE(fs::exists(in_progress_path(out)));

  CHECK(read_evals(out) == read_evals(p.out("full.h5")));
  CHECK(i3.best == full.best);
  CHECK(i3.start_results == full.start_results);
  for (const char* g : {"/heldout/start/trials", "/heldout/best/trials"}) {
    const auto a = read_trials(out, g), b = read_trials(p.out("full.h5"), g);
    REQUIRE(a.size() == b.size());
    for (std::size_t k = 0; k < a.size(); ++k) CHECK(same_bits(a[k], b[k]));
  }
  REQUIRE(i3.heldout.has_value());
  CHECK(i3.heldout->p95_rms_pos_err.lo == full.heldout->p95_rms_pos_err.lo);
  CHECK(i3.heldout->objective.estimate == full.heldout->objective.estimate);

  // A tuning file changed in between is refused.
  write(p.dir + "/t.yaml", s.source + "name: other\n");
  std::error_code ec;
  fs::rename(out, in_progress_path(out), ec);
  CHECK_THROWS_AS(tune_to(p.spec(), out, true), InputError);
}

TEST_CASE("cobyla takes the constraints and reaches a feasible point from an infeasible start", "[tune][constraints]") {
  // Minimising torque effort pulls the gains down; the error bound pushes them up. The start
  // (k4 = 1.5, k1 = 0.08) violates the bound.
  Problem p(R"(campaign: c.yaml
trials: 3
free:
  - {path: controller.k1, lo: 0.05, hi: 3, log: true, start: 0.08}
  - {path: controller.k4, lo: 1, hi: 40, log: true, start: 1.5}
objective: {terms: [{metric: effort_torque, statistic: mean}]}
constraints: [{metric: rms_pos_err, statistic: max, max: 0.85}]
algorithm: {name: cobyla, max_evaluations: 25}
heldout: {trials: 0}
)");
  const TuneSpec s = p.spec();
  const TuneSummary r = tune_to(s, p.out("c.h5"));
  REQUIRE(r.complete);
  CHECK_FALSE(r.evaluations.front().feasible);
  REQUIRE(r.best >= 0);
  const Evaluation& b = r.evaluations[r.best];
  CHECK(b.feasible);
  CHECK(recorded(s, b.value, "max_rms_pos_err") <= 0.85);
  // The stored constraint column is stat - max.
  storage::H5File f = storage::H5File::open_ro(p.out("c.h5"));
  storage::AppendTable t = storage::AppendTable::open(f, "/evaluations");
  const auto c = t.read_float("constraints/max_rms_pos_err_max"), st = t.read_float("stats/max_rms_pos_err");
  for (std::size_t k = 0; k < c.size(); ++k) CHECK(c[k] == st[k] - 0.85);
}

TEST_CASE("tuning one controller of a paired campaign flies that controller on the campaign's trials", "[tune][spec]") {
  Problem p(R"(campaign: pc.yaml
controller: stiff
free:
  - {path: controller.k1, lo: 0.1, hi: 3, log: true}
objective:
  terms: [{metric: rms_pos_err, statistic: p95}]
heldout: {seed: 12, trials: 3}
)");
  write(p.dir + "/pc.yaml", std::string(kCampaign) +
                                "controllers:\n  - {name: table3}\n  - {name: stiff, set: {controller.k4: 12}}\n");
  const TuneSpec s = p.spec();
  const Campaign paired = load_campaign(p.dir + "/pc.yaml");
  CHECK(s.controller == "stiff");
  CHECK(s.campaign.controllers.empty());
  CHECK(s.campaign.base.controller.k4 == 12);
  REQUIRE(s.heldout_campaign.has_value());
  CHECK(s.heldout_campaign->base.controller.k4 == 12);
  // Each evaluation trial is the paired campaign's trial of that controller: same scenario.
  const TrialFactory tuned(s.campaign), all(paired);
  for (std::int64_t i = 0; i < s.campaign.n_trials; ++i) CHECK(differing_fields(tuned.make(i), all.make(i, nullptr, 1)).empty());
  CHECK(emit_tune_resolved(s).find("controller: stiff") != std::string::npos);

  std::vector<InputProblem> ps;
  {
    Problem q("campaign: pc.yaml\nfree: [{path: controller.k1, lo: 0.1, hi: 3}]\nobjective: {terms: [{metric: rms_pos_err, statistic: p95}]}\n");
    write(q.dir + "/pc.yaml", std::string(kCampaign) + "controllers:\n  - {name: table3}\n  - {name: stiff}\n");
    try {
      (void)q.spec();
    } catch (const InputError& e) {
      ps = e.problems();
    }
  }
  INFO(dump(ps));
  CHECK(has_problem(ps, "controller", "tune one of them: table3, stiff"));
  ps = problems_of("campaign: c.yaml\ncontroller: stiff\nfree: [{path: controller.k1, lo: 0.1, hi: 3}]\nobjective: {terms: [{metric: rms_pos_err, statistic: p95}]}\n");
  CHECK(has_problem(ps, "controller", "names no controllers", 2));
}
