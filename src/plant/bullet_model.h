// The UAM as a Bullet floating-base multibody: construction, configuration and the list of
// Bullet defaults that uamc overrides. Used by BulletPlant; exposed so that tests can build
// the very same multibody with Bullet's defaults, or put it in a btMultiBodyDynamicsWorld.
//
// Frames (see common/types.h): W world NED, B UAV body FRD at the UAV CoM, L1, L2, L3 arm
// links (x along b1, y along the joint axis b2, z along the link, origin at the link CoM),
// E end effector (tip of link 3). Additionally:
//   P  principal frame of the UAV inertia J_B, origin at the UAV CoM, R_BP = [p1 p2 p3]
//      (columns: principal axes expressed in B, det +1), J_B = R_BP diag(J_P) R_BPᵀ.
//      Bullet takes a diagonal base inertia, so Bullet's base frame is P, not B.
//
// Bullet's conventions (read in btMultiBody.{h,cpp}, Bullet 3.24), which the code relies on:
//   - m_baseQuat ("getWorldToBaseRot") rotates world vectors into the base frame: it is
//     q_PW = conj(q_WP); quatRotate(q, v) = q v q⁻¹, the same Hamilton convention as Eigen.
//   - getBasePos / getBaseVel / getBaseOmega / addBaseForce / addBaseTorque / addLinkForce:
//     all in the world frame W; base position = base CoM.
//   - Revolute link: m_cachedRotParentToThis = Rot(axis, -q) * zeroRotParentToThis, i.e. the
//     child is rotated by +q about the axis: with axis +y, positive q takes +z toward +x
//     (the arm swings from +b3 toward +b1 for positive α, as ArmParams requires).
//   - computeAccelerationsArticulatedBodyAlgorithmMultiDof(dt, r, v, m, ...) writes the
//     accelerations to &r[getNumDofs()]: [ω̇_W (3), v̇_W (3, classical CoM acceleration),
//     q̈ (ndof)]; with dt > 0 it also adds dt * acc to the velocities (clamped to
//     ±maxCoordinateVelocity), with dt = 0 it leaves the velocities alone.
//   - Joint torques (addJointTorque) are internal generalized forces: the ABA applies the
//     reaction on the parent link itself (checked by the momentum-conservation tests).
//   - clearForcesAndTorques() zeroes base/link forces and the joint torques.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBody.h>

#include <memory>

#include "common/types.h"
#include "model/scenario.h"

namespace uamc {

/// Principal frame P of a symmetric positive-definite inertia J_B (about the UAV CoM).
struct PrincipalFrame {
  Mat3 R_BP = Mat3::Identity();  // v_B = R_BP v_P
  Vec3 J_P = Vec3::Ones();       // principal moments, kg m²
};

/// Eigen-decomposition of J_B with det(R_BP) = +1. A diagonal J_B gives R_BP = I exactly (no
/// round-off is introduced for the common case). Throws std::invalid_argument if J_B is not
/// symmetric positive definite.
PrincipalFrame principal_frame(const Mat3& J_B);

/// Link indices of the arm multibody.
enum UamLinkIndex : int { kLink1 = 0, kLink2 = 1, kLink3 = 2, kPayloadLink = 3 };
inline constexpr int kArmLinkCount = 4;      // links 1, 2, 3 and the payload (a fixed link)
inline constexpr int kBareArmLinkCount = 3;  // links 1, 2, 3 only: the arm without the payload link

/// Bullet defaults that change the physics, and the values uamc uses instead. Bullet:
/// linear/angular damping 0.04 (a velocity-proportional AND velocity-squared drag applied to
/// every body inside the ABA), maximum coordinate velocity 100 (every generalized velocity,
/// base ω and v included, is clamped to ±100 whenever an acceleration is applied), sleeping
/// (a body whose Σ(velocity²) < 0.05 for 2 s goes to sleep in a world), the gyroscopic term
/// (on by default; off would drop ω × Iω), and btMultiBodyDynamicsWorld's optional RK4 (off by
/// default; first order for a floating base, since its stages never update the base
/// orientation). Not member settings, but also defaults we avoid or that cannot act here:
/// stepPositionsMultiDof limits the base rotation per step to π/4 (|ω| dt > π/4 is clamped;
/// uamc's RK4 does not use stepPositionsMultiDof, and at dt = 0.5 ms the semi-implicit path
/// would need |ω| > 1570 rad/s to hit it); maxAppliedImpulse (1000) limits constraint-solver
/// impulses only, and there are no constraints; btMultibodyLink's m_jointDamping and
/// m_jointFriction are not used by Bullet's dynamics ("todo: implement"), and stay 0.
void apply_uamc_overrides(btMultiBody& mb);

/// Creates the multibody topology: the base alone (arm_present = false) or the base plus
/// kArmLinkCount links (revolute 1, revolute 2, fixed 3, fixed payload), or, with
/// payload_link = false, kBareArmLinkCount links (no payload link). `uamc_overrides` = false
/// keeps Bullet's defaults (and canSleep = true, as in Bullet's examples) for tests. Masses
/// and geometry are placeholders until configure_uam_multibody is called.
std::unique_ptr<btMultiBody> create_uam_multibody(bool arm_present, bool uamc_overrides = true,
                                                  bool payload_link = true);

/// Writes masses, inertias, joint frames and offsets of `vehicle` into an existing multibody
/// of the right topology (no allocation, so a campaign can reuse one multibody for thousands
/// of trials). Joint positions are kept; caches are refreshed. A multibody without the
/// payload link (create_uam_multibody(true, _, false)) ignores `payload` and `payload_attached`.
void configure_uam_multibody(btMultiBody& mb, const VehicleParams& vehicle,
                             const PrincipalFrame& P, const PayloadParams& payload,
                             bool payload_attached);

/// Payload link: mass and inertia of the cube when attached, exactly zero when detached (a
/// massless fixed link contributes nothing to the ABA: no division by a link mass occurs for
/// fixed joints). Its CoM is size/2 beyond E along the link-3 axis.
void set_payload_link(btMultiBody& mb, const PayloadParams& payload, bool attached);

/// Convenience for tests: create + configure in one call.
std::unique_ptr<btMultiBody> make_uam_multibody(const Scenario& s, bool payload_attached = false,
                                                bool uamc_overrides = true);

// Conversions between Eigen and Bullet (double precision: exact).
inline btVector3 to_bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Vec3 to_eigen(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

}  // namespace uamc
