// Arm joint loop (Fig. 2 of the paper: the arm is controlled separately by a PID).
// τ_j = kp e + kd ė + ki ∫e + kff α̈_d, e = α_d − α, clamped to ±torque_max; the integral
// is frozen while the output saturates (anti-windup).
#pragma once

#include "common/types.h"
#include "model/scenario.h"
#include "reference/reference.h"

namespace uamc {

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

 private:
  JointControlParams p_;
  Vec2 integral_ = Vec2::Zero();
};

}  // namespace uamc
