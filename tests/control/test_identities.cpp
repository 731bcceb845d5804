// Algebraic identities of the control law, checked at random states.
#include <catch2/catch.hpp>
#include <random>

#include "common/math.h"
#include "control/adaptive_backstepping.h"
#include "nominal_closed_loop.h"

using namespace uamc;
using namespace uamc::testing;

namespace {

struct RandomCase {
  ControllerParams k;
  NominalTruth m;
  ClosedLoopState s;
  ReferenceParams ref;
};

// Random state with moderate tilt (< ~35°), random estimates inside the projection bounds,
// a random SPD inertia with products of inertia, and a figure-8 reference at a random time.
RandomCase random_case(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  auto v3 = [&](double s) { return Vec3(s * U(rng), s * U(rng), s * U(rng)); };
  RandomCase c;
  c.k.omega_d_dot = OmegaDotMode::kExact;
  c.k.gamma = (Vec6() << 0.001, 0.002, 0.003, 0.004, 0.005, 0.006).finished();
  Mat3 A;
  for (int i = 0; i < 9; ++i) A.data()[i] = 0.05 * U(rng);
  c.m.J = Vec3(0.03, 0.03, 0.05).asDiagonal();
  c.m.J += 0.3 * A * A.transpose();
  c.m.J(0, 1) = c.m.J(1, 0) = 0.004 * U(rng);
  c.m.a = 1.0 / (1.5 + U(rng) * 0.3);
  c.m.d_f = v3(0.5);
  c.m.d_tau = v3(0.05);
  c.s.x.t = 10.0 * (1.0 + U(rng));
  c.s.x.p_W = v3(2.0);
  c.s.x.v_W = v3(1.0);
  c.s.x.R_WB = rotation_from_euler_zyx(0.5 * U(rng), 0.5 * U(rng), 3.0 * U(rng));
  c.s.x.w_B = v3(1.0);
  const double u = 18.0 + 3.0 * U(rng);
  c.s.c.a_hat = 0.55 + 0.2 * U(rng);
  c.s.c.a_u = c.s.c.a_hat * u;
  c.s.c.d_f_hat = v3(0.3);
  c.s.c.J_v_hat = inertia_to_Jv(c.m.J) * 0.7 + Vec6::Constant(0.002 * U(rng));
  c.s.c.d_tau_hat = v3(0.03);
  return c;
}

double V(const RandomCase& c, const ClosedLoopState& s) {
  return lyapunov_abc(c.k, s.c, s.x, evaluate_reference(c.ref, s.x.t), c.m.as_true());
}

}  // namespace

TEST_CASE("virtual control w_d satisfies eq 20 and the yaw law satisfies eq 39", "[control]") {
  std::mt19937_64 rng(2024);
  for (int n = 0; n < 200; ++n) {
    const RandomCase c = random_case(rng);
    const RefSample r = evaluate_reference(c.ref, c.s.x.t);
    const AbcEvaluation ev = evaluate_abc(c.k, c.s.c, c.s.x, r, nullptr);
    const Vec3 e3 = Vec3::UnitZ();
    const Vec3 sigma = ev.sigma1 + c.k.k_df * ev.sigma2;
    const Mat3 P = Mat3::Identity() - e3 * e3.transpose();
    // (20): â u S(e3) ω_d = −(I − e3e3ᵀ) Rᵀ σ
    const Vec3 lhs = c.s.c.a_u * skew(e3) * ev.w_d;
    const Vec3 rhs = -P * c.s.x.R_WB.transpose() * sigma;
    REQUIRE((lhs - rhs).norm() <= 1e-12 * (1.0 + rhs.norm()));
    // (39): e3ᵀ W⁻¹ ω_d = −kψ zψ + ψ̇_d, with ψ̇ = (sφ ω2 + cφ ω3)/cθ for 3-2-1 angles.
    const Vec3 e = euler_zyx(c.s.x.R_WB);
    const double psi_rate = (std::sin(e(0)) * ev.w_d(1) + std::cos(e(0)) * ev.w_d(2)) / std::cos(e(1));
    REQUIRE(psi_rate == Approx(-c.k.k_psi * ev.z_psi + r.psi_dot).margin(1e-10));
    REQUIRE(ev.z_psi > -kPi);
    REQUIRE(ev.z_psi <= kPi);
  }
}

TEST_CASE("certainty-equivalence w_d_dot is the derivative of w_d along the predicted vector field", "[control]") {
  // Directional central difference of ω_d along the certainty-equivalence field (ã = 0,
  // d̃_f = 0), Richardson-extrapolated: D = (4 D(h/2) − D(h))/3 has truncation O(h⁴). Along
  // this path ω_d has a large third derivative (u̇ is hundreds of N/s at random states), so
  // plain central differences at h = 1e-5 still carry ~1e-5 of truncation error; with
  // Richardson at h = 2e-6 truncation is < 1e-10 and round-off ≈ 1e-9, so 1e-7 relative
  // separates a correct dual-number derivative from any missing or wrong term.
  std::mt19937_64 rng(99);
  for (int n = 0; n < 100; ++n) {
    RandomCase c = random_case(rng);
    c.k.omega_d_dot = OmegaDotMode::kCertaintyEquivalence;
    NominalTruth predicted = c.m;
    predicted.a = c.s.c.a_hat;
    predicted.d_f = c.s.c.d_f_hat;
    const ClosedLoopRate f = closed_loop_rate(c.k, predicted, c.ref, c.s);
    auto central = [&](double h) {
      const ClosedLoopState sp = advance(c.s, f, h), sm = advance(c.s, f, -h);
      const Vec3 wp = virtual_control_w_d(c.k, sp.c, sp.x, evaluate_reference(c.ref, sp.x.t));
      const Vec3 wm = virtual_control_w_d(c.k, sm.c, sm.x, evaluate_reference(c.ref, sm.x.t));
      return Vec3((wp - wm) / (2 * h));
    };
    const double h = 2e-6;
    const Vec3 fd = (4.0 * central(h / 2) - central(h)) / 3.0;
    REQUIRE((fd - f.ev.w_d_dot).norm() <= 1e-7 * (1.0 + fd.norm()));
  }
}

TEST_CASE("Lyapunov derivative equals minus the weighted error norms at random states (Theorem 2 identity)", "[control]") {
  // ERRATA.md, "How to check an implementation": on model (4) with exact ω̇_d and no
  // projection active, dV4ψ/dt = −(k1‖z1‖² + k2‖z2‖² + k3‖z3‖² + k4‖z4‖² + kψ zψ²) at every
  // state. The left side is a central difference of V along the closed-loop vector field
  // (h = 1e-6: truncation ≈ 1e-12 relative, round-off ≈ 1e-10·V/|V̇|). The reference
  // implementation measured a relative residual of 1e-6 with the corrected law, 2e-2 with
  // the paper's sign in (40) and 0.6 with the paper's order in (34): 1e-4 separates them.
  std::mt19937_64 rng(7);
  double worst = 0;
  for (int n = 0; n < 200; ++n) {
    const RandomCase c = random_case(rng);
    const ClosedLoopRate f = closed_loop_rate(c.k, c.m, c.ref, c.s);
    REQUIRE_FALSE(f.ev.a_hat_at_bound);
    const double h = 1e-6;
    const double Vdot = (V(c, advance(c.s, f, h)) - V(c, advance(c.s, f, -h))) / (2 * h);
    const AbcEvaluation& ev = f.ev;
    const double expected = -(c.k.k1 * ev.z1.squaredNorm() + c.k.k2 * ev.z2.squaredNorm() +
                              c.k.k3 * ev.z3.squaredNorm() + c.k.k4 * ev.z4.squaredNorm() +
                              c.k.k_psi * ev.z_psi * ev.z_psi);
    const double rel = std::abs(Vdot - expected) / std::abs(expected);
    worst = std::max(worst, rel);
    INFO("case " << n << ": dV/dt = " << Vdot << ", expected " << expected);
    REQUIRE(rel < 1e-4);
  }
  WARN("worst relative residual of the Lyapunov identity: " << worst);
}

TEST_CASE("paper's printed order in eq 34 breaks the Lyapunov identity", "[control]") {
  // A test that the identity test can fail: replacing the corrected coupling term
  // â u Sᵀ(e3) Rᵀ z3 by the paper's printed â u Rᵀ Sᵀ(e3) z3 leaves a large residual.
  std::mt19937_64 rng(8);
  int large = 0;
  for (int n = 0; n < 50; ++n) {
    const RandomCase c = random_case(rng);
    ClosedLoopRate f = closed_loop_rate(c.k, c.m, c.ref, c.s);
    const Vec3 e3 = Vec3::UnitZ();
    const Mat3& R = c.s.x.R_WB;
    const double au = c.s.c.a_u;
    const Vec3 delta = -au * R.transpose() * skew(e3).transpose() * f.ev.z3 + au * skew(e3).transpose() * R.transpose() * f.ev.z3;
    const Vec3 w_dot_wrong = f.w_dot + c.m.J.ldlt().solve(delta);
    // dV/dt changes by z4ᵀ J Δω̇ = z4ᵀ delta.
    const double expected = -(c.k.k1 * f.ev.z1.squaredNorm() + c.k.k2 * f.ev.z2.squaredNorm() +
                              c.k.k3 * f.ev.z3.squaredNorm() + c.k.k4 * f.ev.z4.squaredNorm() +
                              c.k.k_psi * f.ev.z_psi * f.ev.z_psi);
    f.w_dot = w_dot_wrong;
    const double h = 1e-6;
    const double Vdot = (V(c, advance(c.s, f, h)) - V(c, advance(c.s, f, -h))) / (2 * h);
    if (std::abs(Vdot - expected) / std::abs(expected) > 1e-2) ++large;
  }
  REQUIRE(large > 40);
}
