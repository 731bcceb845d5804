// Reference kind `point_to_point`: a septic blend (zero velocity, acceleration and jerk at
// both ends) from `from` to `to` over [t0, t0 + duration], the ends held; yaw likewise.
#pragma once

#include "reference/kind.h"
#include "reference/kinds/blends.h"

namespace uamc {

struct PointToPointParams {
  static constexpr const char* key = "point_to_point";
  Vec3 from{0, 0, 0}, to{0, 0, -1};
  double yaw_from = 0.0, yaw_to = 0.0;
  double t0 = 0.0, duration = 5.0;

  template <class Rows>
  static void rows(Rows& r) {
    using namespace param_check;
    using P = PointToPointParams;
    r.add("from", &P::from, finite, "m", "start position, frame W (held before t0)");
    r.add("to", &P::to, finite, "m", "end position, frame W (held after t0 + duration)");
    r.add("yaw_from", &P::yaw_from, finite, "rad", "start yaw");
    r.add("yaw_to", &P::yaw_to, finite, "rad", "end yaw");
    r.add("t0", &P::t0, non_negative, "s", "start time of the septic move");
    r.add("duration", &P::duration, positive, "s", "duration of the septic move");
  }
};

struct PointToPoint {
  static constexpr const char* name = "point_to_point";
  static constexpr const char* doc = "a smooth move between two held points (reference.point_to_point)";
  using Sections = std::tuple<PointToPointParams>;

  static RefSample evaluate(const PointToPointParams& q, double t) {
    RefSample r;
    double b[5];
    const double T = q.duration;
    blend::septic((t - q.t0) / T, b);
    const Vec3 d = q.to - q.from;
    const double dy = q.yaw_to - q.yaw_from;
    r.p = q.from + d * b[0];
    r.v = d * (b[1] / T);
    r.a = d * (b[2] / (T * T));
    r.j = d * (b[3] / (T * T * T));
    r.s = d * (b[4] / (T * T * T * T));
    r.psi = q.yaw_from + dy * b[0];
    r.psi_dot = dy * b[1] / T;
    r.psi_ddot = dy * b[2] / (T * T);
    return r;
  }
};

}  // namespace uamc
