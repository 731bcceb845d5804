// Section `reference.yaw`: the yaw of the curve kinds (helix, circle, lissajous, waypoints).
// Constant ψ_d = value; along the horizontal velocity ψ_d = atan2(v_y, v_x) + value, with
// ψ̇_d = (v_x a_y − v_y a_x)/D and ψ̈_d = (Ṅ D − N Ḋ)/D², N = v_x a_y − v_y a_x,
// D = v_x² + v_y², Ṅ = v_x j_y − v_y j_x, Ḋ = 2 (v_x a_x + v_y a_y) (D floored at
// 1e-12 m²/s² where the vehicle has no horizontal velocity); from_file: the waypoints' yaw
// column (waypoints only).
#pragma once

#include <algorithm>
#include <cmath>

#include "reference/kind.h"

namespace uamc {

enum class YawMode { kConstant, kAlongVelocity, kFromFile };

struct CurveYawParams {
  static constexpr const char* key = "yaw";
  YawMode mode = YawMode::kConstant;
  double value = 0.0;  // rad: ψ_d (constant) or the offset (along_velocity)

  template <class Rows>
  static void rows(Rows& r) {
    using namespace param_check;
    r.add("mode", &CurveYawParams::mode, finite, "",
          "yaw of helix, circle, lissajous and waypoints: constant ψ_d = value, along_velocity ψ_d = "
          "atan2(v_y, v_x) + value, or from_file (waypoints with a yaw column)",
          {"constant", "along_velocity", "from_file"});
    r.add("value", &CurveYawParams::value, finite, "rad", "the constant yaw, or the offset from the velocity direction");
  }
};

/// Sets r.psi, psi_dot, psi_ddot from r's v, a, j for the constant and along_velocity modes.
inline void apply_curve_yaw(const CurveYawParams& y, RefSample& r) {
  if (y.mode == YawMode::kConstant) {
    r.psi = y.value;
    r.psi_dot = r.psi_ddot = 0.0;
    return;
  }
  const double vx = r.v.x(), vy = r.v.y(), ax = r.a.x(), ay = r.a.y(), jx = r.j.x(), jy = r.j.y();
  const double D = std::max(vx * vx + vy * vy, 1e-12);
  const double N = vx * ay - vy * ax;
  const double N_dot = vx * jy - vy * jx;
  const double D_dot = 2 * (vx * ax + vy * ay);
  r.psi = std::atan2(vy, vx) + y.value;
  r.psi_dot = N / D;
  r.psi_ddot = (N_dot * D - N * D_dot) / (D * D);
}

/// The check of the kinds that have no yaw column.
inline std::optional<KindProblem> no_yaw_from_file(const CurveYawParams& y, const char* kind) {
  if (y.mode != YawMode::kFromFile) return std::nullopt;
  return KindProblem{"yaw.mode", std::string("expected reference.yaw.mode constant or along_velocity with reference.kind ") + kind +
                                     " (from_file reads the yaw column of reference.kind waypoints)"};
}

}  // namespace uamc
