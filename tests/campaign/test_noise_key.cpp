// Common random numbers for the trial's noise processes (sensor noise, turbulence): every
// controller of a paired campaign flies trial i with the noise key (campaign seed, i), so
// apart from the controller the paired trials are the same trial.
#include <catch2/catch.hpp>

#include <cstring>

#include "campaign/campaign.h"
#include "sim/trial.h"

using namespace uamc;

namespace {

void noisy(Scenario& sc) {
  sc.run.duration = 1.0;
  sc.controller.sampled = true;
  sc.sensors.enabled = true;
  sc.sensors.position_sigma = Vec3::Constant(0.01);
  sc.sensors.gyro_sigma = Vec3::Constant(0.005);
  sc.sensors.delay = 0.004;
  sc.wind.dryden.enabled = true;
  sc.wind.dryden.w20 = 5.0;
  sc.aero.drag = Vec3(0.3, 0.3, 0.1);
}

}  // namespace

TEST_CASE("every controller of a paired campaign flies trial i with the noise key (seed, i)", "[campaign][noise]") {
  const Campaign c = load_campaign(std::string(UAMC_SOURCE_DIR) + "/campaigns/compare_ci.yaml");
  REQUIRE(c.controllers.size() == 2);
  const TrialFactory f(c);
  for (std::int64_t i = 0; i < 3; ++i) {
    for (std::int64_t k = 0; k < 2; ++k) {
      const Scenario sc = f.make(i, nullptr, k);
      CHECK(sc.noise_key.seed == c.seed);
      CHECK(sc.noise_key.trial == static_cast<std::uint64_t>(i));
    }
  }
}

TEST_CASE("with noise and turbulence on, paired trials differ only by their controller", "[campaign][noise]") {
  const Campaign c = load_campaign(std::string(UAMC_SOURCE_DIR) + "/campaigns/compare_ci.yaml");
  const TrialFactory f(c);
  TrialRunner runner;
  Scenario a = f.make(1, nullptr, 0), b = f.make(1, nullptr, 1);
  noisy(a);
  noisy(b);
  const TrialResult ra = runner.run(a);
  // Controller 1's trial flown by controller 0: the same bits as controller 0's trial.
  b.controller = a.controller;
  const TrialResult rb = runner.run(b);
  REQUIRE(ra.outcome.code == rb.outcome.code);
  for (int m = 0; m < kNumMetrics; ++m) {
    INFO(kMetricDefs[m].name);
    const double x = ra.metrics[m], y = rb.metrics[m];
    CHECK(std::memcmp(&x, &y, sizeof(double)) == 0);
  }
  // Another trial index draws another realisation (same scenario otherwise).
  Scenario other = a;
  other.noise_key.trial = 2;
  CHECK(runner.run(other).metrics[metric_index("rms_pos_err")] != ra.metrics[metric_index("rms_pos_err")]);
}
