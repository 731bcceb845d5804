// Wind (mean, Dryden turbulence, 1-cosine gust) and rotor drag: plant/wind.h, plant/external.h.
#include <catch2/catch.hpp>

#include <unsupported/Eigen/FFT>

#include <cmath>
#include <complex>
#include <vector>

#include "common/math.h"
#include "plant/external.h"
#include "plant/wind.h"

using namespace uamc;

namespace {

// Short length scales (altitude 2 m, airspeed 10 m/s: T_u = 1.54 s, T_w = 0.2 s) so that a
// 20 000-s realisation holds many correlation times.
WindParams turbulent(double sample_period) {
  WindParams w;
  w.dryden.enabled = true;
  w.dryden.w20 = 5.0;
  w.dryden.altitude = 2.0;
  w.dryden.airspeed = 10.0;
  w.dryden.sample_period = sample_period;
  return w;
}

std::vector<double> component(const WindField& f, int c) {
  std::vector<double> x(f.num_samples());
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = f.turbulence_sample(c, k);
  return x;
}

// Welch's one-sided PSD (Hann window, 50 % overlap, mean removed per segment), in units²/Hz.
std::vector<double> welch(const std::vector<double>& x, int n, double h) {
  Eigen::FFT<double> fft;
  std::vector<double> win(n), psd(n / 2 + 1, 0.0), seg(n);
  double wsum = 0;
  for (int i = 0; i < n; ++i) {
    win[i] = 0.5 - 0.5 * std::cos(2 * kPi * i / n);
    wsum += win[i] * win[i];
  }
  int count = 0;
  for (std::size_t start = 0; start + n <= x.size(); start += n / 2, ++count) {
    double mean = 0;
    for (int i = 0; i < n; ++i) mean += x[start + i];
    mean /= n;
    for (int i = 0; i < n; ++i) seg[i] = (x[start + i] - mean) * win[i];
    std::vector<std::complex<double>> X;
    fft.fwd(X, seg);
    for (int k = 0; k <= n / 2; ++k) psd[k] += std::norm(X[k]);
  }
  for (int k = 0; k <= n / 2; ++k) psd[k] *= (k == 0 || k == n / 2 ? 1.0 : 2.0) * h / (wsum * count);
  return psd;
}

}  // namespace

TEST_CASE("Dryden low-altitude scales follow MIL-F-8785C", "[plant][wind]") {
  DrydenParams p;
  p.w20 = 15 * 0.514444;  // 15 kt
  p.altitude = 50 * 0.3048;  // 50 ft
  const DrydenScales d = dryden_scales(p);
  const double k = 0.177 + 0.000823 * 50;
  CHECK(d.sigma(2) == Approx(0.1 * p.w20));
  CHECK(d.sigma(0) == Approx(0.1 * p.w20 / std::pow(k, 0.4)));
  CHECK(d.length(2) == Approx(p.altitude));
  CHECK(d.length(0) / 0.3048 == Approx(50 / std::pow(k, 1.2)));
  // Each one-sided spectrum integrates to σ² (trapezoid on a log grid up to 1e5 rad/s).
  for (int c = 0; c < 3; ++c) {
    double integral = 0;
    const int n = 200000;
    const double lo = 1e-6, hi = 1e5;
    for (int i = 0; i < n; ++i) {
      const double a = lo * std::pow(hi / lo, double(i) / n), b = lo * std::pow(hi / lo, double(i + 1) / n);
      integral += 0.5 * (dryden_psd(p, c, a) + dryden_psd(p, c, b)) * (b - a);
    }
    CHECK(integral == Approx(d.sigma(c) * d.sigma(c)).epsilon(2e-3));
  }
}

TEST_CASE("Dryden realisation: variance sigma^2 and Welch PSD within 15 % of the analytic spectrum over two decades", "[plant][wind]") {
  const double h = 0.02;
  const WindParams p = turbulent(h);
  WindField f;
  f.reset(p, 20000.0, NoiseKey{7, 3});
  const DrydenScales d = dryden_scales(p.dryden);
  for (int c = 0; c < 3; ++c) {
    const std::vector<double> x = component(f, c);
    double m = 0, v = 0;
    for (double xi : x) m += xi;
    m /= x.size();
    for (double xi : x) v += (xi - m) * (xi - m);
    v /= x.size() - 1;
    INFO("component " << c << ": variance " << v << ", sigma^2 " << d.sigma(c) * d.sigma(c));
    // Standard error of the variance over 20 000 s with T <= 1.54 s is below 2 %.
    CHECK(v == Approx(d.sigma(c) * d.sigma(c)).epsilon(0.06));

    const int n = 8192;
    const std::vector<double> s = welch(x, n, h);
    const double df = 1.0 / (n * h);
    // Bands of 1/5 decade from 0.02 Hz to 2 Hz; Φ(ω) = S(f) / (2π).
    for (int b = 0; b < 10; ++b) {
      const double f0 = 0.02 * std::pow(10.0, b / 5.0), f1 = 0.02 * std::pow(10.0, (b + 1) / 5.0);
      double est = 0, ref = 0;
      int bins = 0;
      for (int k = static_cast<int>(std::ceil(f0 / df)); k * df < f1; ++k, ++bins) {
        est += s[k] / (2 * kPi);
        ref += dryden_psd(p.dryden, c, 2 * kPi * k * df);
      }
      INFO("band " << f0 << "-" << f1 << " Hz, " << bins << " bins: Welch " << est / bins << ", Dryden " << ref / bins);
      CHECK(est / ref == Approx(1.0).epsilon(0.15));
    }
  }
}

TEST_CASE("the wind realisation is a pure function of (seed, trial, parameters), not of the query times", "[plant][wind]") {
  WindParams p = turbulent(0.01);
  p.mean_W = Vec3(3, -1, 0);
  WindField a, b, other;
  a.reset(p, 20.0, NoiseKey{11, 5});
  b.reset(p, 30.0, NoiseKey{11, 5});  // a longer run: the shared part is the same
  other.reset(p, 20.0, NoiseKey{11, 6});
  // Queried at the stage times of a 0.5-ms RK4 step and of a 0.125-ms one: equal at the common times.
  for (double t = 0; t < 20.0; t += 0.0005) {
    const Vec3 coarse = a.velocity_W(t);
    const Vec3 fine = b.velocity_W(t);
    REQUIRE(coarse == fine);
  }
  CHECK(a.velocity_W(7.3) != other.velocity_W(7.3));
  // Between grid points the wind is the linear interpolation of the grid samples.
  const Vec3 v0 = a.velocity_W(1.00), v1 = a.velocity_W(1.01), vm = a.velocity_W(1.005);
  CHECK((vm - 0.5 * (v0 + v1)).norm() < 1e-12);
}

TEST_CASE("the 1-cosine gust peaks at its amplitude mid-way and is zero outside its duration", "[plant][wind]") {
  WindParams p;
  p.gust.amplitude_W = Vec3(0, 4, 0);
  p.gust.onset = 2.0;
  p.gust.duration = 1.0;
  WindField f;
  f.reset(p, 5.0, {});
  CHECK(f.velocity_W(1.999).isZero(0));
  CHECK(f.velocity_W(3.001).isZero(0));
  CHECK(f.velocity_W(2.5).y() == Approx(4.0));
  CHECK(f.velocity_W(2.25).y() == Approx(2.0));
}

TEST_CASE("rotor drag matches -R D R^T v_air in W, -D v_air in B, and rotates with the frame", "[plant][aero]") {
  const Vec3 D(0.4, 0.3, 0.1);
  const Vec3 v_air(2.0, -1.0, 0.5);
  for (const Vec3& rpy : {Vec3(0, 0, 0), Vec3(0.3, -0.2, 1.1), Vec3(-1.0, 0.7, -2.5)}) {
    const Mat3 R = rotation_from_euler_zyx(rpy(0), rpy(1), rpy(2));
    const Vec3 f_W = rotor_drag_W(R, D, v_air);
    // Frame B: f_B = -D v_air_B.
    const Vec3 f_B = R.transpose() * f_W;
    const Vec3 v_B = R.transpose() * v_air;
    for (int i = 0; i < 3; ++i) CHECK(f_B(i) == Approx(-D(i) * v_B(i)).margin(1e-14));
    // Rotating the world by Q rotates the force: drag(Q R, Q v) = Q drag(R, v).
    const Mat3 Q = rotation_from_euler_zyx(0.2, 0.1, -0.7);
    CHECK((rotor_drag_W(Q * R, D, Q * v_air) - Q * f_W).norm() < 1e-14);
    // Drag dissipates: it never adds power.
    CHECK(f_W.dot(v_air) <= 0);
  }
  // Isotropic D: independent of the attitude.
  const Mat3 R = rotation_from_euler_zyx(0.5, 0.4, 0.3);
  CHECK((rotor_drag_W(R, Vec3::Constant(0.3), v_air) + 0.3 * v_air).norm() < 1e-14);
}

TEST_CASE("external loads: the air-relative velocity uses the wind, and steps and sinusoids add to the constant part", "[plant][aero]") {
  Scenario sc;
  sc.aero.drag = Vec3(0.5, 0.5, 0.2);
  sc.wind.mean_W = Vec3(3, 0, 0);
  sc.disturbance.force_W = Vec3(0.1, 0.2, 0.3);
  sc.disturbance.step_force_W = Vec3(1, 0, 0);
  sc.disturbance.step_time = 2.0;
  sc.disturbance.sine_torque_B = Vec3(0, 0, 0.5);
  sc.disturbance.sine_frequency = 0.25;
  WindField wind;
  wind.reset(sc.wind, 10.0, {});
  const ExternalLoads loads(sc, wind);
  REQUIRE(loads.active());
  PlantState s;
  s.v_W = Vec3(3, 0, 0);  // moving with the air: no drag
  PlantInput in;
  loads.apply(1.0, s, in);
  CHECK((in.force_ext_W - sc.disturbance.force_W).norm() < 1e-15);
  CHECK(in.torque_ext_B.z() == Approx(0.5));  // sin(2π 0.25 1) = 1
  s.v_W.setZero();  // still: the wind blows at 3 m/s along x
  loads.apply(3.0, s, in);
  CHECK(in.force_ext_W.x() == Approx(0.1 + 1.0 + 0.5 * 3));
  Scenario off;
  CHECK_FALSE(ExternalLoads(off, wind).active());
}
