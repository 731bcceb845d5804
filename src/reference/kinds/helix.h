// Reference kinds `helix` and `circle`, with exact derivatives up to snap:
//   p_d = centre + [r cos(w t + φ), r sin(w t + φ), c t],  w = 2π/period;
// the circle is the helix with c = 0. Yaw: reference.yaw (curve_yaw.h).
#pragma once

#include <cmath>

#include "reference/kind.h"
#include "reference/kinds/curve_yaw.h"

namespace uamc {

struct HelixParams {
  static constexpr const char* key = "helix";
  Vec3 centre{0.0, 0.0, -1.0};
  double radius = 1.0, period = 10.0, phase = 0.0;
  double climb_rate = -0.05;  // m/s along e3 (negative = climbing in NED)

  template <class Rows>
  static void rows(Rows& r) {
    using namespace param_check;
    r.add("centre", &HelixParams::centre, finite, "m", "helix/circle centre at t = 0, frame W");
    r.add("radius", &HelixParams::radius, positive, "m",
          "radius r: p_d = centre + [r cos(w t + phase), r sin(w t + phase), climb_rate t]");
    r.add("period", &HelixParams::period, positive, "s", "period of one turn, w = 2π/period");
    r.add("phase", &HelixParams::phase, finite, "rad", "angle at t = 0");
    r.add("climb_rate", &HelixParams::climb_rate, finite, "m/s", "vertical rate along e3 (NED: negative climbs); kind circle ignores it");
  }
};

inline RefSample helix_sample(const HelixParams& h, const CurveYawParams& yaw, double t, double climb) {
  RefSample r;
  const double w = 2 * kPi / h.period, x = w * t + h.phase;
  const double c = std::cos(x), s = std::sin(x), R = h.radius;
  // d/dt [cos, sin] = w [-sin, cos]
  r.p = h.centre + Vec3(R * c, R * s, climb * t);
  r.v = Vec3(-R * w * s, R * w * c, climb);
  r.a = Vec3(-R * w * w * c, -R * w * w * s, 0);
  r.j = Vec3(R * w * w * w * s, -R * w * w * w * c, 0);
  r.s = Vec3(R * w * w * w * w * c, R * w * w * w * w * s, 0);
  apply_curve_yaw(yaw, r);
  return r;
}

struct Helix {
  static constexpr const char* name = "helix";
  static constexpr const char* doc = "a helix (reference.helix, reference.yaw)";
  static constexpr const char* check_doc = "reference.yaw.mode is not from_file";
  using Sections = std::tuple<HelixParams, CurveYawParams>;
  static RefSample evaluate(const HelixParams& h, const CurveYawParams& y, double t) { return helix_sample(h, y, t, h.climb_rate); }
  static std::optional<KindProblem> check(const HelixParams&, const CurveYawParams& y) { return no_yaw_from_file(y, name); }
};

struct Circle {
  static constexpr const char* name = "circle";
  static constexpr const char* doc = "the helix with climb_rate 0 (reference.helix, reference.yaw)";
  static constexpr const char* check_doc = "reference.yaw.mode is not from_file";
  using Sections = std::tuple<HelixParams, CurveYawParams>;
  static RefSample evaluate(const HelixParams& h, const CurveYawParams& y, double t) { return helix_sample(h, y, t, 0.0); }
  static std::optional<KindProblem> check(const HelixParams&, const CurveYawParams& y) { return no_yaw_from_file(y, name); }
};

}  // namespace uamc
