// The actuator chain between the controller's body-frame command (u, τ) and the plant:
// mixer with per-rotor saturation, motor lag and rotor faults (plant/rotors.h for the
// model and its sources). Immutable; the motor speeds are states the caller integrates
// (with the plant's RK4 in the continuous-time loop), so one Actuators serves every stage.
// The chain is split in two: mix() (the allocation and the rotor speeds it commands, a
// function of the command alone) and respond() (lag and fault at a stage); a caller that
// holds the command over a step (the sampled loop) mixes once per step.
#pragma once

#include "plant/rotors.h"

namespace uamc {

/// The mixer's answer to one command and the rotor speeds it commands.
struct MotorCommand {
  Allocation alloc;               // the mixer's answer to the command
  Vec4 speed_cmd = Vec4::Zero();  // ϖ_c,i = √(f_c,i / k_f), rad/s (motor lag only)
};

struct ActuatorSample {
  Allocation alloc;    // the mixer's answer to the command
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
  /// The mixer for the command (u, τ).
  MotorCommand mix(double u, const Vec3& tau_B) const;
  /// Lag and fault at time t for motor speeds x and the mixed command m: writes ẋ
  /// (num_states() values) and the rotor thrusts delivered, f; returns A f.
  Wrench respond(double t, const MotorCommand& m, const double* x, double* x_dot, Vec4& f) const;
  /// The whole chain at time t for the command (u, τ): mix, then respond.
  ActuatorSample evaluate(double t, double u, const Vec3& tau_B, const double* x, double* x_dot) const;

 private:
  RotorSet rotors_;
  bool lag_;
};

}  // namespace uamc
