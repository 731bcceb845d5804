// The nominal plant (model (4)) and the plant factory.
#include <catch2/catch.hpp>

#include <cmath>

#include "plant/bullet_plant.h"
#include "plant/nominal_plant.h"
#include "plant_test_util.h"

using namespace uamc;
using namespace uamc::test;

TEST_CASE("nominal_constants follows NominalModelParams and the payload", "[plant][nominal]") {
  Scenario s = base_scenario(true, true);
  s.disturbance.force_W = Vec3(0.3, 0.3, 0.3);
  s.disturbance.torque_B = Vec3(0.02, -0.01, 0.01);
  const double m_all = s.vehicle.mass + 0.3;  // three 0.1 kg links
  TrueModelConstants c = nominal_constants(s, false);
  REQUIRE(c.a == Approx(1.0 / m_all).epsilon(1e-15));
  REQUIRE(c.J == s.vehicle.inertia_B);
  REQUIRE((c.d_f - s.disturbance.force_W / m_all).norm() < 1e-15);
  REQUIRE(c.d_tau == s.disturbance.torque_B);
  c = nominal_constants(s, true);
  REQUIRE(c.a == Approx(1.0 / (m_all + s.payload.mass)).epsilon(1e-15));
  s.physics.nominal.lump_arm_mass = false;
  s.physics.nominal.use_vehicle_inertia = false;
  s.physics.nominal.inertia_B = Vec3(0.04, 0.04, 0.06).asDiagonal();
  c = nominal_constants(s, false);
  REQUIRE(c.a == Approx(1.0 / s.vehicle.mass).epsilon(1e-15));
  REQUIRE(c.J == s.physics.nominal.inertia_B);
  s.vehicle.arm.present = false;
  s.physics.nominal.lump_arm_mass = true;
  REQUIRE(nominal_constants(s, false).a == Approx(1.0 / s.vehicle.mass).epsilon(1e-15));

  NominalPlant plant;
  s = base_scenario(true, false);
  plant.reset(s, Vec2(0.1, 0.2), Vec2(1.0, 1.0));
  REQUIRE(plant.constants().a == Approx(1.0 / m_all).epsilon(1e-15));
  plant.set_payload_attached(true);
  REQUIRE(plant.constants().a == Approx(1.0 / (m_all + s.payload.mass)).epsilon(1e-15));
  REQUIRE(plant.invariants().total_mass == Approx(m_all + s.payload.mass).epsilon(1e-15));
  plant.set_payload_attached(false);
  REQUIRE(plant.constants().a == Approx(1.0 / m_all).epsilon(1e-15));
  // The arm is frozen: α = α0, α̇ = 0.
  plant.step(PlantInput{}, 1e-3);
  REQUIRE(plant.state().alpha == Vec2(0.1, 0.2));
  REQUIRE(plant.state().alpha_dot == Vec2::Zero());
}

TEST_CASE("Nominal plant hovers at u equal to m g and falls freely at u equal to zero",
          "[plant][nominal]") {
  Scenario s = base_scenario(true, true);
  s.initial.p_W = Vec3(1.0, 2.0, -3.0);
  s.initial.rpy = Vec3(0.0, 0.0, 0.7);  // level, any yaw
  NominalPlant plant;
  plant.reset(s, Vec2::Zero(), Vec2::Zero());
  PlantInput in;
  in.u = kGravity / plant.constants().a;
  for (int k = 0; k < 2000; ++k) plant.step(in, 1e-3);
  REQUIRE((plant.state().p_W - s.initial.p_W).norm() < 1e-12);
  plant.reset(s, Vec2::Zero(), Vec2::Zero());
  for (int k = 0; k < 1000; ++k) plant.step(PlantInput{}, 1e-3);
  // RK4 integrates a constant acceleration exactly.
  REQUIRE(std::abs(plant.state().p_W.z() - (-3.0 + 0.5 * kGravity)) < 1e-12);
}

TEST_CASE("Nominal plant conserves angular momentum and energy of a torque-free body with products of inertia and keeps R orthonormal",
          "[plant][nominal][conservation]") {
  Scenario s = base_scenario(false, true);
  s.initial.w_B = Vec3(3.0, -2.0, 4.0);
  s.initial.v_W = Vec3(0.5, 0.0, -0.2);
  NominalPlant plant;
  plant.set_gravity(0.0);
  plant.reset(s, Vec2::Zero(), Vec2::Zero());
  const PlantInvariants inv0 = plant.invariants();
  for (int k = 0; k < 5000; ++k) plant.step(PlantInput{}, 1e-3);
  const PlantInvariants inv = plant.invariants();
  const Mat3 R = plant.state().R_WB;
  // As for the Bullet plant: RK4 at 1 ms and ~5 rad/s, < 1e-9 relative over 5 s.
  REQUIRE((inv.angular_momentum_W - inv0.angular_momentum_W).norm() <
          1e-9 * inv0.angular_momentum_W.norm());
  REQUIRE(std::abs(inv.kinetic_energy - inv0.kinetic_energy) < 1e-9 * inv0.kinetic_energy);
  REQUIRE((R.transpose() * R - Mat3::Identity()).norm() < 1e-14);
  REQUIRE(R.determinant() == Approx(1.0).epsilon(1e-14));
}

TEST_CASE("make_plant returns the requested plant kind", "[plant]") {
  auto b = make_plant(PlantKind::kBullet);
  auto n = make_plant(PlantKind::kNominal);
  REQUIRE(dynamic_cast<BulletPlant*>(b.get()) != nullptr);
  REQUIRE(dynamic_cast<NominalPlant*>(n.get()) != nullptr);
  // Both plants accept the same scenario and report the same initial state.
  Scenario s = base_scenario(true, true);
  s.initial.rpy = Vec3(0.1, 0.2, 0.3);
  s.initial.w_B = Vec3(0.3, 0.2, 0.1);
  b->reset(s, Vec2::Zero(), Vec2::Zero());
  n->reset(s, Vec2::Zero(), Vec2::Zero());
  REQUIRE((b->state().R_WB - n->state().R_WB).norm() < 1e-14);
  REQUIRE((b->state().w_B - n->state().w_B).norm() < 1e-14);
}
