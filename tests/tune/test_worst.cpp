// The worst-case search (tune/worst.h): it finds a planted maximum, never exceeds its budget,
// beats plain Monte Carlo on the same budget there, and the scenario it writes replays to the
// same trial.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <yaml-cpp/yaml.h>

#include "campaign/campaign_fixture.h"
#include "config/scenario_yaml.h"
#include "sim/metrics.h"
#include "campaign/verify.h"
#include "tune/worst.h"

using namespace uamc;
using namespace uamc::tune;

namespace {

// A smooth bump with its maximum 1 at u* (off every DIRECT grid point), in [0, 1]^3.
const std::vector<double> kPeak = {0.3137, 0.7219, 0.1841};
double bump(const std::vector<double>& u) {
  double r2 = 0;
  for (std::size_t i = 0; i < u.size(); ++i) r2 += (u[i] - kPeak[i]) * (u[i] - kPeak[i]) * (1.0 + i);
  return std::exp(-4.0 * r2);
}

}  // namespace

TEST_CASE("the worst-case search finds a planted maximum within its budget", "[worst]") {
  const std::vector<double> lo(3, 0.0), hi(3, 1.0);
  for (const GlobalMethod m : {GlobalMethod::kDirectL, GlobalMethod::kCrs2, GlobalMethod::kIsres}) {
    BoxSearchOptions o;
    o.method = m;
    o.budget = 300;
    std::int64_t calls = 0;
    const BoxMaximum r = maximise_in_box([&](const std::vector<double>& u) { ++calls; return bump(u); }, lo, hi, o);
    INFO("method " << static_cast<int>(m) << ": value " << r.value << " at " << r.x[0] << ", " << r.x[1] << ", " << r.x[2]);
    CHECK(calls <= o.budget);
    CHECK(calls == r.evaluations_global + r.evaluations_local);
    CHECK(r.value == bump(r.x));
    CHECK(r.value >= r.value_global);
    CHECK(r.value > 1.0 - 1e-6);  // within ~5e-4 of u*
    for (int i = 0; i < 3; ++i) CHECK(std::abs(r.x[i] - kPeak[i]) < 2e-3);
  }
  // Plain Monte Carlo with the same budget gets nowhere near as close (seeded, reproducible).
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  double mc = 0;
  for (int k = 0; k < 300; ++k) mc = std::max(mc, bump({u(rng), u(rng), u(rng)}));
  CHECK(mc < 1.0 - 1e-3);
}

TEST_CASE("a planted maximum on the box's corner is found exactly", "[worst]") {
  // Monotone in every coordinate: the maximum is the corner hi (where uniform dispersions put
  // their worst cases).
  const std::vector<double> lo = {0.0, 0.2, -1.0}, hi = {1.0, 0.5, 3.0};
  BoxSearchOptions o;
  o.budget = 100;
  const BoxMaximum r = maximise_in_box([](const std::vector<double>& x) { return x[0] + 2 * x[1] + 0.5 * x[2]; }, lo, hi, o);
  CHECK(r.x == hi);
}

TEST_CASE("the worst scenario written for uamc sim replays to the searched trial", "[worst]") {
  const Campaign c = testing::test_campaign(8, "random");
  WorstOptions o;
  o.metric = "max_tilt";
  o.search.budget = 10;
  o.threads = 2;
  const WorstResult r = find_worst(c, o);
  CHECK(r.mc_trials == 10);
  CHECK(r.search.evaluations_global + r.search.evaluations_local <= 10);
  const int m = metric_index("max_tilt");
  CHECK(worst_score(r.trial, m, c.base.run.duration) == r.search.value);
  // The file's scenario (comment header and all) parses back to the same bits and trial.
  const std::string text = worst_scenario_text(c, o, r);
  const Scenario back = parse_scenario(YAML::Load(text), "worst.yaml");
  CHECK(emit_scenario(back) == emit_scenario(r.scenario));
  TrialRunner runner;
  const TrialResult again = runner.run(back);
  CHECK(again.metrics[m] == r.trial.metrics[m]);
  // Its parameters lie in the dispersion box: the mass within +-30 % of nominal.
  const double mass0 = c.base.vehicle.mass;
  CHECK(r.scenario.vehicle.mass >= mass0 * 0.7);
  CHECK(r.scenario.vehicle.mass <= mass0 * 1.3);
}

TEST_CASE("the Monte Carlo comparison is the worst of the campaign's first budget trials", "[worst]") {
  const Campaign c = testing::test_campaign(8, "random");
  WorstOptions o;
  o.metric = "rms_pos_err";
  o.search.budget = 12;
  o.threads = 2;
  const WorstResult r = find_worst(c, o);
  // Recomputed trial by trial: the trials `uamc run --trials 12` flies.
  Campaign mc = c;
  mc.n_trials = o.search.budget;
  const TrialFactory factory(mc);
  TrialRunner runner;
  const int m = metric_index(o.metric);
  double worst = -1;
  std::int64_t at = -1;
  for (std::int64_t i = 0; i < mc.n_trials; ++i) {
    const double s = worst_score(runner.run(factory.make(i)), m, c.base.run.duration);
    if (s > worst) worst = s, at = i;
  }
  CHECK(r.mc_worst == worst);
  CHECK(r.mc_worst_trial == at);
  const std::string says = worst_comparison(o, r);
  CHECK_THAT(says, Catch::Matchers::Contains("(trial " + std::to_string(at) + ")"));
  CHECK_THAT(says, Catch::Matchers::Contains(r.search.value > worst ? "the search found the worse case"
                                             : r.search.value < worst ? "Monte Carlo found the worse case" : "the same score"));
  CHECK_THAT(worst_scenario_text(c, o, r), Catch::Matchers::Contains(says));
}

TEST_CASE("both worst cases are flown again under the reference integration and the verdict is given there", "[worst][verify]") {
  const Campaign c = testing::test_campaign(8, "random");
  WorstOptions o;
  o.search.budget = 8;
  o.threads = 2;
  const WorstResult r = find_worst(c, o);
  const int m = metric_index(o.metric);
  TrialRunner runner;
  Scenario ref = r.scenario;
  reference_integration(ref);
  CHECK(ref.physics.integrator == Integrator::kRk4);
  CHECK(ref.physics.substeps == 8);
  CHECK(runner.run(ref).metrics[m] == r.verified.metrics[m]);
  CHECK(r.verified_score == worst_score(r.verified, m, c.base.run.duration));
  Campaign mc = c;
  mc.n_trials = o.search.budget;
  Scenario mref = TrialFactory(mc).make(r.mc_worst_trial);
  reference_integration(mref);
  CHECK(runner.run(mref).metrics[m] == r.mc_verified.metrics[m]);
  const double d = r.verified_score - r.mc_verified_score;
  CHECK_THAT(worst_comparison(o, r),
             Catch::Matchers::Contains(std::string(d > 0 ? "the search found the worse case" : d < 0 ? "Monte Carlo found the worse case"
                                                                                                      : "the same score") +
                                       " there"));
}
