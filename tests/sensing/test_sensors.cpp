// The measurement model (sensing/sensors.h): noise and bias statistics, quantisation, the
// transport delay in whole steps, and independence of the realisation from physics.dt.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <vector>

#include "common/math.h"
#include "sensing/sensors.h"

using namespace uamc;

namespace {

StateSample at_rest() {
  StateSample s;
  s.p_W = Vec3(1, 2, -3);
  s.v_W = Vec3(0.5, -0.5, 0.1);
  s.R_WB = rotation_from_euler_zyx(0.1, -0.2, 0.3);
  s.w_B = Vec3(0.01, 0.02, -0.03);
  return s;
}

struct Moments {
  Vec3 mean = Vec3::Zero(), sd = Vec3::Zero();
};

template <class F>
Moments moments(int n, F&& sample) {
  std::vector<Vec3> x(n);
  Moments m;
  for (int i = 0; i < n; ++i) m.mean += (x[i] = sample(i));
  m.mean /= n;
  for (const Vec3& xi : x) m.sd += (xi - m.mean).cwiseAbs2();
  m.sd = (m.sd / (n - 1)).cwiseSqrt();
  return m;
}

}  // namespace

TEST_CASE("sensor noise has the configured per-axis sigma, zero mean, and independent axes", "[sensing]") {
  SensorParams p;
  p.enabled = true;
  p.position_sigma = Vec3(0.01, 0.02, 0.05);
  p.velocity_sigma = Vec3(0.1, 0.1, 0.2);
  p.gyro_sigma = Vec3(0.003, 0.004, 0.005);
  p.attitude_sigma = Vec3(0.01, 0.01, 0.02);
  p.sample_period = 0.0025;
  const double dt = 0.0025;
  Sensors s;
  s.reset(p, dt, NoiseKey{3, 9});
  const StateSample x = at_rest();
  const int n = 40000;  // SE of a standard deviation: 0.35 %
  std::vector<StateSample> m(n);
  for (int i = 0; i < n; ++i) {
    s.record(i, x);
    m[i] = s.measure(i, i * dt);
  }
  const Moments mp = moments(n, [&](int i) { return Vec3(m[i].p_W - x.p_W); });
  const Moments mv = moments(n, [&](int i) { return Vec3(m[i].v_W - x.v_W); });
  const Moments mw = moments(n, [&](int i) { return Vec3(m[i].w_B - x.w_B); });
  const Moments mr = moments(n, [&](int i) {
    const Eigen::AngleAxisd aa(Mat3(x.R_WB.transpose() * m[i].R_WB));
    return Vec3(aa.angle() * aa.axis());
  });
  for (int c = 0; c < 3; ++c) {
    CHECK(mp.sd(c) == Approx(p.position_sigma(c)).epsilon(0.02));
    CHECK(mv.sd(c) == Approx(p.velocity_sigma(c)).epsilon(0.02));
    CHECK(mw.sd(c) == Approx(p.gyro_sigma(c)).epsilon(0.02));
    CHECK(mr.sd(c) == Approx(p.attitude_sigma(c)).epsilon(0.02));
    CHECK(std::abs(mp.mean(c)) < 5 * p.position_sigma(c) / std::sqrt(n));
    CHECK(std::abs(mw.mean(c)) < 5 * p.gyro_sigma(c) / std::sqrt(n));
  }
  // Independent axes and channels: sample correlations below 5 / sqrt(n).
  double cxy = 0, cpv = 0;
  for (int i = 0; i < n; ++i) {
    cxy += (m[i].p_W.x() - x.p_W.x()) * (m[i].p_W.y() - x.p_W.y());
    cpv += (m[i].p_W.x() - x.p_W.x()) * (m[i].v_W.x() - x.v_W.x());
  }
  CHECK(std::abs(cxy / n / (p.position_sigma(0) * p.position_sigma(1))) < 5 / std::sqrt(n));
  CHECK(std::abs(cpv / n / (p.position_sigma(0) * p.velocity_sigma(0))) < 5 / std::sqrt(n));
}

TEST_CASE("gyro bias: the constant part shifts the mean, and the random walk's variance grows as sigma_b^2 t", "[sensing]") {
  SensorParams p;
  p.enabled = true;
  p.gyro_bias = Vec3(0.01, -0.02, 0.005);
  p.gyro_bias_walk = Vec3(0.001, 0.002, 0.004);
  const double dt = 0.0025, T = 1.0;
  const int keys = 3000;  // SE of a variance: 2.6 %
  Sensors s;
  const Moments walk = moments(keys, [&](int k) {
    s.reset(p, dt, NoiseKey{5, static_cast<std::uint64_t>(k)});
    return s.bias_walk(T);
  });
  for (int c = 0; c < 3; ++c) {
    CHECK(walk.sd(c) * walk.sd(c) == Approx(p.gyro_bias_walk(c) * p.gyro_bias_walk(c) * T).epsilon(0.1));
    CHECK(std::abs(walk.mean(c)) < 5 * p.gyro_bias_walk(c) * std::sqrt(T / keys));
  }
  p.gyro_bias_walk.setZero();
  s.reset(p, dt, {});
  const StateSample x = at_rest();
  s.record(0, x);
  CHECK((s.measure(0, 0.0).w_B - (x.w_B + p.gyro_bias)).norm() < 1e-15);
}

TEST_CASE("the transport delay is exact in whole physics steps", "[sensing]") {
  SensorParams p;
  p.enabled = true;
  p.delay = 0.0123;  // 24.6 steps of 0.5 ms: 25 steps
  const double dt = 0.0005;
  Sensors s;
  s.reset(p, dt, {});
  REQUIRE(s.delay_steps() == 25);
  for (long i = 0; i < 200; ++i) {
    StateSample x;
    x.p_W = Vec3(double(i), 0, 0);
    s.record(i, x);
    const StateSample m = s.measure(i, i * dt);
    REQUIRE(m.p_W.x() == double(std::max(i - 25, 0L)));
  }
}

TEST_CASE("between steps (the coupled loop) the delayed measurement interpolates the recorded states, and no delay gives the stage state", "[sensing]") {
  SensorParams p;
  p.enabled = true;
  p.delay = 0.005;  // 10 steps of 0.5 ms
  const double dt = 0.0005;
  Sensors s;
  s.reset(p, dt, {});
  REQUIRE(s.delay_steps() == 10);
  const Vec3 axis = Vec3(1, 2, 2) / 3;
  auto state = [&](double t) {  // p and ω linear in t, R a constant-rate rotation
    StateSample x;
    x.p_W = Vec3(t, -2 * t, 0.5);
    x.w_B = Vec3(0, 0, 3 * t);
    x.R_WB = so3_exp(0.7 * t * axis);
    return x;
  };
  for (long i = 0; i < 40; ++i) {
    s.record(i, state(i * dt));
    for (double theta : {0.0, 0.5, 1.0}) {
      const double t = (i + theta) * dt;
      const StateSample m = s.measure_at(i, t, state(t));
      const double td = std::max(t - 10 * dt, 0.0);  // before the first state: the first state
      INFO("step " << i << " theta " << theta);
      CHECK((m.p_W - state(td).p_W).norm() < 1e-15);
      CHECK((m.w_B - state(td).w_B).norm() < 1e-15);
      CHECK((m.R_WB - state(td).R_WB).norm() < 1e-12);  // slerp follows a constant-rate rotation
      if (theta == 0.0) CHECK(m.p_W == s.measure(i, t).p_W);  // at a step: the sampled measurement
    }
  }
  p.delay = 0;
  s.reset(p, dt, {});
  s.record(0, state(0));
  CHECK(s.measure_at(0, 0.3 * dt, state(0.3 * dt)).p_W == state(0.3 * dt).p_W);
}

TEST_CASE("quantised channels are multiples of their quantum within half a quantum of the truth", "[sensing]") {
  SensorParams p;
  p.enabled = true;
  p.position_quantum = 0.01;
  p.gyro_quantum = 1.065e-3;
  p.joint_quantum = 2 * kPi / 4096;
  Sensors s;
  s.reset(p, 0.001, {});
  for (int i = 0; i < 100; ++i) {
    StateSample x;
    x.p_W = Vec3(0.123456 * i, -0.0071 * i, 1.5);
    x.w_B = Vec3(0.0137 * i, 0, -0.002 * i);
    s.record(i, x);
    const StateSample m = s.measure(i, i * 0.001);
    for (int c = 0; c < 3; ++c) {
      CHECK(std::abs(m.p_W(c) - x.p_W(c)) <= 0.005 + 1e-12);
      CHECK(std::abs(m.p_W(c) / 0.01 - std::round(m.p_W(c) / 0.01)) < 1e-9);
      CHECK(std::abs(m.w_B(c) - x.w_B(c)) <= 0.5 * 1.065e-3 + 1e-12);
    }
    Vec2 a, ad;
    s.measure_joints(i * 0.001, Vec2(0.01 * i, -0.3), Vec2::Zero(), a, ad);
    CHECK(std::abs(a(0) - 0.01 * i) <= 0.5 * p.joint_quantum + 1e-12);
  }
}

TEST_CASE("the noise realisation depends on time, not on physics.dt", "[sensing]") {
  SensorParams p;
  p.enabled = true;
  p.position_sigma = Vec3::Constant(0.1);
  p.gyro_bias_walk = Vec3::Constant(0.01);
  Sensors coarse, fine;
  coarse.reset(p, 0.0005, NoiseKey{1, 2});
  fine.reset(p, 0.000125, NoiseKey{1, 2});
  const StateSample x = at_rest();
  for (long i = 0; i < 4000; ++i) {  // 2 s at 0.5 ms; the fine run takes 4 steps per coarse step
    coarse.record(i, x);
    for (long j = 4 * i; j < 4 * i + 4; ++j) fine.record(j, x);
    const StateSample a = coarse.measure(i, i * 0.0005);
    const StateSample b = fine.measure(4 * i, 4 * i * 0.000125);
    REQUIRE(a.p_W == b.p_W);
    REQUIRE(a.w_B == b.w_B);
  }
}
