// The coupled closed loop under an error-controlled Dormand–Prince 5(4) step, and the
// sampled loop's plant step under the same method (Dopri5HeldSteps, below)
// (physics.integrator: dopri5; integrate/dopri5.h, the steps' driver integrate/adaptive_driver.h: Dormand and Prince 1980; Hairer, Nørsett and
// Wanner, Solving ODEs I, Sec. II.4–II.6: Table 4.6, the error norm (4.11), the PI step
// control of DOPRI5 and its dense output).
//
// The integrated vector is [plant flat state (Plant::get_flat); x_c, the joint-loop
// integrals, the motor speeds (CoupledLoop)], so the controller state is integrated with the
// plant under one error control. Every stage evaluates the CoupledLoop at the stage state and
// the plant's derivative there (Plant::flat_derivative: Bullet's ABA at a set q, q̇); the
// plant's own state changes only when a step is accepted (Plant::set_flat), so a rejected step
// leaves it where it was.
//
//  - Samples: metrics, failure limits and trace rows are taken on the grid t_k = k · physics.dt
//    from the step's continuous extension (order 4), exactly as the fixed-step loop takes them
//    at its steps (sim/trial_observer.h), so they do not depend on where the steps fall.
//  - Events: steps end exactly at the breakpoints of step_breakpoints (payload grasp and
//    release, reference segment ends, disturbance steps, a rotor fault's onset, gust edges,
//    the turbulence grid) and
//    at the run's end; the payload switches there and k1 is evaluated afresh.
//  - After each accepted step x_c is projected (Controller::project) and the plant normalises
//    its rotation (set_flat); k1 of the next step is the last stage (first same as last) unless
//    the projection or an event moved the state.
//  - physics.integrator: ark4 takes the same loop with the additive Runge–Kutta pair
//    ARK4(3)6L[2]SA (integrate/ark43.h) instead: the arm's joint servo (the PID torque where it is
//    linear, through the plant's response to unit joint torques) is the implicit part, the
//    rest explicit, so the servo's fast real mode (about −1378 1/s with the arm straight down:
//    docs/SPEED.md, "Why Fig. 4 is slower") no longer bounds the step. Samples come from its cubic
//    Hermite interpolant.
//  - A stage with a controller fault or a non-finite value rejects the step. When the step
//    must fall below physics.min_step the trial ends with the fault, non_finite_state or
//    step_size_underflow outcome, with the reason.
//  - Sensors: refused in this loop (config/schema_rules.cpp, loop_integrator): its measurement is
//    taken at every stage, with the delay interpolated between whole physics steps that may
//    lie inside the current step. With sensors the sampled loop runs (Dopri5HeldSteps below).
#pragma once

#include <atomic>
#include <vector>

#include <Eigen/Core>

#include "control/controller.h"
#include "integrate/adaptive_driver.h"
#include "integrate/dopri5.h"
#include "model/scenario.h"
#include "plant/plant.h"
#include "sim/coupled_loop.h"
#include "sim/plant_side.h"
#include "sim/trial_result.h"
#include "sim/trial_observer.h"

namespace uamc {

/// The integrated vector of the error-controlled steps: the plant's flat state, then the
/// stage's states. Bounded size, so no heap allocation in a step.
using LoopVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, Plant::kMaxFlatStates + StageController::kMaxStates, 1>;

/// The one right-hand side of the error-controlled steps (the stepper's F of
/// integrate/adaptive_driver.h): at (t, y) the stage's inputs at the stage state, then the
/// plant's derivative under them. Stage index 1: a stage inside a step, which CoupledLoop
/// neither caches nor records. `fault` (may be null) is the stage's controller fault
/// (CoupledLoop::fault): cleared before each attempt, and a fault rejects the attempt.
class LoopRhs {
 public:
  LoopRhs(Plant& plant, StageController& stage, StepStatistics& stats, ControllerFault* fault)
      : plant_(plant), stage_(stage), stats_(stats), fault_(fault) {}
  LoopVec operator()(double t, const LoopVec& y) const;
  void begin_attempt() {
    if (fault_) *fault_ = ControllerFault::kNone;
  }
  bool failed() const { return fault_ && *fault_ != ControllerFault::kNone; }

 private:
  Plant& plant_;
  StageController& stage_;
  StepStatistics& stats_;
  ControllerFault* fault_;
};

/// What the loop drives (set up by TrialRunner::run).
struct ErrorControlledTrial {
  const Scenario& sc;
  Plant& plant;
  Controller& ctrl;
  const PlantSide& side;
  CoupledLoop& loop;
  TrialObserver& obs;
  const std::atomic<bool>* cancel;
};

/// Runs the trial from the plant's current state at t = 0; returns the time reached.
double run_error_controlled_loop(const ErrorControlledTrial& trial, TrialResult& res);

/// The sampled loop's plant step under physics.integrator dopri5 (the fixed-step loop of
/// sim/trial.cpp whenever it is not the coupled loop: controller.sampled, or controller.dt
/// n > 1 physics steps). That loop holds the controller's command (updated at
/// t = k · controller.dt) and the joint loop's torques (updated at every physics step, as the
/// fixed-step sampled loop does) over each physics step [t, t + dt] (zero-order hold), so the
/// right-hand side is smooth there and every physics step's end is a breakpoint. Over it the
/// plant and the held stage's states (the motor speeds) are integrated by error-controlled
/// Dormand–Prince steps that end at t + dt and at the breakpoints of step_breakpoints inside
/// (normally one step of dt). The measurement, the sensor delay and noise, x_c's RK4 step
/// over the controller period and the samples are the fixed-step loop's own code, so the
/// model is the RK4 sampled loop's and only the plant's integration differs.
class Dopri5HeldSteps {
 public:
  /// `end`: the run's last sample time (breakpoints are taken inside (0, end)); `stats`
  /// receives the steps' statistics (the trial's).
  Dopri5HeldSteps(const Scenario& sc, Plant& plant, double end, StepStatistics& stats);
  /// Advances the plant and the states x of `stage` (stage.num_states() values) from t to
  /// t + dt. False when a step must fall below physics.min_step (res then holds the
  /// step_size_underflow or non_finite_state outcome, with the reason).
  bool advance(StageController& stage, double* x, double t, double dt, TrialResult& res);

 private:
  const PhysicsParams& ph_;
  Plant& plant_;
  std::vector<double> stops_;  // the breakpoints, sorted
  std::size_t next_ = 0;       // the first breakpoint not yet passed
  AdaptiveDriver<Dopri5Stepper<LoopVec>> driver_;  // its step size and PI state carry across samples
};

/// The instants in (0, end) where the right-hand side may jump or kink and a step must end:
/// the pick-and-place reference's segment ends, grasp and release and arm-transition switches;
/// a point-to-point transition's ends; the disturbance step; a rotor's loss of effectiveness;
/// the gust's edges; the turbulence grid (linear between samples). Sorted, without duplicates.
std::vector<double> step_breakpoints(const Scenario& sc, double end);

}  // namespace uamc
