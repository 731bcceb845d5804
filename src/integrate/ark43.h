// The additive Runge–Kutta pair ARK4(3)6L[2]SA of Kennedy and Carpenter (Appl. Numer. Math.
// 44 (2003) 139–181, Table 5 and its embedded weights; the same coefficients as SUNDIALS'
// ARKODE_ARK436L2SA_ERK_6_3_4 / _DIRK_6_3_4) for y' = f(t, y) split as f = (f − L y) + L y,
// with L a linear operator: the explicit tableau aᴱ takes f − L y, the L-stable, stiffly
// accurate ESDIRK tableau aᴵ (γ = 1/4) takes L y. More generally the implicit part may be any
// g(t, y) = L y + w(t) affine in y (the stiff part with its forcing, so that the forcing enters
// at the implicit stages' times); every stage is then one linear solve,
//   Y_i = y + h Σ_{j<i} (aᴱ_ij (F_j − g_j) + aᴵ_ij g_j) + γ h g(t + c_i h, Y_i),
//   g_i = g(t + c_i h, Y_i),  F_i = f(t + c_i h, Y_i),
// and because bᴱ = bᴵ = b the solution and its embedded order-3 error are the explicit-looking
//   y1 = y + h Σ b_i F_i,  err = h Σ (b_i − b̂_i) F_i.
// The splitting is exact for any L (f − L y is not approximated), so L only has to hold the
// stiff part for the step to be stable: here the joint servo (sim/error_controlled_loop.cpp). With L = 0 it
// is the explicit 4(3) pair.
// Dense output: the cubic Hermite interpolant of y, y1, f(t, y), f(t + h, y1) (order 3).
//
// Y is a fixed-size Eigen vector. f(t, y) returns dy/dt; op.implicit(t, v) returns g(t, v),
// op.solve(t, s, r) returns the Y with Y = r + s g(t, Y), op.filter(s, e) returns (I − s L)⁻¹ e;
// op.linearise(t, y, mass_changed) takes L at a step's start (Ark43Stepper).
#pragma once

#include <Eigen/Core>

namespace uamc {

/// One attempt of ark43_step.
template <class Y>
struct Ark43Result {
  Y y1;     // the order-4 solution at t + h
  Y k_end;  // f(t + h, y1): the next step's first stage if y1 is accepted unchanged
  Y err;    // h Σ (b_i − b̂_i) F_i
  Y y0, k0;  // for the dense output
  double h = 0;
};

namespace ark43 {
// Kennedy and Carpenter (2003), ARK4(3)6L[2]SA: c, the ERK and ESDIRK tableaux, b and b̂.
inline constexpr int kStages = 6;
inline constexpr double kGamma = 1.0 / 4;
inline constexpr double c[kStages] = {0, 1.0 / 2, 83.0 / 250, 31.0 / 50, 17.0 / 20, 1};
inline constexpr double ae[kStages][kStages] = {
    {0, 0, 0, 0, 0, 0},
    {1.0 / 2, 0, 0, 0, 0, 0},
    {13861.0 / 62500, 6889.0 / 62500, 0, 0, 0, 0},
    {-116923316275.0 / 2393684061468, -2731218467317.0 / 15368042101831, 9408046702089.0 / 11113171139209, 0, 0, 0},
    {-451086348788.0 / 2902428689909, -2682348792572.0 / 7519795681897, 12662868775082.0 / 11960479115383,
     3355817975965.0 / 11060851509271, 0, 0},
    {647845179188.0 / 3216320057751, 73281519250.0 / 8382639484533, 552539513391.0 / 3454668386233,
     3354512671639.0 / 8306763924573, 4040.0 / 17871, 0}};
inline constexpr double ai[kStages][kStages] = {
    {0, 0, 0, 0, 0, 0},
    {1.0 / 4, 1.0 / 4, 0, 0, 0, 0},
    {8611.0 / 62500, -1743.0 / 31250, 1.0 / 4, 0, 0, 0},
    {5012029.0 / 34652500, -654441.0 / 2922500, 174375.0 / 388108, 1.0 / 4, 0, 0},
    {15267082809.0 / 155376265600, -71443401.0 / 120774400, 730878875.0 / 902184768, 2285395.0 / 8070912, 1.0 / 4, 0},
    {82889.0 / 524892, 0, 15625.0 / 83664, 69875.0 / 102672, -2260.0 / 8211, 1.0 / 4}};
inline constexpr double b[kStages] = {82889.0 / 524892, 0, 15625.0 / 83664, 69875.0 / 102672, -2260.0 / 8211, 1.0 / 4};
inline constexpr double bhat[kStages] = {4586570599.0 / 29645900160, 0, 178811875.0 / 945068544,
                                         814220225.0 / 1159782912, -3700637.0 / 11593932, 61727.0 / 225920};
}  // namespace ark43

/// One step from (t, y) with k1 = f(t, y) given.
template <class Y, class F, class Op>
Ark43Result<Y> ark43_step(double t, const Y& y, const Y& k1, double h, F&& f, const Op& op) {
  using namespace ark43;
  Y F_[kStages], G[kStages];
  F_[0] = k1;
  G[0] = op.implicit(t, y);
  for (int i = 1; i < kStages; ++i) {
    Y r = y;
    for (int j = 0; j < i; ++j) r += h * (ae[i][j] * (F_[j] - G[j]) + ai[i][j] * G[j]);
    const double ti = t + c[i] * h;
    const Y Yi = op.solve(ti, kGamma * h, r);
    F_[i] = f(ti, Yi);
    G[i] = op.implicit(ti, Yi);
  }
  Ark43Result<Y> res;
  res.y1 = y;
  res.err = Y::Zero(y.size());
  for (int i = 0; i < kStages; ++i) {
    res.y1 += (h * b[i]) * F_[i];
    res.err += (h * (b[i] - bhat[i])) * F_[i];
  }
  // The estimate filtered by (I − γ h L)⁻¹ (Hairer and Wanner, Solving ODEs II, eq. IV.8.20,
  // after Shampine): b̂'s stability function tends to −0.15 as hλ → −∞ while b's tends to 0, so
  // the raw estimate of a stiff component is about 0.15 of its deviation and would cut the
  // step to resolve a mode the implicit part already damps; on the non-stiff components the
  // filter changes the estimate by O(h ‖L‖) only where L acts.
  res.err = op.filter(kGamma * h, res.err);
  res.k_end = f(t + h, res.y1);
  res.y0 = y;
  res.k0 = k1;
  res.h = h;
  return res;
}

/// The cubic Hermite interpolant at θ = (t − t0)/h ∈ [0, 1].
template <class Y>
Y ark43_dense(const Ark43Result<Y>& r, double theta) {
  const double t2 = theta * theta, t3 = t2 * theta;
  return (2 * t3 - 3 * t2 + 1) * r.y0 + (r.h * (t3 - 2 * t2 + theta)) * r.k0 + (3 * t2 - 2 * t3) * r.y1 +
         (r.h * (t3 - t2)) * r.k_end;
}

/// L = 0: the explicit pair alone (tests, and a plant or scenario without a joint servo).
struct ZeroLinearPart {
  template <class Y>
  Y implicit(double, const Y& v) const { return Y::Zero(v.size()); }
  template <class Y>
  Y solve(double, double, const Y& r) const { return r; }
  template <class Y>
  Y filter(double, const Y& e) const { return e; }
  template <class Y>
  void linearise(double, const Y&, bool) {}
};

/// The pair as a stepper of AdaptiveDriver (integrate/adaptive_driver.h): L taken by
/// op.linearise at each step's start (`mass_changed`: the system's mass distribution changed
/// there, so any L kept from before is stale).
template <class Y, class Op>
struct Ark43Stepper {
  using Result = Ark43Result<Y>;
  Op op;
  void begin_step(double t, const Y& y, bool mass_changed) { op.linearise(t, y, mass_changed); }
  template <class F>
  Result step(double t, const Y& y, const Y& k1, double h, F&& f) const { return ark43_step(t, y, k1, h, f, op); }
  static Y dense(const Result& r, double theta) { return ark43_dense(r, theta); }
  static const Y& last_stage(const Result& r) { return r.k_end; }
};

}  // namespace uamc
