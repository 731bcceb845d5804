// The embedded Runge–Kutta pair of Dormand and Prince, 5(4), with its continuous extension
// (Hairer, Nørsett and Wanner, Solving Ordinary Differential Equations I, Sec. II.4 and II.6,
// Table 4.6 and the dense output of their code DOPRI5), for an error-controlled step:
//   k_i = f(t + c_i h, y + h Σ_j a_ij k_j),  i = 1..7,
//   y1 = y + h Σ b_i k_i (order 5, b = a_7j: k7 = f(t + h, y1), "first same as last"),
//   err = h Σ e_i k_i (the difference to the embedded order-4 solution),
//   y(t + θh) = r1 + θ (r2 + (1 − θ)(r3 + θ (r4 + (1 − θ) r5)))  (order 4 for θ ∈ [0, 1]).
// The closed loop is stiff only while the controller is far from its reference
// (docs/SPEED.md), so a step controlled by this error estimate takes small steps
// there and large ones elsewhere.
//
// Y is a fixed-size Eigen vector (no heap allocation in a step). f(t, y) returns dy/dt.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace uamc {

/// One accepted or rejected attempt of dopri5_step.
template <class Y>
struct Dopri5Result {
  Y y1;            // the order-5 solution at t + h
  Y k7;            // f(t + h, y1): the next step's k1 if y1 is accepted unchanged
  Y err;           // h Σ e_i k_i: local error estimate of the order-4 solution
  Y dense[5];      // r1..r5 of the continuous extension
};

/// One Dormand–Prince step from (t, y) with k1 = f(t, y) given.
template <class Y, class F>
Dopri5Result<Y> dopri5_step(double t, const Y& y, const Y& k1, double h, F&& f) {
  // Table 4.6 of Hairer, Nørsett and Wanner.
  constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;
  // Dense output (DOPRI5's CONTD5 coefficients).
  constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                   d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                   d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
  const Y k2 = f(t + c2 * h, (y + h * (a21 * k1)).eval());
  const Y k3 = f(t + c3 * h, (y + h * (a31 * k1 + a32 * k2)).eval());
  const Y k4 = f(t + c4 * h, (y + h * (a41 * k1 + a42 * k2 + a43 * k3)).eval());
  const Y k5 = f(t + c5 * h, (y + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4)).eval());
  const Y k6 = f(t + h, (y + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)).eval());
  Dopri5Result<Y> r;
  r.y1 = y + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
  r.k7 = f(t + h, r.y1);
  r.err = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * r.k7);
  r.dense[0] = y;
  r.dense[1] = r.y1 - y;
  r.dense[2] = h * k1 - r.dense[1];
  r.dense[3] = r.dense[1] - h * r.k7 - r.dense[2];
  r.dense[4] = h * (d1 * k1 + d3 * k3 + d4 * k4 + d5 * k5 + d6 * k6 + d7 * r.k7);
  return r;
}

/// The continuous extension at θ = (t − t0)/h ∈ [0, 1].
template <class Y>
Y dopri5_dense(const Dopri5Result<Y>& r, double theta) {
  const double s = 1.0 - theta;
  return r.dense[0] + theta * (r.dense[1] + s * (r.dense[2] + theta * (r.dense[3] + s * r.dense[4])));
}

/// Weighted RMS norm of an error estimate (Hairer et al., eq. II.4.11): components whose
/// weight mask is 0 (quadrature states, which do not feed back) are left out.
template <class Y>
double dopri5_error_norm(const Y& err, const Y& y0, const Y& y1, double rtol, double atol, const Y& mask) {
  double sum = 0;
  int n = 0;
  for (int i = 0; i < err.size(); ++i) {
    if (mask(i) == 0) continue;
    const double sc = atol + rtol * std::max(std::abs(y0(i)), std::abs(y1(i)));
    sum += (err(i) / sc) * (err(i) / sc);
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

/// The same norm over every component.
template <class Y>
double dopri5_error_norm(const Y& err, const Y& y0, const Y& y1, double rtol, double atol) {
  double sum = 0;
  for (int i = 0; i < err.size(); ++i) {
    const double sc = atol + rtol * std::max(std::abs(y0(i)), std::abs(y1(i)));
    sum += (err(i) / sc) * (err(i) / sc);
  }
  return err.size() > 0 ? std::sqrt(sum / static_cast<double>(err.size())) : 0.0;
}

/// The PI step-size controller of Hairer and Wanner (DOPRI5: β = 0.04, α = 0.2 − 0.75 β,
/// safety 0.9, factor clamped to [0.2, 10]): the next step after an accepted step of error
/// norm `err` (≤ 1) when the previous accepted one had `err_prev`, or after a rejection.
struct Dopri5StepControl {
  double err_prev = 1e-4;
  double next_after_accept(double h, double err) {
    constexpr double beta = 0.04, alpha = 0.2 - 0.75 * beta;
    const double e = std::max(err, 1e-10);
    const double fac = std::clamp(0.9 * std::pow(e, -alpha) * std::pow(err_prev, beta), 0.2, 10.0);
    err_prev = std::max(err, 1e-4);
    return h * fac;
  }
  static double next_after_reject(double h, double err) {
    return h * std::max(0.2, 0.9 * std::pow(err, -0.2));
  }
};

/// The pair as a stepper of AdaptiveDriver (integrate/adaptive_driver.h).
template <class Y>
struct Dopri5Stepper {
  using Result = Dopri5Result<Y>;
  void begin_step(double, const Y&, bool) {}
  template <class F>
  Result step(double t, const Y& y, const Y& k1, double h, F&& f) const { return dopri5_step(t, y, k1, h, f); }
  static Y dense(const Result& r, double theta) { return dopri5_dense(r, theta); }
  static const Y& last_stage(const Result& r) { return r.k7; }
};

}  // namespace uamc
