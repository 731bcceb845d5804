#include "plant/external.h"

#include <cmath>

namespace uamc {

Vec3 rotor_drag_W(const Mat3& R_WB, const Vec3& drag_B, const Vec3& v_air_W) {
  return -(R_WB * (drag_B.asDiagonal() * (R_WB.transpose() * v_air_W)));
}

ExternalLoads::ExternalLoads(const Scenario& sc, const WindField& wind)
    : d_(sc.disturbance), aero_(sc.aero), wind_(wind) {
  step_ = !d_.step_force_W.isZero(0) || !d_.step_torque_B.isZero(0);
  sine_ = !d_.sine_force_W.isZero(0) || !d_.sine_torque_B.isZero(0);
  drag_ = !aero_.drag.isZero(0);
  active_ = step_ || sine_ || drag_;
}

void ExternalLoads::apply(double t, const PlantState& s, PlantInput& in) const {
  in.force_ext_W = d_.force_W;
  in.torque_ext_B = d_.torque_B;
  if (step_ && t >= d_.step_time) {
    in.force_ext_W += d_.step_force_W;
    in.torque_ext_B += d_.step_torque_B;
  }
  if (sine_) {
    const double k = std::sin(2 * kPi * d_.sine_frequency * t + d_.sine_phase);
    in.force_ext_W += k * d_.sine_force_W;
    in.torque_ext_B += k * d_.sine_torque_B;
  }
  if (drag_) in.force_ext_W += rotor_drag_W(s.R_WB, aero_.drag, s.v_W - wind_.velocity_W(t));
}

}  // namespace uamc
