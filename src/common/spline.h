// Interpolating piecewise polynomials smooth enough for the controllers' references.
//
// fit_c8_spline(t, Y) returns, for each column of Y, the piecewise polynomial p of degree 9
// on each interval [t_i, t_{i+1}] with
//   p(t_i) = Y(i, :)                       (interpolation, both ends of every piece),
//   p^(r) continuous at t_1 .. t_{n-2},    r = 1 .. 8 (C⁸ at the interior waypoints),
//   p^(r)(t_0) = p^(r)(t_{n-1}) = 0,       r = 1 .. 4 (at rest: v = a = j = s = 0).
// Among all interpolants with those end conditions it minimises ∫ ‖p⁽⁵⁾‖² dt: on each piece
// the Euler-Lagrange equation is p⁽¹⁰⁾ = 0, and the natural conditions at an interior knot
// are the continuity of p⁽⁵⁾..p⁽⁸⁾ (de Boor, "A Practical Guide to Splines", ch. XIII, the
// spline of order 2k = 10 for k = 5). It is the unconstrained closed form of the polynomial
// QP of Richter, Bry and Roy (ISRR 2013 / Springer 2016), sec. 3, with the cost on the fifth
// derivative instead of the fourth: a minimum-snap spline (degree 7, C⁶) cannot also have
// zero snap at its ends, and a snap step where the trajectory starts or stops holding would
// reach the law's ω̇_d. The derivatives up to snap are therefore continuous everywhere,
// including where p starts and stops holding its end points.
//
// Pieces are written in a local variable τ = (t − t_i)/h_i ∈ [0, 1] (h_i = t_{i+1} − t_i),
// which keeps the linear system well conditioned whatever the time scale; it is solved once,
// sparse (Eigen SparseLU), for all columns at once.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

namespace uamc {

class PiecewisePolynomial {
 public:
  static constexpr int kDegree = 9;
  static constexpr int kCoeffs = kDegree + 1;
  static constexpr int kDerivs = 5;  // value and derivatives 1..4 are returned
  static constexpr int kMaxDims = 4;  // x, y, z, yaw: evaluation allocates nothing
  using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDims, 1>;

  PiecewisePolynomial() = default;

  /// Knots (strictly increasing, at least 2) and values (one row per knot, one column per
  /// dimension, at most kMaxDims). Throws std::invalid_argument on bad input (callers validate user input first).
  PiecewisePolynomial(std::vector<double> knots, const Eigen::MatrixXd& values);

  bool empty() const { return knots_.empty(); }
  int dims() const { return dims_; }
  int pieces() const { return static_cast<int>(knots_.size()) - 1; }
  const std::vector<double>& knots() const { return knots_; }

  /// d[r](k) = d^r p_k / dt^r at t, r = 0..4. Before the first knot the first value is held,
  /// after the last the last value (all derivatives zero there).
  using Derivs = std::array<Vec, kDerivs>;
  Derivs evaluate(double t) const;

  /// The same on piece `i` (0 ≤ i < pieces()) extended to any t: one-sided limits at knots.
  Derivs evaluate_piece(int i, double t) const;

 private:
  std::vector<double> knots_;
  int dims_ = 0;
  // coeffs_[i] is kCoeffs x dims: p_i(τ) = Σ_k coeffs_[i](k, :) τ^k.
  std::vector<Eigen::MatrixXd> coeffs_;
};

}  // namespace uamc
