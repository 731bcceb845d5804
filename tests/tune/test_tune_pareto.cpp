// The Pareto front of `pareto:` (a weighted sweep over NLopt runs) and the racing of
// algorithm grid (successive halving): the stored front is non-dominated and complete, its
// values are those of a re-evaluation on the same trials; racing selects the full grid's
// best where the gap is clear, with fewer trial simulations, and the same bits for any
// thread count. Small problems of tune_fixture.h (nominal plant, 4 s, 1 ms step).
#include <catch2/catch.hpp>

#include <cstring>
#include <random>

#include "campaign/campaign.h"
#include "campaign/interrupt.h"
#include "sim/metrics.h"
#include "sim/trial.h"
#include "storage/append_table.h"
#include "tune/evaluation.h"
#include "tune/gains.h"
#include "tune/tuner.h"
#include "tune_fixture.h"

using namespace uamc;
using namespace uamc::tune;
using namespace uamc::tune::testing;

namespace {

const char* kParetoTune = R"(campaign: c.yaml
free:
  - {path: controller.k1, lo: 0.1, hi: 5, log: true}
  - {path: controller.k4, lo: 1, hi: 50, log: true}
objective:
  terms:
    - {metric: rms_pos_err, statistic: p95}
    - {metric: effort_torque, statistic: mean, weight: 0.001}
algorithm: {name: bobyqa, max_evaluations: 6}
pareto: {weights: [0, 0.01, 0.1], max_evaluations: 6}
heldout: {trials: 0}
)";

/// One free gain whose grid points differ clearly (k1 on [0.1, 5]: 0.1 and 5 are far worse).
std::string grid_tune(bool racing, const std::string& free = "  - {path: controller.k1, lo: 0.1, hi: 5, log: true}\n",
                      int points = 5) {
  return "campaign: c.yaml\ntrials: 16\nfree:\n" + free +
         "objective:\n  terms: [{metric: rms_pos_err, statistic: p95}]\n"
         "algorithm: {name: grid, grid_points: " + std::to_string(points) + "}\nheldout: {trials: 0}\n" +
         (racing ? "racing: {first_trials: 2, eta: 2}\n" : "");
}

bool dominates(double e1, double f1, double e2, double f2) { return e1 <= e2 && f1 <= f2 && (e1 < e2 || f1 < f2); }

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

/// Datasets of the file whose unit attribute is empty.
std::vector<std::string> without_unit(const storage::H5File& f) {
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
  return missing;
}


}  // namespace

TEST_CASE("non_dominated keeps exactly the points no other point dominates", "[tune][pareto]") {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> v(0, 9);  // a coarse lattice: many ties and duplicates
  for (int rep = 0; rep < 50; ++rep) {
    std::vector<std::pair<double, double>> pts(30);
    for (auto& p : pts) p = {v(rng), v(rng)};
    const auto front = non_dominated(pts);
    std::vector<bool> in(pts.size(), false);
    for (std::size_t i : front) in[i] = true;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      bool dominated = false, earlier_twin = false;
      for (std::size_t j = 0; j < pts.size(); ++j) {
        dominated = dominated || dominates(pts[j].first, pts[j].second, pts[i].first, pts[i].second);
        earlier_twin = earlier_twin || (j < i && pts[j] == pts[i]);
      }
      CHECK(in[i] == (!dominated && !earlier_twin));
    }
    for (std::size_t k = 1; k < front.size(); ++k) CHECK(pts[front[k - 1]].second < pts[front[k]].second);
  }
}

TEST_CASE("the stored Pareto front is non-dominated, complete, and matches a re-evaluation on the same trials", "[tune][pareto]") {
  Problem p(kParetoTune);
  const TuneSpec s = p.spec();
  const TuneSummary r = tune_to(s, p.out("tune.h5"));
  REQUIRE(r.complete);
  REQUIRE(r.pareto.has_value());
  storage::H5File f = storage::H5File::open_ro(p.out("tune.h5"));
  const auto err = f.read_array<double>("/pareto/front/error").data, eff = f.read_array<double>("/pareto/front/effort").data;
  const auto k1 = f.read_array<double>("/pareto/front/gains/controller.k1").data, k4 = f.read_array<double>("/pareto/front/gains/controller.k4").data;
  REQUIRE(err.size() >= 2);  // the weights 0 and 0.1 trade error for effort on this problem
  REQUIRE(err.size() == r.pareto->front.size());
  CHECK(f.get_attr_string("/pareto/front/error", "unit") == "m");
  CHECK(without_unit(f).empty());
  // Non-dominated.
  for (std::size_t i = 0; i < err.size(); ++i)
    for (std::size_t j = 0; j < err.size(); ++j)
      if (i != j) CHECK_FALSE(dominates(err[j], eff[j], err[i], eff[i]));
  // Complete: every feasible candidate without a failure, of every run and of the main
  // search, is matched or dominated.
  std::size_t candidates = 0;
  for (std::size_t k = 0; k <= s.pareto.weights.size(); ++k) {
    storage::AppendTable t = storage::AppendTable::open(f, k == 0 ? std::string("/evaluations") : "/pareto/run_" + std::to_string(k - 1));
    const auto e = t.read_float("stats/p95_rms_pos_err"), w = t.read_float("stats/mean_effort_torque");
    const auto nf = t.read_int("n_failed"), fe = t.read_int("feasible");
    for (std::size_t i = 0; i < e.size(); ++i) {
      if (nf[i] != 0 || fe[i] == 0) continue;
      ++candidates;
      bool covered = false;
      for (std::size_t j = 0; j < err.size(); ++j) covered = covered || (err[j] <= e[i] && eff[j] <= w[i]);
      CHECK(covered);
    }
  }
  CHECK(static_cast<std::int64_t>(candidates) == r.pareto->candidates);
  // Each point re-evaluated on the evaluation trials gives its stored values bit for bit.
  const TrialFactory factory(s.campaign);
  TrialRunner runner;
  for (std::size_t j = 0; j < err.size(); ++j) {
    TrialSet ts;
    for (std::int64_t i = 0; i < s.campaign.n_trials; ++i) {
      Scenario sc = factory.make(i);
      apply_gains(s.free, {k1[j], k4[j]}, sc);
      const TrialResult tr = runner.run(sc);
      ts.outcome.push_back(static_cast<std::int32_t>(tr.outcome.code));
      ts.metrics.push_back(tr.metrics.values);
    }
    const double e = stat_value(s.pareto.error, ts, s.objective.no_success_value);
    const double w = stat_value(s.pareto.effort, ts, s.objective.no_success_value);
    CHECK(std::memcmp(&e, &err[j], sizeof e) == 0);
    CHECK(std::memcmp(&w, &eff[j], sizeof w) == 0);
  }
}

TEST_CASE("an epsilon-constraint sweep bounds each run's effort and keeps a non-dominated front", "[tune][pareto]") {
  std::string text = kParetoTune;
  text.replace(text.find("algorithm: {name: bobyqa"), 24, "algorithm: {name: cobyla");
  text.replace(text.find("weights: [0, 0.01, 0.1]"), 23, "epsilons: [1.15, 1.3, 1.6]");
  Problem p(text);
  const TuneSpec s = p.spec();
  REQUIRE(s.pareto.epsilon());
  const TuneSummary r = tune_to(s, p.out("tune.h5"));
  REQUIRE(r.complete);
  storage::H5File f = storage::H5File::open_ro(p.out("tune.h5"));
  const auto err = f.read_array<double>("/pareto/front/error").data, eff = f.read_array<double>("/pareto/front/effort").data;
  REQUIRE(err.size() >= 2);
  for (std::size_t i = 0; i < err.size(); ++i)
    for (std::size_t j = 0; j < err.size(); ++j)
      if (i != j) CHECK_FALSE(dominates(err[j], eff[j], err[i], eff[i]));
  CHECK(f.has("/pareto/front/epsilon"));
  CHECK(without_unit(f).empty());
  for (std::size_t k = 0; k < 3; ++k) {
    // Run k's constraint is effort - epsilon_k, and its best feasible candidate keeps it.
    storage::AppendTable t = storage::AppendTable::open(f, "/pareto/run_" + std::to_string(k));
    const double eps = s.pareto.epsilons[k];
    const auto c = t.read_float("constraints/mean_effort_torque_max"), w = t.read_float("stats/mean_effort_torque");
    const auto e = t.read_float("stats/p95_rms_pos_err");
    const auto fe = t.read_int("feasible");
    double best = 1e300;
    for (std::size_t i = 0; i < c.size(); ++i) {
      CHECK(c[i] == w[i] - eps);
      if (fe[i]) {
        CHECK(w[i] <= eps);
        best = std::min(best, e[i]);
      }
    }
    REQUIRE(best < 1e300);  // the start (mean effort_torque 1.10) meets every bound
    // The front holds a point at least as good: error <= the run's best within its bound.
    bool covered = false;
    for (std::size_t j = 0; j < err.size(); ++j) covered = covered || (eff[j] <= eps && err[j] <= best);
    CHECK(covered);
  }
}

TEST_CASE("an interrupted Pareto sweep resumes to the front of an uninterrupted run", "[tune][pareto][resume]") {
  Problem p(kParetoTune);
  const TuneSpec s = p.spec();
  const TuneSummary full = tune_to(s, p.out("full.h5"));
  REQUIRE(full.complete);
  // Interrupt during the second sweep run (main search: 6 evaluations, then 6 per run).
  std::int64_t calls = 0;
  const TuneSummary cut = tune_to(s, p.out("cut.h5"), false, 2, [&](std::int64_t) {
    if (++calls == 6 + 6 + 3) interrupt_flag().store(true);
  });
  interrupt_flag().store(false);
  REQUIRE_FALSE(cut.complete);
  const TuneSummary resumed = tune_to(s, p.out("cut.h5"), true);
  REQUIRE(resumed.complete);
  REQUIRE(resumed.pareto->front.size() == full.pareto->front.size());
  CHECK(resumed.pareto->reused > 0);
  for (std::size_t i = 0; i < full.pareto->front.size(); ++i) {
    CHECK(same_bits(resumed.pareto->front[i].gains, full.pareto->front[i].gains));
    CHECK(resumed.pareto->front[i].error == full.pareto->front[i].error);
  }
}

TEST_CASE("racing selects the full grid's best when the gap is clear, with fewer trial simulations", "[tune][racing]") {
  Problem full_p(grid_tune(false));
  const TuneSummary full = tune_to(full_p.spec(), full_p.out("full.h5"));
  Problem race_p(grid_tune(true));
  const TuneSummary race = tune_to(race_p.spec(), race_p.out("race.h5"));
  REQUIRE(full.complete);
  REQUIRE(race.complete);
  // Every candidate on every trial without racing.
  REQUIRE(full.evaluations.size() == 6);  // the start and 5 grid points
  CHECK(full.race->trial_simulations == full.race->full_trial_simulations);
  // The precondition: the best is clearly better than the second best (by 5 % of its value).
  std::vector<double> obj;
  for (const auto& e : full.evaluations) obj.push_back(e.value.objective);
  std::sort(obj.begin(), obj.end());
  INFO("best " << obj[0] << ", second " << obj[1]);
  REQUIRE(obj[1] - obj[0] > 0.05 * obj[0]);
  const Evaluation& fb = full.evaluations[full.best];
  const Evaluation& rb = race.evaluations[race.best];
  CHECK(same_bits(rb.gains, fb.gains));
  CHECK(rb.value.objective == fb.value.objective);  // the same trials, the same bits
  CHECK(race.race->trial_simulations < full.race->trial_simulations);
  {
    storage::H5File f = storage::H5File::open_ro(race_p.out("race.h5"));
    CHECK(without_unit(f).empty());
    CHECK(f.read_meta("/racing/objective").unit == "m");  // the objective's: p95 rms_pos_err
  }
  CHECK(race.race->full_trial_simulations == full.race->full_trial_simulations);
  // The race's rungs: growing prefixes, fewer candidates, ending on every trial.
  REQUIRE(race.race->rungs.size() >= 2);
  CHECK(race.race->rungs.front().n_trials == 2);
  CHECK(race.race->rungs.back().n_trials == 16);
  for (std::size_t i = 1; i < race.race->rungs.size(); ++i) {
    CHECK(race.race->rungs[i].n_trials > race.race->rungs[i - 1].n_trials);
    CHECK(race.race->rungs[i].alive < race.race->rungs[i - 1].alive);
  }
}

TEST_CASE("racing gives the same race and evaluations for 1 and 2 threads, bit for bit", "[tune][racing]") {
  const std::string two = "  - {path: controller.k1, lo: 0.1, hi: 5, log: true}\n  - {path: controller.k4, lo: 1, hi: 50, log: true}\n";
  Problem p(grid_tune(true, two, 3));
  const TuneSpec s = p.spec();
  const TuneSummary a = tune_to(s, p.out("t1.h5"), false, 1);
  const TuneSummary b = tune_to(s, p.out("t2.h5"), false, 2);
  REQUIRE(a.complete);
  REQUIRE(b.complete);
  storage::H5File fa = storage::H5File::open_ro(p.out("t1.h5")), fb = storage::H5File::open_ro(p.out("t2.h5"));
  for (const char* d : {"/racing/objective", "/racing/max_violation", "/racing/candidate_x"})
    CHECK(same_bits(fa.read_array<double>(d).data, fb.read_array<double>(d).data));
  CHECK(fa.read_array<std::int64_t>("/racing/candidate").data == fb.read_array<std::int64_t>("/racing/candidate").data);
  CHECK(fa.read_array<std::int64_t>("/racing/kept").data == fb.read_array<std::int64_t>("/racing/kept").data);
  REQUIRE(a.evaluations.size() == b.evaluations.size());
  for (std::size_t i = 0; i < a.evaluations.size(); ++i) {
    CHECK(same_bits(a.evaluations[i].x, b.evaluations[i].x));
    CHECK(same_bits(a.evaluations[i].value.stats, b.evaluations[i].value.stats));
  }
  CHECK(a.best == b.best);
  CHECK(a.race->trial_simulations == b.race->trial_simulations);
}

TEST_CASE("a resumed raced grid takes its stored evaluations and reaches the uninterrupted result", "[tune][racing][resume]") {
  std::string text = grid_tune(true);
  text.replace(text.find("heldout: {trials: 0}"), 20, "heldout: {trials: 3, seed: 12}");
  Problem p(text);
  const TuneSpec s = p.spec();
  const TuneSummary full = tune_to(s, p.out("full.h5"));
  REQUIRE(full.complete);
  // Interrupted after the race stored its first evaluation: the held-out trials do not run.
  const TuneSummary cut = tune_to(s, p.out("cut.h5"), false, 2, [&](std::int64_t k) {
    if (k == 0) interrupt_flag().store(true);
  });
  interrupt_flag().store(false);
  REQUIRE_FALSE(cut.complete);
  const TuneSummary resumed = tune_to(s, p.out("cut.h5"), true);
  REQUIRE(resumed.complete);
  CHECK(resumed.reused == static_cast<std::int64_t>(cut.evaluations.size()));
  CHECK(resumed.best == full.best);
  CHECK(same_bits(resumed.evaluations[resumed.best].gains, full.evaluations[full.best].gains));
  REQUIRE(resumed.heldout.has_value());
  CHECK(resumed.heldout->best.value.objective == full.heldout->best.value.objective);
}

TEST_CASE("pareto and racing sections are checked", "[tune][spec]") {
  const std::string base = "campaign: c.yaml\nfree:\n  - {path: controller.k1, lo: 0.1, hi: 5, log: true}\n"
                           "objective:\n  terms: [{metric: rms_pos_err, statistic: p95}]\n";
  auto one = [&](const std::string& extra, const std::string& key, const std::string& says) {
    const auto ps = problems_of(base + extra);
    REQUIRE(ps.size() == 1);
    CHECK(ps[0].key == key);
    CHECK_THAT(ps[0].expected, Catch::Matchers::Contains(says));
    CHECK(ps[0].where.line > 5);
  };
  one("racing: {first_trials: 2}\n", "racing", "expected algorithm.name: grid");
  one("algorithm: {name: grid}\npareto: {weights: [0, 1]}\n", "pareto", "NLopt");
  one("pareto: {weights: [0.1]}\n", "pareto.weights", "at least two");
  one("pareto: {weights: [0, -1]}\n", "pareto.weights[1]", ">= 0");
  one("pareto: {epsilons: [1, 2]}\n", "pareto.epsilons", "cobyla, isres or auglag");
  one("algorithm: {name: cobyla}\npareto: {epsilons: [1, 2], weights: [0, 1]}\n", "pareto.epsilons", "not both");
  one("pareto: {max_evaluations: 3}\n", "pareto.weights", "epsilons");
  one("pareto: {weights: [0, 1], effort: {metric: effort_torqe, statistic: mean}}\n", "pareto.effort.metric", "effort_torque");
  one("algorithm: {name: grid}\nracing: {first_trials: 4}\n", "racing.first_trials", "fewer first trials");
  one("algorithm: {name: bobyqa, grid_points: 3}\n", "algorithm.grid_points", "only algorithm.name: grid");
  one("algorithm: {name: grid, multistart: 2}\n", "algorithm.multistart", "the grid has no starts");
  const auto big = problems_of(grid_tune(false, "  - {path: controller.k1, lo: 0.1, hi: 5}\n  - {path: controller.k4, lo: 1, hi: 50}\n", 400));
  REQUIRE(big.size() == 1);
  CHECK(big[0].key == "algorithm.grid_points");
  CHECK_THAT(big[0].expected, Catch::Matchers::Contains("160000 candidates"));
  CHECK(problems_of(base + "algorithm: {name: grid, grid_points: 3}\nracing: {first_trials: 2, eta: 3}\n").empty());
}
