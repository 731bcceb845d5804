// Reference kind `lissajous`: p_d,i = centre_i + A_i sin(2π f_i t + φ_i) per axis, with exact
// derivatives up to snap. The paper's figure-8 is amplitude [1.5, 1, 0], frequency
// [0.1, 0.2, 0], phase 0. Yaw: reference.yaw (curve_yaw.h).
#pragma once

#include <cmath>

#include "reference/kind.h"
#include "reference/kinds/curve_yaw.h"

namespace uamc {

struct LissajousParams {
  static constexpr const char* key = "lissajous";
  Vec3 centre{0.0, 0.0, -1.0};
  Vec3 amplitude{1.5, 1.0, 0.0};
  Vec3 frequency{0.1, 0.2, 0.0};  // Hz
  Vec3 phase = Vec3::Zero();      // rad

  template <class Rows>
  static void rows(Rows& r) {
    using namespace param_check;
    using P = LissajousParams;
    r.add("centre", &P::centre, finite, "m", "Lissajous centre, frame W");
    r.add("amplitude", &P::amplitude, finite, "m",
          "amplitude A_i: p_d,i = centre_i + A_i sin(2π f_i t + phase_i) (figure-8: [1.5, 1, 0])");
    r.add("frequency", &P::frequency, non_negative, "Hz", "frequency f_i per axis (figure-8: [0.1, 0.2, 0])");
    r.add("phase", &P::phase, finite, "rad", "phase per axis");
  }
};

struct Lissajous {
  static constexpr const char* name = "lissajous";
  static constexpr const char* doc = "a Lissajous curve (reference.lissajous, reference.yaw)";
  static constexpr const char* check_doc = "reference.yaw.mode is not from_file";
  using Sections = std::tuple<LissajousParams, CurveYawParams>;

  static RefSample evaluate(const LissajousParams& l, const CurveYawParams& yaw, double t) {
    RefSample r;
    r.p = l.centre;
    for (int i = 0; i < 3; ++i) {
      const double w = 2 * kPi * l.frequency(i), A = l.amplitude(i);
      const double s = std::sin(w * t + l.phase(i)), c = std::cos(w * t + l.phase(i));
      r.p(i) += A * s;
      r.v(i) = A * w * c;
      r.a(i) = -A * w * w * s;
      r.j(i) = -A * w * w * w * c;
      r.s(i) = A * w * w * w * w * s;
    }
    apply_curve_yaw(yaw, r);
    return r;
  }
  static std::optional<KindProblem> check(const LissajousParams&, const CurveYawParams& y) { return no_yaw_from_file(y, name); }
};

}  // namespace uamc
