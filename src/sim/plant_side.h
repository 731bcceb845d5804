// The plant side of the closed loop: everything between the controller's body-frame command
// (u, τ) and the plant's inputs, evaluated at every stage of the plant's integrator in both
// loop modes of sim/trial.cpp:
//  - the actuator chain (plant/actuators.h: mixer, per-rotor limits, motor lag, rotor fault)
//    when `actuators.enabled`, else the vehicle's clamp of u and each τ component;
//  - the external loads (plant/external.h: constant, step and sinusoidal disturbances, rotor
//    drag in the wind of plant/wind.h).
// Its states are the motor speeds (0 or 4), integrated with the plant's by the caller.
// With every realism section off it applies exactly the clamp and the constant disturbance
// the loop applied before these models existed (same arithmetic, same bits).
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
  /// Sets in.u, in.tau_B, in.force_ext_W and in.torque_ext_B for the command at (t, s) with
  /// motor speeds x, and writes their derivatives to x_dot; returns what the rotors did
  /// (meaningful only when actuators are enabled).
  ActuatorSample apply(double t, const PlantState& s, const ControlCommand& cmd, const double* x, double* x_dot,
                       PlantInput& in) const;
  /// Whether the commanded thrust is outside what can be delivered (metric clamp_fraction).
  bool thrust_clamped(double u_cmd, const PlantInput& in) const;
  bool actuators_enabled() const { return sc_.actuators.enabled; }

 private:
  const Scenario& sc_;
  const Actuators actuators_;
  const ExternalLoads loads_;
};

/// A sampled-data step with a held command: the joint torques and the command are held while
/// the motors and the loads are evaluated at every stage (used when varies_within_step()).
class HeldCommandStage final : public StageController {
 public:
  explicit HeldCommandStage(const PlantSide& side) : side_(side) {}
  int num_states() const override { return side_.num_states(); }
  PlantInput evaluate(int, double t, const PlantState& s, const double* x, double* x_dot) override {
    PlantInput in = held;
    side_.apply(t, s, cmd, x, x_dot, in);
    return in;
  }
  ControlCommand cmd;  // the controller's command over the step
  PlantInput held;     // the joint torques over the step

 private:
  const PlantSide& side_;
};

}  // namespace uamc
