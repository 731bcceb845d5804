#include "plant/bullet_plant.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <LinearMath/btAlignedObjectArray.h>

#include <array>
#include <stdexcept>

#include "common/math.h"
#include "plant/bullet_model.h"
#include "plant/flat_rk4.h"

namespace uamc {

namespace {

using Vec4 = Eigen::Vector4d;

// Generalized state in Bullet's coordinates: base CoM position p_W, base orientation q_WP
// (coefficients x, y, z, w of the unit quaternion rotating P vectors into W), base CoM velocity
// v_W, base angular velocity ω_W (world frame, as Bullet stores it), joint angles and rates.
struct State {
  Vec3 p = Vec3::Zero();
  Vec4 q = Vec4(0, 0, 0, 1);
  Vec3 v = Vec3::Zero();
  Vec3 w = Vec3::Zero();
  Vec2 a = Vec2::Zero();
  Vec2 ad = Vec2::Zero();
};

// Time derivative of State.
struct Deriv {
  Vec3 dp, dv, dw;
  Vec4 dq;
  Vec2 da, dad;
};

Quat as_quat(const Vec4& c) { return Quat(c(3), c(0), c(1), c(2)); }  // Eigen: (w, x, y, z)

// q̇_WP = ½ (0, ω_W) ⊗ q_WP  (Ṙ_WP = S(ω_W) R_WP), valid for any (also unnormalised) q.
Vec4 quat_rate(const Vec4& q, const Vec3& w_W) {
  const Quat wq(0.0, w_W.x(), w_W.y(), w_W.z());
  return 0.5 * (wq * as_quat(q)).coeffs();
}

// The flat layout of State and Deriv (Plant::get_flat): p, q (x, y, z, w), v, ω_W, α, α̇.
namespace flat {
constexpr int kP = 0, kQ = 3, kV = 7, kW = 10, kA = 13, kAd = 15, kSize = 17;
}
static_assert(flat::kSize <= Plant::kMaxFlatStates, "the Bullet state fits the flat vector");

State from_flat(const double* y) {
  State s;
  s.p = Eigen::Map<const Vec3>(y + flat::kP);
  s.q = Eigen::Map<const Vec4>(y + flat::kQ);
  s.v = Eigen::Map<const Vec3>(y + flat::kV);
  s.w = Eigen::Map<const Vec3>(y + flat::kW);
  s.a = Eigen::Map<const Vec2>(y + flat::kA);
  s.ad = Eigen::Map<const Vec2>(y + flat::kAd);
  return s;
}

// auto picks for a closed loop (resolved_integrator, which the trial applies before reset);
// the plant stepped on its own, without a controller, takes RK4.
Integrator own_step(Integrator i) { return i == Integrator::kAuto ? Integrator::kRk4 : i; }

// dopri5 is not a step of this class: its loop (sim/error_controlled_loop.h) steps the flat state.
void check_fixed_step(Integrator i) {
  if (i == Integrator::kDopri5 || i == Integrator::kArk4)
    throw std::logic_error("BulletPlant::step: dopri5 and ark4 are stepped by the trial loop through the flat state");
}

}  // namespace

struct BulletPlant::Impl {
  // One multibody per topology, created on first use and reconfigured by later resets: the
  // arm with the payload link (used while the payload is attached), the arm without it (while
  // detached) and the base alone.
  std::unique_ptr<btMultiBody> mb_arm, mb_bare, mb_solo;
  btMultiBody* mb = nullptr;
  // Scratch space for the ABA, reused across steps (no per-step allocation after the first).
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;

  PrincipalFrame P;
  Mat3 R_PB = Mat3::Identity();
  Vec3 b3_P = Vec3::UnitZ();  // b3 expressed in P
  PayloadParams payload;
  bool arm = false;
  bool attached = false;
  Integrator integrator = Integrator::kRk4;
  double g = kGravity;
  double t = 0.0;
  State y;  // current state; the multibody always holds it between calls

  // Writes a state into the multibody and returns the rotation R_WP of its (normalised)
  // orientation.
  Mat3 load(const State& s) {
    const Quat q = as_quat(s.q).normalized();
    mb->setBasePos(to_bt(s.p));
    mb->setWorldToBaseRot(btQuaternion(-q.x(), -q.y(), -q.z(), q.w()));  // q_PW = conj(q_WP)
    mb->setBaseVel(to_bt(s.v));
    mb->setBaseOmega(to_bt(s.w));
    if (arm) {
      mb->setJointPos(kLink1, s.a(0));
      mb->setJointPos(kLink2, s.a(1));
      mb->setJointVel(kLink1, s.ad(0));
      mb->setJointVel(kLink2, s.ad(1));
    }
    return q.toRotationMatrix();
  }

  // Reads the state back from the multibody (after Bullet's own semi-implicit step).
  void read_back() {
    const btQuaternion& q_PW = mb->getWorldToBaseRot();
    y.p = to_eigen(mb->getBasePos());
    y.q = Vec4(-q_PW.x(), -q_PW.y(), -q_PW.z(), q_PW.w());
    y.v = to_eigen(mb->getBaseVel());
    y.w = to_eigen(mb->getBaseOmega());
    if (arm) {
      y.a = Vec2(mb->getJointPos(kLink1), mb->getJointPos(kLink2));
      y.ad = Vec2(mb->getJointVel(kLink1), mb->getJointVel(kLink2));
    }
  }

  // Clears everything Bullet accumulated and applies this stage's forces (all in W, as
  // Bullet wants them): gravity m g e3 on every body, thrust −u R_WB e3 and the external force
  // at the UAV CoM, body torques R_WB (τ + τ_ext), joint torques.
  void apply_forces(const Mat3& R_WP, const PlantInput& in) {
    mb->clearForcesAndTorques();
    const Vec3 f_W = Vec3(0.0, 0.0, mb->getBaseMass() * g) + in.force_ext_W -
                     in.u * (R_WP * b3_P);  // R_WB e3 = R_WP R_PB e3
    const Vec3 tau_W = R_WP * (R_PB * (in.tau_B + in.torque_ext_B));
    mb->addBaseForce(to_bt(f_W));
    mb->addBaseTorque(to_bt(tau_W));
    if (arm) {
      for (int i = 0; i < mb->getNumLinks(); ++i)  // with or without the payload link
        mb->addLinkForce(i, btVector3(0.0, 0.0, mb->getLinkMass(i) * g));
      mb->addJointTorque(kLink1, in.joint_torque(0));
      mb->addJointTorque(kLink2, in.joint_torque(1));
    }
  }

  // Accelerations at a stage state, without letting Bullet apply them (dt = 0).
  Deriv eval(const State& s, const PlantInput& in) { return eval_loaded(s, load(s), in); }
  // The same for a state already written into the multibody by load().
  Deriv eval_loaded(const State& s, const Mat3& R_WP, const PlantInput& in) {
    apply_forces(R_WP, in);
    mb->computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, scratch_r, scratch_v, scratch_m,
                                                             /*isConstraintPass=*/false,
                                                             /*jointFeedbackInWorldSpace=*/false,
                                                             /*jointFeedbackInJointFrame=*/false);
    const btScalar* acc = &scratch_r[mb->getNumDofs()];  // [ω̇_W, v̇_W, q̈]
    Deriv k;
    k.dp = s.v;
    k.dq = quat_rate(s.q, s.w);
    k.dw = Vec3(acc[0], acc[1], acc[2]);
    k.dv = Vec3(acc[3], acc[4], acc[5]);
    k.da = s.ad;
    k.dad = arm ? Vec2(acc[6], acc[7]) : Vec2::Zero();
    return k;
  }

  // The PlantState (project frames) of a stage state.
  PlantState stage_state(const State& s, double t_stage) const {
    return stage_state(s, t_stage, as_quat(s.q).normalized().toRotationMatrix());
  }
  PlantState stage_state(const State& s, double t_stage, const Mat3& R_WP) const {
    PlantState o;
    o.t = t_stage;
    o.p_W = s.p;
    o.v_W = s.v;
    o.R_WB = R_WP * R_PB;
    o.w_B = o.R_WB.transpose() * s.w;
    o.alpha = s.a;
    o.alpha_dot = s.ad;
    return o;
  }

  void step_semi_implicit(const PlantInput& in, double h) {
    apply_forces(as_quat(y.q).toRotationMatrix(), in);
    // v⁺ = v + h a(q, v)  (Bullet clamps to ±maxCoordinateVelocity, set to "no limit").
    mb->computeAccelerationsArticulatedBodyAlgorithmMultiDof(h, scratch_r, scratch_v, scratch_m,
                                                             false, false, false);
    // q⁺ = q + h v⁺  (base orientation: exponential map of ω_W h).
    mb->stepPositionsMultiDof(h);
    mb->clearForcesAndTorques();
    read_back();
  }

  Mat3 R_WB() const { return as_quat(y.q).toRotationMatrix() * R_PB; }
};

int BulletPlant::flat_size() const { return flat::kSize; }

void BulletPlant::get_flat(double* y) const {
  const State& s = impl_->y;
  Eigen::Map<Vec3>(y + flat::kP) = s.p;
  Eigen::Map<Vec4>(y + flat::kQ) = s.q;
  Eigen::Map<Vec3>(y + flat::kV) = s.v;
  Eigen::Map<Vec3>(y + flat::kW) = s.w;
  Eigen::Map<Vec2>(y + flat::kA) = s.a;
  Eigen::Map<Vec2>(y + flat::kAd) = s.ad;
}

void BulletPlant::set_flat(const double* y, double t) {
  Impl& d = *impl_;
  d.y = from_flat(y);
  d.y.q.normalize();  // as after an RK4 step
  d.t = t;
  d.load(d.y);
  d.mb->clearForcesAndTorques();
}

PlantState BulletPlant::flat_view(const double* y, double t) const { return impl_->stage_state(from_flat(y), t); }

void BulletPlant::flat_derivative(const double* y, const PlantInput& in, double* dy) {
  const State s = from_flat(y);
  const Deriv k = impl_->eval(s, in);  // the ABA at s (the multibody holds s afterwards)
  Eigen::Map<Vec3>(dy + flat::kP) = k.dp;
  Eigen::Map<Vec4>(dy + flat::kQ) = k.dq;
  Eigen::Map<Vec3>(dy + flat::kV) = k.dv;
  Eigen::Map<Vec3>(dy + flat::kW) = k.dw;
  Eigen::Map<Vec2>(dy + flat::kA) = k.da;
  Eigen::Map<Vec2>(dy + flat::kAd) = k.dad;
}

void BulletPlant::flat_joints(const double* y, Vec2& alpha, Vec2& alpha_dot) const {
  alpha = Eigen::Map<const Vec2>(y + flat::kA);
  alpha_dot = Eigen::Map<const Vec2>(y + flat::kAd);
}

BulletPlant::BulletPlant() : impl_(std::make_unique<Impl>()) {
  Scenario s;
  s.vehicle.arm.present = false;
  reset(s, Vec2::Zero(), Vec2::Zero());
}

BulletPlant::~BulletPlant() = default;

void BulletPlant::reset(const Scenario& s, const Vec2& alpha0, const Vec2& alpha_dot0) {
  Impl& d = *impl_;
  d.P = principal_frame(s.vehicle.inertia_B);
  d.R_PB = d.P.R_BP.transpose();
  d.b3_P = d.R_PB * Vec3::UnitZ();
  d.payload = s.payload;
  d.arm = s.vehicle.arm.present;
  d.attached = false;  // a trial starts without the payload
  d.integrator = own_step(s.physics.integrator);
  d.t = 0.0;

  const auto prepare = [&](std::unique_ptr<btMultiBody>& slot, bool arm, bool payload_link) {
    const bool created = !slot;
    if (created) slot = create_uam_multibody(arm, /*uamc_overrides=*/true, payload_link);
    configure_uam_multibody(*slot, s.vehicle, d.P, s.payload, false);
    apply_uamc_overrides(*slot);
    slot->wakeUp();
    slot->clearForcesAndTorques();
    slot->clearConstraintForces();
    if (created)  // size its buffers and the scratch now, not at the first grasp (dt = 0: no state change)
      slot->computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, d.scratch_r, d.scratch_v, d.scratch_m, false,
                                                                 false, false);
    return slot.get();
  };
  if (d.arm) {
    prepare(d.mb_arm, true, true);  // set_payload_attached(true) switches to it
    d.mb = prepare(d.mb_bare, true, false);
  } else {
    d.mb = prepare(d.mb_solo, false, false);
  }

  const InitialState& init = s.initial;
  const Mat3 R_WB = rotation_from_euler_zyx(init.rpy(0), init.rpy(1), init.rpy(2));
  const Quat q_WP = Quat(R_WB * d.P.R_BP).normalized();
  d.y.p = init.p_W;
  d.y.q = q_WP.coeffs();
  d.y.v = init.v_W;
  d.y.w = R_WB * init.w_B;
  d.y.a = d.arm ? alpha0 : Vec2::Zero();
  d.y.ad = d.arm ? alpha_dot0 : Vec2::Zero();
  d.load(d.y);
}

void BulletPlant::step(const PlantInput& in, double dt) {
  Impl& d = *impl_;
  check_fixed_step(d.integrator);
  if (d.integrator == Integrator::kRk4) {
    flat_rk4_step(*this, nullptr, in, nullptr, d.t, dt);  // sets t + dt
    return;
  }
  d.step_semi_implicit(in, dt);
  d.t += dt;
}

void BulletPlant::step_coupled(StageController& c, double* xc, double dt) {
  Impl& d = *impl_;
  check_fixed_step(d.integrator);
  if (d.integrator == Integrator::kRk4) {
    flat_rk4_step(*this, &c, PlantInput{}, xc, d.t, dt);  // sets t + dt
    return;
  }
  std::array<double, StageController::kMaxStates> xdot{};
  const PlantInput in = c.evaluate(0, d.t, d.stage_state(d.y, d.t), xc, xdot.data());
  d.step_semi_implicit(in, dt);
  for (int j = 0; j < c.num_states(); ++j) xc[j] += dt * xdot[j];
  d.t += dt;
}

PlantState BulletPlant::state() const {
  const Impl& d = *impl_;
  PlantState s;
  s.t = d.t;
  s.p_W = d.y.p;
  s.v_W = d.y.v;
  s.R_WB = d.R_WB();
  s.w_B = s.R_WB.transpose() * d.y.w;
  s.alpha = d.y.a;
  s.alpha_dot = d.y.ad;
  return s;
}

void BulletPlant::set_payload_attached(bool attached) {
  Impl& d = *impl_;
  if (!d.arm) return;
  d.attached = attached;
  set_payload_link(*d.mb_arm, d.payload, attached);
  btMultiBody* const next = attached ? d.mb_arm.get() : d.mb_bare.get();
  if (next == d.mb) return;
  // The other multibody takes over the state exactly as this one holds it.
  next->setBasePos(d.mb->getBasePos());
  next->setWorldToBaseRot(d.mb->getWorldToBaseRot());
  next->setBaseVel(d.mb->getBaseVel());
  next->setBaseOmega(d.mb->getBaseOmega());
  for (const int i : {kLink1, kLink2}) {
    next->setJointPos(i, d.mb->getJointPos(i));
    next->setJointVel(i, d.mb->getJointVel(i));
  }
  next->clearForcesAndTorques();
  d.mb = next;
}

bool BulletPlant::payload_attached() const { return impl_->attached; }

void BulletPlant::set_gravity(double g) { impl_->g = g; }

void BulletPlant::set_integrator(Integrator integrator) { impl_->integrator = own_step(integrator); }

Integrator BulletPlant::integrator() const { return impl_->integrator; }

const btMultiBody& BulletPlant::multibody() const { return *impl_->mb; }

Vec3 BulletPlant::end_effector_W() const {
  const Impl& d = *impl_;
  if (!d.arm) return d.y.p;
  // E = the payload's pivot: link-3 CoM + (1 - f3) L3 along the link-3 axis.
  return to_eigen(d.mb->localPosToWorld(kLink3, d.mb_arm->getLink(kPayloadLink).m_eVector));
}

Vec3 BulletPlant::link_com_W(int i) const {
  const Impl& d = *impl_;
  if (!d.arm || i < 0 || i >= kArmLinkCount)
    throw std::out_of_range("BulletPlant::link_com_W: no such arm link");
  if (i == kPayloadLink) {  // a fixed link with no rotation: its CoM is e + d in link 3's frame
    const btMultibodyLink& pl = d.mb_arm->getLink(kPayloadLink);
    return to_eigen(d.mb->localPosToWorld(kLink3, pl.m_eVector + pl.m_dVector));
  }
  return to_eigen(d.mb->localPosToWorld(i, btVector3(0.0, 0.0, 0.0)));
}

PlantInvariants BulletPlant::invariants() const {
  const Impl& d = *impl_;
  const btMultiBody& mb = *d.mb;
  const int n = mb.getNumLinks();
  constexpr int kMaxBodies = kArmLinkCount + 1;

  // Velocities of every body's CoM and its angular velocity, in the body's own frame.
  std::array<btVector3, kMaxBodies> w_loc, v_loc;
  mb.compTreeLinkVelocities(w_loc.data(), v_loc.data());

  // World orientation (world-to-body quaternion) and CoM position of every body.
  std::array<btQuaternion, kMaxBodies> q_body_W;
  std::array<btVector3, kMaxBodies> r_W;
  q_body_W[0] = mb.getWorldToBaseRot();
  r_W[0] = mb.getBasePos();
  for (int i = 0; i < n; ++i) {
    const int parent = mb.getParent(i);
    q_body_W[i + 1] = mb.getParentToLocalRot(i) * q_body_W[parent + 1];
    r_W[i + 1] = r_W[parent + 1] + quatRotate(q_body_W[i + 1].inverse(), mb.getRVector(i));
  }

  PlantInvariants inv;
  Vec3 mr = Vec3::Zero();
  for (int b = 0; b <= n; ++b) {
    const double m = b == 0 ? mb.getBaseMass() : mb.getLinkMass(b - 1);
    const Vec3 I_loc = to_eigen(b == 0 ? mb.getBaseInertia() : mb.getLinkInertia(b - 1));
    const Vec3 w_l = to_eigen(w_loc[b]);
    const Quat q_Wb = Quat(q_body_W[b].w(), -q_body_W[b].x(), -q_body_W[b].y(), -q_body_W[b].z());
    const Mat3 R_Wb = q_Wb.toRotationMatrix();
    const Vec3 r = to_eigen(r_W[b]);
    const Vec3 v = R_Wb * to_eigen(v_loc[b]);
    const Vec3 h_loc = I_loc.cwiseProduct(w_l);  // angular momentum about the body CoM, local
    inv.total_mass += m;
    mr += m * r;
    inv.linear_momentum_W += m * v;
    inv.angular_momentum_W += r.cross(m * v) + R_Wb * h_loc;
    inv.kinetic_energy += 0.5 * m * v.squaredNorm() + 0.5 * w_l.dot(h_loc);
    inv.potential_energy += -m * d.g * r.z();
  }
  inv.com_W = mr / inv.total_mass;
  return inv;
}

}  // namespace uamc
