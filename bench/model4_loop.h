// The paper's model (4) in closed loop with the adaptive law, as one ODE for the bench
// prototypes (bench/dopri5_prototype.cpp, bench/stiffness_eigenvalues.cpp,
// bench/step_schedule_study.cpp). Not the trial loop: no Bullet, no joint loop, metrics as
// quadratures integrated with the state.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "common/math.h"
#include "integrate/rk4.h"
#include "config/scenario_yaml.h"
#include "control/adaptive_backstepping.h"
#include "plant/nominal_plant.h"
#include "reference/reference.h"

namespace uamc::bench {

// State: p, v, R (row-major), ω | AbcState (kSize) | quadratures ∫|p − p_d|², ∫u², ∫|τ|².
constexpr int kP = 0, kV = 3, kR = 6, kW = 15, kC = 18, kQ = kC + AbcState::kSize, kN = kQ + 3;
using Y = Eigen::Matrix<double, kN, 1>;

struct Loop {
  Scenario sc;
  TrueModelConstants tc;
  long evaluations = 0;

  /// Loads campaigns/scenarios/<name>.yaml of the source tree, payload detached.
  static Loop for_scenario(const std::string& name) {
    Loop L;
    L.sc = load_scenario_file(std::string(UAMC_SOURCE_DIR) + "/campaigns/scenarios/" + name + ".yaml");
    L.tc = nominal_constants(L.sc, false);
    return L;
  }

  // Model (4) (plant/nominal_plant.h) with the law of evaluate_abc, the command clamped to
  // the vehicle's limits as the trial loop does.
  Y f(double t, const Y& x) {
    ++evaluations;
    const Vec3 p = x.segment<3>(kP), v = x.segment<3>(kV), w = x.segment<3>(kW);
    Mat3 R;
    for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = x(kR + i);
    const AbcState cs = project_abc_state(sc.controller, AbcState::unpack(x.data() + kC));
    const RefSample r = evaluate_reference(sc.reference, t);
    const AbcEvaluation ev = evaluate_abc(sc.controller, cs, {t, p, v, R, w}, r, nullptr);
    const double u = std::clamp(ev.cmd.u, sc.vehicle.thrust_min, sc.vehicle.thrust_max);
    const Vec3 tau = ev.cmd.tau_B.cwiseMax(-sc.vehicle.torque_max).cwiseMin(sc.vehicle.torque_max);
    Y d = Y::Zero();
    d.segment<3>(kP) = v;
    d.segment<3>(kV) = kGravity * Vec3::UnitZ() - tc.a * u * R.col(2) + tc.d_f;
    const Mat3 R_dot = R * skew(w);
    for (int i = 0; i < 9; ++i) d(kR + i) = R_dot(i / 3, i % 3);
    d.segment<3>(kW) = tc.J.inverse() * (tau + tc.d_tau - w.cross(tc.J * w));
    ev.dot.pack(d.data() + kC);
    d(kQ) = (p - r.p).squaredNorm();
    d(kQ + 1) = u * u;
    d(kQ + 2) = tau.squaredNorm();
    return d;
  }
  Y initial() const {
    Y x = Y::Zero();
    x.segment<3>(kP) = sc.initial.p_W;
    const Mat3 R = rotation_from_euler_zyx(sc.initial.rpy(0), sc.initial.rpy(1), sc.initial.rpy(2));
    for (int i = 0; i < 9; ++i) x(kR + i) = R(i / 3, i % 3);
    initial_abc_state(sc.controller, {0.0, sc.initial.p_W, sc.initial.v_W, R, sc.initial.w_B},
                      evaluate_reference(sc.reference, 0.0))
        .pack(x.data() + kC);
    return x;
  }
  /// â onto its interval, by the law's own projection (control/adaptive_backstepping.h).
  void project(Y& x) const { project_abc_state(sc.controller, AbcState::unpack(x.data() + kC)).pack(x.data() + kC); }
};

/// The loop's state as a type of this namespace, for integrate/rk4.h (its vector space by ADL).
struct LoopState {
  Y x;
};
inline LoopState rk4_axpy(const LoopState& y, double a, const LoopState& k) { return {y.x + a * k.x}; }
inline LoopState rk4_combine(const LoopState& y, double c, const LoopState& k1, const LoopState& k2, const LoopState& k3,
                             const LoopState& k4) {
  return {y.x + c * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x)};
}

/// Classical RK4 (integrate/rk4.h) from (t0, x) for n steps of h, with â projected after each step.
inline Y rk4_steps(Loop& L, Y x, double t0, double h, long n) {
  for (long i = 0; i < n; ++i) {
    const double t = t0 + i * h;
    x = rk4_step(LoopState{x}, h, [&](int, double off, const LoopState& y) { return LoopState{L.f(t + off, y.x)}; }).x;
    L.project(x);
  }
  return x;
}

/// Relative error of the RMS position error, in %, of state x against ref after T seconds.
inline double rms_error_percent(const Y& x, const Y& ref, double T) {
  const double rms = std::sqrt(x(kQ) / T), rms_ref = std::sqrt(ref(kQ) / T);
  return 100 * std::abs(rms - rms_ref) / rms_ref;
}

/// Relative error of state component i, in %.
inline double relative_error_percent(const Y& x, const Y& ref, int i) {
  return 100 * std::abs(x(i) - ref(i)) / std::abs(ref(i));
}

}  // namespace uamc::bench
