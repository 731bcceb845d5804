#include "common/math.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <sstream>
#include <string>

namespace uamc {

Vec6 inertia_to_Jv(const Mat3& J) {
  Vec6 v;
  v << J(0, 0), J(1, 1), J(2, 2), J(0, 1), J(1, 2), J(2, 0);
  return v;
}

Mat3 Jv_to_inertia(const Vec6& v) {
  Mat3 J;
  J << v(0), v(3), v(5),  //
      v(3), v(1), v(4),   //
      v(5), v(4), v(2);
  return J;
}

Mat36 Psi(const Vec3& x) {
  Mat36 P;
  P << x(0), 0, 0, x(1), 0, x(2),  //
      0, x(1), 0, x(0), x(2), 0,   //
      0, 0, x(2), 0, x(1), x(0);
  return P;
}

Mat36 Phi(const Vec3& w) { return skew(w) * Psi(w); }

Vec3 euler_zyx(const Mat3& R) {
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double s = std::clamp(-R(2, 0), -1.0, 1.0);
  const double pitch = std::asin(s);
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Mat3 rotation_from_euler_zyx(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

double wrap_angle(double x) {
  // Already in (−π, π]: std::remainder would return x itself (|x / 2π| ≤ 1/2, the tie at π
  // rounding to the even quotient 0), so skip the call (a law evaluation takes two).
  if (x > -kPi && x <= kPi) return x;
  double y = std::remainder(x, 2.0 * kPi);  // in [-π, π]
  if (y <= -kPi) y += 2.0 * kPi;
  return y;
}

double tilt_angle(const Mat3& R) { return std::acos(std::clamp(R(2, 2), -1.0, 1.0)); }

Mat3 so3_exp(const Vec3& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Mat3::Identity() + skew(phi);
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

Mat3 orthonormalize(const Mat3& R) {
  Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 Q = svd.matrixU() * svd.matrixV().transpose();
  if (Q.determinant() < 0) {
    Mat3 U = svd.matrixU();
    U.col(2) *= -1.0;
    Q = U * svd.matrixV().transpose();
  }
  return Q;
}

bool is_physical_inertia(const Mat3& J, std::string* why) {
  auto fail = [&](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (!J.allFinite()) return fail("has non-finite entries");
  const double scale = J.cwiseAbs().maxCoeff();
  if ((J - J.transpose()).cwiseAbs().maxCoeff() > 1e-12 * std::max(scale, 1.0))
    return fail("is not symmetric");
  Eigen::SelfAdjointEigenSolver<Mat3> es(J);
  const Vec3 m = es.eigenvalues();  // ascending
  if (m(0) <= 0) {
    std::ostringstream os;
    os << "is not positive definite (principal moments " << m(0) << ", " << m(1) << ", " << m(2)
       << ")";
    return fail(os.str());
  }
  // Triangle inequality of principal moments: I1 + I2 >= I3 for every permutation.
  if (m(0) + m(1) < m(2) * (1.0 - 1e-9)) {
    std::ostringstream os;
    os << "violates the triangle inequality of principal moments (" << m(0) << " + " << m(1)
       << " < " << m(2) << "), no rigid body has it";
    return fail(os.str());
  }
  return true;
}

}  // namespace uamc
