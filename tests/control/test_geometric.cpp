// The geometric controller (Lee, Leok and McClamroch 2010) on its own paper's example: the
// vehicle of Sec. V (m = 4.34 kg, J = diag(0.0820, 0.0845, 0.1377) kg m²) with the paper's
// gains k_x = 16 m, k_v = 5.6 m, k_R = 8.81, k_Ω = 2.54, the law knowing m and J exactly and
// no thrust limit, as in the paper. The closed loop is the rigid body (2)-(5) integrated
// with the generic RK4 step of integrate/rk4.h.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/math.h"
#include "integrate/rk4.h"
#include "control/geometric.h"

using namespace uamc;

namespace {

constexpr double kMass = 4.34;
const Mat3 kJ = Vec3(0.0820, 0.0845, 0.1377).asDiagonal();

ControllerParams lee_gains() {
  ControllerParams k;
  k.kind = ControllerKind::kGeometric;
  k.a_hat0 = 1.0 / kMass;
  k.J_v_hat0 = inertia_to_Jv(kJ);
  k.geometric.k_x = 16 * kMass;
  k.geometric.k_v = 5.6 * kMass;
  k.geometric.k_r = 8.81;
  k.geometric.k_omega = 2.54;
  k.geometric.e_x_max = 1e12;  // the paper has no saturation: s(e_x) = e_x to the last bit here
  return k;
}

struct Body {
  Vec3 p = Vec3::Zero(), v = Vec3::Zero();
  Mat3 R = Mat3::Identity();
  Vec3 w = Vec3::Zero();
};
Body rk4_axpy(const Body& y, double a, const Body& k) { return {y.p + a * k.p, y.v + a * k.v, y.R + a * k.R, y.w + a * k.w}; }
Body rk4_combine(const Body& y, double c, const Body& k1, const Body& k2, const Body& k3, const Body& k4) {
  return {y.p + c * (k1.p + 2.0 * k2.p + 2.0 * k3.p + k4.p), y.v + c * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v),
          y.R + c * (k1.R + 2.0 * k2.R + 2.0 * k3.R + k4.R), y.w + c * (k1.w + 2.0 * k2.w + 2.0 * k3.w + k4.w)};
}

using RefFn = RefSample (*)(double);

/// Case I: the elliptic helix x_d = [0.4 t, 0.4 sin πt, 0.6 cos πt], b1d = [cos πt, sin πt, 0].
RefSample helix(double t) {
  const double w = kPi, s = std::sin(w * t), c = std::cos(w * t);
  RefSample r;
  r.p = Vec3(0.4 * t, 0.4 * s, 0.6 * c);
  r.v = Vec3(0.4, 0.4 * w * c, -0.6 * w * s);
  r.a = Vec3(0, -0.4 * w * w * s, -0.6 * w * w * c);
  r.j = Vec3(0, -0.4 * w * w * w * c, 0.6 * w * w * w * s);
  r.s = Vec3(0, 0.4 * w * w * w * w * s, 0.6 * w * w * w * w * c);
  r.psi = w * t;
  r.psi_dot = w;
  r.psi_ddot = 0;
  return r;
}

/// Case II: hover at the origin, b1d = e1.
RefSample origin(double) { return RefSample{}; }

struct Run {
  std::vector<double> t, ex, psi;  // ‖e_x‖ and Ψ, every 10 ms
};

Run fly(const Body& start, RefFn ref, double duration) {
  const ControllerParams k = lee_gains();
  const GeometricController c(k, false);
  const std::vector<SignalSpec>& sig = c.telemetry_signals();
  int psi_at = 0;
  for (const auto& s : sig) {
    if (s.name == "Psi_R") break;
    psi_at += s.width;
  }
  std::vector<double> tel(32);
  Body y = start;
  const double h = 5e-4;
  Run run;
  const long n = std::lround(duration / h);
  for (long i = 0; i <= n; ++i) {
    const double t = i * h;
    if (i % 20 == 0) {
      const RefSample r = ref(t);
      c.evaluate(nullptr, {t, y.p, y.v, y.R, y.w}, r, nullptr, tel.data());
      run.t.push_back(t);
      run.ex.push_back((y.p - r.p).norm());
      run.psi.push_back(tel[psi_at]);
    }
    y = rk4_step(y, h, [&](int, double off, const Body& s) {
      const ControlOutput o = c.evaluate(nullptr, {t + off, s.p, s.v, s.R, s.w}, ref(t + off), nullptr, nullptr);
      Body d;
      d.p = s.v;
      d.v = kGravity * Vec3::UnitZ() - (o.cmd.u / kMass) * s.R.col(2);                   // eq. (3)
      d.R = s.R * skew(s.w);                                                            // eq. (4)
      d.w = kJ.inverse() * (o.cmd.tau_B - s.w.cross(kJ * s.w));                          // eq. (5)
      return d;
    });
    y.R = orthonormalize(y.R);
  }
  return run;
}

double first_time_below(const Run& r, const std::vector<double>& x, double level) {
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] < level) return r.t[i];
  return INFINITY;
}

}  // namespace

TEST_CASE("Lee et al. Case I: the elliptic helix is tracked, position and attitude errors converge to zero",
          "[control][geometric][paper]") {
  const Run r = fly(Body{}, helix, 10.0);
  INFO("|e_x|(0) = " << r.ex.front() << " m, Psi(0) = " << r.psi.front() << ", |e_x|(5 s) = " << r.ex[500]
                     << ", |e_x|(10 s) = " << r.ex.back() << ", Psi(10 s) = " << r.psi.back());
  CHECK(r.ex.front() == Approx(0.6));  // x(0) = 0, x_d(0) = [0, 0, 0.6]
  CHECK(r.ex[500] < 1e-2);
  CHECK(r.ex.back() < 1e-4);
  CHECK(r.psi.back() < 1e-8);
  // Exponential convergence (Prop. 2): the error keeps shrinking by a factor over each second.
  CHECK(r.ex[1000] < 0.1 * r.ex[600]);
}

TEST_CASE("Lee et al. Case II: the vehicle recovers from an initial attitude error of 178 degrees",
          "[control][geometric][paper]") {
  Body b;
  b.R << 1, 0, 0, 0, -0.9995, -0.0314, 0, 0.0314, -0.9995;  // Sec. V, Case II: R(0)
  const double angle = std::acos((b.R.trace() - 1) / 2) * 180 / kPi;
  const Run r = fly(b, origin, 10.0);
  const double t1 = first_time_below(r, r.psi, 1.0);
  INFO("initial attitude error " << angle << " deg, Psi(0) = " << r.psi.front() << ", Psi < 1 from t = " << t1
                                 << " s, |e_x|(10 s) = " << r.ex.back() << " m, Psi(10 s) = " << r.psi.back());
  CHECK(angle == Approx(178.19).margin(0.01));
  CHECK(r.psi.front() > 1.99);  // Prop. 3's region 1 <= Psi(0) < 2, outside Prop. 2's
  // Prop. 3: the attitude enters Psi < 1 in finite time; then the errors converge.
  CHECK(t1 < 2.0);
  CHECK(r.psi.back() < 1e-8);
  CHECK(r.ex.back() < 1e-3);
}
