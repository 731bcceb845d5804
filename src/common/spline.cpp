#include "common/spline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

namespace uamc {

namespace {

constexpr int kN = PiecewisePolynomial::kCoeffs;

// d^r/dτ^r τ^k at τ: k!/(k-r)! τ^(k-r) (0 for k < r).
double monomial_derivative(int k, int r, double tau) {
  if (k < r) return 0.0;
  double f = 1.0;
  for (int m = k - r + 1; m <= k; ++m) f *= m;
  return f * std::pow(tau, k - r);
}

// kFalling[r][k] = k!/(k-r)!, the factor of τ^(k-r) in d^r/dτ^r τ^k.
struct FallingTable {
  double f[PiecewisePolynomial::kDerivs][kN];
};
constexpr FallingTable make_falling() {
  FallingTable t{};
  for (int r = 0; r < PiecewisePolynomial::kDerivs; ++r)
    for (int k = 0; k < kN; ++k) {
      double f = k >= r ? 1.0 : 0.0;
      for (int m = k - r + 1; m <= k && k >= r; ++m) f *= m;
      t.f[r][k] = f;
    }
  return t;
}
constexpr FallingTable kFallingTable = make_falling();
constexpr const auto& kFalling = kFallingTable.f;

}  // namespace

PiecewisePolynomial::PiecewisePolynomial(std::vector<double> knots, const Eigen::MatrixXd& values)
    : knots_(std::move(knots)), dims_(static_cast<int>(values.cols())) {
  const int n = static_cast<int>(knots_.size());
  if (n < 2 || values.rows() != n || dims_ < 1 || dims_ > kMaxDims) throw std::invalid_argument("PiecewisePolynomial: need >= 2 knots, one value row each");
  for (int i = 0; i + 1 < n; ++i)
    if (!(knots_[i + 1] > knots_[i])) throw std::invalid_argument("PiecewisePolynomial: knots must increase strictly");
  if (!values.allFinite()) throw std::invalid_argument("PiecewisePolynomial: values must be finite");
  const int M = n - 1;  // pieces
  std::vector<Eigen::Triplet<double>> A;
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(kN * M, dims_);
  int row = 0;
  auto h = [&](int i) { return knots_[i + 1] - knots_[i]; };
  // Interpolation at both ends of each piece.
  for (int i = 0; i < M; ++i) {
    A.emplace_back(row, kN * i, 1.0);  // p_i(0) = y_i
    b.row(row++) = values.row(i);
    for (int k = 0; k < kN; ++k) A.emplace_back(row, kN * i + k, 1.0);  // p_i(1) = y_{i+1}
    b.row(row++) = values.row(i + 1);
  }
  // C⁸ at interior knots, in t: p_i^(r)(1)/h_i^r = p_{i+1}^(r)(0)/h_{i+1}^r; scaled by h_i^r.
  for (int i = 0; i + 1 < M; ++i)
    for (int r = 1; r <= 8; ++r) {
      for (int k = r; k < kN; ++k) A.emplace_back(row, kN * i + k, monomial_derivative(k, r, 1.0));
      A.emplace_back(row, kN * (i + 1) + r, -monomial_derivative(r, r, 0.0) * std::pow(h(i) / h(i + 1), r));
      ++row;
    }
  // At rest at both ends: derivatives 1..4 zero.
  for (int r = 1; r <= 4; ++r) {
    A.emplace_back(row++, r, monomial_derivative(r, r, 0.0));
    for (int k = r; k < kN; ++k) A.emplace_back(row, kN * (M - 1) + k, monomial_derivative(k, r, 1.0));
    ++row;
  }
  Eigen::SparseMatrix<double> S(kN * M, kN * M);
  S.setFromTriplets(A.begin(), A.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(S);
  if (lu.info() != Eigen::Success) throw std::invalid_argument("PiecewisePolynomial: singular system");
  const Eigen::MatrixXd c = lu.solve(b);
  coeffs_.resize(M);
  for (int i = 0; i < M; ++i) coeffs_[i] = c.block(kN * i, 0, kN, dims_);
}

PiecewisePolynomial::Derivs PiecewisePolynomial::evaluate_piece(int i, double t) const {
  const double hi = knots_[i + 1] - knots_[i];
  const double tau = (t - knots_[i]) / hi;
  const Eigen::MatrixXd& c = coeffs_[i];
  Derivs d;
  double scale = 1.0;  // 1/h^r
  for (int r = 0; r < kDerivs; ++r) {
    // Horner on the r-th derivative's coefficients k!/(k-r)! c_k.
    Vec v = Vec::Zero(dims_);
    for (int k = kDegree; k >= r; --k) v = v * tau + kFalling[r][k] * c.row(k).transpose();
    d[r] = v * scale;
    scale /= hi;
  }
  return d;
}

PiecewisePolynomial::Derivs PiecewisePolynomial::evaluate(double t) const {
  if (t <= knots_.front() || t >= knots_.back()) {
    Derivs d;
    const int i = t <= knots_.front() ? 0 : pieces() - 1;
    d = evaluate_piece(i, t <= knots_.front() ? knots_.front() : knots_.back());
    for (int r = 1; r < kDerivs; ++r) d[r].setZero();  // held (they are ~1e-15 there)
    return d;
  }
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t);
  const int i = std::min(static_cast<int>(it - knots_.begin()) - 1, pieces() - 1);
  return evaluate_piece(i, t);
}

}  // namespace uamc
