// Every Bullet default that uamc overrides, shown to matter; and why the plant steps the
// multibody directly instead of through btMultiBodyDynamicsWorld::stepSimulation.
#include <catch2/catch.hpp>

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <cmath>
#include <limits>
#include <memory>

#include "plant/bullet_model.h"
#include "plant/bullet_plant.h"
#include "plant_test_util.h"

using namespace uamc;
using namespace uamc::test;

namespace {

// Bullet's own semi-implicit step of a bare multibody with no forces (what a world does).
struct RawStepper {
  btAlignedObjectArray<btScalar> r;
  btAlignedObjectArray<btVector3> v;
  btAlignedObjectArray<btMatrix3x3> m;
  void step(btMultiBody& mb, double dt) {
    mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(dt, r, v, m, false, false, false);
    mb.stepPositionsMultiDof(dt);
    mb.clearForcesAndTorques();
  }
};

Vec3 angular_momentum_W(const btMultiBody& mb) {
  // Base alone: L = R_WP diag(J_P) R_PW ω_W.
  const btVector3 w_P = quatRotate(mb.getWorldToBaseRot(), mb.getBaseOmega());
  const btVector3 h_P = mb.getBaseInertia() * w_P;
  return to_eigen(quatRotate(mb.getWorldToBaseRot().inverse(), h_P));
}

// A minimal btMultiBodyDynamicsWorld (collision pipeline included, as a world needs it).
struct World {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  explicit World(const Vec3& gravity) { world.setGravity(to_bt(gravity)); }
};

Mat3 R_WP_of(const btMultiBody& mb) {
  const btQuaternion& q = mb.getWorldToBaseRot();  // q_PW
  return Quat(q.w(), -q.x(), -q.y(), -q.z()).toRotationMatrix();
}

}  // namespace

TEST_CASE("Bullet default damping removes momentum while the uamc override keeps it",
          "[plant][defaults]") {
  const Scenario s = base_scenario(false, false);
  auto bullet_default = make_uam_multibody(s, false, /*uamc_overrides=*/false);
  auto ours = make_uam_multibody(s, false, /*uamc_overrides=*/true);
  REQUIRE(bullet_default->getLinearDamping() == Approx(0.04));
  REQUIRE(bullet_default->getAngularDamping() == Approx(0.04));
  REQUIRE(ours->getLinearDamping() == 0.0);
  REQUIRE(ours->getAngularDamping() == 0.0);
  RawStepper stepper;
  for (btMultiBody* mb : {bullet_default.get(), ours.get()}) {
    mb->setBaseVel(btVector3(1.0, 0.0, 0.0));
    mb->setBaseOmega(btVector3(0.0, 0.0, 2.0));
    for (int k = 0; k < 1000; ++k) stepper.step(*mb, 1e-3);
  }
  // Bullet: v̇ = −(0.04 + 0.04 |v|) v, about 8 % of the speed lost in 1 s.
  REQUIRE(bullet_default->getBaseVel().x() < 0.95);
  REQUIRE(bullet_default->getBaseOmega().z() < 1.9);
  // Ours: no force, no change (exact: a free body's v and, about a principal axis, ω).
  REQUIRE(ours->getBaseVel().x() == 1.0);
  REQUIRE(ours->getBaseOmega().z() == 2.0);
}

TEST_CASE("Bullet default maximum coordinate velocity clamps a 150 rad/s joint rate while the uamc override keeps it",
          "[plant][defaults]") {
  const Scenario s = base_scenario(true, false);
  auto bullet_default = make_uam_multibody(s, false, false);
  auto ours = make_uam_multibody(s, false, true);
  REQUIRE(bullet_default->getMaxCoordinateVelocity() == Approx(100.0));
  REQUIRE(ours->getMaxCoordinateVelocity() == std::numeric_limits<double>::max());
  RawStepper stepper;
  for (btMultiBody* mb : {bullet_default.get(), ours.get()}) {
    mb->setJointVel(kLink2, 150.0);
    mb->setBaseVel(btVector3(0.0, 120.0, 0.0));
    stepper.step(*mb, 1e-5);
  }
  // One step of 10 µs: the dynamics change the rates by far less than 1 (rad/s, m/s).
  REQUIRE(bullet_default->getJointVel(kLink2) == Approx(100.0));
  REQUIRE(bullet_default->getBaseVel().y() == Approx(100.0));
  REQUIRE(ours->getJointVel(kLink2) > 149.0);
  REQUIRE(ours->getBaseVel().y() > 119.0);
}

TEST_CASE("Bullet default sleeping freezes a slowly drifting body in a world while the uamc override keeps it moving",
          "[plant][defaults]") {
  const Scenario s = base_scenario(false, false);
  auto run = [&](bool uamc_overrides) {
    World w(Vec3::Zero());
    auto mb = make_uam_multibody(s, false, uamc_overrides);
    // Sleeping acts through the colliders' activation states, so give the base one.
    btSphereShape sphere(0.2);
    btMultiBodyLinkCollider collider(mb.get(), -1);
    collider.setCollisionShape(&sphere);
    collider.setWorldTransform(mb->getBaseWorldTransform());
    w.world.addCollisionObject(&collider, btBroadphaseProxy::DefaultFilter,
                               btBroadphaseProxy::AllFilter);
    mb->setBaseCollider(&collider);
    w.world.addMultiBody(mb.get());
    mb->setBaseVel(btVector3(0.1, 0.0, 0.0));  // Σ v² = 0.01 < Bullet's 0.05 threshold
    for (int k = 0; k < 5 * 60; ++k) w.world.stepSimulation(1.0 / 60.0);
    const double v = mb->getBaseVel().x();
    const bool awake = mb->isAwake();
    w.world.removeMultiBody(mb.get());
    w.world.removeCollisionObject(&collider);
    return std::make_pair(v, awake);
  };
  const auto [v_default, awake_default] = run(false);
  const auto [v_ours, awake_ours] = run(true);
  INFO("after 5 s: Bullet default v = " << v_default << " (awake " << awake_default
                                        << "), uamc v = " << v_ours << " (awake " << awake_ours
                                        << ")");
  REQUIRE_FALSE(awake_default);
  REQUIRE(v_default == 0.0);  // the world cleared the velocity of the sleeping body
  REQUIRE(awake_ours);
  REQUIRE(v_ours == Approx(0.1).epsilon(1e-12));
  // The plant's own multibody cannot sleep either.
  BulletPlant plant;
  plant.reset(s, Vec2::Zero(), Vec2::Zero());
  REQUIRE_FALSE(plant.multibody().getCanSleep());
}

TEST_CASE("Dropping the gyroscopic term breaks angular momentum conservation and the uamc override keeps it on",
          "[plant][defaults]") {
  const Scenario s = base_scenario(false, true);  // distinct principal moments
  auto gyro_off = make_uam_multibody(s, false, true);
  gyro_off->setUseGyroTerm(false);
  auto ours = make_uam_multibody(s, false, true);
  REQUIRE(ours->getUseGyroTerm());
  RawStepper stepper;
  Vec3 L0[2], L1[2];
  int i = 0;
  for (btMultiBody* mb : {gyro_off.get(), ours.get()}) {
    mb->setBaseOmega(btVector3(3.0, -2.0, 4.0));
    L0[i] = angular_momentum_W(*mb);
    for (int k = 0; k < 10000; ++k) stepper.step(*mb, 1e-4);
    L1[i] = angular_momentum_W(*mb);
    ++i;
  }
  const double drift_off = (L1[0] - L0[0]).norm() / L0[0].norm();
  const double drift_on = (L1[1] - L0[1]).norm() / L0[1].norm();
  INFO("relative angular-momentum drift over 1 s: gyro off " << drift_off << ", on " << drift_on);
  // Without ω × Iω the body-frame rate stays constant and L_W = R J ω_B rotates: O(1) error.
  REQUIRE(drift_off > 0.1);
  // With it, only semi-implicit Euler's O(h) error remains (h = 0.1 ms).
  REQUIRE(drift_on < 1e-3);
}

TEST_CASE("The Bullet built-in RK4 option converges only at first order for a floating base while uamc RK4 converges at fourth order",
          "[plant][defaults]") {
  Scenario s = base_scenario(false, false);
  s.vehicle.inertia_B = Vec3(0.03, 0.035, 0.05).asDiagonal();  // P = B, distinct moments
  s.initial.w_B = Vec3(3.0, -2.0, 4.0);
  const double T = 1.0;
  // Reference: uamc RK4 at 0.1 ms (its error, ~1e-13, is negligible here).
  BulletPlant ref;
  ref.set_gravity(0.0);
  ref.reset(s, Vec2::Zero(), Vec2::Zero());
  for (int k = 0; k < 10000; ++k) ref.step(PlantInput{}, 1e-4);
  const Mat3 R_ref = ref.state().R_WB;

  auto bullet_rk4_error = [&](double dt) {
    World w(Vec3::Zero());
    auto mb = make_uam_multibody(s, false, true);
    mb->useRK4Integration(true);
    mb->setBaseOmega(to_bt(s.initial.w_B));  // R = I: ω_W = ω_B
    w.world.addMultiBody(mb.get());
    const int n = static_cast<int>(std::lround(T / dt));
    for (int k = 0; k < n; ++k) w.world.stepSimulation(dt, 0);  // maxSubSteps 0: exactly dt
    const double e = (R_WP_of(*mb) - R_ref).norm();
    w.world.removeMultiBody(mb.get());
    return e;
  };
  auto uamc_rk4_error = [&](double dt) {
    BulletPlant p;
    p.set_gravity(0.0);
    p.reset(s, Vec2::Zero(), Vec2::Zero());
    const int n = static_cast<int>(std::lround(T / dt));
    for (int k = 0; k < n; ++k) p.step(PlantInput{}, dt);
    return (p.state().R_WB - R_ref).norm();
  };
  const double b1 = bullet_rk4_error(1e-2), b2 = bullet_rk4_error(5e-3);
  const double u1 = uamc_rk4_error(1e-2), u2 = uamc_rk4_error(5e-3);
  INFO("attitude error after 1 s: Bullet RK4 " << b1 << " (10 ms), " << b2 << " (5 ms), ratio "
                                               << b1 / b2 << "; uamc RK4 " << u1 << ", " << u2
                                               << ", ratio " << u1 / u2);
  REQUIRE(b1 / b2 < 3.0);  // first order: ratio 2
  REQUIRE(u1 / u2 > 12.0);  // fourth order: ratio 16
  REQUIRE(u2 < 1e-3 * b2);
}

TEST_CASE("World stepSimulation with its default fixed substep does not advance by a small requested dt",
          "[plant][defaults]") {
  const Scenario s = base_scenario(false, false);
  World w(Vec3::Zero());
  auto mb = make_uam_multibody(s, false, true);
  mb->setBaseVel(btVector3(1.0, 0.0, 0.0));
  w.world.addMultiBody(mb.get());
  // Ten calls of 1 ms: 10 ms requested, less than the default fixed substep of 1/60 s, and
  // maxSubSteps = 1: nothing is integrated (Bullet only accumulates time to interpolate).
  for (int k = 0; k < 10; ++k) w.world.stepSimulation(1e-3);
  REQUIRE(mb->getBasePos().x() == 0.0);
  // Seven more: 17 ms > 1/60 s, now one whole substep of 1/60 s is taken at once.
  for (int k = 0; k < 7; ++k) w.world.stepSimulation(1e-3);
  REQUIRE(mb->getBasePos().x() == Approx(1.0 / 60.0).epsilon(1e-12));
  w.world.removeMultiBody(mb.get());
}

TEST_CASE("World stepSimulation with maxSubSteps 0 agrees with the direct semi-implicit path",
          "[plant][defaults]") {
  Scenario s = base_scenario(true, false);  // P = B, so R_WB = R_WP below
  s.initial.rpy = Vec3(0.1, -0.2, 0.3);
  s.initial.w_B = Vec3(0.2, 0.1, -0.3);
  s.physics.integrator = Integrator::kSemiImplicitEuler;
  BulletPlant plant;
  plant.reset(s, Vec2(0.3, -0.4), Vec2(0.5, 0.0));

  World w(Vec3(0.0, 0.0, kGravity));  // the world adds m g to every body itself
  auto mb = make_uam_multibody(s, false, true);
  const btMultiBody& src = plant.multibody();
  mb->setBasePos(src.getBasePos());
  mb->setWorldToBaseRot(src.getWorldToBaseRot());
  mb->setBaseVel(src.getBaseVel());
  mb->setBaseOmega(src.getBaseOmega());
  for (int i : {kLink1, kLink2}) {
    mb->setJointPos(i, src.getJointPos(i));
    mb->setJointVel(i, src.getJointVel(i));
  }
  w.world.addMultiBody(mb.get());

  const double dt = 1e-3;
  double max_dp = 0, max_da = 0;
  for (int k = 0; k < 1000; ++k) {
    PlantInput in;
    in.u = 18.0;
    in.joint_torque = Vec2(0.02 * std::sin(4.0 * k * dt), -0.01);
    // World path: the same forces, added by hand (gravity is the world's).
    mb->addBaseForce(to_bt(-in.u * (R_WP_of(*mb) * Vec3::UnitZ())));
    mb->addJointTorque(kLink1, in.joint_torque(0));
    mb->addJointTorque(kLink2, in.joint_torque(1));
    w.world.stepSimulation(dt, 0);
    plant.step(in, dt);
    const PlantState st = plant.state();
    max_dp = std::max(max_dp, (st.p_W - to_eigen(mb->getBasePos())).norm());
    max_da = std::max(max_da, std::abs(st.alpha(0) - mb->getJointPos(kLink1)) +
                                  std::abs(st.alpha(1) - mb->getJointPos(kLink2)));
  }
  INFO("max difference over 1 s: position " << max_dp << " m, joints " << max_da << " rad");
  // The same arithmetic in a different order at most: round-off only.
  REQUIRE(max_dp < 1e-12);
  REQUIRE(max_da < 1e-12);
  w.world.removeMultiBody(mb.get());
}
