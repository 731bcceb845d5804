#include "plant/rotors.h"

#include <algorithm>
#include <cmath>

namespace uamc {

namespace {

// Largest k in [0, 1] with lo <= base_i + k d_i <= hi for every rotor, given base inside.
double largest_fitting_scale(const Vec4& base, const Vec4& d, double lo, double hi) {
  double k = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (d(i) > 0) k = std::min(k, (hi - base(i)) / d(i));
    else if (d(i) < 0) k = std::min(k, (lo - base(i)) / d(i));
  }
  return std::max(k, 0.0);
}

}  // namespace

RotorSet::RotorSet(const RotorParams& p) : p_(p) {
  // PX4 numbering (header table): angles of r_i from +b1 toward +b2, and spin s_i.
  static constexpr double kX[4] = {45, 225, 315, 135};
  static constexpr double kPlus[4] = {90, 270, 0, 180};
  const double* deg = p.layout == RotorLayout::kX ? kX : kPlus;
  const double spin[4] = {-1, -1, +1, +1};  // CCW, CCW, CW, CW seen from above
  const double kappa = p.drag_torque_coefficient / p.thrust_coefficient;
  for (int i = 0; i < 4; ++i) {
    const double a = deg[i] * kPi / 180.0;
    r_.col(i) = Vec3(p.arm_length * std::cos(a), p.arm_length * std::sin(a), 0.0);
    s_(i) = p.reverse_spin ? -spin[i] : spin[i];
    // r_i × (−f e3) = f (−y_i, x_i, 0); drag torque −s_i κ f e3.
    A_.col(i) = Eigen::Vector4d(1.0, -r_(1, i), r_(0, i), -s_(i) * kappa);
  }
  A_inv_ = A_.inverse();
}

Allocation RotorSet::allocate(double u, const Vec3& tau_B) const {
  Allocation a;
  const double lo = p_.f_min, hi = p_.f_max;
  a.f_unconstrained = A_inv_ * Eigen::Vector4d(u, tau_B(0), tau_B(1), tau_B(2));
  for (int i = 0; i < 4; ++i) a.saturated[i] = a.f_unconstrained(i) < lo || a.f_unconstrained(i) > hi;
  // 1. collective thrust, clamped to what four rotors can give, then kept.
  const double u_fit = std::clamp(u, 4 * lo, 4 * hi);
  const Vec4 f0 = A_inv_.col(0) * u_fit;
  // 2. roll/pitch, scaled as one vector.
  const Vec4 d_rp = A_inv_.col(1) * tau_B(0) + A_inv_.col(2) * tau_B(1);
  a.roll_pitch_scale = largest_fitting_scale(f0, d_rp, lo, hi);
  const Vec4 f1 = f0 + a.roll_pitch_scale * d_rp;
  // 3. yaw.
  const Vec4 d_y = A_inv_.col(3) * tau_B(2);
  a.yaw_scale = largest_fitting_scale(f1, d_y, lo, hi);
  // The scales make every rotor fit up to rounding; the clamp removes that last ulp.
  a.f = (f1 + a.yaw_scale * d_y).cwiseMax(lo).cwiseMin(hi);
  return a;
}

}  // namespace uamc
