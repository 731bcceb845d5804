// Basic types and frame conventions shared by every layer of uamc.
//
// Frames (used everywhere, in names as suffixes, Drake-style monogram notation):
//   W  world, NED: x north, y east, z down; gravity is +g e3.
//   B  UAV body, FRD (forward, right, down), origin at the UAV centre of mass.
//   L1, L2, L3  arm links; E  end effector (tip of link 3).
// Names: p_W = position expressed in W, v_W = velocity in W, R_WB rotates B vectors
// into W (v_W = R_WB v_B), w_B = angular velocity of B relative to W expressed in B.
// Units are SI unless the name says otherwise (`_deg`).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace uamc {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat36 = Eigen::Matrix<double, 3, 6>;
using Quat = Eigen::Quaterniond;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kGravity = 9.81;  // m/s², along +e3 (NED)

}  // namespace uamc
