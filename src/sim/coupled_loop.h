// The coupled (continuous-time) closed loop as a StageController: the controller and the arm
// joint loop evaluated at every stage of the plant's integrator, their states (x_c, then the
// two PID integrals, then the plant side's motor speeds) integrated with the plant's. Used by
// the fixed-step loop (sim/trial.cpp: RK4 over the plant's flat state, plant/flat_rk4.h, or the
// Bullet plant's own semi-implicit Euler) and by the
// error-controlled loop (sim/error_controlled_loop.h: Dormand–Prince over the plant's flat state).
#pragma once

#include <algorithm>

#include "control/controller.h"
#include "control/joint_pid.h"
#include "model/scenario.h"
#include "plant/plant.h"
#include "reference/reference.h"
#include "sensing/sensors.h"
#include "sim/plant_side.h"

namespace uamc {

inline MeasuredState measured(const StateSample& m, double t) { return {t, m.p_W, m.v_W, m.R_WB, m.w_B}; }

/// Stage 0 of each step is evaluated once, before the step, for logging, metrics and limits
/// (prepare()); the plant's own stage-0 call returns that cached result.
class CoupledLoop final : public StageController {
 public:
  static constexpr int kJointStates = 2;  // the joint loop's two PID integrals
  CoupledLoop(const Scenario& sc, const Controller& c, const PlantSide& side)
      : sc_(sc), c_(c), side_(side), nc_(c.num_states()), pid_(sc.joints) {}
  int num_states() const override { return motor_offset() + side_.num_states(); }
  /// Where the motor speeds start in the loop's state.
  int motor_offset() const { return nc_ + kJointStates; }

  PlantInput evaluate(int stage, double t, const PlantState& s, const double* xc, double* xc_dot) override {
    if (stage == 0 && cached_) {
      cached_ = false;
      std::copy(dot0_, dot0_ + num_states(), xc_dot);
      return in0_;
    }
    const RefSample r = evaluate_reference(sc_.reference, t);
    const ArmRefSample ar = evaluate_arm_reference(sc_.arm_motion, sc_.reference, t);
    const MeasuredState meas = sensors ? measured(sensors->measure_at(step, t, {s.p_W, s.v_W, s.R_WB, s.w_B}), t)
                                       : MeasuredState{t, s.p_W, s.v_W, s.R_WB, s.w_B};
    const ControlOutput out = c_.evaluate(xc, meas, r, xc_dot, stage == 0 ? telemetry0_ : nullptr);
    if (out.fault != ControllerFault::kNone && fault == ControllerFault::kNone) {
      fault = out.fault;
      fault_time = t;
    }
    PlantInput in = base_input;
    side_.apply(t, s, out.cmd, xc + motor_offset(), xc_dot + motor_offset(), in, stage == 0 ? &act0 : nullptr);
    double* idot = xc_dot + nc_;  // the joint loop's integrals follow x_c
    if (sc_.vehicle.arm.present) {
      Vec2 d, alpha = s.alpha, alpha_dot = s.alpha_dot;
      if (sensors) sensors->measure_joints(t, s.alpha, s.alpha_dot, alpha, alpha_dot);
      in.joint_torque = pid_.torque(alpha, alpha_dot, ar, Vec2(xc[nc_], xc[nc_ + 1]), &d);
      idot[0] = d(0);
      idot[1] = d(1);
    } else {
      in.joint_torque.setZero();
      idot[0] = idot[1] = 0.0;
    }
    if (stage == 0) {
      out0 = out;
      r0 = r;
      ar0 = ar;
    }
    return in;
  }

  /// Evaluates stage 0 at the start of a step and caches it for the plant's first call;
  /// `telemetry` (may be null) receives the controller's telemetry at that instant.
  const PlantInput& prepare(double t, const PlantState& s, const double* xc, double* telemetry) {
    cached_ = false;
    telemetry0_ = telemetry;
    in0_ = evaluate(0, t, s, xc, dot0_);
    telemetry0_ = nullptr;
    cached_ = true;
    return in0_;
  }

  /// Where the joint loop's two integrals start in the loop's state.
  int joint_integral_offset() const { return nc_; }
  /// The joint loop's gradient at (t, s, xc) (exact state feedback: the IMEX step runs
  /// without sensors); zero without an arm.
  JointPidGradient joint_gradient(double t, const PlantState& s, const double* xc) const {
    if (!sc_.vehicle.arm.present) return {};
    const ArmRefSample ar = evaluate_arm_reference(sc_.arm_motion, sc_.reference, t);
    return pid_.gradient(s.alpha, s.alpha_dot, ar, Vec2(xc[nc_], xc[nc_ + 1]));
  }

  /// The joint loop's torque at zero joint state at time t (JointPid::reference_torque).
  Vec2 joint_reference_torque(double t) const {
    if (!sc_.vehicle.arm.present) return Vec2::Zero();
    return pid_.reference_torque(evaluate_arm_reference(sc_.arm_motion, sc_.reference, t));
  }

  PlantInput base_input;  // disturbances
  Sensors* sensors = nullptr;  // the measurement model; null: exact state feedback
  long step = 0;               // the physics step being integrated (for the sensor delay)
  RefSample r0;           // references at stage 0
  ArmRefSample ar0;
  ActuatorSample act0;    // what the rotors did at stage 0 (written by its evaluation)
  ControlOutput out0;     // the controller's output at stage 0
  ControllerFault fault = ControllerFault::kNone;
  double fault_time = 0;

 private:
  const Scenario& sc_;
  const Controller& c_;
  const PlantSide& side_;
  const int nc_;
  JointPid pid_;
  bool cached_ = false;
  double* telemetry0_ = nullptr;
  PlantInput in0_;
  double dot0_[StageController::kMaxStates] = {};
};

static_assert(StageController::kMaxStates >= Controller::kMaxStates + CoupledLoop::kJointStates + 4,
              "the coupled loop's state holds x_c, the joint integrals and four motor speeds");

}  // namespace uamc
