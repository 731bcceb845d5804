// Held-out validation on another campaign (e.g. the campaign at its full step and horizon)
// and the tuned scenario of `uamc tune --export-scenario`.
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>

#include "campaign/campaign.h"
#include "config/scenario_yaml.h"
#include "config/yaml_reader.h"
#include "sim/metrics.h"
#include "sim/trial.h"
#include "storage/trial_table.h"
#include "tune/gains.h"
#include "tune/tuner.h"
#include "tune_fixture.h"

using namespace uamc;
using namespace uamc::tune;
using namespace uamc::tune::testing;

namespace {

// The campaign of c.yaml at a finer step and a longer horizon.
const char* kFullCampaign = R"(name: small_campaign_full
scenario: s.yaml
trials: 4
seed: 11
design: latin_hypercube
set: {run.duration: 6, physics.dt: 0.0005, controller.dt: 0.0005}
dispersions:
  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: disturbance.force_w, distribution: uniform, lo: -0.5, hi: 0.5}
)";

std::string tune_text(const std::string& heldout_campaign) {
  return "campaign: c.yaml\nfree:\n  - {path: controller.k1, lo: 0.05, hi: 3, log: true, start: 0.3}\n"
         "objective:\n  terms: [{metric: rms_pos_err, statistic: p95}]\n"
         "algorithm: {name: bobyqa, max_evaluations: 4}\n"
         "heldout: {seed: 12, trials: 3" + (heldout_campaign.empty() ? std::string() : ", campaign: " + heldout_campaign) + "}\n";
}

std::vector<InputProblem> problems(Problem& p, const std::string& text) {
  write(p.dir + "/t.yaml", text);
  try {
    (void)p.spec();
  } catch (const InputError& e) {
    return e.problems();
  }
  return {};
}

}  // namespace

TEST_CASE("held-out trials fly the held-out campaign's own step and horizon", "[tune][heldout]") {
  Problem p(tune_text("c_full.yaml"));
  write(p.dir + "/c_full.yaml", kFullCampaign);
  const TuneSpec s = p.spec();
  REQUIRE(s.heldout_campaign.has_value());
  CHECK(s.heldout_campaign->base.physics.dt == 0.0005);
  CHECK(s.campaign.base.physics.dt == 0.001);
  const TuneSummary r = tune_to(s, p.out("tune.h5"));
  REQUIRE(r.complete);
  storage::H5File f = storage::H5File::open_ro(p.out("tune.h5"));
  const storage::TrialTable best = storage::TrialTable::open(f, "/heldout/best/trials");
  REQUIRE(best.n_done() == 3);
  // Every held-out trial ran the full 6 s; each record is the held-out campaign's trial with
  // the best gains, bit for bit.
  const auto sim_time = best.read_metric("sim_time");
  const TrialFactory factory(*s.heldout_campaign);
  TrialRunner runner;
  for (std::int64_t i = 0; i < 3; ++i) {
    CHECK(sim_time[i] == 6.0);
    Scenario sc = factory.make(i);
    apply_gains(s.free, r.evaluations[r.best].gains, sc);
    const TrialResult tr = runner.run(sc);
    const storage::TrialRow row = best.read_row(i);
    CHECK(std::memcmp(row.metrics.data(), tr.metrics.values.data(), row.metrics.size() * sizeof(double)) == 0);
  }
  CHECK_THAT(f.read_string("/heldout/campaign_resolved"), Catch::Matchers::Contains("small_campaign_full"));
}

TEST_CASE("a held-out campaign must exist and keep the free gains fixed", "[tune][heldout][spec]") {
  Problem p(tune_text(""));
  write(p.dir + "/c_full.yaml", kFullCampaign);
  auto missing = problems(p, tune_text("c_ful.yaml"));
  REQUIRE(missing.size() == 1);
  CHECK(missing[0].key == "heldout.campaign");
  CHECK(missing[0].where.line == 7);  // the heldout: line
  CHECK_THAT(missing[0].expected, Catch::Matchers::Contains("did you mean 'c_full.yaml'"));
  write(p.dir + "/c_k1.yaml", std::string(kFullCampaign) + "  - {path: controller.k1, distribution: uniform, lo: 0.2, hi: 0.4}\n");
  auto dispersed = problems(p, tune_text("c_k1.yaml"));
  REQUIRE(dispersed.size() == 1);
  CHECK(dispersed[0].key == "heldout.campaign");
  CHECK_THAT(dispersed[0].expected, Catch::Matchers::Contains("does not disperse the free gain controller.k1"));
}

TEST_CASE("the exported tuned scenario is the held-out base scenario with the best gains", "[tune][export]") {
  Problem p(tune_text("c_full.yaml"));
  write(p.dir + "/c_full.yaml", kFullCampaign);
  const TuneSpec s = p.spec();
  const TuneSummary r = tune_to(s, p.out("tune.h5"));
  REQUIRE(r.complete);
  const std::string text = tuned_scenario_text(s, r);
  const Scenario exported = parse_scenario(load_yaml_text(text, "best.yaml"), "best.yaml");
  Scenario want = s.heldout_campaign->base;
  apply_gains(s.free, r.evaluations[r.best].gains, want);
  CHECK(emit_scenario(exported) == emit_scenario(want));
  const double k1 = r.evaluations[r.best].gains[0], got = read_target(s.free[0].targets[0], exported);
  CHECK(std::memcmp(&got, &k1, sizeof k1) == 0);
  CHECK(exported.physics.dt == 0.0005);
  CHECK(exported.run.duration == 6.0);
  CHECK_THAT(text, Catch::Matchers::Contains("controller.k1 = "));
}
