#include "sim/plant_side.h"

#include <algorithm>

namespace uamc {

PlantSide::PlantSide(const Scenario& sc, const WindField& wind)
    : sc_(sc), actuators_(sc.actuators), loads_(sc, wind) {}

void PlantSide::initial_states(const ControlCommand& cmd, double* x) const {
  if (num_states() > 0) actuators_.initial_states(cmd.u, cmd.tau_B, x);
}

ActuatorSample PlantSide::apply(double t, const PlantState& s, const ControlCommand& cmd, const double* x,
                                double* x_dot, PlantInput& in) const {
  ActuatorSample a;
  if (loads_.active()) loads_.apply(t, s, in);  // else in keeps the constant disturbance
  if (!sc_.actuators.enabled) {
    // The vehicle's limits: the one place where a command is clamped without rotors.
    in.u = std::clamp(cmd.u, sc_.vehicle.thrust_min, sc_.vehicle.thrust_max);
    in.tau_B = cmd.tau_B.cwiseMax(-sc_.vehicle.torque_max).cwiseMin(sc_.vehicle.torque_max);
    return a;
  }
  a = actuators_.evaluate(t, cmd.u, cmd.tau_B, x, x_dot);
  in.u = a.applied.u;
  in.tau_B = a.applied.tau_B;
  return a;
}

bool PlantSide::thrust_clamped(double u_cmd, const PlantInput& in) const {
  if (!sc_.actuators.enabled) return in.u != u_cmd;
  return u_cmd < 4 * sc_.actuators.f_min || u_cmd > 4 * sc_.actuators.f_max;
}

}  // namespace uamc
