#include "sim/dopri5_loop.h"


#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/Core>
#include <Eigen/LU>

#include "sim/truth.h"
#include "common/ark43.h"
#include "common/dopri5.h"
#include "reference/reference.h"

namespace uamc {

namespace {

/// The integrated vector: the plant's flat state, then the loop's states. Bounded size, so
/// no heap allocation in a step.
constexpr int kMaxN = Plant::kMaxFlatStates + StageController::kMaxStates;
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxN, 1>;

std::string step_reason(double t, double h, double min_step, double err) {
  std::ostringstream os;
  os << "step_size_underflow at t = " << t << " s: the error control asks for a step of " << h
     << " s < physics.min_step = " << min_step << " s (error norm " << err << " of the last attempt)";
  return os.str();
}

/// physics.integrator dopri5: Dormand–Prince 5(4), first same as last.
struct Dopri5Method {
  using Result = Dopri5Result<Vec>;
  void begin_step(double, const Vec&, bool) {}
  template <class F>
  Result step(double t, const Vec& y, const Vec& k1, double h, F&& f) const { return dopri5_step(t, y, k1, h, f); }
  static Vec dense(const Result& r, double theta) { return dopri5_dense(r, theta); }
  static const Vec& last_stage(const Result& r) { return r.k7; }
};

/// The joint servo as the implicit part of the IMEX step: g(t, v) = U (Vᵀ v + w(t)), the
/// plant's response to the joint PID's torque where that torque is linear. U_j = ∂(dy/dt)/∂τ_j
/// is the response to a unit torque at joint j (Plant::flat_joint_torque_response, the loop's
/// rows zero); Vᵀ v = ∂τ/∂y v is the PID's gradient (CoupledLoop::joint_gradient: −kp, −kd, ki
/// on α_j, α̇_j, ∫e_j) and w(t) its reference part (CoupledLoop::joint_reference_torque:
/// kp α_d + kd α̇_d + kff α̈_d), for the joints that do not saturate at the step's start.
/// L = U Vᵀ has rank 2, so Y = r + s g(t, Y) is Y = r + s U z with
/// z = (I₂ − s VᵀU)⁻¹ (Vᵀ r + w(t)) (Woodbury): one 2x2 solve per stage. The measured fast
/// mode it holds: docs/SPEED.md, "Why Fig. 4 is slower".
class JointServoOperator {
 public:
  JointServoOperator(Plant& plant, const CoupledLoop& loop, int np, int n)
      : plant_(plant), loop_(loop), np_(np), n_(n), off_(np + loop.joint_integral_offset()) {}
  /// L at (t, y). U depends on the configuration only (the dynamics are affine in τ with the
  /// coefficient M(q)⁻¹), so it is kept while the joint angles and the attitude stay within
  /// kRefresh of where it was taken and the mass distribution is the same (`mass_changed`:
  /// the payload switched); any L gives the exact splitting, a stale U only damps the joint
  /// mode less exactly. The gradient V is taken at every step (the PID may saturate).
  /// kRefresh = 0.05 rather than 0.01: the same steps and metrics at rtol 1e-5 on Fig. 4-6
  /// over 100 s, 3-19 % less CPU (docs/PHYSICS_STEP.md, "physics.integrator: ark4").
  void linearise(double t, const Vec& y, bool mass_changed) {
    constexpr double kRefresh = 5e-2;  // rad
    const PlantState s = plant_.flat_view(y.data(), t);
    if (mass_changed || !have_u_ || (s.alpha - alpha_u_).lpNorm<Eigen::Infinity>() > kRefresh ||
        (s.R_WB - R_u_).lpNorm<Eigen::Infinity>() > kRefresh) {
      double d[2 * Plant::kMaxFlatStates];
      plant_.flat_joint_torque_response(y.data(), d);
      for (int j = 0; j < 2; ++j) {
        U_[j] = Vec::Zero(n_);
        std::copy(d + j * np_, d + (j + 1) * np_, U_[j].data());
      }
      have_u_ = true;
      alpha_u_ = s.alpha;
      R_u_ = s.R_WB;
    }
    g_ = loop_.joint_gradient(t, s, y.data() + np_);
    for (int j = 0; j < 2; ++j) VU_.col(j) = vt(U_[j]);
  }
  Vec implicit(double t, const Vec& v) const {
    const Vec2 z = vt(v) + w(t);
    return U_[0] * z(0) + U_[1] * z(1);
  }
  Vec solve(double t, double s, const Vec& r) const {
    const Vec2 z = resolvent(s) * (vt(r) + w(t));
    return r + s * (U_[0] * z(0) + U_[1] * z(1));
  }
  Vec filter(double s, const Vec& e) const {
    const Vec2 z = resolvent(s) * (s * vt(e));
    return e + U_[0] * z(0) + U_[1] * z(1);
  }

 private:
  Eigen::Matrix2d resolvent(double s) const { return (Eigen::Matrix2d::Identity() - s * VU_).inverse(); }  // (I₂ − s VᵀU)⁻¹
  Vec2 w(double t) const {  // the reference part, for the joints whose torque is linear
    const Vec2 c = loop_.joint_reference_torque(t);
    return Vec2(g_.d_alpha_dot(0) != 0 ? c(0) : 0.0, g_.d_alpha_dot(1) != 0 ? c(1) : 0.0);
  }
  Vec2 vt(const Vec& v) const {
    Vec2 a, ad;
    plant_.flat_joints(v.data(), a, ad);
    return g_.d_alpha.cwiseProduct(a) + g_.d_alpha_dot.cwiseProduct(ad) +
           g_.d_integral.cwiseProduct(Vec2(v(off_), v(off_ + 1)));
  }
  Plant& plant_;
  const CoupledLoop& loop_;
  const int np_, n_, off_;  // off_: the joint integrals in the integrated vector
  JointPidGradient g_;
  Vec U_[2];
  Eigen::Matrix2d VU_ = Eigen::Matrix2d::Zero();
  bool have_u_ = false;
  Vec2 alpha_u_ = Vec2::Zero();  // where U was taken
  Mat3 R_u_ = Mat3::Identity();
};

/// physics.integrator ark4: ARK4(3)6L[2]SA with the joint servo implicit (common/ark43.h).
struct Ark4Method {
  using Result = Ark43Result<Vec>;
  JointServoOperator op;
  void begin_step(double t, const Vec& y, bool mass_changed) { op.linearise(t, y, mass_changed); }
  template <class F>
  Result step(double t, const Vec& y, const Vec& k1, double h, F&& f) const { return ark43_step(t, y, k1, h, f, op); }
  static Vec dense(const Result& r, double theta) { return ark43_dense(r, theta); }
  static const Vec& last_stage(const Result& r) { return r.k_end; }
};

}  // namespace

std::vector<double> step_breakpoints(const Scenario& sc, double end) {
  std::vector<double> b;
  const auto add = [&b](std::initializer_list<double> xs) {  // (not b.insert: GCC 12's -Wstringop-overflow)
    for (const double x : xs) b.push_back(x);
  };
  const ReferenceParams& ref = sc.reference;
  const PickPlaceParams& q = ref.get<PickPlaceParams>();
  if (ref.kind == kind_id<PickPlace>)
    add({q.t_dip1, q.t_dip1 + q.dip_duration, q.t_transfer, q.t_arrive2, q.t_dip2,
                       q.t_dip2 + q.dip_duration, q.t_final, q.t_grasp, q.t_release});
  if (sc.arm_motion.kind == ArmMotionKind::kPickPlace)
    add({0.5 * (q.t_extend1 + q.t_retract_arm1), 0.5 * (q.t_retract_arm1 + q.t_extend2),
                       0.5 * (q.t_extend2 + q.t_retract_arm2)});
  if (ref.kind == kind_id<PointToPoint>) {
    const PointToPointParams& p2p = ref.get<PointToPointParams>();
    add({p2p.t0, p2p.t0 + p2p.duration});
  }
  const DisturbanceParams& d = sc.disturbance;
  if (!d.step_force_W.isZero() || !d.step_torque_B.isZero()) b.push_back(d.step_time);
  if (sc.actuators.enabled && sc.actuators.loe.rotor != RotorId::kNone) b.push_back(sc.actuators.loe.time);
  const GustParams& g = sc.wind.gust;
  if (g.duration > 0) add({g.onset, g.onset + g.duration});
  const DrydenParams& w = sc.wind.dryden;
  if (w.enabled && w.sample_period > 0)
    for (long k = 1; k * w.sample_period < end; ++k) b.push_back(k * w.sample_period);
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  b.erase(std::remove_if(b.begin(), b.end(), [&](double x) { return !(x > 0 && x < end); }), b.end());
  return b;
}

namespace {

template <class Method>
double run_loop(const ErrorControlledTrial& tr, TrialResult& res, Method& method) {
  const Scenario& sc = tr.sc;
  const PhysicsParams& ph = sc.physics;
  Plant& plant = tr.plant;
  CoupledLoop& loop = tr.loop;
  const double dt = ph.dt;  // the sample period
  const long n_samples = std::lround(sc.run.duration / dt);
  const double t_end = static_cast<double>(n_samples) * dt;  // the last sample, as in the fixed-step loop
  const double eps = 1e-9 * dt;                                // sample times within eps coincide
  const long log_every = sc.run.log_period <= 0 ? 1 : std::max(1L, std::lround(sc.run.log_period / dt));
  const int np = plant.flat_size(), n = np + loop.num_states();
  IntegratorStats& stats = res.stats;

  Vec y = Vec::Zero(n);
  plant.get_flat(y.data());
  double* xc = y.data() + np;
  {
    const PlantState s0 = plant.state();
    tr.ctrl.initial_state({0.0, s0.p_W, s0.v_W, s0.R_WB, s0.w_B}, evaluate_reference(sc.reference, 0.0), xc);
    if (tr.side.num_states() > 0) {  // the motors start in steady state for the first command
      loop.prepare(0.0, s0, xc, nullptr);
      tr.side.initial_states(loop.out0.cmd, xc + loop.motor_offset());
    }
  }
  bool attached = payload_attached(sc.reference, 0.0);

  // The closed loop's right-hand side at (t, y): the loop's inputs at the stage state, then
  // the plant's derivative under them (stage index 1: CoupledLoop neither caches nor records).
  const auto f = [&](double t, const Vec& yy) {
    Vec dy(n);
    const PlantState s = plant.flat_view(yy.data(), t);
    const PlantInput in = loop.evaluate(1, t, s, yy.data() + np, dy.data() + np);
    plant.flat_derivative(yy.data(), in, dy.data());
    ++stats.evaluations;
    return dy;
  };

  // One sample at t_k (k = 0..n_samples) from the state yk: what the fixed-step loop does at
  // its step k before stepping. False when the trial ends there.
  const auto sample = [&](long k, double tk, const Vec& yk) {
    if (!yk.allFinite()) {
      fail_trial(res, Outcome::kNonFiniteState, tk, "plant state is not finite at t = " + std::to_string(tk) + " s");
      return false;
    }
    const PlantState st = plant.flat_view(yk.data(), tk);
    const bool log_now = tr.obs.logging() && k % log_every == 0;
    loop.fault = ControllerFault::kNone;
    const PlantInput in = loop.prepare(tk, st, yk.data() + np, log_now ? tr.obs.telemetry() : nullptr);
    if (loop.fault != ControllerFault::kNone) {
      fail_controller_fault(res, tr.ctrl, loop.fault, tk, yk.data() + np, st.R_WB);
      return false;
    }
    const bool last = k == n_samples;
    return tr.obs.observe({tk, st, loop.r0, loop.ar0, in, loop.out0, loop.act0, attached, yk.data() + np}, log_now, last, dt,
                         res) &&
           !last;
  };

  std::vector<double> stops = step_breakpoints(sc, t_end);
  stops.push_back(t_end);
  std::size_t next_stop = 0;
  double t = 0;
  long k = 0;  // the next sample
  if (!sample(k++, 0.0, y)) return 0.0;
  Vec k1 = f(0.0, y);
  method.begin_step(0.0, y, true);
  double h = std::min(ph.max_step, dt);
  Dopri5StepControl control;
  while (true) {
    const double t_stop = stops[next_stop];
    const bool land = t + h >= t_stop - eps;  // this step ends on the stop
    const double hh = land ? t_stop - t : h;
    loop.fault = ControllerFault::kNone;
    const typename Method::Result r = method.step(t, y, k1, hh, f);
    const bool faulted = loop.fault != ControllerFault::kNone;
    const double err = faulted ? std::numeric_limits<double>::infinity()
                               : dopri5_error_norm(r.err, y, r.y1, ph.rtol, ph.atol);
    if (!(err <= 1.0)) {  // rejected (also a NaN norm): the plant's state is unchanged
      ++stats.rejected;
      h = std::isfinite(err) ? Dopri5StepControl::next_after_reject(hh, err) : 0.25 * hh;
      if (h >= ph.min_step) continue;
      const PlantState st = plant.flat_view(y.data(), t);
      if (faulted)
        fail_controller_fault(res, tr.ctrl, loop.fault, loop.fault_time, xc, st.R_WB);
      else if (std::isnan(err) || !r.y1.allFinite())
        fail_trial(res, Outcome::kNonFiniteState, t,
                   "the closed loop's derivative is not finite for every step down to physics.min_step at t = " +
                       std::to_string(t) + " s");
      else
        fail_trial(res, Outcome::kStepSizeUnderflow, t, step_reason(t, h, ph.min_step, err));
      return t;
    }
    const double t1 = land ? t_stop : t + hh;
    for (; k <= n_samples && static_cast<double>(k) * dt < t1 - eps; ++k) {  // samples inside the step
      const double tk = static_cast<double>(k) * dt;
      if (!sample(k, tk, Method::dense(r, (tk - t) / hh))) return tk;
    }
    ++stats.accepted;
    if (!land) {
      stats.min_step = stats.accepted == 1 ? hh : std::min(stats.min_step, hh);
      stats.max_step = std::max(stats.max_step, hh);
    }
    y = r.y1;
    t = t1;
    Vec projected = y;
    tr.ctrl.project(projected.data() + np);
    bool moved = projected != y;  // â held at its bound: the last stage is not f(t, y)
    bool switched = false;        // the payload switched: the mass distribution changed
    plant.set_flat(projected.data(), t);  // the plant normalises its rotation
    plant.get_flat(projected.data());
    y = projected;
    if (land) {
      ++next_stop;
      const bool now_attached = payload_attached(sc.reference, t);
      if (now_attached != attached) {  // the grasp or release: the mass distribution changes here
        attached = now_attached;
        plant.set_payload_attached(attached);
        tr.ctrl.set_truth(scenario_truth(sc, attached));
        moved = switched = true;
      }
    }
    if (k <= n_samples && std::abs(static_cast<double>(k) * dt - t) <= eps) {
      if (!sample(k, t, y)) return t;
      ++k;
    }
    if (t >= t_end - eps) return t;
    // First same as last, unless the projection or an event changed the right-hand side.
    k1 = moved ? f(t, y) : Method::last_stage(r);
    method.begin_step(t, y, switched);
    const double h_next = std::min(control.next_after_accept(hh, err), ph.max_step);
    h = land && hh < h ? std::max(h_next, h) : h_next;  // a step cut by a stop does not shrink the next
    if (h < ph.min_step) {
      fail_trial(res, Outcome::kStepSizeUnderflow, t, step_reason(t, h, ph.min_step, err));
      return t;
    }
    if (tr.cancel && stats.accepted % 64 == 0 && tr.cancel->load(std::memory_order_relaxed)) {
      res.cancelled = true;
      return t;
    }
  }
}

}  // namespace

double run_error_controlled_loop(const ErrorControlledTrial& tr, TrialResult& res) {
  if (tr.sc.physics.integrator == BulletIntegrator::kArk4) {
    Ark4Method m{JointServoOperator(tr.plant, tr.loop, tr.plant.flat_size(), tr.plant.flat_size() + tr.loop.num_states())};
    return run_loop(tr, res, m);
  }
  Dopri5Method m;
  return run_loop(tr, res, m);
}

}  // namespace uamc

namespace uamc {

Dopri5HeldSteps::Dopri5HeldSteps(const Scenario& sc, Plant& plant, double end)
    : ph_(sc.physics), plant_(plant), stops_(step_breakpoints(sc, end)), h_(std::min(sc.physics.max_step, sc.physics.dt)) {}

bool Dopri5HeldSteps::advance(StageController& stage, double* x, double t, double dt, TrialResult& res) {
  const int np = plant_.flat_size(), nx = stage.num_states(), n = np + nx;
  const double t_end = t + dt;
  const double eps = 1e-9 * dt;  // times within eps coincide (as in run_error_controlled_loop)
  IntegratorStats& stats = res.stats;
  Vec y(n);
  plant_.get_flat(y.data());
  std::copy(x, x + nx, y.data() + np);
  // The right-hand side with the held command and torques: the stage sets the motors' and
  // the loads' part of the inputs at the stage state (stage index 1: not a step's start).
  const auto f = [&](double tt, const Vec& yy) {
    Vec dy(n);
    const PlantState s = plant_.flat_view(yy.data(), tt);
    const PlantInput in = stage.evaluate(1, tt, s, yy.data() + np, dy.data() + np);
    plant_.flat_derivative(yy.data(), in, dy.data());
    ++stats.evaluations;
    return dy;
  };
  double tc = t;
  Vec k1 = f(tc, y);  // the held inputs changed at t: no first-same-as-last across samples
  while (true) {
    while (next_ < stops_.size() && stops_[next_] <= tc + eps) ++next_;
    const double t_stop = next_ < stops_.size() && stops_[next_] < t_end - eps ? stops_[next_] : t_end;
    const bool land = tc + h_ >= t_stop - eps;  // this step ends on the stop
    const double hh = land ? t_stop - tc : h_;
    const Dopri5Result<Vec> r = dopri5_step(tc, y, k1, hh, f);
    const double err = dopri5_error_norm(r.err, y, r.y1, ph_.rtol, ph_.atol);
    if (!(err <= 1.0)) {  // rejected (also a NaN norm): the plant's state is unchanged
      ++stats.rejected;
      h_ = std::isfinite(err) ? Dopri5StepControl::next_after_reject(hh, err) : 0.25 * hh;
      if (h_ >= ph_.min_step) continue;
      if (std::isnan(err) || !r.y1.allFinite())
        fail_trial(res, Outcome::kNonFiniteState, tc,
                   "the plant's derivative is not finite for every step down to physics.min_step at t = " +
                       std::to_string(tc) + " s");
      else
        fail_trial(res, Outcome::kStepSizeUnderflow, tc, step_reason(tc, h_, ph_.min_step, err));
      return false;
    }
    ++stats.accepted;
    if (!land) {
      stats.min_step = stats.min_step == 0 ? hh : std::min(stats.min_step, hh);
      stats.max_step = std::max(stats.max_step, hh);
    }
    tc = land ? t_stop : tc + hh;
    y = r.y1;
    plant_.set_flat(y.data(), tc);  // the plant normalises its rotation
    plant_.get_flat(y.data());
    const double h_next = std::min(control_.next_after_accept(hh, err), ph_.max_step);
    h_ = land && hh < h_ ? std::max(h_next, h_) : h_next;  // a step cut by a stop does not shrink the next
    if (tc >= t_end - eps) break;
    if (h_ < ph_.min_step) {
      fail_trial(res, Outcome::kStepSizeUnderflow, tc, step_reason(tc, h_, ph_.min_step, err));
      return false;
    }
    k1 = land ? f(tc, y) : r.k7;  // a breakpoint may change the right-hand side
  }
  std::copy(y.data() + np, y.data() + n, x);
  return true;
}

}  // namespace uamc
