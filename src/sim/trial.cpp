#include "sim/trial.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "common/math.h"
#include "integrate/rk4.h"
#include "control/joint_pid.h"
#include "plant/nominal_plant.h"
#include "reference/reference.h"
#include "sim/coupled_loop.h"
#include "sim/dopri5_loop.h"
#include "sim/plant_side.h"
#include "sim/trial_observer.h"

namespace uamc {

TrialRunner::TrialRunner() = default;
TrialRunner::~TrialRunner() = default;

namespace {

bool finite_state(const PlantState& s) {
  return s.p_W.allFinite() && s.v_W.allFinite() && s.R_WB.allFinite() && s.w_B.allFinite() &&
         s.alpha.allFinite() && s.alpha_dot.allFinite();
}

/// x_c of the sampled-data controller: a short vector for its RK4 step (integrate/rk4.h).
using ControllerStates = SmallVec<Controller::kMaxStates>;

}  // namespace

TrialResult TrialRunner::run(const Scenario& sc, TraceSink* sink, const std::atomic<bool>* cancel) {
  if (sc.physics.integrator == Integrator::kAuto) {  // the trial steps with what auto picks
    Scenario resolved = sc;
    resolved.physics.integrator = resolved_integrator(sc);
    return run(resolved, sink, cancel);
  }
  std::unique_ptr<Plant>& slot = sc.physics.plant == PlantKind::kBullet ? bullet_ : nominal_;
  if (!slot) slot = make_plant(sc.physics.plant);
  Plant& plant = *slot;

  const double dt = sc.physics.dt;  // the sample period
  const int substeps = static_cast<int>(sc.physics.substeps);  // fixed-step plant steps per sample
  const double h = dt / substeps;
  const long n_steps = std::lround(sc.run.duration / dt);
  const long ctrl_every = std::max(1L, std::lround(sc.controller.dt / dt));
  const bool coupled = continuous_time_loop(sc);  // else the sampled loop, the controller every ctrl_every samples
  const double dt_ctrl = ctrl_every * dt;
  const long log_stride = log_every(sc);

  const ArmRefSample arm0 = evaluate_arm_reference(sc.arm_motion, sc.reference, 0.0);
  const Vec2 alpha0 = sc.initial.alpha_from_reference ? arm0.alpha : sc.initial.alpha;
  const Vec2 alpha_dot0 = sc.initial.alpha_from_reference ? arm0.alpha_dot : sc.initial.alpha_dot;
  plant.reset(sc, alpha0, alpha_dot0);
  bool attached = payload_attached(sc.reference, 0.0);
  plant.set_payload_attached(attached);

  const std::unique_ptr<Controller> ctrl = make_controller(sc.controller);
  const int nc = ctrl->num_states();
  ctrl->set_truth(scenario_truth(sc, attached));
  JointPid joints(sc.joints);  // sampled mode (the coupled loop integrates its own)
  wind_.reset(sc.wind, sc.run.duration, sc.noise_key);
  const PlantSide side(sc, wind_);
  CoupledLoop loop(sc, *ctrl, side);
  HeldCommandStage held(side);  // sampled mode
  // x_c, then (coupled mode) the joint loop's two integrals and the motor speeds; xc0 is x_c
  // at the step's start. Sampled mode keeps the motor speeds in `motors`.
  double xc[StageController::kMaxStates] = {}, xc0[StageController::kMaxStates] = {};
  double xc_dot[StageController::kMaxStates] = {};
  double xc_seen[StageController::kMaxStates] = {};  // sampled mode: x_c at the last evaluation
  double motors[StageController::kMaxStates] = {}, motors_dot[StageController::kMaxStates] = {};
  const bool sensing = sc.sensors.enabled;
  if (sensing) {
    sensors_.reset(sc.sensors, dt, sc.noise_key);
    loop.sensors = &sensors_;
  }

  TrialObserver obs(sc, *ctrl, side, sink, row_);
  double* telemetry = obs.telemetry();  // written by the controller at a logged step

  PlantInput in;
  in.force_ext_W = sc.disturbance.force_W;
  in.torque_ext_B = sc.disturbance.torque_B;
  loop.base_input = in;
  TrialResult res;
  double t = 0;
  const bool dopri5 = sc.physics.integrator == Integrator::kDopri5;
  const bool ark4 = sc.physics.integrator == Integrator::kArk4;
  if (ark4 && (!coupled || sensing))  // refused by the scenario rule dopri5_loop (config/schema_rules.cpp)
    throw std::logic_error("physics.integrator ark4 needs the continuous-time loop without sensors");
  if ((dopri5 || ark4) && coupled) {
    // Error-controlled steps over the plant's flat state; samples from the dense output.
    if (sensing)  // refused by the scenario rule dopri5_loop (config/schema_rules.cpp)
      throw std::logic_error("physics.integrator dopri5 with the continuous-time loop needs sensors.enabled: false");
    t = run_error_controlled_loop({sc, plant, *ctrl, side, loop, obs, cancel}, res);
    if (res.outcome.code == Outcome::kSuccess) res.outcome.time = t;
    res.metrics = obs.finish(t);
    obs.end();
    return res;
  }

  // The sampled loop under dopri5: the plant's step over each held physics step.
  std::optional<Dopri5HeldSteps> held_steps;
  if (dopri5) held_steps.emplace(sc, plant, static_cast<double>(n_steps) * dt, res.stats);
  ControlOutput out;  // the controller's output held over the step (coupled: at stage 0)
  MotorCommand mixed;  // sampled mode: its mix, taken at each controller update and held with it
  long i = 0;
  for (;; ++i) {
    t = i * dt;
    const PlantState st = plant.state();
    if (!finite_state(st)) {
      fail_trial(res, Outcome::kNonFiniteState, t, "plant state is not finite at t = " + std::to_string(t) + " s");
      break;
    }
    const bool now_attached = payload_attached(sc.reference, t);
    if (now_attached != attached) {
      attached = now_attached;
      plant.set_payload_attached(attached);
      ctrl->set_truth(scenario_truth(sc, attached));
    }
    const bool log_now = obs.logging() && i % log_stride == 0;
    RefSample r;
    ArmRefSample ar;
    ActuatorSample act;
    const MeasuredState meas{t, st.p_W, st.v_W, st.R_WB, st.w_B};
    if (sensing) sensors_.record(i, {st.p_W, st.v_W, st.R_WB, st.w_B});
    if (coupled) {
      loop.step = i;
      if (i == 0) {
        const MeasuredState seen = sensing ? measured(sensors_.measure(i, t), t) : meas;
        ctrl->initial_state(seen, evaluate_reference(sc.reference, t), xc);  // integrals start at 0
        if (side.num_states() > 0) {  // the motors start in steady state for the first command
          loop.prepare(t, st, xc, nullptr);
          side.initial_states(loop.out0.cmd, xc + loop.motor_offset());
        }
      }
      in = loop.prepare(t, st, xc, log_now ? telemetry : nullptr);
      r = loop.r0;  // the references the law just used
      ar = loop.ar0;
      out = loop.out0;
      act = loop.act0;
      if (loop.fault != ControllerFault::kNone) {
        fail_controller_fault(res, *ctrl, loop.fault, t, xc, st.R_WB);
        break;
      }
    } else {
      r = evaluate_reference(sc.reference, t);
      ar = evaluate_arm_reference(sc.arm_motion, sc.reference, t);
      if (i % ctrl_every == 0) {
        const MeasuredState seen = sensing ? measured(sensors_.measure(i, t), t) : meas;  // what the controller sees
        if (i == 0) ctrl->initial_state(seen, r, xc);
        out = ctrl->evaluate(xc, seen, r, xc_dot, telemetry);
        if (out.fault != ControllerFault::kNone) {
          fail_controller_fault(res, *ctrl, out.fault, t, xc, st.R_WB);
          break;
        }
        // x_c takes one RK4 step over the period with the measurement and reference held
        // (zero-order hold). The adaptation is stiff: linearised about hover, â relaxes with
        // rate λ (k1 + k2) u² ≈ 1000 1/s for Table 3's gains, so explicit Euler at a 0.5 ms
        // period is at the edge of accuracy (the figure-8 error at 20 s was 0.41 m against
        // 0.037 m for the continuous law); RK4 resolves it at that period.
        if (obs.logging()) std::copy(xc, xc + nc, xc_seen);  // x_c of this evaluation, for the trace
        const ControllerStates k1(xc_dot, nc);
        const ControllerStates next = rk4_step(ControllerStates(xc, nc), dt_ctrl, [&](int stage, double, const ControllerStates& y) {
          if (stage == 0) return k1;
          ControllerStates k;
          k.n = nc;
          ctrl->evaluate(y.data(), seen, r, k.data(), nullptr);
          return k;
        });
        next.copy_to(xc);
        ctrl->project(xc);
        if (side.actuators_enabled()) mixed = side.mix(out.cmd);  // held with the command until the next update
      }
      if (i == 0) side.initial_states(out.cmd, motors);
      side.apply(t, st, out.cmd, mixed, motors, motors_dot, in, &act);
      if (!sc.vehicle.arm.present) {
        in.joint_torque.setZero();
      } else if (sensing) {
        Vec2 alpha_m, alpha_dot_m;
        sensors_.measure_joints(t, st.alpha, st.alpha_dot, alpha_m, alpha_dot_m);
        in.joint_torque = joints.update(alpha_m, alpha_dot_m, ar, dt);
      } else {
        in.joint_torque = joints.update(st.alpha, st.alpha_dot, ar, dt);
      }
    }
    const bool last = i == n_steps;
    if (!obs.observe({t, st, r, ar, in, out, act, attached, coupled ? xc : xc_seen}, log_now, last, dt, res) || last)
      break;
    if (cancel && i % 1000 == 0 && cancel->load(std::memory_order_relaxed)) {
      res.cancelled = true;
      break;
    }
    if (coupled) {
      std::copy(xc, xc + nc, xc0);
      for (int j = 0; j < substeps && loop.fault == ControllerFault::kNone; ++j) {
        plant.step_coupled(loop, xc, h);
        ctrl->project(xc);
      }
      if (loop.fault != ControllerFault::kNone) {
        fail_controller_fault(res, *ctrl, loop.fault, loop.fault_time, xc0, st.R_WB);
        break;
      }
    } else {  // the command and the joint torques held, the motors and the loads evaluated at every stage
      held.hold(out.cmd, mixed, in);
      if (held_steps) {  // error-controlled steps over the held step (sim/dopri5_loop.h)
        if (!held_steps->advance(held, motors, t, dt, res)) break;
      } else {
        for (int j = 0; j < substeps; ++j) plant.step_coupled(held, motors, h);
      }
    }
  }
  if (res.outcome.code == Outcome::kSuccess) res.outcome.time = t;
  res.metrics = obs.finish(t);
  obs.end();
  return res;
}

}  // namespace uamc
