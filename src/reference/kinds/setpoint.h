// Reference kind `setpoint`: a constant position and yaw.
#pragma once

#include "reference/kind.h"

namespace uamc {

struct SetpointParams {
  static constexpr const char* key = "setpoint";
  Vec3 p{0, 0, -1};
  double yaw = 0.0;

  template <class Rows>
  static void rows(Rows& r) {
    using namespace param_check;
    r.add("p", &SetpointParams::p, finite, "m", "constant desired position, frame W");
    r.add("yaw", &SetpointParams::yaw, finite, "rad", "constant desired yaw");
  }
};

struct Setpoint {
  static constexpr const char* name = "setpoint";
  static constexpr const char* doc = "a constant position and yaw (reference.setpoint)";
  using Sections = std::tuple<SetpointParams>;

  static RefSample evaluate(const SetpointParams& q, double) {
    RefSample r;
    r.p = q.p;
    r.psi = q.yaw;
    return r;
  }
};

}  // namespace uamc
