// Reference kind `pick_place`: Table 4 of the paper with SCENARIOS.md's timings, every time
// and location a parameter. The dip h is applied over one half period (dip_duration) and
// then held at zero: the literal table keeps h on until 73 s for the second dip, which would
// leave a 5.9 cm step there. The arm's schedule (arm_motion.kind
// pick_place) reads this section too (reference.cpp).
#pragma once

#include <cmath>

#include "reference/kind.h"
#include "reference/kinds/blends.h"

namespace uamc {

struct PickPlaceParams {
  static constexpr const char* key = "pick_place";
  Vec3 location1{1.4379, 2.0000, -1.4121};
  Vec3 location2{-2.0, -1.4379, -0.9121};
  Vec3 final_position{0.0, 0.0, 0.0};
  double yaw1 = 0.0, yaw2 = -0.5 * kPi, final_yaw = 0.0;
  double dip_depth = 0.1;  // h(t0) = [0, 0, depth sin(π t0 / dip_duration)]
  double dip_duration = 5.0;
  double t_dip1 = 27.0, t_grasp = 29.0, t_retract1 = 32.0;
  double t_transfer = 40.0, transfer_centre = 45.0, transfer_rate = 1.0;
  double t_arrive2 = 60.0, t_dip2 = 67.0, t_release = 70.0, t_retract2 = 73.0;
  double t_final = 80.0;
  // Arm (SCENARIOS.md): Home (-π/4, 3π/4), Extended (π/4, π/4); logistic transitions
  // a + (b - a)/(1 + exp(-rate (t - t_c))) centred at the four times below.
  Vec2 arm_home{-0.25 * kPi, 0.75 * kPi};
  Vec2 arm_extended{0.25 * kPi, 0.25 * kPi};
  double arm_rate = 2.0;
  double t_extend1 = 25.0, t_retract_arm1 = 35.0, t_extend2 = 65.0, t_retract_arm2 = 75.0;

  template <class Rows>
  static void rows(Rows& r) {
    using namespace param_check;
    using P = PickPlaceParams;
    r.add("location1", &P::location1, finite, "m", "Location 1 p_d¹ above table 1, frame W (Sec. 4.2)");
    r.add("location2", &P::location2, finite, "m", "Location 2 p_d² above table 2, frame W (Sec. 4.2)");
    r.add("final_position", &P::final_position, finite, "m", "position commanded from t_final (Table 4: [0, 0, 0])");
    r.add("yaw1", &P::yaw1, finite, "rad", "ψ_d¹ (Sec. 4.2: 0)");
    r.add("yaw2", &P::yaw2, finite, "rad", "ψ_d² (Sec. 4.2: -π/2)");
    r.add("final_yaw", &P::final_yaw, finite, "rad", "yaw commanded from t_final (Table 4: 0)");
    r.add("dip_depth", &P::dip_depth, finite, "m", "h(t0) = [0, 0, dip_depth sin(π t0 / dip_duration)] (Sec. 4.2: 0.1)");
    r.add("dip_duration", &P::dip_duration, positive, "s", "duration of the dip h (Sec. 4.2: 5)");
    r.add("t_dip1", &P::t_dip1, non_negative, "s", "start of the dip at Location 1 (Table 4: 27)");
    r.add("t_grasp", &P::t_grasp, non_negative, "s", "the cube is attached at E (Table 4: 29)");
    r.add("t_retract1", &P::t_retract1, non_negative, "s", "back at Location 1 (Table 4: 32)");
    r.add("t_transfer", &P::t_transfer, non_negative, "s", "start of the logistic transfer to Location 2 (Table 4: 40)");
    r.add("transfer_centre", &P::transfer_centre, non_negative, "s", "centre of the logistic transfer (Table 4: 45)");
    r.add("transfer_rate", &P::transfer_rate, positive, "1/s",
          "rate of the logistic transfer, 1/(1 + exp(-rate (t - centre))) (Table 4: 1)");
    r.add("t_arrive2", &P::t_arrive2, non_negative, "s", "Location 2 held from here (Table 4: 60)");
    r.add("t_dip2", &P::t_dip2, non_negative, "s", "start of the dip at Location 2 (Table 4: 67)");
    r.add("t_release", &P::t_release, non_negative, "s", "the cube is released (Table 4: 70)");
    r.add("t_retract2", &P::t_retract2, non_negative, "s", "back at Location 2 (Table 4: 73)");
    r.add("t_final", &P::t_final, non_negative, "s", "go to final_position, final_yaw (Table 4: 80)");
    r.add("arm_home", &P::arm_home, finite, "rad", "arm Home configuration α (Sec. 4.2: [-π/4, 3π/4])");
    r.add("arm_extended", &P::arm_extended, finite, "rad", "arm Extended configuration α (SCENARIOS.md: [π/4, π/4])");
    r.add("arm_rate", &P::arm_rate, positive, "1/s", "rate of the logistic arm transitions (SCENARIOS.md: 2)");
    r.add("t_extend1", &P::t_extend1, non_negative, "s", "centre of the first extension (SCENARIOS.md: 25)");
    r.add("t_retract_arm1", &P::t_retract_arm1, non_negative, "s", "centre of the first retraction (SCENARIOS.md: 35)");
    r.add("t_extend2", &P::t_extend2, non_negative, "s", "centre of the second extension (SCENARIOS.md: 65)");
    r.add("t_retract_arm2", &P::t_retract_arm2, non_negative, "s", "centre of the second retraction (SCENARIOS.md: 75)");
  }
};

struct PickPlace {
  static constexpr const char* name = "pick_place";
  static constexpr const char* doc = "Table 4's pick and place (reference.pick_place)";
  using Sections = std::tuple<PickPlaceParams>;

  static RefSample evaluate(const PickPlaceParams& q, double t) {
    RefSample r;
    if (t < q.t_transfer) {
      hold(r, q.location1, q.yaw1);
      add_dip(r, q.dip_depth, q.dip_duration, t - q.t_dip1);
    } else if (t < q.t_arrive2) {
      r = RefSample{};
      add_logistic(r, q.location1, q.location2, q.transfer_rate, q.transfer_centre, t);
      const blend::Logistic L = blend::logistic(q.transfer_rate * (t - q.transfer_centre));
      const double dy = q.yaw2 - q.yaw1;
      r.psi = q.yaw1 + dy * L.s[0];
      r.psi_dot = dy * q.transfer_rate * L.s[1];
      r.psi_ddot = dy * q.transfer_rate * q.transfer_rate * L.s[2];
    } else if (t < q.t_final) {
      hold(r, q.location2, q.yaw2);
      add_dip(r, q.dip_depth, q.dip_duration, t - q.t_dip2);
    } else {
      hold(r, q.final_position, q.final_yaw);
    }
    return r;
  }

 private:
  static void hold(RefSample& r, const Vec3& p, double psi) {
    r = RefSample{};
    r.p = p;
    r.psi = psi;
  }
  // r.p += from + (to - from) σ(rate (t - c)) with derivatives (position only).
  static void add_logistic(RefSample& r, const Vec3& from, const Vec3& to, double rate, double c, double t) {
    const blend::Logistic L = blend::logistic(rate * (t - c));
    const Vec3 d = to - from;
    r.p += from + d * L.s[0];
    r.v += d * (rate * L.s[1]);
    r.a += d * (rate * rate * L.s[2]);
    r.j += d * (rate * rate * rate * L.s[3]);
    r.s += d * (rate * rate * rate * rate * L.s[4]);
  }
  // Dip h(t0) = [0, 0, depth sin(π t0 / D)] over one half period, then zero.
  static void add_dip(RefSample& r, double depth, double D, double t0) {
    if (t0 < 0 || t0 > D) return;
    const double w = kPi / D;
    const double s = std::sin(w * t0), c = std::cos(w * t0);
    r.p.z() += depth * s;
    r.v.z() += depth * w * c;
    r.a.z() += -depth * w * w * s;
    r.j.z() += -depth * w * w * w * c;
    r.s.z() += depth * w * w * w * w * s;
  }
};

}  // namespace uamc
