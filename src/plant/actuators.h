// The actuator chain between the controller's body-frame command (u, τ) and the plant:
// mixer with per-rotor saturation, motor lag and rotor faults (plant/rotors.h for the
// model and its sources). Immutable; the motor speeds are states the caller integrates
// (with the plant's RK4 in the continuous-time loop), so one Actuators serves every stage.
#pragma once

#include "plant/rotors.h"

namespace uamc {

struct ActuatorSample {
  Allocation alloc;    // the mixer's answer to the command
  Wrench allocated;    // A f_alloc: what the rotors would give without lag or fault
  Vec4 f = Vec4::Zero();  // rotor thrusts delivered (after lag and fault), N
  Wrench applied;      // A f: the thrust and torque the plant receives
};

class Actuators {
 public:
  explicit Actuators(const RotorParams& p);
  const RotorSet& rotors() const { return rotors_; }
  /// Motor speed states: 4 when the motors lag (motor_time_constant > 0), else 0.
  int num_states() const { return lag_ ? 4 : 0; }
  /// Motor speeds in steady state for the command (no start-up transient).
  void initial_states(double u, const Vec3& tau_B, double* x) const;
  /// The chain at time t for motor speeds x; writes ẋ (num_states() values).
  ActuatorSample evaluate(double t, double u, const Vec3& tau_B, const double* x, double* x_dot) const;

 private:
  RotorSet rotors_;
  bool lag_;
};

}  // namespace uamc
