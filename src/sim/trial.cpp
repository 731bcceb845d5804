#include "sim/trial.h"

#include <cmath>
#include <sstream>

#include "common/math.h"
#include "control/adaptive_backstepping.h"
#include "control/joint_pid.h"
#include "plant/nominal_plant.h"
#include "reference/reference.h"

namespace uamc {

const std::vector<SignalSpec>& trace_signals() {
  static const std::vector<SignalSpec> s = {
      {"t", 1, "s", "", "", "time"},
      {"p", 3, "m", "W", "x,y,z", "UAV CoM position"},
      {"v", 3, "m/s", "W", "x,y,z", "UAV CoM velocity"},
      {"rpy", 3, "rad", "", "roll,pitch,yaw", "3-2-1 Euler angles of R_WB"},
      {"quat", 4, "1", "", "w,x,y,z", "R_WB as a unit quaternion"},
      {"w", 3, "rad/s", "B", "x,y,z", "body angular velocity"},
      {"alpha", 2, "rad", "", "joint1,joint2", "arm joint angles"},
      {"alpha_dot", 2, "rad/s", "", "joint1,joint2", "arm joint rates"},
      {"alpha_d", 2, "rad", "", "joint1,joint2", "arm joint references"},
      {"p_d", 3, "m", "W", "x,y,z", "position reference"},
      {"v_d", 3, "m/s", "W", "x,y,z", "velocity reference"},
      {"psi", 1, "rad", "", "", "yaw"},
      {"psi_d", 1, "rad", "", "", "yaw reference"},
      {"u", 1, "N", "", "", "thrust applied (after the limit)"},
      {"u_cmd", 1, "N", "", "", "thrust commanded by the controller"},
      {"tau", 3, "N m", "B", "x,y,z", "body torque applied"},
      {"joint_torque", 2, "N m", "", "joint1,joint2", "arm joint torques"},
      {"a_hat", 1, "1/kg", "", "", "estimate of a = 1/m"},
      {"d_f_hat", 3, "m/s^2", "W", "x,y,z", "force-disturbance estimate per unit mass"},
      {"J_v_hat", 6, "kg m^2", "B", "Jxx,Jyy,Jzz,Jxy,Jyz,Jzx", "inertia estimate"},
      {"d_tau_hat", 3, "N m", "B", "x,y,z", "torque-disturbance estimate"},
      {"z1", 3, "m", "W", "x,y,z", "backstepping error z1 = p - p_d"},
      {"z2", 3, "m/s", "W", "x,y,z", "backstepping error z2"},
      {"z3", 3, "m/s^2", "W", "x,y,z", "backstepping error z3"},
      {"z4", 3, "rad/s", "B", "x,y,z", "z4 = w - w_d"},
      {"z_psi", 1, "rad", "", "", "wrap(psi - psi_d)"},
      {"w_d", 3, "rad/s", "B", "x,y,z", "virtual control w_d"},
      {"V", 1, "1", "", "", "Lyapunov function V4psi with the nominal true parameters"},
      {"force_ext", 3, "N", "W", "x,y,z", "external force applied"},
      {"torque_ext", 3, "N m", "B", "x,y,z", "external torque applied"},
      {"pos_err", 1, "m", "", "", "|p - p_d|"},
      {"yaw_err", 1, "rad", "", "", "wrap(psi - psi_d)"},
      {"payload_attached", 1, "1", "", "", "1 while the payload is held"},
  };
  return s;
}

TrueParameters scenario_truth(const Scenario& sc, bool attached) {
  const TrueModelConstants c = nominal_constants(sc, attached);
  return {c.a, inertia_to_Jv(c.J), c.d_f, c.d_tau};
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

/// The continuous-time loop: the adaptive law and the arm joint loop evaluated at every
/// integrator stage, their states (AbcState, then the two PID integrals) integrated with
/// the plant's. Stage 0 of each step is evaluated once, before the step, for logging,
/// metrics and limits; the plant's own stage-0 call returns that cached result.
class CoupledLoop final : public StageController {
 public:
  static constexpr int kN = AbcState::kSize + 2;
  CoupledLoop(const Scenario& sc, const TrueParameters* oracle) : sc_(sc), oracle_(oracle), pid_(sc.joints) {}
  int num_states() const override { return kN; }

  PlantInput evaluate(int stage, double t, const PlantState& s, const double* xc, double* xc_dot) override {
    if (stage == 0 && cached_) {
      cached_ = false;
      std::copy(dot0_, dot0_ + kN, xc_dot);
      return in0_;
    }
    AbcState cs = AbcState::unpack(xc);
    const ControllerParams& k = sc_.controller;
    if (k.project_a_hat) cs.a_hat = std::clamp(cs.a_hat, k.a_min, k.a_max);
    const RefSample r = evaluate_reference(sc_.reference, t);
    const ArmRefSample ar = evaluate_arm_reference(sc_.arm_motion, sc_.reference, t);
    const MeasuredState meas{t, s.p_W, s.v_W, s.R_WB, s.w_B};
    const AbcEvaluation ev = evaluate_abc(k, cs, meas, r, oracle_);
    if (ev.fault != ControllerFault::kNone && fault == ControllerFault::kNone) {
      fault = ev.fault;
      fault_time = t;
    }
    PlantInput in = base_input;
    in.u = std::clamp(ev.cmd.u, sc_.vehicle.thrust_min, sc_.vehicle.thrust_max);
    in.tau_B = ev.cmd.tau_B.cwiseMax(-sc_.vehicle.torque_max).cwiseMin(sc_.vehicle.torque_max);
    ev.dot.pack(xc_dot);
    if (sc_.vehicle.arm.present) {
      Vec2 idot;
      in.joint_torque = pid_.torque(s.alpha, s.alpha_dot, ar, Vec2(xc[AbcState::kSize], xc[AbcState::kSize + 1]), &idot);
      xc_dot[AbcState::kSize] = idot(0);
      xc_dot[AbcState::kSize + 1] = idot(1);
    } else {
      in.joint_torque.setZero();
      xc_dot[AbcState::kSize] = xc_dot[AbcState::kSize + 1] = 0.0;
    }
    if (stage == 0) {
      ev0 = ev;
      state0 = cs;
      u_cmd0 = ev.cmd.u;
      r0 = r;
      ar0 = ar;
    }
    return in;
  }

  /// Evaluates stage 0 at the start of a step and caches it for the plant's first call.
  const PlantInput& prepare(double t, const PlantState& s, const double* xc) {
    cached_ = false;
    in0_ = evaluate(0, t, s, xc, dot0_);
    cached_ = true;
    return in0_;
  }

  PlantInput base_input;  // disturbances
  RefSample r0;           // references at stage 0
  ArmRefSample ar0;
  AbcEvaluation ev0;
  AbcState state0;
  double u_cmd0 = 0;
  ControllerFault fault = ControllerFault::kNone;
  double fault_time = 0;
  void set_oracle(const TrueParameters* o) { oracle_ = o; }

 private:
  const Scenario& sc_;
  const TrueParameters* oracle_;
  JointPid pid_;
  bool cached_ = false;
  PlantInput in0_;
  double dot0_[kN] = {};
};

Outcome outcome_of(ControllerFault f) {
  return f == ControllerFault::kSingularAttitude ? Outcome::kSingularAttitude
         : f == ControllerFault::kSingularThrust ? Outcome::kSingularThrust
                                                 : Outcome::kControllerNonFinite;
}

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

  const bool exact = sc.controller.omega_d_dot == OmegaDotMode::kExact;
  TrueParameters truth = scenario_truth(sc, attached);
  AdaptiveBacksteppingController ctrl(sc.controller);  // sampled-data mode
  if (exact) ctrl.set_oracle(truth);
  JointPid joints(sc.joints);
  CoupledLoop loop(sc, exact ? &truth : nullptr);
  double xc[CoupledLoop::kN] = {};

  double p_scale, psi_scale;
  reference_scales(sc, p_scale, psi_scale);
  MetricsAccumulator acc;
  acc.reset(sc.metrics, sc.run.duration, p_scale, psi_scale);

  if (sink) {
    sink->begin(trace_signals());
    int width = 0;
    for (const auto& s : trace_signals()) width += s.width;
    row_.assign(width, 0.0);
  }

  TrialResult res;
  auto fail = [&](Outcome code, double t, std::string why) {
    res.outcome.code = code;
    res.outcome.time = t;
    res.outcome.reason = std::move(why);
  };
  auto fault_text = [](Outcome o, double t, const AbcState& cs, const Mat3& R) {
    std::ostringstream os;
    os << outcome_name(o) << " at t = " << t << " s (a_hat u = " << cs.a_hat * cs.u << " m/s^2, tilt "
       << tilt_angle(R) << " rad)";
    return os.str();
  };

  ControlCommand cmd;
  PlantInput in;
  in.force_ext_W = sc.disturbance.force_W;
  in.torque_ext_B = sc.disturbance.torque_B;
  loop.base_input = in;
  ControllerTelemetry tel;
  AbcState cs;  // controller state at t (for V)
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
      truth = scenario_truth(sc, attached);
      if (exact) ctrl.set_oracle(truth);
    }
    RefSample r;
    ArmRefSample ar;
    const MeasuredState meas{t, st.p_W, st.v_W, st.R_WB, st.w_B};
    double u_cmd = 0;
    if (coupled) {
      if (i == 0) {
        initial_abc_state(sc.controller, meas, evaluate_reference(sc.reference, t)).pack(xc);
        xc[AbcState::kSize] = xc[AbcState::kSize + 1] = 0.0;
      }
      in = loop.prepare(t, st, xc);
      r = loop.r0;  // the references the law just used
      ar = loop.ar0;
      if (loop.fault != ControllerFault::kNone) {
        const Outcome o = outcome_of(loop.fault);
        fail(o, t, fault_text(o, t, loop.state0, st.R_WB));
        break;
      }
      const AbcEvaluation& ev = loop.ev0;
      cs = loop.state0;
      u_cmd = loop.u_cmd0;
      tel.a_hat = cs.a_hat;
      tel.d_f_hat = cs.d_f_hat;
      tel.d_tau_hat = cs.d_tau_hat;
      tel.J_v_hat = cs.J_v_hat;
      tel.z1 = ev.z1;
      tel.z2 = ev.z2;
      tel.z3 = ev.z3;
      tel.z4 = ev.z4;
      tel.z_psi = ev.z_psi;
      tel.w_d_B = ev.w_d;
      tel.w_d_dot_B = ev.w_d_dot;
      tel.a_hat_at_bound = ev.a_hat_at_bound;
    } else {
      r = evaluate_reference(sc.reference, t);
      ar = evaluate_arm_reference(sc.arm_motion, sc.reference, t);
      if (i % ctrl_every == 0) {
        if (i == 0) ctrl.reset(meas, r);
        cs = ctrl.state();
        cmd = ctrl.update(meas, r, dt_ctrl);
        if (ctrl.fault() != ControllerFault::kNone) {
          const Outcome o = outcome_of(ctrl.fault());
          fail(o, t, fault_text(o, t, cs, st.R_WB));
          break;
        }
        tel = ctrl.telemetry();
      }
      u_cmd = cmd.u;
      in.u = std::clamp(cmd.u, sc.vehicle.thrust_min, sc.vehicle.thrust_max);
      in.tau_B = cmd.tau_B.cwiseMax(-sc.vehicle.torque_max).cwiseMin(sc.vehicle.torque_max);
      in.joint_torque = sc.vehicle.arm.present ? joints.update(st.alpha, st.alpha_dot, ar, dt) : Vec2::Zero();
    }
    const bool clamped = in.u != u_cmd;

    const double pos_err = (st.p_W - r.p).norm();
    const double yaw = std::atan2(st.R_WB(1, 0), st.R_WB(0, 0));  // 3-2-1 yaw
    const double yaw_err = wrap_angle(yaw - r.psi);
    const double tilt = tilt_angle(st.R_WB);
    const double joint_err = sc.vehicle.arm.present ? (st.alpha - ar.alpha).cwiseAbs().maxCoeff() : 0.0;

    if (sink && i % log_every == 0) {
      double* o = row_.data();
      auto put = [&](const auto& v) {
        for (int k = 0; k < v.size(); ++k) *o++ = v(k);
      };
      auto put1 = [&](double v) { *o++ = v; };
      const Quat q(st.R_WB);
      const Vec3 rpy = euler_zyx(st.R_WB);
      put1(t);
      put(st.p_W);
      put(st.v_W);
      put(rpy);
      put(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()));
      put(st.w_B);
      put(st.alpha);
      put(st.alpha_dot);
      put(ar.alpha);
      put(r.p);
      put(r.v);
      put1(rpy(2));
      put1(r.psi);
      put1(in.u);
      put1(u_cmd);
      put(in.tau_B);
      put(in.joint_torque);
      put1(tel.a_hat);
      put(tel.d_f_hat);
      put(tel.J_v_hat);
      put(tel.d_tau_hat);
      put(tel.z1);
      put(tel.z2);
      put(tel.z3);
      put(tel.z4);
      put1(tel.z_psi);
      put(tel.w_d_B);
      put1(lyapunov_abc(sc.controller, cs, meas, r, truth));
      put(in.force_ext_W);
      put(in.torque_ext_B);
      put1(pos_err);
      put1(yaw_err);
      put1(attached ? 1.0 : 0.0);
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
    bound_time = tel.a_hat_at_bound ? bound_time + dt : 0.0;
    if (bound_time > sc.metrics.max_a_hat_bound_time) {
      fail(Outcome::kAHatAtBound, t, fmt("a_hat held at its projection bound for", bound_time, "s", ">", sc.metrics.max_a_hat_bound_time, t));
      break;
    }
    if (i == n_steps) break;
    if (cancel && i % 1000 == 0 && cancel->load(std::memory_order_relaxed)) {
      res.cancelled = true;
      break;
    }
    acc.add(t, dt, pos_err, yaw_err, in.u, in.tau_B.squaredNorm(), tilt, clamped, tel.a_hat_at_bound, joint_err);
    if (coupled) {
      plant.step_coupled(loop, xc, dt);
      if (sc.controller.project_a_hat) xc[1] = std::clamp(xc[1], sc.controller.a_min, sc.controller.a_max);
      if (loop.fault != ControllerFault::kNone) {
        const Outcome o = outcome_of(loop.fault);
        fail(o, loop.fault_time, fault_text(o, loop.fault_time, loop.state0, st.R_WB));
        break;
      }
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
