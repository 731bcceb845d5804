// Trial runner properties: failures are recorded outcomes with reasons; the two
// discretisations agree; logging does not change the dynamics.
#include <catch2/catch.hpp>
#include <cstring>

#include "capture_sink.h"
#include "config/scenario_yaml.h"
#include "sim/trial.h"

using namespace uamc;
using namespace uamc::testing;

namespace {
Scenario nominal_short() {
  Scenario sc = load_scenario_file(std::string(UAMC_SOURCE_DIR) + "/campaigns/scenarios/nominal_figure8.yaml");
  sc.run.duration = 5;
  return sc;
}
}  // namespace

TEST_CASE("logging does not change a trial's metrics", "[sim]") {
  const Scenario sc = nominal_short();
  TrialRunner runner;
  const TrialResult a = runner.run(sc);
  CaptureSink sink;
  const TrialResult b = runner.run(sc, &sink);
  CHECK(std::memcmp(a.metrics.values.data(), b.metrics.values.data(), sizeof(double) * kNumMetrics) == 0);
  CHECK(sink.rows.size() == 501);  // 5 s at the 10 ms log period, both ends included
}

TEST_CASE("the coupled closed loop on the nominal plant matches the continuous law", "[sim]") {
  // With the law evaluated at every RK4 stage the simulation is the continuous closed loop:
  // ERRATA.md's independent implementation measured |p - p_d| = 0.39 m at 5 s.
  const Scenario sc = nominal_short();
  CaptureSink sink;
  TrialRunner runner;
  REQUIRE(runner.run(sc, &sink).outcome.code == Outcome::kSuccess);
  CHECK(sink.at("pos_err", 5.0) == Approx(0.39).epsilon(0.03));
}

TEST_CASE("a sampled-data controller converges to the continuous loop as its period shrinks", "[sim]") {
  Scenario sc = nominal_short();
  TrialRunner runner;
  // The continuous loop integrated well below the smallest period's error: RK4 at dt / 16.
  Scenario fine = sc;
  fine.physics.integrator = Integrator::kRk4;
  fine.physics.substeps = 16;
  const double cont = runner.run(fine).metrics[metric_index("final_pos_err")];
  sc.controller.sampled = true;
  double err[3];
  const double dts[3] = {0.001, 0.00025, 0.0000625};
  for (int i = 0; i < 3; ++i) {
    sc.physics.dt = sc.controller.dt = dts[i];
    err[i] = std::abs(runner.run(sc).metrics[metric_index("final_pos_err")] - cont);
  }
  INFO("|sampled - continuous| of the 5-s error at 1, 0.25, 0.0625 ms: " << err[0] << ", " << err[1] << ", " << err[2]);
  // Not monotone below 1 ms: measured +6.4e-4 m at 1 ms, +1.0e-5 at 0.25 ms, -9.2e-5 at
  // 0.0625 ms (the sign changes between the last two). The sampled law's x_c takes one RK4
  // step per period, and inside the projection's boundary layer â relaxes at |dâ/dt| / layer,
  // 5000 1/s and more, beyond RK4's stability bound at every period here; the clamp keeps it
  // bounded, and what is left of the period's error no longer shrinks with the period alone.
  CHECK(err[1] < err[0]);
  CHECK(err[2] < 0.25 * err[0]);
  CHECK(err[2] < 0.01 * cont);
}

TEST_CASE("a diverging trial is recorded with its failure reason and time", "[sim]") {
  Scenario sc = nominal_short();
  sc.controller.project_a_hat = false;  // ERRATA.md: â crosses zero within milliseconds
  TrialRunner runner;
  const TrialResult r = runner.run(sc);
  CHECK(r.outcome.code != Outcome::kSuccess);
  CHECK(r.outcome.time < 1.0);
  CHECK_FALSE(r.outcome.reason.empty());
  for (double m : r.metrics.values) CHECK_FALSE(std::isinf(m));
}

TEST_CASE("tilt and position-error limits end a trial with their reason", "[sim]") {
  Scenario sc = nominal_short();
  sc.metrics.max_position_error = 1.0;  // the start is 2.8 m from the reference
  TrialRunner runner;
  const TrialResult r = runner.run(sc);
  CHECK(r.outcome.code == Outcome::kPositionErrorLimit);
  CHECK(r.outcome.reason.find("position error") != std::string::npos);
  CHECK(r.outcome.time == 0.0);
}

TEST_CASE("the non-adaptive baseline is configuration and keeps its estimates constant", "[sim]") {
  Scenario sc = nominal_short();
  sc.controller.lambda = 0;
  sc.controller.k_df = 0;
  sc.controller.k_dtau = 0;
  sc.controller.gamma.setZero();
  sc.controller.omega_d_dot = OmegaDotMode::kCertaintyEquivalence;
  CaptureSink sink;
  TrialRunner runner;
  runner.run(sc, &sink);
  CHECK(sink.at("a_hat", 4.0) == sc.controller.a_hat0);
  CHECK(sink.at("d_f_hat", 4.0, 0) == 0.0);
  CHECK(sink.at("J_v_hat", 4.0, 0) == sc.controller.J_v_hat0(0));
}
