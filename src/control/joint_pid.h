// Arm joint loop (Fig. 2 of the paper: the arm is controlled separately by a PID).
// τ_j = kp e + kd ė + ki ∫e + kff α̈_d, e = α_d − α, clamped to ±torque_max; the integral
// is frozen while the output saturates (anti-windup).
#pragma once

#include "common/types.h"
#include "model/scenario.h"
#include "reference/reference.h"

namespace uamc {

/// ∂τ_i/∂α_i, ∂τ_i/∂α̇_i and ∂τ_i/∂(∫e)_i of JointPid::torque (the law is diagonal: joint i's
/// torque depends on joint i alone): (−kp, −kd, ki), zero where the output saturates.
struct JointPidGradient {
  Vec2 d_alpha = Vec2::Zero();
  Vec2 d_alpha_dot = Vec2::Zero();
  Vec2 d_integral = Vec2::Zero();
};

class JointPid {
 public:
  explicit JointPid(const JointControlParams& p) : p_(p) {}
  void reset() { integral_.setZero(); }
  /// Torques for the current joint state; advances the integral by dt.
  Vec2 update(const Vec2& alpha, const Vec2& alpha_dot, const ArmRefSample& ref, double dt);
  /// The same law as a pure function of an explicit integral state; `integral_dot`
  /// receives its derivative (zero while saturated: anti-windup).
  Vec2 torque(const Vec2& alpha, const Vec2& alpha_dot, const ArmRefSample& ref, const Vec2& integral,
              Vec2* integral_dot) const;
  /// The unsaturated law at α = α̇ = ∫e = 0: kp α_d + kd α̇_d + kff α̈_d, so that the law is
  /// reference_torque(ref) + gradient · (α, α̇, ∫e) where it does not saturate.
  Vec2 reference_torque(const ArmRefSample& ref) const;
  /// The gradient of torque() at the same arguments (for the IMEX step, sim/error_controlled_loop.h).
  JointPidGradient gradient(const Vec2& alpha, const Vec2& alpha_dot, const ArmRefSample& ref,
                            const Vec2& integral) const;

 private:
  double raw(int i, const Vec2& alpha, const Vec2& alpha_dot, const ArmRefSample& ref, const Vec2& integral) const;
  JointControlParams p_;
  Vec2 integral_ = Vec2::Zero();
};

}  // namespace uamc
