// Wind at the vehicle (scenario section `wind`): a mean wind, Dryden turbulence and a
// 1-cosine discrete gust, all in frame W. Off by default (zero wind).
//
// Dryden turbulence, low-altitude form (MIL-F-8785C §3.7.2.3; MIL-HDBK-1797 Appendix A),
// with h the altitude in ft (h < 1000 ft) and W20 the wind speed at 20 ft:
//   σ_w = 0.1 W20,   σ_u = σ_v = σ_w / (0.177 + 0.000823 h)^0.4,
//   L_w = h,         L_u = L_v = h / (0.177 + 0.000823 h)^1.2   (ft),
// and, with the airspeed V (Taylor's frozen-turbulence hypothesis, ω = Ω V), the one-sided
// spectra over ω in [0, ∞) (each integrates to σ²):
//   Φ_u(ω) = σ_u² (2 L_u / (π V)) / (1 + (L_u ω / V)²),
//   Φ_v(ω) = σ_v² (L_v / (π V)) (1 + 3 (L_v ω / V)²) / (1 + (L_v ω / V)²)²,  Φ_w likewise.
// u is along the horizontal mean wind (north when there is none), v horizontal and normal to
// it, w along +e3 (down).
//
// Realisation: each component is the output of its shaping filter (u: 1/(1 + T s); v, w:
// (1 + √3 T s)/(1 + T s)², T = L/V) driven by white noise, discretised exactly (zero-order
// hold of nothing: the exact transition and covariance of the linear SDE over one sample
// period) on the grid t_k = k · sample_period, started from the stationary distribution, and
// scaled so that the stationary variance is σ². The normal draws come from the counter-based
// streams RandomStream::kWindTurbulence keyed by (seed, trial) with dim = k: the realisation
// is a pure function of (seed, trial, parameters) and does not depend on physics.dt. Between
// grid points the wind is interpolated linearly.
//
// Gust (the 1-cosine discrete gust of MIL-F-8785C §3.7.3, full-wave form that returns to
// zero): v_g(t) = amplitude_W (1 − cos(2π (t − onset) / duration)) / 2 on
// [onset, onset + duration], zero elsewhere.
#pragma once

#include <cstdint>
#include <vector>

#include "common/types.h"
#include "model/scenario.h"

namespace uamc {

/// The Dryden intensities (m/s) and length scales (m) of the low-altitude model.
struct DrydenScales {
  Vec3 sigma = Vec3::Zero();  // σ_u, σ_v, σ_w
  Vec3 length = Vec3::Zero(); // L_u, L_v, L_w
};
DrydenScales dryden_scales(const DrydenParams& p);

/// One-sided Dryden PSD of component c (0 = u, 1 = v, 2 = w) at ω (rad/s), (m/s)² s/rad.
double dryden_psd(const DrydenParams& p, int c, double omega);

class WindField {
 public:
  /// Generates the turbulence for [0, duration] (reusing this object's storage).
  void reset(const WindParams& p, double duration, const NoiseKey& key);
  /// Total wind velocity in W at time t.
  Vec3 velocity_W(double t) const;
  /// The turbulence part alone on its grid (for tests): component c, sample k.
  double turbulence_sample(int c, std::size_t k) const { return samples_[3 * k + c]; }
  std::size_t num_samples() const { return samples_.size() / 3; }

 private:
  WindParams p_;
  Mat3 R_turb_ = Mat3::Identity();  // columns: u, v, w directions in W
  std::vector<double> samples_;     // 3 per grid point: u, v, w
};

}  // namespace uamc
