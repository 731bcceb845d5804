#include "sim/plant_side.h"

#include <algorithm>

namespace uamc {

PlantSide::PlantSide(const Scenario& sc, const WindField& wind)
    : sc_(sc), actuators_(sc.actuators), loads_(sc, wind) {}

void PlantSide::initial_states(const ControlCommand& cmd, double* x) const {
  if (num_states() > 0) actuators_.initial_states(cmd.u, cmd.tau_B, x);
}

void PlantSide::clamp_command(const ControlCommand& cmd, PlantInput& in) const {
  // The vehicle's limits: the one place where a command is clamped without rotors.
  in.u = std::clamp(cmd.u, sc_.vehicle.thrust_min, sc_.vehicle.thrust_max);
  in.tau_B = cmd.tau_B.cwiseMax(-sc_.vehicle.torque_max).cwiseMin(sc_.vehicle.torque_max);
}

void PlantSide::apply_rotors(double t, const MotorCommand& mixed, const double* x, double* x_dot, PlantInput& in,
                             ActuatorSample* act) const {
  Vec4 f;
  const Wrench w = actuators_.respond(t, mixed, x, x_dot, f);
  in.u = w.u;
  in.tau_B = w.tau_B;
  if (act) {
    act->alloc = mixed.alloc;
    act->f = f;
    act->applied = w;
  }
}

void PlantSide::apply(double t, const PlantState& s, const ControlCommand& cmd, const double* x, double* x_dot,
                      PlantInput& in, ActuatorSample* act) const {
  apply(t, s, cmd, sc_.actuators.enabled ? mix(cmd) : MotorCommand{}, x, x_dot, in, act);
}

void PlantSide::apply(double t, const PlantState& s, const ControlCommand& cmd, const MotorCommand& mixed,
                      const double* x, double* x_dot, PlantInput& in, ActuatorSample* act) const {
  if (loads_.active()) loads_.apply(t, s, in);  // else in keeps the constant disturbance
  if (sc_.actuators.enabled)
    apply_rotors(t, mixed, x, x_dot, in, act);
  else
    clamp_command(cmd, in);
}

bool PlantSide::thrust_clamped(double u_cmd, const PlantInput& in) const {
  if (!sc_.actuators.enabled) return in.u != u_cmd;
  return u_cmd < 4 * sc_.actuators.f_min || u_cmd > 4 * sc_.actuators.f_max;
}

}  // namespace uamc
