#include "sim/trial_observer.h"


#include <algorithm>
#include <cmath>
#include <sstream>

#include "sim/truth.h"
#include "common/math.h"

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

/// The controller's own state x_c, logged by its named components (Controller::
/// state_components) as `xc_<name>`, after the trial's signals.
SignalSpec state_signal(const SignalSpec& component) {
  SignalSpec s = component;
  s.name = "xc_" + component.name;
  s.description = "controller state: " + component.description;
  return s;
}

std::vector<SignalSpec> trace_signals_of(const Controller& c) {
  std::vector<SignalSpec> r;
  for (const auto& x : head_signals()) r.push_back(x.spec);
  for (const auto& x : c.telemetry_signals()) r.push_back(x);
  for (const auto& x : tail_signals()) r.push_back(x.spec);
  for (const auto& x : c.state_components()) r.push_back(state_signal(x));
  return r;
}

int telemetry_width(const Controller& c) {
  int w = 0;
  for (const auto& x : c.telemetry_signals()) w += x.width;
  return w;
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

std::vector<SignalSpec> trace_signals(const ControllerParams& controller) {
  return trace_signals_of(*make_controller(controller));
}

void fail_trial(TrialResult& res, Outcome code, double t, std::string why) {
  res.outcome.code = code;
  res.outcome.time = t;
  res.outcome.reason = std::move(why);
}

void fail_controller_fault(TrialResult& res, const Controller& c, ControllerFault f, double t, const double* xc,
                           const Mat3& R_WB) {
  const Outcome o = f == ControllerFault::kSingularAttitude ? Outcome::kSingularAttitude
                    : f == ControllerFault::kSingularThrust ? Outcome::kSingularThrust
                                                            : Outcome::kControllerNonFinite;
  std::ostringstream os;
  os << outcome_name(o) << " at t = " << t << " s (" << c.fault_context(xc) << "tilt " << tilt_angle(R_WB) << " rad)";
  fail_trial(res, o, t, os.str());
}

TrialObserver::TrialObserver(const Scenario& sc, const Controller& c, const PlantSide& side, TraceSink* sink,
                             std::vector<double>& row)
    : sc_(sc), side_(side), sink_(sink), row_(row) {
  double p_scale, psi_scale;
  reference_scales(sc, p_scale, psi_scale);
  acc_.reset(sc.metrics, sc.run.duration, p_scale, psi_scale);
  if (a_outside_bounds(sc)) acc_.set_a_outside_bounds();
  head_w_ = width_of(head_signals());
  tel_w_ = telemetry_width(c);
  tail_w_ = width_of(tail_signals());
  xc_w_ = c.num_states();
  if (sink_) {
    sink_->begin(trace_signals_of(c));
    row_.assign(head_w_ + tel_w_ + tail_w_ + xc_w_, 0.0);
    telemetry_ = row_.data() + head_w_;
  }
}

void TrialObserver::end() const {
  if (sink_) sink_->end();
}

bool TrialObserver::observe(const TrialSample& s, bool log_now, bool last, double dt, TrialResult& res) {
  const PlantState& st = s.st;
  const double t = s.t;
  const double u_cmd = s.out.cmd.u;
  const bool clamped = side_.thrust_clamped(u_cmd, s.in);

  const double pos_err = (st.p_W - s.r.p).norm();
  const double yaw = std::atan2(st.R_WB(1, 0), st.R_WB(0, 0));  // 3-2-1 yaw
  const double yaw_err = wrap_angle(yaw - s.r.psi);
  const double tilt = tilt_angle(st.R_WB);
  const double joint_err = sc_.vehicle.arm.present ? (st.alpha - s.ar.alpha).cwiseAbs().maxCoeff() : 0.0;

  if (log_now && sink_) {
    const TrialView view{t, st, s.r, s.ar, s.in, u_cmd, pos_err, yaw_err, s.attached, euler_zyx(st.R_WB), Quat(st.R_WB)};
    put_all(head_signals(), view, row_.data());  // the telemetry between is already written
    put_all(tail_signals(), view, row_.data() + head_w_ + tel_w_);
    std::copy(s.xc, s.xc + xc_w_, row_.data() + head_w_ + tel_w_ + tail_w_);
    sink_->append(row_.data());
  }

  // Failure limits (checked on the state at t).
  const MetricsParams& m = sc_.metrics;
  if (tilt > m.max_tilt) {
    fail_trial(res, Outcome::kTiltLimit, t, fmt("tilt", tilt, "rad", ">", m.max_tilt, t));
    return false;
  }
  if (pos_err > m.max_position_error) {
    fail_trial(res, Outcome::kPositionErrorLimit, t, fmt("position error", pos_err, "m", ">", m.max_position_error, t));
    return false;
  }
  bound_time_ = s.out.a_hat_at_bound ? bound_time_ + dt : 0.0;
  if (bound_time_ > m.max_a_hat_bound_time) {
    fail_trial(res, Outcome::kAHatAtBound, t,
               fmt("a_hat held at its projection bound for", bound_time_, "s", ">", m.max_a_hat_bound_time, t));
    return false;
  }
  if (last) return true;
  acc_.add(t, dt, pos_err, yaw_err, s.in.u, s.in.tau_B.squaredNorm(), tilt, clamped, s.out.a_hat_at_bound, joint_err);
  if (side_.actuators_enabled()) {
    const Wrench allocated = side_.allocated(s.act);
    const double du = s.out.cmd.u - allocated.u;
    acc_.add_actuators(dt, s.act.alloc.saturated, s.act.alloc.f_unconstrained.maxCoeff(), du * du,
                       (s.out.cmd.tau_B - allocated.tau_B).squaredNorm());
  }
  return true;
}

}  // namespace uamc
