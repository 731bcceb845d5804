#include "sensing/sensors.h"

#include <cmath>

#include "common/math.h"
#include "common/random.h"

namespace uamc {

namespace {

// Channels of the noise streams (3 components each): never renumber.
enum Channel { kPosition = 0, kVelocity = 3, kAttitude = 6, kGyro = 9, kBiasWalk = 12, kJoint = 15, kJointRate = 17 };

double quantise(double x, double q) { return q > 0 ? q * std::round(x / q) : x; }

// Grid index of time t; the 1e-9 guards t = i dt landing a rounding error below a grid point.
std::int64_t grid_index(double t, double h) { return static_cast<std::int64_t>(std::floor(t / h + 1e-9)); }

}  // namespace

void Sensors::reset(const SensorParams& p, double dt, const NoiseKey& key) {
  p_ = p;
  key_ = key;
  dt_ = dt;
  delay_steps_ = std::lround(p.delay / dt);
  ring_.assign(static_cast<std::size_t>(delay_steps_ + 1), StateSample{});
  walk_k_ = 0;
  walk_.setZero();
  noise_k_ = -1;
  joint_noise_k_ = -1;
}

double Sensors::noise(int channel, std::int64_t k) const {
  return standard_normal(key_.seed, key_.trial, static_cast<std::uint32_t>(k),
                         static_cast<std::uint32_t>(RandomStream::kSensorNoise) + 2 * channel);
}

void Sensors::record(long i, const StateSample& s) { ring_[static_cast<std::size_t>(i % (delay_steps_ + 1))] = s; }

Vec3 Sensors::bias_walk(double t) {
  const std::int64_t k = grid_index(t, p_.sample_period);
  const double sq = std::sqrt(p_.sample_period);
  for (; walk_k_ < k; ++walk_k_)
    for (int c = 0; c < 3; ++c) walk_(c) += p_.gyro_bias_walk(c) * sq * noise(kBiasWalk + c, walk_k_);
  return walk_;
}

const StateSample& Sensors::recorded(long j) const {
  return ring_[static_cast<std::size_t>(std::max(j, 0L) % (delay_steps_ + 1))];
}

StateSample Sensors::measure(long i, double t) {
  return corrupt(recorded(i - delay_steps_), t);  // the state delay_steps_ steps ago
}

StateSample Sensors::measure_at(long i, double t, const StateSample& now) {
  if (delay_steps_ == 0) return corrupt(now, t);
  const long j = i - delay_steps_;
  const double theta = (t - static_cast<double>(i) * dt_) / dt_;
  if (j < 0 || theta <= 0) return corrupt(recorded(j), t);
  const StateSample& a = recorded(j);
  const StateSample& b = recorded(j + 1);
  StateSample x;
  x.p_W = a.p_W + theta * (b.p_W - a.p_W);
  x.v_W = a.v_W + theta * (b.v_W - a.v_W);
  x.w_B = a.w_B + theta * (b.w_B - a.w_B);
  x.R_WB = Quat(a.R_WB).slerp(theta, Quat(b.R_WB)).toRotationMatrix();
  return corrupt(x, t);
}

StateSample Sensors::corrupt(const StateSample& x, double t) {
  const std::int64_t k = grid_index(t, p_.sample_period);
  StateSample m;
  Vec3 dR;
  const Vec3 walk = bias_walk(t);
  if (k != noise_k_) {
    for (int ch = kPosition; ch < kBiasWalk; ++ch) state_noise_[ch] = noise(ch, k);
    noise_k_ = k;
  }
  const double* n = state_noise_;
  for (int c = 0; c < 3; ++c) {
    m.p_W(c) = quantise(x.p_W(c) + p_.position_sigma(c) * n[kPosition + c], p_.position_quantum);
    m.v_W(c) = quantise(x.v_W(c) + p_.velocity_sigma(c) * n[kVelocity + c], p_.velocity_quantum);
    dR(c) = p_.attitude_sigma(c) * n[kAttitude + c];
    m.w_B(c) = quantise(x.w_B(c) + p_.gyro_bias(c) + walk(c) + p_.gyro_sigma(c) * n[kGyro + c], p_.gyro_quantum);
  }
  m.R_WB = dR.isZero(0) ? x.R_WB : Mat3(x.R_WB * so3_exp(dR));
  return m;
}

void Sensors::measure_joints(double t, const Vec2& alpha, const Vec2& alpha_dot, Vec2& alpha_m, Vec2& alpha_dot_m) {
  const std::int64_t k = grid_index(t, p_.sample_period);
  if (k != joint_noise_k_) {
    for (int ch = kJoint; ch < kJointRate + 2; ++ch) joint_noise_[ch - kJoint] = noise(ch, k);
    joint_noise_k_ = k;
  }
  for (int c = 0; c < 2; ++c) {
    alpha_m(c) = quantise(alpha(c) + p_.joint_sigma(c) * joint_noise_[c], p_.joint_quantum);
    alpha_dot_m(c) = alpha_dot(c) + p_.joint_rate_sigma(c) * joint_noise_[kJointRate - kJoint + c];
  }
}

}  // namespace uamc
