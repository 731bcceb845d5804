// Closed loop of the controller with model (4) of the paper, as one ODE integrated with
// classical RK4 (no zero-order hold): the setting of Theorems 1 and 2.
#pragma once

#include "common/math.h"
#include "control/adaptive_backstepping.h"
#include "reference/reference.h"

namespace uamc::testing {

struct NominalTruth {
  double a = 1.0 / 1.9;
  Mat3 J = Vec3(0.03, 0.03, 0.05).asDiagonal();
  Vec3 d_f = Vec3(0.3, 0.3, 0.3) / 1.9;
  Vec3 d_tau = Vec3(0.02, -0.01, 0.01);
  TrueParameters as_true() const { return {a, inertia_to_Jv(J), d_f, d_tau}; }
};

struct ClosedLoopState {
  MeasuredState x;  // p, v, R, ω (x.t is the time)
  AbcState c;
};

struct ClosedLoopRate {
  Vec3 p_dot, v_dot, w_dot;
  Vec3 w_B;  // Ṙ = R S(ω)
  AbcState c_dot;
  AbcEvaluation ev;
};

inline ClosedLoopRate closed_loop_rate(const ControllerParams& k, const NominalTruth& m, const ReferenceParams& ref,
                                       const ClosedLoopState& s) {
  const RefSample r = evaluate_reference(ref, s.x.t);
  const TrueParameters truth = m.as_true();
  ClosedLoopRate f;
  f.ev = evaluate_abc(k, s.c, s.x, r, &truth);
  const Vec3 e3 = Vec3::UnitZ();
  f.p_dot = s.x.v_W;
  f.v_dot = kGravity * e3 - m.a * s.c.u() * s.x.R_WB * e3 + m.d_f;                           // (4b)
  f.w_dot = m.J.ldlt().solve(-s.x.w_B.cross(m.J * s.x.w_B) + f.ev.cmd.tau_B + m.d_tau);  // (4d)
  f.w_B = s.x.w_B;
  f.c_dot = f.ev.dot;
  return f;
}

inline ClosedLoopState advance(const ClosedLoopState& s, const ClosedLoopRate& f, double h) {
  ClosedLoopState n = s;
  n.x.t += h;
  n.x.p_W += h * f.p_dot;
  n.x.v_W += h * f.v_dot;
  n.x.R_WB = s.x.R_WB * so3_exp(h * f.w_B);
  n.x.w_B += h * f.w_dot;
  n.c += f.c_dot * h;
  return n;
}

/// One classical RK4 step of the coupled system (rotation by the exponential map of the
/// stage-averaged body rate, then re-orthonormalised).
inline ClosedLoopState rk4_step(const ControllerParams& k, const NominalTruth& m, const ReferenceParams& ref,
                                const ClosedLoopState& s, double h) {
  const ClosedLoopRate k1 = closed_loop_rate(k, m, ref, s);
  const ClosedLoopRate k2 = closed_loop_rate(k, m, ref, advance(s, k1, h / 2));
  const ClosedLoopRate k3 = closed_loop_rate(k, m, ref, advance(s, k2, h / 2));
  const ClosedLoopRate k4 = closed_loop_rate(k, m, ref, advance(s, k3, h));
  ClosedLoopRate avg;
  avg.p_dot = (k1.p_dot + 2 * k2.p_dot + 2 * k3.p_dot + k4.p_dot) / 6;
  avg.v_dot = (k1.v_dot + 2 * k2.v_dot + 2 * k3.v_dot + k4.v_dot) / 6;
  avg.w_dot = (k1.w_dot + 2 * k2.w_dot + 2 * k3.w_dot + k4.w_dot) / 6;
  avg.w_B = (k1.w_B + 2 * k2.w_B + 2 * k3.w_B + k4.w_B) / 6;
  avg.c_dot = k1.c_dot * (1.0 / 6);
  avg.c_dot += k2.c_dot * (2.0 / 6);
  avg.c_dot += k3.c_dot * (2.0 / 6);
  avg.c_dot += k4.c_dot * (1.0 / 6);
  ClosedLoopState n = advance(s, avg, h);
  n.x.R_WB = orthonormalize(n.x.R_WB);
  if (k.project_a_hat) n.c.a_hat = std::clamp(n.c.a_hat, k.a_min, k.a_max);
  return n;
}

}  // namespace uamc::testing
