// Frame conventions: the principal-frame conversion of the Bullet plant, and the frames of
// thrust, torques and disturbances, checked against the nominal model (4).
#include <catch2/catch.hpp>

#include <cmath>

#include "plant/bullet_plant.h"
#include "plant/nominal_plant.h"
#include "plant_test_util.h"

using namespace uamc;
using namespace uamc::test;

namespace {

Scenario rigid_scenario() {
  Scenario s = base_scenario(false, true);  // products of inertia: P ≠ B
  s.initial.p_W = Vec3(-2.0, 2.0, -1.0);
  s.initial.v_W = Vec3(0.4, -0.3, 0.2);
  s.initial.rpy = Vec3(0.3, -0.25, 1.1);
  s.initial.w_B = Vec3(0.7, -0.5, 0.9);  // off every principal axis
  s.physics.nominal.lump_arm_mass = true;   // no arm: a = 1 / vehicle mass either way
  s.physics.nominal.use_vehicle_inertia = true;
  return s;
}

// Time-varying inputs in every channel: thrust near hover, torques about all three axes,
// a world-frame force and a body-frame torque disturbance.
PlantInput inputs(double t, double m) {
  PlantInput in;
  in.u = m * kGravity * (0.9 + 0.2 * std::sin(2.0 * t));
  in.tau_B = Vec3(0.01 * std::sin(3.0 * t), -0.02 * std::cos(2.0 * t), 0.015);
  in.force_ext_W = Vec3(0.3, -0.2, 0.3);
  in.torque_ext_B = Vec3(0.02, -0.01, 0.01);
  return in;
}

}  // namespace

TEST_CASE("The reported initial state equals the scenario initial state in the project frames",
          "[plant][frames]") {
  for (const bool arm : {false, true}) {
    Scenario s = rigid_scenario();
    s.vehicle.arm.present = arm;
    BulletPlant bullet;
    bullet.reset(s, Vec2(0.3, -0.2), Vec2(0.1, 0.4));
    const PlantState st = bullet.state();
    const Mat3 R = rotation_from_euler_zyx(0.3, -0.25, 1.1);
    REQUIRE((st.p_W - s.initial.p_W).norm() < 1e-15);
    REQUIRE((st.v_W - s.initial.v_W).norm() < 1e-15);
    REQUIRE((st.R_WB - R).norm() < 1e-14);
    REQUIRE((st.w_B - s.initial.w_B).norm() < 1e-14);
    REQUIRE((euler_zyx(st.R_WB) - s.initial.rpy).norm() < 1e-14);
    if (arm) {
      REQUIRE(st.alpha == Vec2(0.3, -0.2));
      REQUIRE(st.alpha_dot == Vec2(0.1, 0.4));
    }
  }
}

TEST_CASE("Without the arm the Bullet plant and the nominal plant follow the same trajectory with products of inertia thrust torques and disturbances",
          "[plant][frames]") {
  const Scenario s = rigid_scenario();
  BulletPlant bullet;
  NominalPlant nominal;
  bullet.reset(s, Vec2::Zero(), Vec2::Zero());
  nominal.reset(s, Vec2::Zero(), Vec2::Zero());
  const double m = s.vehicle.mass;
  REQUIRE(nominal.constants().a == Approx(1.0 / m));
  const double dt = 1e-3, T = 3.0;
  const int n = static_cast<int>(std::lround(T / dt));
  double max_dp = 0, max_dv = 0, max_dR = 0, max_dw = 0;
  for (int k = 0; k < n; ++k) {
    const PlantInput in = inputs(k * dt, m);
    bullet.step(in, dt);
    nominal.step(in, dt);
    const PlantState a = bullet.state(), b = nominal.state();
    max_dp = std::max(max_dp, (a.p_W - b.p_W).norm());
    max_dv = std::max(max_dv, (a.v_W - b.v_W).norm());
    max_dR = std::max(max_dR, (a.R_WB - b.R_WB).norm());
    max_dw = std::max(max_dw, (a.w_B - b.w_B).norm());
  }
  const PlantState a = bullet.state();
  INFO("after " << T << " s: p = " << str(a.p_W) << ", w_B = " << str(a.w_B)
                << "; max differences p " << max_dp << ", v " << max_dv << ", R " << max_dR
                << ", w " << max_dw);
  // The attitude really moves (otherwise frame errors could hide): it rotates by > 1 rad.
  REQUIRE((a.R_WB - rotation_from_euler_zyx(0.3, -0.25, 1.1)).norm() > 1.0);
  // Both are fourth-order discretisations of the same ODE (in different coordinates: ω_W and
  // a quaternion for Bullet, ω_B and a matrix for the nominal plant), so they differ by
  // O(h⁴) ≈ 1e-12 per unit of time and derivative size, plus round-off. A wrong frame
  // (thrust, torque, P vs B) gives O(1e-2) or more within the first second.
  REQUIRE(max_dp < 1e-9);
  REQUIRE(max_dv < 1e-9);
  REQUIRE(max_dR < 1e-9);
  REQUIRE(max_dw < 1e-9);
}

TEST_CASE("Without the arm the semi-implicit Bullet plant converges to the nominal plant at first order",
          "[plant][frames]") {
  const Scenario s0 = rigid_scenario();
  auto error_at = [&](double dt) {
    Scenario s = s0;
    s.physics.integrator = Integrator::kSemiImplicitEuler;
    BulletPlant bullet;
    NominalPlant nominal;
    bullet.reset(s, Vec2::Zero(), Vec2::Zero());
    nominal.reset(s, Vec2::Zero(), Vec2::Zero());
    const int n = static_cast<int>(std::lround(1.0 / dt));
    for (int k = 0; k < n; ++k) {
      PlantInput in = inputs(k * dt, s.vehicle.mass);
      bullet.step(in, dt);
      nominal.step(in, dt);  // RK4: its own error is negligible at these steps
    }
    return (bullet.state().p_W - nominal.state().p_W).norm() +
           (bullet.state().R_WB - nominal.state().R_WB).norm();
  };
  const double e1 = error_at(1e-3), e2 = error_at(5e-4);
  INFO("semi-implicit vs RK4 reference: " << e1 << " (1 ms), " << e2 << " (0.5 ms)");
  REQUIRE(e1 < 1e-2);
  REQUIRE(e1 / e2 > 1.6);
  REQUIRE(e1 / e2 < 2.5);
}
