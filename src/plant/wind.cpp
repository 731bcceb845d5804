#include "plant/wind.h"

#include <algorithm>
#include <cmath>

#include "common/random.h"

namespace uamc {

namespace {

constexpr double kFt = 0.3048;

// Exact discretisation over one period h of the shaping filters, for a unit-variance output.
// First order (u): x' = (-x + q η)/T; x_{k+1} = e x_k + sqrt(1 - e²) n_k, e = exp(-h/T).
// Second order (v, w): x1' = (-x1 + q η)/T, x2' = (x1 - x2)/T, y = √3 x1 + (1 - √3) x2
// (the state space of (1 + √3 T s)/(1 + T s)²); Φ = e^{Ah} = e [1 0; h/T 1] and the
// process covariance Q = ∫_0^h e^{As} B Bᵀ e^{Aᵀs} ds with B = [q/T, 0]ᵀ. With q chosen so
// that the stationary P11 = 1/2 (then Var y = 2 P11 = 1: P12 = P22 = P11/2 solve the
// Lyapunov equation A P + P Aᵀ + B Bᵀ = 0), q²/T² = 1/T.
struct SecondOrder {
  double phi11, phi21, phi22;  // Φ (phi12 = 0)
  double l11, l21, l22;        // Cholesky factor of Q
};

SecondOrder second_order(double T, double h) {
  SecondOrder s{};
  const double e = std::exp(-h / T), r = h / T;
  s.phi11 = e;
  s.phi21 = e * r;
  s.phi22 = e;
  // Q = (1/T) ∫_0^h e^{-2s/T} [1, s/T; s/T, (s/T)²] ds, with a = 2/T:
  const double a = 2.0 / T, ea = std::exp(-a * h);
  const double i0 = (1 - ea) / a;
  const double i1 = (1 - ea * (1 + a * h)) / (a * a);
  const double i2 = (2 - ea * (a * a * h * h + 2 * a * h + 2)) / (a * a * a);
  const double q11 = i0 / T, q12 = i1 / (T * T), q22 = i2 / (T * T * T);
  s.l11 = std::sqrt(q11);
  s.l21 = q12 / s.l11;
  s.l22 = std::sqrt(std::max(q22 - s.l21 * s.l21, 0.0));
  return s;
}

}  // namespace

DrydenScales dryden_scales(const DrydenParams& p) {
  const double h_ft = p.altitude / kFt;
  const double k = 0.177 + 0.000823 * h_ft;
  DrydenScales d;
  const double sw = 0.1 * p.w20;
  const double su = sw / std::pow(k, 0.4);
  d.sigma = Vec3(su, su, sw);
  const double lu = h_ft / std::pow(k, 1.2) * kFt;
  d.length = Vec3(lu, lu, p.altitude);
  return d;
}

double dryden_psd(const DrydenParams& p, int c, double omega) {
  const DrydenScales d = dryden_scales(p);
  const double s2 = d.sigma(c) * d.sigma(c), L = d.length(c), V = p.airspeed;
  const double x = L * omega / V;
  if (c == 0) return s2 * (2 * L / (kPi * V)) / (1 + x * x);
  return s2 * (L / (kPi * V)) * (1 + 3 * x * x) / ((1 + x * x) * (1 + x * x));
}

void WindField::reset(const WindParams& p, double duration, const NoiseKey& key) {
  p_ = p;
  samples_.clear();
  if (!p.dryden.enabled) return;
  // Turbulence axes: u along the horizontal mean wind, w down.
  Vec3 u_dir(p.mean_W.x(), p.mean_W.y(), 0.0);
  u_dir = u_dir.norm() > 0 ? Vec3(u_dir.normalized()) : Vec3::UnitX();
  R_turb_.col(0) = u_dir;
  R_turb_.col(2) = Vec3::UnitZ();
  R_turb_.col(1) = R_turb_.col(2).cross(u_dir);
  const DrydenScales d = dryden_scales(p.dryden);
  const double h = p.dryden.sample_period;
  const std::size_t n = static_cast<std::size_t>(std::ceil(duration / h)) + 2;
  samples_.resize(3 * n);
  const auto normal = [&](std::size_t k, int channel) {
    return standard_normal(key.seed, key.trial, static_cast<std::uint32_t>(k),
                           static_cast<std::uint32_t>(RandomStream::kWindTurbulence) + 2 * channel);
  };
  // u: first order, stationary start N(0, 1).
  {
    const double T = d.length(0) / p.dryden.airspeed, e = std::exp(-h / T), g = std::sqrt(1 - e * e);
    double x = normal(0, 0);
    for (std::size_t k = 0; k < n; ++k) {
      samples_[3 * k] = d.sigma(0) * x;
      x = e * x + g * normal(k + 1, 0);
    }
  }
  // v, w: second order, stationary start with P = [1/2, 1/4; 1/4, 1/4].
  for (int c = 1; c < 3; ++c) {
    const double T = d.length(c) / p.dryden.airspeed;
    const SecondOrder s = second_order(T, h);
    const double r3 = std::sqrt(3.0);
    // Cholesky of the stationary P: l11 = √(1/2), l21 = (1/4)/l11, l22 = √(1/4 − l21²).
    const double p11 = std::sqrt(0.5), p21 = 0.25 / p11, p22 = std::sqrt(0.25 - p21 * p21);
    // Channels 1, 2 (v), 3, 4 (w): two independent normals per step per component.
    const int ch = 1 + 2 * (c - 1);
    const double n1 = normal(0, ch), n2 = normal(0, ch + 1);
    double x1 = p11 * n1, x2 = p21 * n1 + p22 * n2;
    for (std::size_t k = 0; k < n; ++k) {
      samples_[3 * k + c] = d.sigma(c) * (r3 * x1 + (1 - r3) * x2);
      const double m1 = normal(k + 1, ch), m2 = normal(k + 1, ch + 1);
      const double y1 = s.phi11 * x1 + s.l11 * m1;
      const double y2 = s.phi21 * x1 + s.phi22 * x2 + s.l21 * m1 + s.l22 * m2;
      x1 = y1;
      x2 = y2;
    }
  }
}

Vec3 WindField::velocity_W(double t) const {
  Vec3 w = p_.mean_W;
  if (!samples_.empty()) {
    const double x = std::max(t, 0.0) / p_.dryden.sample_period;
    const std::size_t k = std::min(static_cast<std::size_t>(x), num_samples() - 2);
    const double f = x - static_cast<double>(k);
    Vec3 turb;
    for (int c = 0; c < 3; ++c) turb(c) = (1 - f) * samples_[3 * k + c] + f * samples_[3 * (k + 1) + c];
    w += R_turb_ * turb;
  }
  const GustParams& g = p_.gust;
  if (g.duration > 0 && t >= g.onset && t <= g.onset + g.duration)
    w += g.amplitude_W * (0.5 * (1 - std::cos(2 * kPi * (t - g.onset) / g.duration)));
  return w;
}

}  // namespace uamc
