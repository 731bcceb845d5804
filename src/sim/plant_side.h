// The plant side of the closed loop: everything between the controller's body-frame command
// (u, τ) and the plant's inputs, evaluated at every stage of the plant's integrator in both
// loop modes of sim/trial.cpp:
//  - the actuator chain (plant/actuators.h: mixer, per-rotor limits, motor lag, rotor fault)
//    when `actuators.enabled`, else the vehicle's clamp of u and each τ component;
//  - the external loads (plant/external.h: constant, step and sinusoidal disturbances, rotor
//    drag in the wind of plant/wind.h).
// Its states are the motor speeds (0 or 4), integrated with the plant's by the caller.
// With every realism section off it applies only the vehicle's clamp of the command and the
// constant disturbance (tests/campaign/test_pinned_records.cpp pins those records).
#pragma once

#include "control/controller.h"
#include "model/scenario.h"
#include "plant/actuators.h"
#include "plant/external.h"
#include "plant/plant.h"

namespace uamc {

class PlantSide {
 public:
  PlantSide(const Scenario& sc, const WindField& wind);
  /// Number of states (motor speeds; 0 without motor lag).
  int num_states() const { return sc_.actuators.enabled ? actuators_.num_states() : 0; }
  /// True when the inputs change within a step for a held command (lagging motors or
  /// time-varying loads): the sampled loop must then evaluate this at every stage.
  bool varies_within_step() const { return num_states() > 0 || loads_.active(); }
  /// Motor speeds in steady state for the command `cmd` (no start-up transient).
  void initial_states(const ControlCommand& cmd, double* x) const;
  /// The mixer's answer to the command: a function of the command alone, so a loop that
  /// holds the command over a step mixes once. Only with actuators enabled.
  MotorCommand mix(const ControlCommand& cmd) const { return actuators_.mix(cmd.u, cmd.tau_B); }
  /// Sets in.u, in.tau_B, in.force_ext_W and in.torque_ext_B for the command at (t, s) with
  /// motor speeds x, and writes their derivatives to x_dot; `act`, when given, receives what
  /// the rotors did (meaningful only when actuators are enabled).
  void apply(double t, const PlantState& s, const ControlCommand& cmd, const double* x, double* x_dot, PlantInput& in,
             ActuatorSample* act = nullptr) const;
  /// The same with the command's mix already made (`mixed` = mix(cmd); actuators enabled or not).
  void apply(double t, const PlantState& s, const ControlCommand& cmd, const MotorCommand& mixed, const double* x,
             double* x_dot, PlantInput& in, ActuatorSample* act = nullptr) const;
  /// A f_alloc: what the rotors would give for the sample's allocation without lag or fault
  /// (metrics rms_alloc_err_*).
  Wrench allocated(const ActuatorSample& a) const { return actuators_.rotors().wrench(a.alloc.f); }
  /// Whether the commanded thrust is outside what can be delivered (metric clamp_fraction).
  bool thrust_clamped(double u_cmd, const PlantInput& in) const;
  bool actuators_enabled() const { return sc_.actuators.enabled; }

 private:
  void clamp_command(const ControlCommand& cmd, PlantInput& in) const;  // the limits without rotors
  void apply_rotors(double t, const MotorCommand& mixed, const double* x, double* x_dot, PlantInput& in,
                    ActuatorSample* act) const;
  const Scenario& sc_;
  const Actuators actuators_;
  const ExternalLoads loads_;
};

/// A sampled-data step with a held command: the joint torques, the command and its mix are
/// held while the motors and the loads are evaluated at every stage (used when
/// varies_within_step()).
class HeldCommandStage final : public StageController {
 public:
  explicit HeldCommandStage(const PlantSide& side) : side_(side) {}
  int num_states() const override { return side_.num_states(); }
  /// Holds the command, its mix (PlantSide::mix(cmd), or any value when actuators are off)
  /// and the inputs (joint torques) for the step.
  void hold(const ControlCommand& cmd, const MotorCommand& mixed, const PlantInput& in) {
    cmd_ = cmd;
    mixed_ = mixed;
    held_ = in;
  }
  PlantInput evaluate(int, double t, const PlantState& s, const double* x, double* x_dot) override {
    PlantInput in = held_;
    side_.apply(t, s, cmd_, mixed_, x, x_dot, in);
    return in;
  }

 private:
  const PlantSide& side_;
  ControlCommand cmd_;  // the controller's command over the step
  MotorCommand mixed_;  // its mix
  PlantInput held_;     // the joint torques over the step
};

}  // namespace uamc
