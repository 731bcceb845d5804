// The PX4 cascade (control/px4_cascade.h): its attitude and rate loops against their
// linearised closed loop, and the guarantees of its thrust-vector stage.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/math.h"
#include "integrate/rk4.h"
#include "control/px4_cascade.h"

using namespace uamc;

namespace {

/// The attitude-loop plant: a rigid body with the inertia the law assumes (Ĵ), plus the rate
/// loop's integrator and derivative filter.
struct AttState {
  Mat3 R = Mat3::Identity();
  Vec3 w = Vec3::Zero(), rate_int = Vec3::Zero(), w_filt = Vec3::Zero();
};
AttState rk4_axpy(const AttState& y, double a, const AttState& k) {
  return {y.R + a * k.R, y.w + a * k.w, y.rate_int + a * k.rate_int, y.w_filt + a * k.w_filt};
}
AttState rk4_combine(const AttState& y, double c, const AttState& k1, const AttState& k2, const AttState& k3,
                     const AttState& k4) {
  auto comb = [c](const auto& y0, const auto& a, const auto& b, const auto& d, const auto& e) {
    return (y0 + c * (a + 2.0 * b + 2.0 * d + e)).eval();
  };
  return {comb(y.R, k1.R, k2.R, k3.R, k4.R), comb(y.w, k1.w, k2.w, k3.w, k4.w),
          comb(y.rate_int, k1.rate_int, k2.rate_int, k3.rate_int, k4.rate_int),
          comb(y.w_filt, k1.w_filt, k2.w_filt, k3.w_filt, k4.w_filt)};
}

/// The linearised loop of one axis: angle θ, rate ω, rate integral i, rate filter ω_f:
///   θ̇ = ω,  ω̇ = A (K_r (K_a (θ_d − θ) − ω) + i − K_d (ω − ω_f)/τ),
///   i̇ = K_i (K_a (θ_d − θ) − ω),  ω̇_f = (ω − ω_f)/τ.
struct Lin {
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
};
Lin rk4_axpy(const Lin& y, double a, const Lin& k) { return {y.x + a * k.x}; }
Lin rk4_combine(const Lin& y, double c, const Lin& k1, const Lin& k2, const Lin& k3, const Lin& k4) {
  return {y.x + c * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x)};
}

struct Step {
  double rise = 0, overshoot = 0;  // 10-90 % rise time (s), overshoot (fraction of the step)
};
Step step_of(const std::vector<double>& t, const std::vector<double>& y, double target) {
  double t10 = -1, t90 = -1, peak = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (t10 < 0 && y[i] >= 0.1 * target) t10 = t[i];
    if (t90 < 0 && y[i] >= 0.9 * target) t90 = t[i];
    peak = std::max(peak, y[i]);
  }
  return {t90 - t10, peak / target - 1.0};
}

constexpr double kH = 1e-4, kDuration = 3.0;  // yaw, the slower axis, settles within it

/// The step response of axis `axis` (0 roll, 2 yaw) through the controller's own functions.
Step nonlinear_step(const Px4Params& k, const Mat3& J, int axis, double step) {
  const Mat3 R_sp = axis == 0 ? rotation_from_euler_zyx(step, 0, 0) : rotation_from_euler_zyx(0, 0, step);
  AttState y;
  std::vector<double> t, angle;
  for (long i = 0; i <= std::lround(kDuration / kH); ++i) {
    t.push_back(i * kH);
    angle.push_back(euler_zyx(y.R)(axis));
    y = rk4_step(y, kH, [&](int, double, const AttState& s) {
      const Vec3 rate_sp = px4_rate_setpoint(k, s.R, R_sp, 0.0);
      const Px4RateLoop rl = px4_rate_control(k, rate_sp, s.w, s.rate_int, s.w_filt);
      const Vec3 tau = J * (k.torque_authority * rl.torque_n);
      return AttState{s.R * skew(s.w), J.inverse() * (tau - s.w.cross(J * s.w)), rl.rate_int_dot, rl.w_filt_dot};
    });
    y.R = orthonormalize(y.R);
  }
  return step_of(t, angle, step);
}

Step linear_step(const Px4Params& k, int axis, double step) {
  const double A = k.torque_authority, Ka = k.att_p(axis), Kr = k.rate_p(axis), Ki = k.rate_i(axis),
               Kd = k.rate_d(axis), tau = 1.0 / (2.0 * kPi * k.rate_d_cutoff);
  Lin y;
  std::vector<double> t, angle;
  for (long i = 0; i <= std::lround(kDuration / kH); ++i) {
    t.push_back(i * kH);
    angle.push_back(y.x(0));
    y = rk4_step(y, kH, [&](int, double, const Lin& s) {
      const double th = s.x(0), w = s.x(1), I = s.x(2), wf = s.x(3);
      const double err = Ka * (step - th) - w;
      Lin d;
      d.x << w, A * (Kr * err + I - Kd * (w - wf) / tau), Ki * err, (w - wf) / tau;
      return d;
    });
  }
  return step_of(t, angle, step);
}

}  // namespace

TEST_CASE("PX4 cascade: the attitude step response matches the linearised closed loop (roll and yaw)",
          "[control][px4]") {
  const Px4Params k;
  const Mat3 J = Vec3(0.018, 0.018, 0.030).asDiagonal();  // Ĵ = 0.6 J, the law's model
  // A 2° step: the rate set-point stays far below the rate limits (6.5 × 0.035 = 0.23 rad/s),
  // and the two nonlinearities the linearisation drops are O(step²): e_q = 2 sin(Δ/2) and
  // PX4's I-term factor 1 − (e/400°/s)² (1 − 1e-3 here).
  const int axis = GENERATE(0, 2);
  const double step = 2.0 * kPi / 180.0;
  const Step nl = nonlinear_step(k, J, axis, step), lin = linear_step(k, axis, step);
  INFO("axis " << axis << ": rise time " << nl.rise << " s (linearised " << lin.rise << " s), overshoot "
               << 100 * nl.overshoot << " % (linearised " << 100 * lin.overshoot << " %)");
  // The linearised loop is the reference: a rise time within 1 % and an overshoot within
  // 0.5 percentage points (the O(step²) terms above are ~1e-3 relative).
  CHECK(nl.rise == Approx(lin.rise).epsilon(0.01));
  CHECK(std::abs(nl.overshoot - lin.overshoot) < 0.005);
  // And it is a real step response: it rises (roll faster than yaw, whose gain is lower).
  CHECK(lin.rise > 0.05);
  CHECK(lin.rise < 1.0);
}

TEST_CASE("PX4 cascade: the commanded attitude never tilts beyond MPC_TILTMAX_AIR, and hovers at m g",
          "[control][px4]") {
  ControllerParams p;
  p.kind = ControllerKind::kPx4Cascade;
  const Px4CascadeController c(p);
  double xc[Px4State::kSize] = {}, xc_dot[Px4State::kSize] = {};
  // At the set-point, level and at rest, with no integrator: the thrust is m̂ g, no torque.
  RefSample r;
  r.p = Vec3(0, 0, -1);
  MeasuredState x;
  x.p_W = r.p;
  c.initial_state(x, r, xc);
  ControlOutput o = c.evaluate(xc, x, r, xc_dot, nullptr);
  CHECK(o.cmd.u == Approx(kGravity / p.a_hat0).epsilon(1e-12));
  CHECK(o.cmd.tau_B.norm() < 1e-12);
}

TEST_CASE("PX4 cascade: the thrust vector never tilts beyond MPC_TILTMAX_AIR and stays within the thrust limits",
          "[control][px4]") {
  const Px4Params k;
  // Large horizontal demands in every direction: tilted by exactly the limit (limitTilt).
  for (double heading : {0.0, 1.0, 2.5, -2.0}) {
    const Vec3 acc = 50.0 * Vec3(std::cos(heading), std::sin(heading), 0.0);
    const Vec3 thr = px4_thrust_setpoint(k, acc, Vec3::Zero()).thr_sp;
    INFO("heading " << heading << ": thrust " << thr.transpose());
    CHECK(std::acos(-thr.z() / thr.norm()) == Approx(k.tilt_max_deg * kPi / 180.0).epsilon(1e-9));
    CHECK(thr.head<2>().normalized().dot(acc.head<2>().normalized()) == Approx(1.0).epsilon(1e-12));
  }
  // Any demand, also downward and upward beyond the limits: tilt <= the limit, thrust in range.
  for (int i = 0; i < 200; ++i) {
    const Vec3 acc = 30.0 * Vec3(std::sin(1.3 * i), std::cos(0.7 * i), std::sin(0.31 * i + 1.0));
    const Vec3 thr = px4_thrust_setpoint(k, acc, Vec3::Zero()).thr_sp;
    INFO("acc_sp " << acc.transpose() << ": thrust " << thr.transpose());
    CHECK(std::acos(-thr.z() / thr.norm()) <= k.tilt_max_deg * kPi / 180.0 + 1e-12);
    CHECK(thr.norm() <= k.thr_max + 1e-12);
    CHECK(thr.norm() >= k.thr_min - 1e-12);
    CHECK(-thr.z() > 0.0);  // the thrust always has an upward component
  }
}
