#include "control/joint_pid.h"

#include <algorithm>
#include <cmath>

namespace uamc {

double JointPid::raw(int i, const Vec2& alpha, const Vec2& alpha_dot, const ArmRefSample& ref,
                     const Vec2& integral) const {
  const double e = ref.alpha(i) - alpha(i);
  const double ed = ref.alpha_dot(i) - alpha_dot(i);
  return p_.kp(i) * e + p_.kd(i) * ed + p_.ki(i) * integral(i) + p_.kff(i) * ref.alpha_ddot(i);
}

Vec2 JointPid::torque(const Vec2& alpha, const Vec2& alpha_dot, const ArmRefSample& ref, const Vec2& integral,
                      Vec2* integral_dot) const {
  Vec2 tau;
  for (int i = 0; i < 2; ++i) {
    const double r = raw(i, alpha, alpha_dot, ref, integral);
    tau(i) = std::clamp(r, -p_.torque_max, p_.torque_max);
    if (integral_dot) (*integral_dot)(i) = r == tau(i) ? ref.alpha(i) - alpha(i) : 0.0;  // anti-windup
  }
  return tau;
}

Vec2 JointPid::reference_torque(const ArmRefSample& ref) const {
  const Vec2 zero = Vec2::Zero();
  return Vec2(raw(0, zero, zero, ref, zero), raw(1, zero, zero, ref, zero));
}

JointPidGradient JointPid::gradient(const Vec2& alpha, const Vec2& alpha_dot, const ArmRefSample& ref,
                                    const Vec2& integral) const {
  JointPidGradient g;
  for (int i = 0; i < 2; ++i) {
    if (std::abs(raw(i, alpha, alpha_dot, ref, integral)) > p_.torque_max) continue;  // saturated: flat
    g.d_alpha(i) = -p_.kp(i);
    g.d_alpha_dot(i) = -p_.kd(i);
    g.d_integral(i) = p_.ki(i);
  }
  return g;
}

Vec2 JointPid::update(const Vec2& alpha, const Vec2& alpha_dot, const ArmRefSample& ref, double dt) {
  Vec2 rate;
  const Vec2 tau = torque(alpha, alpha_dot, ref, integral_, &rate);
  integral_ += rate * dt;
  return tau;
}

}  // namespace uamc
