#include "plant/bullet_model.h"

#include <Eigen/Eigenvalues>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace uamc {

namespace {

btQuaternion to_bt_quat(const Quat& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }

bool is_diagonal(const Mat3& J) {
  return J(0, 1) == 0.0 && J(0, 2) == 0.0 && J(1, 0) == 0.0 && J(1, 2) == 0.0 && J(2, 0) == 0.0 &&
         J(2, 1) == 0.0;
}

// Link-frame offsets along the link axis (+z of the link frame).
btVector3 along_link(double d) { return btVector3(0.0, 0.0, d); }

}  // namespace

PrincipalFrame principal_frame(const Mat3& J_B) {
  const double scale = J_B.cwiseAbs().maxCoeff();
  if (!J_B.allFinite() || (J_B - J_B.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    std::ostringstream os;
    os << "principal_frame: the UAV inertia must be a finite symmetric matrix, got\n" << J_B;
    throw std::invalid_argument(os.str());
  }
  PrincipalFrame P;
  if (is_diagonal(J_B)) {
    P.R_BP.setIdentity();
    P.J_P = J_B.diagonal();
  } else {
    Eigen::SelfAdjointEigenSolver<Mat3> es(0.5 * (J_B + J_B.transpose()));
    P.R_BP = es.eigenvectors();
    P.J_P = es.eigenvalues();
    if (P.R_BP.determinant() < 0.0) P.R_BP.col(2) *= -1.0;  // a proper rotation
  }
  if (P.J_P.minCoeff() <= 0.0) {
    std::ostringstream os;
    os << "principal_frame: the UAV inertia must be positive definite, principal moments "
       << P.J_P.transpose();
    throw std::invalid_argument(os.str());
  }
  return P;
}

void apply_uamc_overrides(btMultiBody& mb) {
  // Bullet default 0.04: a drag −m v (0.04 + 0.04 |v|) and −I ω (0.04 + 0.04 |ω|) on every body,
  // inside the ABA. The plant models no air drag: 0.
  mb.setLinearDamping(0.0);
  mb.setAngularDamping(0.0);
  // Bullet default 100: every generalized velocity (base ω, v, joint rates) is clamped to ±100
  // in applyDeltaVeeMultiDof. A joint spinning continuously (scenario 2) or a diverging trial
  // must not be silently clamped: effectively no limit.
  mb.setMaxCoordinateVelocity(std::numeric_limits<double>::max());
  // Sleeping (constructor argument canSleep): a world stops integrating a body whose
  // Σ velocity² < 0.05 for 2 s. A hovering UAM is exactly such a body: never sleep.
  mb.setCanSleep(false);
  // Gyroscopic term ω × Iω (Bullet's default is already on; stated so it never changes).
  mb.setUseGyroTerm(true);
  // btMultiBodyDynamicsWorld's RK4 (default off; keep it off): its stages never update the base
  // orientation, so it is first order for a floating base. uamc has its own RK4 (BulletPlant).
  mb.useRK4Integration(false);
  // Velocities are Bullet's "local" joint velocities (default), not the experimental globals.
  mb.useGlobalVelocities(false);
}

std::unique_ptr<btMultiBody> create_uam_multibody(bool arm_present, bool uamc_overrides, bool payload_link) {
  const int n_links = !arm_present ? 0 : payload_link ? kArmLinkCount : kBareArmLinkCount;
  const btVector3 one(1.0, 1.0, 1.0);
  // Floating base (fixedBase = false). canSleep: see apply_uamc_overrides.
  auto mb = std::make_unique<btMultiBody>(n_links, 1.0, one, /*fixedBase=*/false,
                                          /*canSleep=*/!uamc_overrides);
  if (arm_present) {
    const btQuaternion I(0.0, 0.0, 0.0, 1.0);
    const btVector3 y(0.0, 1.0, 0.0), zero(0.0, 0.0, 0.0);
    // Topology only; configure_uam_multibody writes the real values.
    mb->setupRevolute(kLink1, 1.0, one, -1, I, y, zero, zero, /*disableParentCollision=*/true);
    mb->setupRevolute(kLink2, 1.0, one, kLink1, I, y, zero, zero, true);
    mb->setupFixed(kLink3, 1.0, one, kLink2, I, zero, zero);
    if (payload_link) mb->setupFixed(kPayloadLink, 0.0, zero, kLink3, I, zero, zero);
  }
  mb->finalizeMultiDof();
  if (uamc_overrides) apply_uamc_overrides(*mb);
  return mb;
}

void set_payload_link(btMultiBody& mb, const PayloadParams& payload, bool attached) {
  if (mb.getNumLinks() != kArmLinkCount) return;  // no arm, no end effector
  btMultibodyLink& l = mb.getLink(kPayloadLink);
  const double m = attached ? payload.mass : 0.0;
  const double I = m * payload.size * payload.size / 6.0;  // solid cube about its centre
  l.m_mass = m;
  l.m_inertiaLocal = btVector3(I, I, I);
}

void configure_uam_multibody(btMultiBody& mb, const VehicleParams& vehicle,
                             const PrincipalFrame& P, const PayloadParams& payload,
                             bool payload_attached) {
  const int n_links = mb.getNumLinks();
  const bool arm = n_links == kArmLinkCount || n_links == kBareArmLinkCount;
  if (arm != vehicle.arm.present)
    throw std::logic_error("configure_uam_multibody: multibody topology does not match arm.present");
  mb.setBaseMass(vehicle.mass);
  mb.setBaseInertia(to_bt(P.J_P));
  if (!arm) return;

  const auto& L = vehicle.arm.links;
  const btVector3 y(0.0, 1.0, 0.0);
  // Link 1's parent is the base, whose Bullet frame is P. At α = 0 link 1 is aligned with B,
  // so the parent-to-link rotation is R_L1P = R_BP, and the mount offset is R_BPᵀ mount_B.
  const Quat q_BP(P.R_BP);
  const Vec3 mount_P = P.R_BP.transpose() * vehicle.arm.mount_B;

  struct Geometry {
    btQuaternion zero_rot;
    btVector3 parent_com_to_pivot;  // in the parent frame
    btVector3 pivot_to_com;         // in this link's frame
  };
  const Geometry g[3] = {
      {to_bt_quat(q_BP), to_bt(mount_P), along_link(L[0].com_fraction * L[0].length)},
      {btQuaternion(0, 0, 0, 1), along_link((1.0 - L[0].com_fraction) * L[0].length),
       along_link(L[1].com_fraction * L[1].length)},
      {btQuaternion(0, 0, 0, 1), along_link((1.0 - L[1].com_fraction) * L[1].length),
       along_link(L[2].com_fraction * L[2].length)}};
  for (int i = 0; i < 3; ++i) {
    btMultibodyLink& l = mb.getLink(i);
    l.m_mass = L[i].mass;
    l.m_inertiaLocal = to_bt(L[i].inertia);
    l.m_zeroRotParentToThis = g[i].zero_rot;
    l.m_eVector = g[i].parent_com_to_pivot;
    l.m_dVector = g[i].pivot_to_com;
    if (l.m_jointType == btMultibodyLink::eRevolute) {
      // As btMultiBody::setupRevolute: spatial axis (u, u × d).
      l.setAxisTop(0, y);
      l.setAxisBottom(0, y.cross(l.m_dVector));
    }
    l.updateCacheMultiDof();
  }
  if (n_links != kArmLinkCount) return;  // no payload link
  // Payload: pivot at E (the tip of link 3), CoM size/2 further along the link-3 axis.
  btMultibodyLink& pl = mb.getLink(kPayloadLink);
  pl.m_zeroRotParentToThis = btQuaternion(0, 0, 0, 1);
  pl.m_eVector = along_link((1.0 - L[2].com_fraction) * L[2].length);
  pl.m_dVector = along_link(0.5 * payload.size);
  pl.updateCacheMultiDof();
  set_payload_link(mb, payload, payload_attached);
}

std::unique_ptr<btMultiBody> make_uam_multibody(const Scenario& s, bool payload_attached,
                                                bool uamc_overrides) {
  auto mb = create_uam_multibody(s.vehicle.arm.present, uamc_overrides);
  configure_uam_multibody(*mb, s.vehicle, principal_frame(s.vehicle.inertia_B), s.payload,
                          payload_attached);
  return mb;
}

}  // namespace uamc
