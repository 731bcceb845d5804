// The realism models in the closed loop (scenario sections actuators, sensors, wind, aero,
// disturbance steps and sinusoids, curve references): what they must leave unchanged, and
// what they must change.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "config/scenario_yaml.h"
#include "sim/trial.h"

using namespace uamc;

namespace {

Scenario fig5_short(double duration) {
  Scenario sc = load_scenario_file(std::string(UAMC_SOURCE_DIR) + "/campaigns/scenarios/fig5_figure8_moving_arm.yaml");
  sc.run.duration = duration;
  return sc;
}

double metric(const TrialResult& r, const char* name) { return r.metrics[metric_index(name)]; }

}  // namespace

TEST_CASE("ideal rotors (no lag, no fault, wide limits) reproduce the direct (u, tau) loop", "[sim][actuators]") {
  // The mixer's round trip A A^-1 = I holds to rounding, so only rounding separates the runs.
  for (bool sampled : {false, true}) {
    Scenario sc = fig5_short(3.0);
    sc.controller.sampled = sampled;
    sc.vehicle.torque_max = 1e3;
    sc.vehicle.thrust_max = 1e3;
    TrialRunner runner;
    const TrialResult direct = runner.run(sc);
    sc.actuators.enabled = true;
    sc.actuators.motor_time_constant = 0;
    sc.actuators.f_max = 1e3;
    sc.actuators.f_min = -1e3;  // the mixer may ask a rotor for negative thrust in this test
    const TrialResult mixed = runner.run(sc);
    REQUIRE(mixed.outcome.code == Outcome::kSuccess);
    INFO("sampled " << sampled);
    CHECK(metric(mixed, "rms_pos_err") == Approx(metric(direct, "rms_pos_err")).epsilon(1e-8));
    CHECK(metric(mixed, "effort_torque") == Approx(metric(direct, "effort_torque")).epsilon(1e-8));
    CHECK(metric(mixed, "rms_alloc_err_torque") < 1e-12);
    CHECK(metric(mixed, "rotor1_saturation_fraction") == 0.0);
    CHECK(metric(mixed, "max_rotor_cmd") > 0.0);
  }
}

TEST_CASE("tight rotor limits and a rotor fault show up in the saturation and allocation metrics", "[sim][actuators]") {
  Scenario sc = fig5_short(3.0);
  sc.actuators.enabled = true;
  sc.actuators.f_max = 6.0;  // hover needs about 4.7 N per rotor
  sc.actuators.loe.rotor = RotorId::k1;
  sc.actuators.loe.fraction = 0.3;
  sc.actuators.loe.time = 1.0;
  TrialRunner runner;
  const TrialResult r = runner.run(sc);
  double sat = 0;
  for (const char* n : {"rotor1_saturation_fraction", "rotor2_saturation_fraction", "rotor3_saturation_fraction",
                        "rotor4_saturation_fraction"})
    sat = std::max(sat, metric(r, n));
  CHECK(sat > 0.0);
  CHECK(metric(r, "max_rotor_cmd") > 6.0);
  CHECK(metric(r, "rms_alloc_err_torque") > 0.0);
}

TEST_CASE("a vehicle heavier than 1/a_min is flagged as outside the theorem's assumptions", "[sim]") {
  Scenario sc = fig5_short(0.5);
  TrialRunner runner;
  CHECK(metric(runner.run(sc), "a_outside_bounds") == 0.0);  // a = 1/1.9
  sc.vehicle.mass = 3.2;  // a = 1/3.5 < a_min = 0.3
  CHECK(a_outside_bounds(sc));
  CHECK(metric(runner.run(sc), "a_outside_bounds") == 1.0);
}

TEST_CASE("sensors with zero noise, bias and delay give the loop's bits, sampled and coupled", "[sim][sensors]") {
  for (bool sampled : {true, false}) {
    INFO("sampled " << sampled);
    Scenario sc = fig5_short(2.0);
    sc.controller.sampled = sampled;
    // One integrator for both runs: auto would take ark4 without sensors and rk4 with them.
    sc.physics.integrator = Integrator::kRk4;
    TrialRunner runner;
    const TrialResult plain = runner.run(sc);
    sc.sensors.enabled = true;
    const TrialResult sensed = runner.run(sc);
    CHECK(std::memcmp(plain.metrics.values.data(), sensed.metrics.values.data(), sizeof(double) * kNumMetrics) == 0);
  }
}

TEST_CASE("a transport delay and sensor noise degrade tracking, and the same noise key replays the same bits (sampled and coupled)",
          "[sim][sensors]") {
  const bool sampled = GENERATE(true, false);
  INFO("sampled " << sampled);
  Scenario sc = fig5_short(3.0);
  sc.controller.sampled = sampled;
  sc.sensors.enabled = true;
  TrialRunner runner;
  const double clean = metric(runner.run(sc), "rms_pos_err");
  sc.sensors.delay = 0.01;
  sc.sensors.position_sigma = Vec3::Constant(0.02);
  sc.sensors.gyro_sigma = Vec3::Constant(0.005);
  sc.noise_key = {77, 3};
  const TrialResult a = runner.run(sc), b = runner.run(sc);
  CHECK(metric(a, "rms_pos_err") != clean);
  CHECK(std::memcmp(a.metrics.values.data(), b.metrics.values.data(), sizeof(double) * kNumMetrics) == 0);
  sc.noise_key.trial = 4;
  CHECK(metric(runner.run(sc), "rms_pos_err") != metric(a, "rms_pos_err"));
}

TEST_CASE("wind acts only through the rotor drag: without drag it leaves the bits, with drag it changes the flight", "[sim][wind]") {
  Scenario sc = fig5_short(3.0);
  TrialRunner runner;
  const TrialResult plain = runner.run(sc);
  sc.wind.mean_W = Vec3(3, 0, 0);  // no drag: no effect
  CHECK(std::memcmp(plain.metrics.values.data(), runner.run(sc).metrics.values.data(), sizeof(double) * kNumMetrics) == 0);
  sc.aero.drag = Vec3(0.3, 0.3, 0.05);
  sc.wind.dryden.enabled = true;
  sc.wind.dryden.w20 = 5;
  const TrialResult windy = runner.run(sc);
  REQUIRE(windy.outcome.code == Outcome::kSuccess);
  CHECK(metric(windy, "rms_pos_err") != metric(plain, "rms_pos_err"));
}

TEST_CASE("a helix flown by the law converges", "[sim][reference]") {
  Scenario sc;
  sc.physics.plant = PlantKind::kNominal;
  sc.vehicle.arm.present = false;
  sc.reference.kind = kind_id<Helix>;
  sc.reference.get<CurveYawParams>().mode = YawMode::kAlongVelocity;
  sc.initial.p_W = Vec3(0.5, 0.3, 0.0);  // 1.2 m from the helix start
  sc.run.duration = 40;
  sc.controller.a_hat0 = 1.0 / (0.7 * 1.6);
  TrialRunner runner;
  sc.metrics.window_start = 30;
  const TrialResult r = runner.run(sc);
  REQUIRE(r.outcome.code == Outcome::kSuccess);
  INFO("max error over [30, 40] s: " << metric(r, "max_pos_err") << " m, final " << metric(r, "final_pos_err") << " m");
  CHECK(metric(r, "max_pos_err") < 0.05);
  CHECK(metric(r, "max_yaw_err") < 0.05);
}

TEST_CASE("a waypoint path flown by the law converges", "[sim][reference][waypoints]") {
  // The shipped survey (campaigns/scenarios/waypoints_survey.yaml: a CSV of 7 waypoints, yaw
  // from the file) on the nominal model: the error left from the 1 m start offset decays
  // while the path still moves (legs until 36 s), and the yaw follows the file's column.
  Scenario sc = load_scenario_file(std::string(UAMC_SOURCE_DIR) + "/campaigns/scenarios/waypoints_survey.yaml");
  sc.physics.plant = PlantKind::kNominal;
  sc.metrics.window_start = 24;
  sc.metrics.window_end = 36;
  TrialRunner runner;
  const TrialResult r = runner.run(sc);
  REQUIRE(r.outcome.code == Outcome::kSuccess);
  INFO("max error over [24, 36] s: " << metric(r, "max_pos_err") << " m, yaw " << metric(r, "max_yaw_err") << " rad");
  CHECK(metric(r, "max_pos_err") < 0.05);
  CHECK(metric(r, "max_yaw_err") < 0.05);
}
