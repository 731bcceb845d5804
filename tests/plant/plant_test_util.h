// Shared scenario builders and helpers for the plant tests.
#pragma once

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>

#include "common/math.h"
#include "model/scenario.h"
#include "plant/plant.h"

namespace uamc::test {

/// A UAV inertia with products of inertia: principal moments (0.03, 0.035, 0.05) about axes
/// tilted from B by a rotation with all three Euler angles nonzero, so that P ≠ B.
inline Mat3 inertia_with_products() {
  const Mat3 R = rotation_from_euler_zyx(0.3, -0.2, 0.5);
  return R * Vec3(0.03, 0.035, 0.05).asDiagonal() * R.transpose();
}

/// The paper's vehicle (Tables 1-2), at the origin, level and at rest, with or without arm;
/// optionally with products of inertia in J.
inline Scenario base_scenario(bool arm, bool products) {
  Scenario s;
  s.vehicle.arm.present = arm;
  if (products) s.vehicle.inertia_B = inertia_with_products();
  s.initial.p_W = Vec3::Zero();
  s.initial.v_W = Vec3::Zero();
  s.initial.rpy = Vec3::Zero();
  s.initial.w_B = Vec3::Zero();
  return s;
}

inline std::string str(const Vec3& v) {
  std::ostringstream os;
  os.precision(17);
  os << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return os.str();
}

/// Direction of a link axis in B for absolute angle θ about +b2 (θ = 0: +b3, θ > 0: toward +b1).
inline Vec3 link_dir_B(double theta) { return Vec3(std::sin(theta), 0.0, std::cos(theta)); }

/// Hand calculation of the arm bodies' CoMs in B: links 1, 2, 3, then the payload centre,
/// and the end effector E.
struct ArmPoints {
  Vec3 com[4];
  Vec3 E;
};
inline ArmPoints arm_points_B(const Scenario& s, const Vec2& alpha) {
  const auto& L = s.vehicle.arm.links;
  const Vec3 d1 = link_dir_B(alpha(0)), d2 = link_dir_B(alpha(0) + alpha(1));
  const Vec3 j1 = s.vehicle.arm.mount_B;
  const Vec3 j2 = j1 + L[0].length * d1;
  const Vec3 j3 = j2 + L[1].length * d2;
  ArmPoints a;
  a.com[0] = j1 + L[0].com_fraction * L[0].length * d1;
  a.com[1] = j2 + L[1].com_fraction * L[1].length * d2;
  a.com[2] = j3 + L[2].com_fraction * L[2].length * d2;
  a.E = j3 + L[2].length * d2;
  a.com[3] = a.E + 0.5 * s.payload.size * d2;
  return a;
}

}  // namespace uamc::test
