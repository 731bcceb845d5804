#include "sim/trial.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/math.h"
#include "common/rk4.h"
#include "control/joint_pid.h"
#include "plant/nominal_plant.h"
#include "reference/reference.h"
#include "sim/plant_side.h"

namespace uamc {

namespace {

/// What the trial's own trace signals are computed from, at one logged step.
struct TrialView {
  double t;
  const PlantState& st;
  const RefSample& r;
  const ArmRefSample& ar;
  const PlantInput& in;
  double u_cmd, pos_err, yaw_err;
  bool attached;
  Vec3 rpy;
  Quat q;
};

/// One trace signal: its description and how its values are written (one table gives both).
struct TrialSignal {
  SignalSpec spec;
  void (*put)(const TrialView&, double*);
};

template <class V>
void put_vec(const V& v, double* o) {
  for (int i = 0; i < v.size(); ++i) o[i] = v(i);
}

/// The trial's signals before the controller's telemetry...
const std::vector<TrialSignal>& head_signals() {
  static const std::vector<TrialSignal> s = {
      {{"t", 1, "s", "", "", "time"}, [](const TrialView& v, double* o) { o[0] = v.t; }},
      {{"p", 3, "m", "W", "x,y,z", "UAV CoM position"}, [](const TrialView& v, double* o) { put_vec(v.st.p_W, o); }},
      {{"v", 3, "m/s", "W", "x,y,z", "UAV CoM velocity"}, [](const TrialView& v, double* o) { put_vec(v.st.v_W, o); }},
      {{"rpy", 3, "rad", "", "roll,pitch,yaw", "3-2-1 Euler angles of R_WB"},
       [](const TrialView& v, double* o) { put_vec(v.rpy, o); }},
      {{"quat", 4, "1", "", "w,x,y,z", "R_WB as a unit quaternion"},
       [](const TrialView& v, double* o) { put_vec(Eigen::Vector4d(v.q.w(), v.q.x(), v.q.y(), v.q.z()), o); }},
      {{"w", 3, "rad/s", "B", "x,y,z", "body angular velocity"}, [](const TrialView& v, double* o) { put_vec(v.st.w_B, o); }},
      {{"alpha", 2, "rad", "", "joint1,joint2", "arm joint angles"},
       [](const TrialView& v, double* o) { put_vec(v.st.alpha, o); }},
      {{"alpha_dot", 2, "rad/s", "", "joint1,joint2", "arm joint rates"},
       [](const TrialView& v, double* o) { put_vec(v.st.alpha_dot, o); }},
      {{"alpha_d", 2, "rad", "", "joint1,joint2", "arm joint references"},
       [](const TrialView& v, double* o) { put_vec(v.ar.alpha, o); }},
      {{"p_d", 3, "m", "W", "x,y,z", "position reference"}, [](const TrialView& v, double* o) { put_vec(v.r.p, o); }},
      {{"v_d", 3, "m/s", "W", "x,y,z", "velocity reference"}, [](const TrialView& v, double* o) { put_vec(v.r.v, o); }},
      {{"psi", 1, "rad", "", "", "yaw"}, [](const TrialView& v, double* o) { o[0] = v.rpy(2); }},
      {{"psi_d", 1, "rad", "", "", "yaw reference"}, [](const TrialView& v, double* o) { o[0] = v.r.psi; }},
      {{"u", 1, "N", "", "", "thrust applied (after the limit)"}, [](const TrialView& v, double* o) { o[0] = v.in.u; }},
      {{"u_cmd", 1, "N", "", "", "thrust commanded by the controller"}, [](const TrialView& v, double* o) { o[0] = v.u_cmd; }},
      {{"tau", 3, "N m", "B", "x,y,z", "body torque applied"}, [](const TrialView& v, double* o) { put_vec(v.in.tau_B, o); }},
      {{"joint_torque", 2, "N m", "", "joint1,joint2", "arm joint torques"},
       [](const TrialView& v, double* o) { put_vec(v.in.joint_torque, o); }},
  };
  return s;
}

/// ... and after it.
const std::vector<TrialSignal>& tail_signals() {
  static const std::vector<TrialSignal> s = {
      {{"force_ext", 3, "N", "W", "x,y,z", "external force applied"},
       [](const TrialView& v, double* o) { put_vec(v.in.force_ext_W, o); }},
      {{"torque_ext", 3, "N m", "B", "x,y,z", "external torque applied"},
       [](const TrialView& v, double* o) { put_vec(v.in.torque_ext_B, o); }},
      {{"pos_err", 1, "m", "", "", "|p - p_d|"}, [](const TrialView& v, double* o) { o[0] = v.pos_err; }},
      {{"yaw_err", 1, "rad", "", "", "wrap(psi - psi_d)"}, [](const TrialView& v, double* o) { o[0] = v.yaw_err; }},
      {{"payload_attached", 1, "1", "", "", "1 while the payload is held"},
       [](const TrialView& v, double* o) { o[0] = v.attached ? 1.0 : 0.0; }},
  };
  return s;
}

int width_of(const std::vector<TrialSignal>& s) {
  int w = 0;
  for (const auto& x : s) w += x.spec.width;
  return w;
}

double* put_all(const std::vector<TrialSignal>& s, const TrialView& v, double* o) {
  for (const auto& x : s) {
    x.put(v, o);
    o += x.spec.width;
  }
  return o;
}

std::vector<SignalSpec> trace_signals_of(const Controller& c) {
  std::vector<SignalSpec> r;
  for (const auto& x : head_signals()) r.push_back(x.spec);
  for (const auto& x : c.telemetry_signals()) r.push_back(x);
  for (const auto& x : tail_signals()) r.push_back(x.spec);
  return r;
}

int telemetry_width(const Controller& c) {
  int w = 0;
  for (const auto& x : c.telemetry_signals()) w += x.width;
  return w;
}

}  // namespace

std::vector<SignalSpec> trace_signals(const ControllerParams& controller) {
  return trace_signals_of(*make_controller(controller));
}

TrueParameters scenario_truth(const Scenario& sc, bool attached) {
  const TrueModelConstants c = nominal_constants(sc, attached);
  return {c.a, inertia_to_Jv(c.J), c.d_f, c.d_tau};
}

bool a_outside_bounds(const Scenario& sc) {
  const ControllerParams& k = sc.controller;
  for (bool attached : {false, true}) {
    if (attached && sc.reference.kind != kind_id<PickPlace>) continue;
    const double a = nominal_constants(sc, attached).a;
    if (a < k.a_min || a > k.a_max) return true;
  }
  return false;
}

TrialRunner::TrialRunner() = default;
TrialRunner::~TrialRunner() = default;

namespace {

bool finite_state(const PlantState& s) {
  return s.p_W.allFinite() && s.v_W.allFinite() && s.R_WB.allFinite() && s.w_B.allFinite() &&
         s.alpha.allFinite() && s.alpha_dot.allFinite();
}

std::string fmt(const char* what, double value, const char* unit, const char* rel, double limit, double t) {
  std::ostringstream os;
  os << what << ' ' << value << ' ' << unit << ' ' << rel << ' ' << limit << ' ' << unit << " at t = " << t << " s";
  return os.str();
}

// Scale of the normalised error of SCENARIOS.md: max ‖p_d‖ and max |ψ_d| over the run,
// sampled every 10 ms (references are smooth between samples).
void reference_scales(const Scenario& sc, double& p_scale, double& psi_scale) {
  p_scale = 0;
  psi_scale = 0;
  const int n = static_cast<int>(std::ceil(sc.run.duration / 0.01));
  for (int i = 0; i <= n; ++i) {
    const RefSample r = evaluate_reference(sc.reference, std::min(i * 0.01, sc.run.duration));
    p_scale = std::max(p_scale, r.p.norm());
    psi_scale = std::max(psi_scale, std::abs(r.psi));
  }
}

}  // namespace

namespace {

MeasuredState measured(const StateSample& m, double t) { return {t, m.p_W, m.v_W, m.R_WB, m.w_B}; }

/// The coupled (continuous-time) loop: the controller and the arm joint loop evaluated at
/// every stage of the plant's integrator, their states (x_c, then the two PID integrals, then
/// the plant side's motor speeds) integrated with the plant's. Stage 0 of each step is
/// evaluated once, before the step, for logging, metrics and limits; the plant's own stage-0
/// call returns that cached result.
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
    const ActuatorSample act = side_.apply(t, s, out.cmd, xc + motor_offset(), xc_dot + motor_offset(), in);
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
      act0 = act;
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

  PlantInput base_input;  // disturbances
  Sensors* sensors = nullptr;  // the measurement model; null: exact state feedback
  long step = 0;               // the physics step being integrated (for the sensor delay)
  RefSample r0;           // references at stage 0
  ArmRefSample ar0;
  ActuatorSample act0;    // what the rotors did at stage 0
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

Outcome outcome_of(ControllerFault f) {
  return f == ControllerFault::kSingularAttitude ? Outcome::kSingularAttitude
         : f == ControllerFault::kSingularThrust ? Outcome::kSingularThrust
                                                 : Outcome::kControllerNonFinite;
}

using ControllerStates = SmallVec<Controller::kMaxStates>;


}  // namespace

TrialResult TrialRunner::run(const Scenario& sc, TraceSink* sink, const std::atomic<bool>* cancel) {
  std::unique_ptr<Plant>& slot = sc.physics.plant == PlantKind::kBullet ? bullet_ : nominal_;
  if (!slot) slot = make_plant(sc.physics.plant);
  Plant& plant = *slot;

  const double dt = sc.physics.dt;
  const long n_steps = std::lround(sc.run.duration / dt);
  const long ctrl_every = std::max(1L, std::lround(sc.controller.dt / dt));
  const bool coupled = !sc.controller.sampled && ctrl_every == 1;
  const double dt_ctrl = ctrl_every * dt;
  const long log_every = sc.run.log_period <= 0 ? 1 : std::max(1L, std::lround(sc.run.log_period / dt));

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
  HeldCommandStage held(side);  // sampled mode, when the plant side varies within a step
  // x_c, then (coupled mode) the joint loop's two integrals and the motor speeds; xc0 is x_c
  // at the step's start. Sampled mode keeps the motor speeds in `motors`.
  double xc[StageController::kMaxStates] = {}, xc0[StageController::kMaxStates] = {};
  double xc_dot[StageController::kMaxStates] = {};
  double motors[StageController::kMaxStates] = {}, motors_dot[StageController::kMaxStates] = {};
  const bool sensing = sc.sensors.enabled;
  if (sensing) {
    sensors_.reset(sc.sensors, dt, sc.noise_key);
    loop.sensors = &sensors_;
  }

  double p_scale, psi_scale;
  reference_scales(sc, p_scale, psi_scale);
  MetricsAccumulator acc;
  acc.reset(sc.metrics, sc.run.duration, p_scale, psi_scale);
  if (a_outside_bounds(sc)) acc.set_a_outside_bounds();

  const int head_w = width_of(head_signals()), tel_w = telemetry_width(*ctrl);
  if (sink) {
    sink->begin(trace_signals_of(*ctrl));
    row_.assign(head_w + tel_w + width_of(tail_signals()), 0.0);
  }
  double* telemetry = sink ? row_.data() + head_w : nullptr;  // written by the controller

  TrialResult res;
  auto fail = [&](Outcome code, double t, std::string why) {
    res.outcome.code = code;
    res.outcome.time = t;
    res.outcome.reason = std::move(why);
  };
  auto fail_fault = [&](ControllerFault f, double t, const double* x_c, const Mat3& R) {
    const Outcome o = outcome_of(f);
    std::ostringstream os;
    os << outcome_name(o) << " at t = " << t << " s (" << ctrl->fault_context(x_c) << "tilt " << tilt_angle(R) << " rad)";
    fail(o, t, os.str());
  };

  ControlOutput out;  // the controller's output held over the step (coupled: at stage 0)
  PlantInput in;
  in.force_ext_W = sc.disturbance.force_W;
  in.torque_ext_B = sc.disturbance.torque_B;
  loop.base_input = in;
  double bound_time = 0;
  double t = 0;
  long i = 0;
  for (;; ++i) {
    t = i * dt;
    const PlantState st = plant.state();
    if (!finite_state(st)) {
      fail(Outcome::kNonFiniteState, t, "plant state is not finite at t = " + std::to_string(t) + " s");
      break;
    }
    const bool now_attached = payload_attached(sc.reference, t);
    if (now_attached != attached) {
      attached = now_attached;
      plant.set_payload_attached(attached);
      ctrl->set_truth(scenario_truth(sc, attached));
    }
    const bool log_now = sink && i % log_every == 0;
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
        fail_fault(loop.fault, t, xc, st.R_WB);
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
          fail_fault(out.fault, t, xc, st.R_WB);
          break;
        }
        // x_c takes one RK4 step over the period with the measurement and reference held
        // (zero-order hold). The adaptation is stiff: linearised about hover, â relaxes with
        // rate λ (k1 + k2) u² ≈ 1000 1/s for Table 3's gains, so explicit Euler at a 0.5 ms
        // period is at the edge of accuracy (the figure-8 error at 20 s was 0.41 m against
        // 0.037 m for the continuous law); RK4 resolves it at that period.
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
      }
      if (i == 0) side.initial_states(out.cmd, motors);
      act = side.apply(t, st, out.cmd, motors, motors_dot, in);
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
    const double u_cmd = out.cmd.u;
    const bool clamped = side.thrust_clamped(u_cmd, in);

    const double pos_err = (st.p_W - r.p).norm();
    const double yaw = std::atan2(st.R_WB(1, 0), st.R_WB(0, 0));  // 3-2-1 yaw
    const double yaw_err = wrap_angle(yaw - r.psi);
    const double tilt = tilt_angle(st.R_WB);
    const double joint_err = sc.vehicle.arm.present ? (st.alpha - ar.alpha).cwiseAbs().maxCoeff() : 0.0;

    if (log_now) {
      const TrialView view{t, st, r, ar, in, u_cmd, pos_err, yaw_err, attached, euler_zyx(st.R_WB), Quat(st.R_WB)};
      put_all(head_signals(), view, row_.data());  // the telemetry between is already written
      put_all(tail_signals(), view, row_.data() + head_w + tel_w);
      sink->append(row_.data());
    }

    // Failure limits (checked on the state at t).
    if (tilt > sc.metrics.max_tilt) {
      fail(Outcome::kTiltLimit, t, fmt("tilt", tilt, "rad", ">", sc.metrics.max_tilt, t));
      break;
    }
    if (pos_err > sc.metrics.max_position_error) {
      fail(Outcome::kPositionErrorLimit, t, fmt("position error", pos_err, "m", ">", sc.metrics.max_position_error, t));
      break;
    }
    bound_time = out.a_hat_at_bound ? bound_time + dt : 0.0;
    if (bound_time > sc.metrics.max_a_hat_bound_time) {
      fail(Outcome::kAHatAtBound, t, fmt("a_hat held at its projection bound for", bound_time, "s", ">", sc.metrics.max_a_hat_bound_time, t));
      break;
    }
    if (i == n_steps) break;
    if (cancel && i % 1000 == 0 && cancel->load(std::memory_order_relaxed)) {
      res.cancelled = true;
      break;
    }
    acc.add(t, dt, pos_err, yaw_err, in.u, in.tau_B.squaredNorm(), tilt, clamped, out.a_hat_at_bound, joint_err);
    if (side.actuators_enabled()) {
      const double du = out.cmd.u - act.allocated.u;
      acc.add_actuators(dt, act.alloc.saturated, act.alloc.f_unconstrained.maxCoeff(), du * du,
                        (out.cmd.tau_B - act.allocated.tau_B).squaredNorm());
    }
    if (coupled) {
      std::copy(xc, xc + nc, xc0);
      plant.step_coupled(loop, xc, dt);
      ctrl->project(xc);
      if (loop.fault != ControllerFault::kNone) {
        fail_fault(loop.fault, loop.fault_time, xc0, st.R_WB);
        break;
      }
    } else if (side.varies_within_step()) {  // motors and loads per stage, command held
      held.cmd = out.cmd;
      held.held = in;
      plant.step_coupled(held, motors, dt);
    } else {
      plant.step(in, dt);
    }
  }
  if (res.outcome.code == Outcome::kSuccess) res.outcome.time = t;
  res.metrics = acc.finish(t);
  if (sink) sink->end();
  return res;
}

}  // namespace uamc
