// Small geometric helpers with the paper's notation.
//
// | paper          | code                 | meaning                                   |
// |----------------|----------------------|-------------------------------------------|
// | S(x)           | skew(x)              | S(x) y = x × y                            |
// | Φ(ω)           | Phi(w)               | Φ(ω) J_v = ω × J ω   (eq. 5)              |
// | Ψ(x)           | Psi(x)               | Ψ(x) J_v = J x       (eq. 27)             |
// | J_v            | inertia_to_Jv(J)     | [Jxx, Jyy, Jzz, Jxy, Jyz, Jzx]            |
// | φ, θ, ψ        | euler_zyx(R)         | 3-2-1 Euler angles: roll, pitch, yaw      |
#pragma once

#include <cmath>
#include <cstdint>

#include "common/types.h"

namespace uamc {

template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> skew(const Eigen::Matrix<Scalar, 3, 1>& x) {
  Eigen::Matrix<Scalar, 3, 3> S;
  S << Scalar(0), -x(2), x(1),  //
      x(2), Scalar(0), -x(0),   //
      -x(1), x(0), Scalar(0);
  return S;
}

/// J_v = [Jxx, Jyy, Jzz, Jxy, Jyz, Jzx] (paper, after eq. 4).
Vec6 inertia_to_Jv(const Mat3& J);
Mat3 Jv_to_inertia(const Vec6& J_v);

/// Ψ(x) with Ψ(x) J_v = J x (eq. 27; checked in ERRATA.md).
Mat36 Psi(const Vec3& x);

/// Φ(ω) = S(ω) Ψ(ω), so that Φ(ω) J_v = ω × (J ω) (eq. 5).
Mat36 Phi(const Vec3& w);

/// 3-2-1 Euler angles (roll φ, pitch θ, yaw ψ) of R_WB = Rz(ψ) Ry(θ) Rx(φ).
Vec3 euler_zyx(const Mat3& R_WB);
Mat3 rotation_from_euler_zyx(double roll, double pitch, double yaw);

/// Wraps an angle to (-π, π].
double wrap_angle(double x);

/// Tilt angle: the angle between b3 and e3 (0 when level), in [0, π].
double tilt_angle(const Mat3& R_WB);

/// std::round (halfway cases away from zero), bit for bit, without the libm call that
/// std::round is on x86-64 without SSE4.1 (the sensors' quantisation rounds at every stage):
/// trunc through a 64-bit integer, exact for |y| < 2^52, where y − trunc(y) is exact too;
/// from 2^52 on every double is an integer.
inline double round_half_away(double y) {
  if (!(std::abs(y) < 0x1p52)) return y;  // an integer already, ±inf or NaN
  const auto trunc = [](double x) { return static_cast<double>(static_cast<std::int64_t>(x)); };  // |x| < 2^52
  const double t = std::copysign(trunc(y), y);  // trunc(y), signed zero kept
  // |y − t| >= 1/2 iff trunc(2 |y − t|) = 1 (2 |y − t| < 2 is exact): no branch on the
  // fraction, which is random for a noisy measurement.
  return t + std::copysign(trunc(2.0 * std::abs(y - t)), y);
}

/// Exponential map of so(3): exp(S(phi)).
Mat3 so3_exp(const Vec3& phi);

/// Nearest rotation matrix (polar decomposition via SVD), used after integration.
Mat3 orthonormalize(const Mat3& R);

/// True when J is symmetric positive definite and its principal moments satisfy the
/// triangle inequalities (a physically realisable rigid body). `why` receives a reason.
bool is_physical_inertia(const Mat3& J, std::string* why = nullptr);

}  // namespace uamc
