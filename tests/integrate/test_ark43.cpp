// The IMEX pair ARK4(3)6L[2]SA (integrate/ark43.h): order 4 with the stiff part implicit, order 3
// of its error estimate, and a step far past the explicit stability limit of the stiff part.
#include <catch2/catch.hpp>

#include <cmath>

#include "integrate/ark43.h"

using namespace uamc;

namespace {

using Y2 = Eigen::Vector2d;

// y1' = λ y1 + y2² + sin t, y2' = −y2 + 0.5 sin(y1) (nonlinear, non-autonomous): the linear
// part L = diag(λ, 0) is the implicit one, the rest explicit, so both tableaux and their
// coupling take part.
struct Split {
  double lambda;
  Y2 f(double t, const Y2& y) const { return {lambda * y(0) + y(1) * y(1) + std::sin(t), -y(1) + 0.5 * std::sin(y(0))}; }
  Y2 implicit(double, const Y2& v) const { return {lambda * v(0), 0.0}; }
  Y2 solve(double, double g, const Y2& r) const { return filter(g, r); }
  Y2 filter(double g, const Y2& e) const { return {e(0) / (1 - g * lambda), e(1)}; }
};

Y2 integrate(const Split& s, double t_end, int n, double* last_err = nullptr, Y2 y = Y2(1.0, 0.5)) {
  const double h = t_end / n;
  const auto f = [&](double t, const Y2& x) { return s.f(t, x); };
  Y2 k = f(0, y);
  for (int i = 0; i < n; ++i) {
    const Ark43Result<Y2> r = ark43_step(i * h, y, k, h, f, s);
    y = r.y1;
    k = r.k_end;
    if (last_err) *last_err = r.err.norm();
  }
  return y;
}

}  // namespace

TEST_CASE("ARK4(3) converges with order 4 with its stiff part implicit", "[ark43]") {
  const Split s{-20.0};
  const Y2 ref = integrate(s, 1.0, 4096);
  double prev = 0;
  for (int n : {20, 40, 80}) {
    const double e = (integrate(s, 1.0, n) - ref).norm();
    if (prev > 0) {
      INFO("n = " << n << ": error ratio " << prev / e);
      CHECK(std::log2(prev / e) > 3.6);  // order 4: ratio 16 (2^3.6 = 12)
      CHECK(std::log2(prev / e) < 4.5);
    }
    prev = e;
  }
}

TEST_CASE("the ARK4(3) error estimate of one step is of order 3 (local error h^4)", "[ark43]") {
  const Split s{-20.0};
  double e1 = 0, e2 = 0;
  integrate(s, 0.01, 1, &e1);  // hλ = −0.2 and −0.1: the asymptotic range
  integrate(s, 0.005, 1, &e2);
  INFO("estimate ratio " << e1 / e2);
  CHECK(std::log2(e1 / e2) > 3.5);
  CHECK(std::log2(e1 / e2) < 4.6);
}

TEST_CASE("ARK4(3) stays stable far past the explicit limit of its stiff part", "[ark43]") {
  // λ = −1e5, h = 0.01: hλ = −1000, where the explicit pair alone diverges at once; the
  // L-stable implicit part damps the fast mode, and the solution follows the slow manifold
  // y1 ≈ −(y2² + sin t)/λ, where it starts (an initial layer of 1e-5 s that the coarse step
  // cannot resolve would shift y2 by about 0.5 · 1e-5), as the fine-step run does.
  const Split stiff{-1e5};
  const Y2 y0(0.25 / 1e5, 0.5);
  const Y2 coarse = integrate(stiff, 1.0, 100, nullptr, y0);
  const Y2 fine = integrate(stiff, 1.0, 20000, nullptr, y0);
  REQUIRE(coarse.allFinite());
  INFO("coarse " << coarse.transpose() << ", fine " << fine.transpose());
  CHECK(std::abs(coarse(1) - fine(1)) < 1e-8);
  // The stiff component itself converges with reduced order (the ESDIRK's stage order is 2;
  // Hairer and Wanner II, Sec. IV.15): measured 1.1e-3 relative at hλ = −1000, bounded at 1e-2.
  CHECK(std::abs(coarse(0) - fine(0)) < 1e-2 * std::abs(fine(0)));
  // The same step with L = 0 (the explicit pair alone) blows up.
  const Split explicit_only = stiff;
  const auto f = [&](double t, const Y2& x) { return explicit_only.f(t, x); };
  Y2 y(1.0, 0.5), k = f(0, y);
  for (int i = 0; i < 10; ++i) {
    const Ark43Result<Y2> r = ark43_step(i * 0.01, y, k, 0.01, f, ZeroLinearPart{});
    y = r.y1;
    k = r.k_end;
  }
  CHECK(!(y.norm() < 1e3));
}

TEST_CASE("the ARK4(3)6L[2]SA tableaux satisfy the additive order conditions", "[ark43]") {
  // Every coupled condition up to order 4 for b with both tableaux (Kennedy and Carpenter
  // 2003, Sec. 2: each A in a tree may be aᴱ or aᴵ), up to order 3 for b̂, and c the row sums.
  using namespace ark43;
  using V = Eigen::Matrix<double, kStages, 1>;
  using M = Eigen::Matrix<double, kStages, kStages>;
  M E, I;
  V bv, bh, cv;
  for (int i = 0; i < kStages; ++i) {
    bv(i) = b[i];
    bh(i) = bhat[i];
    cv(i) = c[i];
    for (int j = 0; j < kStages; ++j) E(i, j) = ae[i][j], I(i, j) = ai[i][j];
  }
  const V one = V::Ones();
  CHECK((E * one - cv).norm() < 1e-15);
  CHECK((I * one - cv).norm() < 1e-15);
  CHECK(I(kStages - 1, kStages - 1) == kGamma);
  for (int i = 0; i < kStages; ++i) CHECK(I.row(kStages - 1)(i) == b[i]);  // stiffly accurate
  const V c2 = cv.cwiseProduct(cv), c3 = c2.cwiseProduct(cv);
  for (const V& w : {bv, bh}) {
    const bool fourth = &w == &bv;
    CHECK(std::abs(w.sum() - 1) < 1e-14);
    CHECK(std::abs(w.dot(cv) - 1.0 / 2) < 1e-14);
    CHECK(std::abs(w.dot(c2) - 1.0 / 3) < 1e-14);
    for (const M* A : {&E, &I}) CHECK(std::abs(w.dot(*A * cv) - 1.0 / 6) < 1e-14);
    if (!fourth) continue;
    CHECK(std::abs(w.dot(c3) - 1.0 / 4) < 1e-14);
    for (const M* A : {&E, &I}) {
      CHECK(std::abs(w.cwiseProduct(cv).dot(*A * cv) - 1.0 / 8) < 1e-14);
      CHECK(std::abs(w.dot(*A * c2) - 1.0 / 12) < 1e-14);
      for (const M* B : {&E, &I}) CHECK(std::abs(w.dot(*A * (*B * cv)) - 1.0 / 24) < 1e-14);
    }
  }
  // b̂ is a genuine order-3 weight: it misses an order-4 condition.
  CHECK(std::abs(bh.dot(c3) - 1.0 / 4) + std::abs(bh.dot(E * (E * cv)) - 1.0 / 24) > 1e-4);
}
