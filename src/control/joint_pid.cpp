#include "control/joint_pid.h"

#include <algorithm>

namespace uamc {

Vec2 JointPid::torque(const Vec2& alpha, const Vec2& alpha_dot, const ArmRefSample& ref, const Vec2& integral,
                      Vec2* integral_dot) const {
  Vec2 tau;
  for (int i = 0; i < 2; ++i) {
    const double e = ref.alpha(i) - alpha(i);
    const double ed = ref.alpha_dot(i) - alpha_dot(i);
    const double raw = p_.kp(i) * e + p_.kd(i) * ed + p_.ki(i) * integral(i) + p_.kff(i) * ref.alpha_ddot(i);
    tau(i) = std::clamp(raw, -p_.torque_max, p_.torque_max);
    if (integral_dot) (*integral_dot)(i) = raw == tau(i) ? e : 0.0;  // anti-windup
  }
  return tau;
}

Vec2 JointPid::update(const Vec2& alpha, const Vec2& alpha_dot, const ArmRefSample& ref, double dt) {
  Vec2 rate;
  const Vec2 tau = torque(alpha, alpha_dot, ref, integral_, &rate);
  integral_ += rate * dt;
  return tau;
}

}  // namespace uamc
