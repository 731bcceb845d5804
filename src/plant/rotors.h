// Rotors, mixer, per-rotor saturation and motor lag of a quadrotor (scenario section
// `actuators`, model/scenario.h RotorParams). Off by default: then the body-frame command
// (u, τ) is applied as clamped by vehicle.thrust_* and vehicle.torque_max.
//
// Geometry (frame B = FRD, rotor i at r_i = (x_i, y_i, 0), spin s_i = +1 when the rotor's
// angular velocity points along +b3, i.e. clockwise seen from above). PX4's numbering and
// spin directions (PX4 airframe reference, "Quadrotor x" and "Quadrotor +"):
// | layout | rotor 1          | rotor 2          | rotor 3          | rotor 4          |
// |--------|------------------|------------------|------------------|------------------|
// | x      | front-right, CCW | rear-left, CCW   | front-left, CW   | rear-right, CW   |
// | plus   | right, CCW       | left, CCW        | front, CW        | rear, CW         |
// `reverse_spin` swaps CW and CCW on every rotor.
//
// Rotor model (rotors_simulator / PX4 SITL multicopter motor model): rotor speed ϖ_i (rad/s),
// thrust f_i = k_f ϖ_i² along −b3, drag torque q_i = k_q ϖ_i² = κ f_i (κ = k_q / k_f, m)
// opposing the rotor's spin, so the body receives −s_i κ f_i about b3. The wrench is
//     [u, τ_x, τ_y, τ_z]ᵀ = A f,   A = [1 … 1; −y_i …; x_i …; −s_i κ …]   (r_i × (−f_i e3)).
// A is invertible for both layouts; the mixer is f = A⁻¹ [u, τ]ᵀ.
//
// Saturation priority (per-rotor limits [f_min, f_max]); in order, each step keeping what
// the previous ones fixed:
//   1. collective thrust: u is clamped to [4 f_min, 4 f_max] and then kept exactly;
//   2. roll and pitch: (τ_x, τ_y) is scaled by the largest factor in [0, 1] that keeps every
//      rotor inside its limits (the direction of the roll/pitch torque is kept);
//   3. yaw: τ_z is scaled by the largest factor in [0, 1] that fits with 1 and 2.
// So yaw is given up first, as in PX4's control allocator
// (src/modules/control_allocator/ControlAllocation/ControlAllocationSequentialDesaturation.cpp:
// roll/pitch are mixed and desaturated first, yaw is added last and reduced to fit).
// Departure: PX4 (MC_AIRMODE = 0, MC_REDUCE_THRUST = 1) also lowers the collective thrust to
// make room for roll/pitch and yaw; here the collective thrust keeps the highest priority,
// which is what the paper's position loop assumes of u.
//
// Motor lag: ϖ̇_i = (ϖ_c,i − ϖ_i) / τ_m, ϖ_c,i = √(f_c,i / k_f), with |ϖ̇_i| limited to
// `rate_limit` when it is > 0 (τ_m = 0: no lag, ϖ = ϖ_c). Loss of effectiveness: from
// `loe.time` on, rotor `loe.rotor` delivers (1 − loe.fraction) of its thrust and drag torque.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Core>

#include "common/types.h"
#include "model/scenario.h"

namespace uamc {

using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;

/// What the mixer did with one command.
struct Allocation {
  Vec4 f = Vec4::Zero();               // rotor thrust commands inside [f_min, f_max], N
  Vec4 f_unconstrained = Vec4::Zero(); // A⁻¹ [u, τ]: the demand before saturation, N
  std::array<bool, 4> saturated{};     // f_unconstrained,i outside [f_min, f_max]
  double roll_pitch_scale = 1.0;       // factor of step 2
  double yaw_scale = 1.0;              // factor of step 3
};

/// The thrust and torque a set of rotor thrusts produces, frame B.
struct Wrench {
  double u = 0.0;             // collective thrust along −b3, N
  Vec3 tau_B = Vec3::Zero();  // N m
};

/// Immutable rotor geometry and mixer built from RotorParams.
class RotorSet {
 public:
  explicit RotorSet(const RotorParams& p);
  const RotorParams& params() const { return p_; }
  /// r_i in B (columns) and spin s_i (±1).
  const Eigen::Matrix<double, 3, 4>& positions_B() const { return r_; }
  const Vec4& spins() const { return s_; }
  /// A with [u, τ]ᵀ = A f.
  const Mat4& effectiveness() const { return A_; }
  const Mat4& mixer() const { return A_inv_; }
  Wrench wrench(const Vec4& f) const {
    const Vec4 w = A_ * f;
    return {w(0), w.tail<3>()};
  }
  /// The mixer with the saturation priority above.
  Allocation allocate(double u, const Vec3& tau_B) const;

 private:
  RotorParams p_;
  Eigen::Matrix<double, 3, 4> r_;
  Vec4 s_;
  Mat4 A_, A_inv_;
};

/// Motor speed derivative of the first-order lag with its optional rate limit.
inline double motor_speed_rate(const RotorParams& p, double speed, double speed_cmd) {
  double rate = (speed_cmd - speed) / p.motor_time_constant;
  if (p.motor_rate_limit > 0) rate = std::clamp(rate, -p.motor_rate_limit, p.motor_rate_limit);
  return rate;
}

/// Rotor speed that produces thrust f (f < 0 is treated as 0).
inline double rotor_speed_for_thrust(const RotorParams& p, double f) {
  return std::sqrt(std::max(f, 0.0) / p.thrust_coefficient);
}

}  // namespace uamc
