// Helpers of the integrator tests (test_dopri5.cpp, test_dopri5_sampled.cpp): the shipped
// scenarios with a chosen integrator, and the agreement of two trials' metrics.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "config/scenario_yaml.h"
#include "sim/metrics.h"
#include "sim/outcome.h"
#include "sim/trial.h"

namespace uamc::testing {

inline Scenario paper(const char* name, double duration) {
  Scenario sc = load_scenario_file(std::string(UAMC_SOURCE_DIR) + "/campaigns/scenarios/" + name + ".yaml");
  sc.run.duration = duration;
  return sc;
}

/// Pick and place with the grasp moved into the first 2 s (the payload event inside the
/// start-up transient, where the steps are small and changing).
inline Scenario early_grasp() {
  Scenario sc = paper("fig6_pick_and_place", 2.0);
  sc.reference.get<PickPlaceParams>().t_dip1 = 0.5;
  sc.reference.get<PickPlaceParams>().t_grasp = 1.0;
  return sc;
}

inline Scenario with_dopri5(Scenario sc, double sample_dt, double rtol = 1e-6) {
  sc.physics.integrator = Integrator::kDopri5;
  sc.physics.dt = sc.controller.dt = sample_dt;
  sc.physics.rtol = sc.physics.atol = rtol;
  return sc;
}

inline Scenario with_ark4(Scenario sc, double sample_dt, double rtol = 1e-6) {
  sc = with_dopri5(sc, sample_dt, rtol);
  sc.physics.integrator = Integrator::kArk4;
  return sc;
}

inline Scenario with_rk4(Scenario sc, double dt) {
  sc.physics.integrator = Integrator::kRk4;
  sc.physics.dt = sc.controller.dt = dt;
  return sc;
}

/// The work-precision table's error (bench/work_precision.cpp): the largest relative
/// difference over the metrics, the time fractions by absolute difference. So are metrics at
/// rounding level in both runs (below 1e-9), which are zero in exact arithmetic: with the
/// actuators on and no rotor saturated in thrust, rms_alloc_err_thrust is about 6e-15 N.
inline double largest_metric_error(const TrialMetrics& a, const TrialMetrics& ref, std::string& which) {
  double worst = 0;
  for (int i = 0; i < kNumMetrics; ++i) {
    const std::string n = kMetricDefs[i].name;
    if (n == "sim_time") continue;
    const bool fraction = n == "thrust_limit_fraction" || n == "a_hat_bound_fraction" ||
                          n.find("saturation_fraction") != std::string::npos ||
                          std::max(std::abs(a[i]), std::abs(ref[i])) < 1e-9;
    const double e = fraction ? std::abs(a[i] - ref[i]) : std::abs(a[i] - ref[i]) / std::max(std::abs(ref[i]), 1e-300);
    if (e > worst) worst = e, which = n;
  }
  return worst;
}

inline bool same_bits(const TrialMetrics& a, const TrialMetrics& b) {
  return std::memcmp(a.values.data(), b.values.data(), sizeof(double) * kNumMetrics) == 0;
}

/// largest_metric_error of `r` against `ref`, both required to succeed; the error and its
/// metric, labelled `what`, are reported with the assertions that follow.
inline double agreement(const TrialResult& r, const TrialResult& ref, const char* what = "") {
  REQUIRE(ref.outcome.code == Outcome::kSuccess);
  REQUIRE(r.outcome.code == Outcome::kSuccess);
  std::string which;
  const double e = largest_metric_error(r.metrics, ref.metrics, which);
  UNSCOPED_INFO(what << 100 * e << " % (" << which << ")");
  return e;
}


/// The sampled loop (controller.sampled: true) on the grid (physics_dt, controller_dt).
inline Scenario sampled(Scenario sc, Integrator integrator, double physics_dt, double controller_dt) {
  sc.controller.sampled = true;
  sc.physics.integrator = integrator;
  sc.physics.dt = physics_dt;
  sc.controller.dt = controller_dt;
  sc.physics.rtol = sc.physics.atol = 1e-6;
  return sc;
}

/// The realistic Fig. 5 with its sensors (noise, bias walk, quantisation, 5 ms delay) and a
/// constant gyro bias, its wind and rotor drag, and without the rotor model: with the rotors
/// saturated during the start-up, this loop's metrics over 2 s move by 0.25 % when p(0)
/// moves by 1e-9 m (RK4 against RK4; measured with uamc sim), so they could not tell a model
/// difference from the integrators' rounding. Without the rotors the same perturbation moves
/// them by 2e-5.
inline Scenario realistic_sensors() {
  Scenario sc = paper("fig5_flight_realistic", 2.0);
  sc.actuators.enabled = false;
  sc.sensors.gyro_bias = Vec3(0.01, -0.01, 0.005);
  return sc;
}


}  // namespace uamc::testing
