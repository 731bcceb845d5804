// The arm: joint sign convention, geometry, static balance, hover and the payload.
#include <catch2/catch.hpp>

#include <cmath>

#include "plant/bullet_model.h"
#include "plant/bullet_plant.h"
#include "plant_test_util.h"

using namespace uamc;
using namespace uamc::test;

namespace {

double arm_mass(const Scenario& s, bool payload) {
  double m = 0;
  for (const auto& l : s.vehicle.arm.links) m += l.mass;
  return m + (payload ? s.payload.mass : 0.0);
}

// Runs the plant for T seconds with constant inputs; returns the largest deviation of the
// UAV position, attitude and joint angles from their initial values.
struct Drift {
  double p = 0, R = 0, alpha = 0;
};
Drift run_still(BulletPlant& plant, const PlantInput& in, double dt, double T,
                const Vec2& kp = Vec2::Zero(), const Vec2& kd = Vec2::Zero()) {
  const PlantState s0 = plant.state();
  Drift d;
  const int n = static_cast<int>(std::lround(T / dt));
  for (int k = 0; k < n; ++k) {
    PlantInput u = in;
    const PlantState s = plant.state();
    u.joint_torque += -kp.cwiseProduct(s.alpha - s0.alpha) - kd.cwiseProduct(s.alpha_dot);
    plant.step(u, dt);
    const PlantState s1 = plant.state();
    d.p = std::max(d.p, (s1.p_W - s0.p_W).norm());
    d.R = std::max(d.R, (s1.R_WB - s0.R_WB).norm());
    d.alpha = std::max(d.alpha, (s1.alpha - s0.alpha).norm());
  }
  return d;
}

}  // namespace

TEST_CASE("Positive joint angles swing the end effector and link CoMs toward plus b1 as the hand calculation predicts",
          "[plant][arm][frames]") {
  Scenario s = base_scenario(true, true);  // products of inertia: the arm hangs off frame P
  s.initial.p_W = Vec3(1.0, -2.0, -3.0);
  s.initial.rpy = Vec3(0.2, 0.3, -0.6);
  s.vehicle.arm.mount_B = Vec3(0.02, -0.01, 0.03);
  BulletPlant plant;
  for (const Vec2& alpha : {Vec2(0.0, 0.0), Vec2(0.3, 0.0), Vec2(0.0, 0.4), Vec2(0.7, -1.2),
                           Vec2(-0.5, 2.0)}) {
    plant.reset(s, alpha, Vec2::Zero());
    const PlantState st = plant.state();
    const ArmPoints a = arm_points_B(s, alpha);
    const Vec3 E_B = st.R_WB.transpose() * (plant.end_effector_W() - st.p_W);
    INFO("alpha = " << alpha.transpose() << ": E_B = " << str(E_B) << ", hand " << str(a.E));
    // Geometry is exact up to round-off of a few rotations (lengths ~0.6 m).
    REQUIRE((E_B - a.E).norm() < 1e-14);
    for (int i = 0; i < 3; ++i) {
      const Vec3 c_B = st.R_WB.transpose() * (plant.link_com_W(i) - st.p_W);
      REQUIRE((c_B - a.com[i]).norm() < 1e-14);
    }
  }
  // The sign itself: α1 > 0 moves E toward +b1 relative to the straight-down arm.
  plant.reset(s, Vec2(0.3, 0.0), Vec2::Zero());
  const PlantState st = plant.state();
  const Vec3 E_B = st.R_WB.transpose() * (plant.end_effector_W() - st.p_W);
  REQUIRE(E_B.x() - s.vehicle.arm.mount_B.x() > 0.1);
  // And the system CoM moves toward +b1 too.
  const Vec3 com_B = st.R_WB.transpose() * (plant.invariants().com_W - st.p_W);
  REQUIRE(com_B.x() > 0.0);
}

TEST_CASE("Hover at u equal to total m g with the arm locked at zero by joint PD keeps the UAV still",
          "[plant][arm][hover]") {
  Scenario s = base_scenario(true, true);
  s.initial.p_W = Vec3(0.0, 0.0, -1.0);
  BulletPlant plant;
  plant.reset(s, Vec2::Zero(), Vec2::Zero());
  REQUIRE(plant.invariants().total_mass == Approx(total_mass(s.vehicle)).epsilon(1e-15));
  PlantInput in;
  in.u = total_mass(s.vehicle) * kGravity;
  // Straight-down arm under a thrust through the UAV CoM: every gravity force acts on the b3
  // line through the CoM, so this is an exact equilibrium; the PD only sees round-off.
  const Drift d = run_still(plant, in, 5e-4, 5.0, Vec2(2.0, 2.0), Vec2(0.2, 0.2));
  INFO("drift p " << d.p << " m, R " << d.R << ", alpha " << d.alpha << " rad");
  REQUIRE(d.p < 1e-10);
  REQUIRE(d.R < 1e-10);
  REQUIRE(d.alpha < 1e-10);
}

TEST_CASE("Static balance with the arm extended holds with hand-computed base and joint torques and the system CoM is where the hand calculation puts it",
          "[plant][arm][hover]") {
  for (const bool payload : {false, true}) {
    Scenario s = base_scenario(true, true);
    s.initial.p_W = Vec3(0.5, 0.5, -1.0);
    s.vehicle.arm.mount_B = Vec3(0.02, -0.01, 0.03);
    const Vec2 alpha(0.6, -0.9);
    BulletPlant plant;
    plant.reset(s, alpha, Vec2::Zero());
    plant.set_payload_attached(payload);
    const ArmPoints a = arm_points_B(s, alpha);
    const auto& L = s.vehicle.arm.links;
    const double m[4] = {L[0].mass, L[1].mass, L[2].mass, payload ? s.payload.mass : 0.0};

    // System CoM (level base: B axes = W axes).
    const double M = s.vehicle.mass + arm_mass(s, payload);
    Vec3 com_B = Vec3::Zero();
    for (int i = 0; i < 4; ++i) com_B += m[i] * a.com[i];
    com_B /= M;
    const PlantInvariants inv = plant.invariants();
    REQUIRE(inv.total_mass == Approx(M).epsilon(1e-15));
    REQUIRE((inv.com_W - (s.initial.p_W + com_B)).norm() < 1e-15);
    REQUIRE(com_B.x() > 0.005);  // the extended arm moves the CoM forward by ~1 cm

    // Static torques: the base torque cancels the arm's weight moment about the UAV CoM; each
    // joint torque cancels the weight moment of its outboard links about the joint (a weight
    // forward of the joint pulls α back toward 0, so the holding torque is positive).
    const Vec3 e3 = Vec3::UnitZ();
    const Vec3 j1 = s.vehicle.arm.mount_B, j2 = j1 + L[0].length * link_dir_B(alpha(0));
    PlantInput in;
    in.u = M * kGravity;
    for (int i = 0; i < 4; ++i) in.tau_B -= a.com[i].cross(m[i] * kGravity * e3);
    for (int i = 0; i < 4; ++i) in.joint_torque(0) += m[i] * kGravity * (a.com[i] - j1).x();
    for (int i = 1; i < 4; ++i) in.joint_torque(1) += m[i] * kGravity * (a.com[i] - j2).x();
    INFO("payload " << payload << ": tau_B = " << str(in.tau_B) << ", joint torques "
                    << in.joint_torque.transpose());
    REQUIRE(in.tau_B.y() > 0.0);
    REQUIRE(in.joint_torque(0) > 0.0);
    // Without feedback an exact static balance must hold: 2 s of drift at round-off level.
    // (A 1 % error in any torque gives millimetres within the first second.)
    const Drift d = run_still(plant, in, 5e-4, 2.0);
    INFO("drift p " << d.p << " m, R " << d.R << ", alpha " << d.alpha << " rad");
    REQUIRE(d.p < 1e-9);
    REQUIRE(d.R < 1e-9);
    REQUIRE(d.alpha < 1e-9);
  }
}

TEST_CASE("Attaching the payload adds its mass and moves the system CoM by the hand-computed amount and detaching restores both",
          "[plant][arm][payload]") {
  Scenario s = base_scenario(true, true);
  s.initial.p_W = Vec3(1.0, 2.0, -1.5);
  s.initial.rpy = Vec3(0.1, -0.2, 0.8);
  const Vec2 alpha(0.25 * kPi, 0.25 * kPi);  // Extended (Table 4)
  BulletPlant plant;
  plant.reset(s, alpha, Vec2::Zero());
  const PlantInvariants before = plant.invariants();
  REQUIRE_FALSE(plant.payload_attached());

  plant.set_payload_attached(true);
  REQUIRE(plant.payload_attached());
  const PlantInvariants with = plant.invariants();
  const PlantState st = plant.state();
  const Vec3 payload_W = st.p_W + st.R_WB * arm_points_B(s, alpha).com[3];
  const double mp = s.payload.mass;
  const Vec3 com_expected = (before.total_mass * before.com_W + mp * payload_W) /
                            (before.total_mass + mp);
  REQUIRE(with.total_mass - before.total_mass == Approx(mp).epsilon(1e-14));
  REQUIRE((with.com_W - com_expected).norm() < 1e-14);
  // The payload centre is size/2 beyond E along the link-3 axis.
  const Vec3 E = plant.end_effector_W();
  const Vec3 d3 = st.R_WB * link_dir_B(alpha.sum());
  REQUIRE((payload_W - (E + 0.5 * s.payload.size * d3)).norm() < 1e-14);

  plant.set_payload_attached(false);
  const PlantInvariants after = plant.invariants();
  REQUIRE(after.total_mass == before.total_mass);
  REQUIRE((after.com_W - before.com_W).norm() < 1e-15);
}

TEST_CASE("A zero-mass payload link changes no bit of the ABA's accelerations", "[plant][arm][payload]") {
  // BulletPlant steps the arm without the payload link while the payload is detached; that
  // is the model with a massless payload link only if that fixed leaf adds exact zeros everywhere.
  const Scenario s = base_scenario(true, true);
  const PrincipalFrame P = principal_frame(s.vehicle.inertia_B);
  const auto with = make_uam_multibody(s, /*payload_attached=*/false);
  const auto bare = create_uam_multibody(true, true, /*payload_link=*/false);
  configure_uam_multibody(*bare, s.vehicle, P, s.payload, false);
  REQUIRE(bare->getNumLinks() == kBareArmLinkCount);
  btAlignedObjectArray<btScalar> r[2];
  btAlignedObjectArray<btVector3> v[2];
  btAlignedObjectArray<btMatrix3x3> m[2];
  int differing = 0;
  for (int k = 0; k < 50; ++k) {  // 50 generic states and loads
    const double a = 0.37 * k;
    btMultiBody* mbs[2] = {with.get(), bare.get()};
    for (int j = 0; j < 2; ++j) {
      btMultiBody& mb = *mbs[j];
      mb.clearForcesAndTorques();
      mb.setBasePos(btVector3(std::sin(a), 2 * std::cos(a), -1 - 0.1 * a));
      mb.setWorldToBaseRot(btQuaternion(btVector3(std::cos(a), 1.0, std::sin(2 * a)).normalized(), 0.3 * a));
      mb.setBaseVel(btVector3(0.5 * std::cos(3 * a), -0.2, 0.4 * std::sin(a)));
      mb.setBaseOmega(btVector3(std::sin(5 * a), 0.3 * std::cos(a), -0.7));
      mb.setJointPos(kLink1, 1.1 * std::sin(a));
      mb.setJointPos(kLink2, -0.8 * std::cos(2 * a));
      mb.setJointVel(kLink1, 2.0 * std::cos(a));
      mb.setJointVel(kLink2, -1.5 * std::sin(3 * a));
      mb.addBaseForce(btVector3(0.3, -0.1 * a, 9.81 * mb.getBaseMass() - 20.0));
      mb.addBaseTorque(btVector3(0.01 * a, -0.02, 0.005));
      for (int i = 0; i < mb.getNumLinks(); ++i) mb.addLinkForce(i, btVector3(0.0, 0.0, 9.81 * mb.getLinkMass(i)));
      mb.addJointTorque(kLink1, 0.05 * std::sin(a));
      mb.addJointTorque(kLink2, -0.03);
      mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, r[j], v[j], m[j], false, false, false);
    }
    for (int i = 0; i < 6 + with->getNumDofs(); ++i)
      if (r[0][with->getNumDofs() + i] != r[1][bare->getNumDofs() + i]) ++differing;
  }
  REQUIRE(with->getNumDofs() == bare->getNumDofs());
  REQUIRE(differing == 0);
}

TEST_CASE("Reset reuses the multibody and reproduces a freshly built plant bit for bit",
          "[plant][reset]") {
  Scenario s1 = base_scenario(true, false);
  Scenario s2 = base_scenario(true, true);
  s2.vehicle.mass = 1.9;
  s2.vehicle.arm.links[0].length = 0.25;
  s2.vehicle.arm.links[1].mass = 0.15;
  s2.vehicle.arm.mount_B = Vec3(0.01, 0.0, 0.02);
  s2.initial.w_B = Vec3(0.1, -0.2, 0.3);
  Scenario s_solo = base_scenario(false, true);
  PlantInput in;
  in.u = 19.0;
  in.tau_B = Vec3(0.01, -0.02, 0.005);
  in.joint_torque = Vec2(0.03, -0.02);

  BulletPlant reused;
  reused.reset(s1, Vec2(0.1, 0.2), Vec2::Zero());
  const btMultiBody* arm_multibody = &reused.multibody();
  reused.set_payload_attached(true);
  for (int k = 0; k < 300; ++k) reused.step(in, 1e-3);
  reused.reset(s_solo, Vec2::Zero(), Vec2::Zero());  // switch topology and back
  for (int k = 0; k < 10; ++k) reused.step(in, 1e-3);
  reused.reset(s2, Vec2(-0.3, 0.5), Vec2(1.0, 0.0));
  REQUIRE(&reused.multibody() == arm_multibody);  // reconfigured, not rebuilt
  for (int k = 0; k < 500; ++k) reused.step(in, 1e-3);

  BulletPlant fresh;
  fresh.reset(s2, Vec2(-0.3, 0.5), Vec2(1.0, 0.0));
  for (int k = 0; k < 500; ++k) fresh.step(in, 1e-3);

  const PlantState a = reused.state(), b = fresh.state();
  REQUIRE_FALSE(reused.payload_attached());  // reset detaches
  REQUIRE(a.p_W == b.p_W);
  REQUIRE(a.v_W == b.v_W);
  REQUIRE(a.R_WB == b.R_WB);
  REQUIRE(a.w_B == b.w_B);
  REQUIRE(a.alpha == b.alpha);
  REQUIRE(a.alpha_dot == b.alpha_dot);
}
