// Reference kind `figure8` (SCENARIOS.md): p_d = centre + [ax sin(w t), ay sin(2 w t), 0],
// w = 2π/period, ψ_d = yaw_amplitude cos(w t).
#pragma once

#include <cmath>

#include "reference/kind.h"

namespace uamc {

struct Figure8Params {
  static constexpr const char* key = "figure8";
  Vec3 centre{0.0, 0.0, -1.0};
  double ax = 1.5, ay = 1.0, period = 10.0;
  double yaw_amplitude = 0.75 * kPi;

  template <class Rows>
  static void rows(Rows& r) {
    using namespace param_check;
    r.add("centre", &Figure8Params::centre, finite, "m", "figure-8 centre, frame W (SCENARIOS.md: [0, 0, -1])");
    r.add("ax", &Figure8Params::ax, finite, "m", "x amplitude: p_d = centre + [ax sin(w t), ay sin(2 w t), 0] (SCENARIOS.md: 1.5)");
    r.add("ay", &Figure8Params::ay, finite, "m", "y amplitude (SCENARIOS.md: 1.0)");
    r.add("period", &Figure8Params::period, positive, "s", "period T, w = 2π/T (SCENARIOS.md: 10)");
    r.add("yaw_amplitude", &Figure8Params::yaw_amplitude, finite, "rad", "ψ_d = yaw_amplitude cos(w t) (SCENARIOS.md: 3π/4)");
  }
};

struct Figure8 {
  static constexpr const char* name = "figure8";
  static constexpr const char* doc = "the paper's figure-8 (reference.figure8)";
  using Sections = std::tuple<Figure8Params>;

  static RefSample evaluate(const Figure8Params& f, double t) {
    RefSample r;
    const double w = 2.0 * kPi / f.period;
    const double s1 = std::sin(w * t), c1 = std::cos(w * t);
    const double s2 = 2 * s1 * c1, c2 = c1 * c1 - s1 * s1;  // double angle: one sincos per call
    const double w2 = 2 * w;
    r.p = f.centre + Vec3(f.ax * s1, f.ay * s2, 0);
    r.v = Vec3(f.ax * w * c1, f.ay * w2 * c2, 0);
    r.a = Vec3(-f.ax * w * w * s1, -f.ay * w2 * w2 * s2, 0);
    r.j = Vec3(-f.ax * w * w * w * c1, -f.ay * w2 * w2 * w2 * c2, 0);
    r.s = Vec3(f.ax * w * w * w * w * s1, f.ay * w2 * w2 * w2 * w2 * s2, 0);
    r.psi = f.yaw_amplitude * c1;
    r.psi_dot = -f.yaw_amplitude * w * s1;
    r.psi_ddot = -f.yaw_amplitude * w * w * c1;
    return r;
  }
};

}  // namespace uamc
