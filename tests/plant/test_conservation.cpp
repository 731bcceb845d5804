// Conservation laws and free motion of the Bullet plant.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "plant/bullet_plant.h"
#include "plant_test_util.h"

using namespace uamc;
using namespace uamc::test;

namespace {

// A UAM tumbling in zero gravity: products of inertia in J, a nonzero base velocity and an
// off-axis body rate, the arm bent and moving.
Scenario tumbling_scenario() {
  Scenario s = base_scenario(true, true);
  s.vehicle.arm.mount_B = Vec3(0.02, -0.01, 0.03);  // off the CoM: couples every axis
  s.initial.p_W = Vec3(0.5, -1.0, -2.0);
  s.initial.v_W = Vec3(0.3, -0.2, 0.1);
  s.initial.rpy = Vec3(0.2, -0.1, 0.7);
  s.initial.w_B = Vec3(0.5, -0.8, 1.2);
  return s;
}

// Internal joint torques only (no thrust, no body torque, no disturbance).
PlantInput joint_torques(double t) {
  PlantInput in;
  in.joint_torque = Vec2(0.05 * std::sin(3.0 * t), -0.03 * std::cos(5.0 * t));
  return in;
}

struct EnergyRun {
  double max_drift;   // max |E(t) - E(0)| over the run, J
  double energy;      // E(0), J
};

// Free articulated motion (g = 0, no inputs): the joints swing, the base tumbles.
EnergyRun energy_drift(Integrator integ, double dt, double T) {
  Scenario s = tumbling_scenario();
  s.physics.integrator = integ;
  BulletPlant plant;
  plant.set_gravity(0.0);
  plant.reset(s, Vec2(0.6, -0.9), Vec2(4.0, -6.0));
  const double E0 = plant.invariants().kinetic_energy;
  double drift = 0.0;
  const int n = static_cast<int>(std::lround(T / dt));
  for (int k = 0; k < n; ++k) {
    plant.step(PlantInput{}, dt);
    const PlantInvariants inv = plant.invariants();
    drift = std::max(drift, std::abs(inv.kinetic_energy + inv.potential_energy - E0));
  }
  return {drift, E0};
}

}  // namespace

namespace {

struct MomentumRun {
  double max_dP, max_dL, max_dcom;  // largest deviations over the run
  double P0, L0;                    // |P(0)|, |L(0)|
  double joint_travel;              // Σ |Δα| over the run, rad
};

// Zero gravity, no thrust, no body torque: only the internal joint torques act.
MomentumRun momentum_run(double dt, double T) {
  Scenario s = tumbling_scenario();
  s.physics.integrator = Integrator::kRk4;
  BulletPlant plant;
  plant.set_gravity(0.0);
  plant.reset(s, Vec2(0.4, -0.7), Vec2(1.0, -2.0));
  const PlantInvariants inv0 = plant.invariants();
  MomentumRun r{0, 0, 0, inv0.linear_momentum_W.norm(), inv0.angular_momentum_W.norm(), 0};
  const int n = static_cast<int>(std::lround(T / dt));
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const Vec2 a_before = plant.state().alpha;
    plant.step(joint_torques(t), dt);
    r.joint_travel += (plant.state().alpha - a_before).cwiseAbs().sum();
    const PlantInvariants inv = plant.invariants();
    r.max_dP = std::max(r.max_dP, (inv.linear_momentum_W - inv0.linear_momentum_W).norm());
    r.max_dL = std::max(r.max_dL, (inv.angular_momentum_W - inv0.angular_momentum_W).norm());
    const Vec3 com_uniform = inv0.com_W + inv0.linear_momentum_W / inv0.total_mass * (t + dt);
    r.max_dcom = std::max(r.max_dcom, (inv.com_W - com_uniform).norm());
  }
  return r;
}

}  // namespace

TEST_CASE("Internal joint torques in zero gravity conserve linear and angular momentum and move the CoM uniformly",
          "[plant][conservation]") {
  const double T = 3.0;
  const MomentumRun a = momentum_run(1e-3, T), b = momentum_run(5e-4, T),
                    c = momentum_run(2.5e-4, T);
  INFO("|P0| = " << a.P0 << ", |L0| = " << a.L0 << ", joint travel " << a.joint_travel
                 << " rad; max |dP| " << a.max_dP << ", " << b.max_dP << ", " << c.max_dP
                 << "; max |dL| " << a.max_dL << ", " << b.max_dL << ", " << c.max_dL
                 << "; max CoM deviation " << a.max_dcom << ", " << b.max_dcom << ", "
                 << c.max_dcom << " (h = 1, 0.5, 0.25 ms)");
  // The arm really moves (otherwise the test proves nothing): radians of travel.
  REQUIRE(a.joint_travel > 5.0);
  // P and L are not linear functions of the generalized state, so RK4 conserves them only up
  // to its truncation error, which must then vanish at fourth order (a missing reaction
  // torque or force would leave an O(1) residual instead): halving h divides it by ~16.
  REQUIRE(a.max_dP / b.max_dP > 12.0);
  REQUIRE(a.max_dL / b.max_dL > 12.0);
  REQUIRE(a.max_dcom / b.max_dcom > 12.0);
  // At h = 0.25 ms the residual is within a few hundred ulps of |P|, |L| over 12000 steps.
  REQUIRE(c.max_dP <= 5e-12 * c.P0);
  REQUIRE(c.max_dL <= 5e-12 * c.L0);
  // CoM moves uniformly at P/M: 1e-12 m over 3 s, against 0.6 m travelled.
  REQUIRE(c.max_dcom <= 1e-12);
}

TEST_CASE("Free articulated motion conserves energy and the drift converges at fourth order for RK4 and first order for semi-implicit Euler",
          "[plant][conservation]") {
  const double T = 1.0;
  const EnergyRun rk_h = energy_drift(Integrator::kRk4, 1e-2, T);
  const EnergyRun rk_h2 = energy_drift(Integrator::kRk4, 5e-3, T);
  const EnergyRun se_h = energy_drift(Integrator::kSemiImplicitEuler, 1e-3, T);
  const EnergyRun se_h2 = energy_drift(Integrator::kSemiImplicitEuler, 5e-4, T);
  const double rk_ratio = rk_h.max_drift / rk_h2.max_drift;
  const double se_ratio = se_h.max_drift / se_h2.max_drift;
  INFO("E0 = " << rk_h.energy << " J; RK4 drift " << rk_h.max_drift << " (h = 1e-2), "
               << rk_h2.max_drift << " (h = 5e-3), ratio " << rk_ratio
               << "; semi-implicit drift " << se_h.max_drift << " (h = 1e-3), " << se_h2.max_drift
               << " (h = 5e-4), ratio " << se_ratio);
  // RK4: halving h divides the error by 2⁴ = 16 in the asymptotic range; > 8 leaves room for
  // the pre-asymptotic terms. The drift itself stays small: < 1e-6 of E at h = 5 ms.
  CHECK(rk_ratio > 8.0);
  CHECK(rk_h2.max_drift < 1e-6 * rk_h2.energy);
  // Semi-implicit Euler: first order, ratio 2 (accept 1.5 .. 3).
  CHECK(se_ratio > 1.5);
  CHECK(se_ratio < 3.0);
  // And RK4 at 5 ms beats semi-implicit Euler at 0.5 ms.
  CHECK(rk_h2.max_drift < se_h2.max_drift);
}

TEST_CASE("Free fall from rest follows half g t squared for both integrators", "[plant][gravity]") {
  for (const auto integ : {Integrator::kRk4, Integrator::kSemiImplicitEuler}) {
    Scenario s = base_scenario(true, true);
    s.physics.integrator = integ;
    BulletPlant plant;
    const Vec2 alpha0(0.5, -0.8);
    plant.reset(s, alpha0, Vec2::Zero());
    const double dt = 1e-3, T = 1.0;
    const int n = 1000;
    for (int k = 0; k < n; ++k) plant.step(PlantInput{}, dt);
    const PlantState st = plant.state();
    const double z_exact = 0.5 * kGravity * T * T;
    INFO("integrator " << static_cast<int>(integ) << ": z = " << st.p_W.z()
                       << ", exact = " << z_exact << ", alpha = " << st.alpha.transpose());
    if (integ == Integrator::kRk4) {
      // RK4 integrates a constant acceleration exactly: only round-off (1000 steps).
      REQUIRE(std::abs(st.p_W.z() - z_exact) < 1e-12);
      REQUIRE(std::abs(st.v_W.z() - kGravity * T) < 1e-12);
    } else {
      // Semi-implicit Euler: z_n = ½ g h² n (n + 1) = ½ g T² + ½ g h T exactly.
      REQUIRE(std::abs(st.p_W.z() - (z_exact + 0.5 * kGravity * dt * T)) < 1e-12);
      REQUIRE(std::abs(st.v_W.z() - kGravity * T) < 1e-12);
    }
    // Uniform gravity exerts no internal force: nothing else moves.
    REQUIRE(st.p_W.head<2>().norm() < 1e-13);
    REQUIRE((st.alpha - alpha0).norm() < 1e-12);
    REQUIRE(st.w_B.norm() < 1e-12);
  }
}

TEST_CASE("Velocities beyond 100 m/s and 100 rad/s are kept without clamping or damping",
          "[plant][defaults]") {
  for (const auto integ : {Integrator::kRk4, Integrator::kSemiImplicitEuler}) {
    Scenario s = base_scenario(false, false);  // J = diag(0.03, 0.03, 0.05): symmetric about b3
    s.physics.integrator = integ;
    s.initial.v_W = Vec3(150.0, -120.0, 0.0);
    s.initial.w_B = Vec3(0.0, 0.0, 150.0);
    BulletPlant plant;
    plant.set_gravity(0.0);
    plant.reset(s, Vec2::Zero(), Vec2::Zero());
    for (int k = 0; k < 1000; ++k) plant.step(PlantInput{}, 1e-4);
    const PlantState st = plant.state();
    // Bullet's defaults would clamp to 100 and damp by ~4 %/s · (1 + |v|): here exact up to
    // round-off of a rotation about b3 (1000 steps of 0.015 rad).
    REQUIRE((st.v_W - s.initial.v_W).norm() < 1e-11);
    REQUIRE((st.w_B - s.initial.w_B).norm() < 1e-9);
    REQUIRE((st.p_W - 0.1 * s.initial.v_W).norm() < 1e-10);
  }
}

TEST_CASE("A torque-free spinning body keeps its rate when symmetric and its angular momentum and energy with products of inertia",
          "[plant][conservation]") {
  {
    Scenario s = base_scenario(false, false);
    s.initial.w_B = Vec3(2.0, -1.0, 5.0);  // off-axis: ω precesses about b3 at constant |ω|
    BulletPlant plant;
    plant.set_gravity(0.0);
    plant.reset(s, Vec2::Zero(), Vec2::Zero());
    for (int k = 0; k < 5000; ++k) plant.step(PlantInput{}, 1e-3);
    const PlantState st = plant.state();
    // Axisymmetric body: ω3 and |ω| are constants of the motion (Euler's equations).
    REQUIRE(std::abs(st.w_B.norm() - s.initial.w_B.norm()) < 1e-10);
    REQUIRE(std::abs(st.w_B.z() - 5.0) < 1e-10);
  }
  {
    Scenario s = base_scenario(false, true);
    s.initial.w_B = Vec3(3.0, -2.0, 4.0);
    BulletPlant plant;
    plant.set_gravity(0.0);
    plant.reset(s, Vec2::Zero(), Vec2::Zero());
    const PlantInvariants inv0 = plant.invariants();
    for (int k = 0; k < 5000; ++k) plant.step(PlantInput{}, 1e-3);
    const PlantInvariants inv = plant.invariants();
    const PlantState st = plant.state();
    INFO("L0 = " << str(inv0.angular_momentum_W) << ", L = " << str(inv.angular_momentum_W)
                 << ", E0 = " << inv0.kinetic_energy << ", E = " << inv.kinetic_energy);
    // The body really tumbles: ω_B changed by O(1) rad/s.
    REQUIRE((st.w_B - s.initial.w_B).norm() > 0.5);
    // RK4 at 1 ms for rates of ~5 rad/s: local error ~ (ω h)⁵ ≈ 3e-12, over 5000 steps < 1e-9.
    REQUIRE((inv.angular_momentum_W - inv0.angular_momentum_W).norm() <
            1e-9 * inv0.angular_momentum_W.norm());
    REQUIRE(std::abs(inv.kinetic_energy - inv0.kinetic_energy) < 1e-9 * inv0.kinetic_energy);
  }
}
