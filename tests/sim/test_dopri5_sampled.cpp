// The sampled loop (controller.sampled: true) under physics.integrator: dopri5
// (Dopri5HeldSteps, sim/error_controlled_loop.h): the plant stepped by error-controlled steps over each
// held physics step is the RK4 sampled loop's model, sensors included, and its records are
// reproducible bit for bit.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <string>

#include "capture_sink.h"
#include "integrator_fixture.h"
#include "sim/trial.h"

using namespace uamc;
using namespace uamc::testing;

TEST_CASE("sampled dopri5 agrees with the RK4 sampled loop on Fig. 5 (2 s)", "[sim][dopri5][sampled]") {
  // The same model (the zero-order hold, x_c's RK4 step per control period, the joint loop
  // per physics step): only the plant's integration over each held step differs, RK4's
  // against an error-controlled one at rtol 1e-6. 0.1 %, the bound of the coupled loop's
  // test on one grid; the rotors (motor speeds integrated in the held steps) on and off.
  Scenario rotors = paper("fig5_figure8_moving_arm", 2.0);
  rotors.actuators.enabled = true;
  for (const Scenario& base : {paper("fig5_figure8_moving_arm", 2.0), rotors})
    for (const double physics_dt : {0.0005, 0.000125}) {
      INFO(base.name << (base.actuators.enabled ? " with rotors" : "") << ", physics.dt = " << physics_dt);
      TrialRunner runner;
      const TrialResult ref = runner.run(sampled(base, Integrator::kRk4, physics_dt, 0.0005));
      const TrialResult dp = runner.run(sampled(base, Integrator::kDopri5, physics_dt, 0.0005));
      CHECK(agreement(dp, ref) < 1e-3);
      // Every physics step ends a step (the held inputs change there).
      CHECK(dp.stats.accepted >= std::lround(base.run.duration / physics_dt));
    }
}

TEST_CASE("sampled dopri5 with sensors agrees with the RK4 sampled loop (2 s)", "[sim][dopri5][sampled]") {
  // The same noise realisation, bias walk and delay in whole physics steps: the bound of the
  // previous test (measured: at most 4e-6 here, 2e-7 there). The sensors must matter: their
  // effect on the metrics (83 % on the torque effort) is far above it.
  const Scenario base = realistic_sensors();
  for (const double physics_dt : {0.0005, 0.000125}) {
    INFO("physics.dt = " << physics_dt);
    TrialRunner runner;
    const TrialResult ref = runner.run(sampled(base, Integrator::kRk4, physics_dt, 0.0005));
    const TrialResult dp = runner.run(sampled(base, Integrator::kDopri5, physics_dt, 0.0005));
    Scenario exact = sampled(base, Integrator::kDopri5, physics_dt, 0.0005);
    exact.sensors.enabled = false;
    const TrialResult blind = runner.run(exact);
    CHECK(agreement(dp, ref) < 1e-3);
    CHECK(agreement(blind, ref, "sensors off: ") > 1e-2);
  }
}

TEST_CASE("sampled dopri5 updates the controller exactly at k controller.dt", "[sim][dopri5][sampled]") {
  // controller.dt = 4 physics.dt: the commanded thrust (held between updates) changes at the
  // samples t = k controller.dt only, and at each of them.
  Scenario sc = sampled(paper("fig5_figure8_moving_arm", 0.5), Integrator::kDopri5, 0.0005, 0.002);
  sc.run.log_period = 0;
  TrialRunner runner;
  CaptureSink sink;
  const TrialResult res = runner.run(sc, &sink);
  REQUIRE(res.outcome.code == Outcome::kSuccess);
  const int u = sink.column("u_cmd");
  REQUIRE(u >= 0);
  REQUIRE(sink.rows.size() == 1001);  // samples 0..1000
  long updates = 1, off_grid = 0, missed = 0;
  for (std::size_t k = 1; k < sink.rows.size(); ++k) {
    const bool changed = sink.rows[k][u] != sink.rows[k - 1][u];
    const bool on_grid = k % 4 == 0;
    updates += changed;
    off_grid += changed && !on_grid;
    missed += !changed && on_grid;
  }
  CHECK(off_grid == 0);
  CHECK(missed == 0);
  CHECK(updates == 251);  // t = 0, 2 ms, ..., 500 ms
}

TEST_CASE("a sampled dopri5 trial with sensors is reproducible bit for bit", "[sim][dopri5][sampled]") {
  const Scenario sc = sampled(paper("fig5_flight_realistic", 1.0), Integrator::kDopri5, 0.0005, 0.0005);
  TrialRunner a, b;
  CaptureSink sa;
  const TrialResult ra = a.run(sc, &sa);
  b.run(sampled(paper("fig6_pick_place_realistic", 0.5), Integrator::kDopri5, 0.0005, 0.0005));
  const TrialResult rb = b.run(sc);  // after another trial, without a trace
  REQUIRE(ra.outcome.code == Outcome::kSuccess);
  CHECK(same_bits(ra.metrics, rb.metrics));
  CHECK(ra.stats.accepted == rb.stats.accepted);
  CHECK(ra.stats.evaluations == rb.stats.evaluations);
}
