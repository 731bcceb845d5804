#include "reference/reference.h"

#include <cmath>

#include "reference/curves.h"

namespace uamc {
namespace {

// Logistic σ(x) = 1/(1+e^-x) and its first four derivatives with respect to x.
struct Logistic {
  double s[5];
};
Logistic logistic(double x) {
  Logistic L{};
  const double s = 1.0 / (1.0 + std::exp(-x));
  const double d1 = s * (1 - s);
  L.s[0] = s;
  L.s[1] = d1;
  L.s[2] = d1 * (1 - 2 * s);
  L.s[3] = d1 * (1 - 6 * s + 6 * s * s);
  L.s[4] = d1 * (1 - 2 * s) * (1 - 12 * s + 12 * s * s);
  return L;
}

// Septic minimum-snap blend on τ ∈ [0,1]: zero velocity, acceleration and jerk at both ends.
// b(τ) = 35τ⁴ − 84τ⁵ + 70τ⁶ − 20τ⁷, and its derivatives with respect to τ.
void septic(double tau, double b[5]) {
  if (tau <= 0) {
    b[0] = 0, b[1] = b[2] = b[3] = b[4] = 0;
    return;
  }
  if (tau >= 1) {
    b[0] = 1, b[1] = b[2] = b[3] = b[4] = 0;
    return;
  }
  const double t = tau, t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t, t6 = t5 * t, t7 = t6 * t;
  b[0] = 35 * t4 - 84 * t5 + 70 * t6 - 20 * t7;
  b[1] = 140 * t3 - 420 * t4 + 420 * t5 - 140 * t6;
  b[2] = 420 * t2 - 1680 * t3 + 2100 * t4 - 840 * t5;
  b[3] = 840 * t - 5040 * t2 + 8400 * t3 - 4200 * t4;
  b[4] = 840 - 10080 * t + 25200 * t2 - 16800 * t3;
}

void hold(RefSample& r, const Vec3& p, double psi) {
  r = RefSample{};
  r.p = p;
  r.psi = psi;
}

// r.p += from + (to - from) σ(rate (t - c)) with derivatives (position only).
void add_logistic(RefSample& r, const Vec3& from, const Vec3& to, double rate, double c, double t) {
  const Logistic L = logistic(rate * (t - c));
  const Vec3 d = to - from;
  r.p += from + d * L.s[0];
  r.v += d * (rate * L.s[1]);
  r.a += d * (rate * rate * L.s[2]);
  r.j += d * (rate * rate * rate * L.s[3]);
  r.s += d * (rate * rate * rate * rate * L.s[4]);
}

// Dip h(t0) = [0, 0, depth sin(π t0 / D)] over one half period, then zero.
void add_dip(RefSample& r, double depth, double D, double t0) {
  if (t0 < 0 || t0 > D) return;
  const double w = kPi / D;
  const double s = std::sin(w * t0), c = std::cos(w * t0);
  r.p.z() += depth * s;
  r.v.z() += depth * w * c;
  r.a.z() += -depth * w * w * s;
  r.j.z() += -depth * w * w * w * c;
  r.s.z() += depth * w * w * w * w * s;
}

RefSample figure8(const Figure8Params& f, double t) {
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

RefSample point_to_point(const PointToPointParams& q, double t) {
  RefSample r;
  double b[5];
  const double T = q.duration;
  septic((t - q.t0) / T, b);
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

// Table 4 of the paper with SCENARIOS.md's timings. The dip h is applied over one half
// period (dip_duration) and then held at zero: the literal table keeps h on until 73 s for
// the second dip, which would leave a 5.9 cm step there; see README "Departures".
RefSample pick_place(const PickPlaceParams& q, double t) {
  RefSample r;
  if (t < q.t_transfer) {
    hold(r, q.location1, q.yaw1);
    add_dip(r, q.dip_depth, q.dip_duration, t - q.t_dip1);
  } else if (t < q.t_arrive2) {
    r = RefSample{};
    add_logistic(r, q.location1, q.location2, q.transfer_rate, q.transfer_centre, t);
    const Logistic L = logistic(q.transfer_rate * (t - q.transfer_centre));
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

// One logistic joint transition from a to b centred at c.
ArmRefSample arm_logistic(const Vec2& a, const Vec2& b, double rate, double c, double t) {
  const Logistic L = logistic(rate * (t - c));
  ArmRefSample s;
  s.alpha = a + (b - a) * L.s[0];
  s.alpha_dot = (b - a) * (rate * L.s[1]);
  s.alpha_ddot = (b - a) * (rate * rate * L.s[2]);
  return s;
}

}  // namespace

RefSample evaluate_reference(const ReferenceParams& ref, double t) {
  switch (ref.kind) {
    case ReferenceKind::kFigure8: return figure8(ref.figure8, t);
    case ReferenceKind::kSetpoint: {
      RefSample r;
      hold(r, ref.setpoint.p, ref.setpoint.yaw);
      return r;
    }
    case ReferenceKind::kPointToPoint: return point_to_point(ref.point_to_point, t);
    case ReferenceKind::kPickPlace: return pick_place(ref.pick_place, t);
    case ReferenceKind::kHelix: return helix(ref.helix, ref.yaw, t, false);
    case ReferenceKind::kCircle: return helix(ref.helix, ref.yaw, t, true);
    case ReferenceKind::kLissajous: return lissajous(ref.lissajous, ref.yaw, t);
  }
  return {};
}

ArmRefSample evaluate_arm_reference(const ArmMotionParams& arm, const ReferenceParams& ref, double t) {
  ArmRefSample s;
  switch (arm.kind) {
    case ArmMotionKind::kFixed: s.alpha = arm.fixed; break;
    case ArmMotionKind::kSinusoid:
      for (int i = 0; i < 2; ++i) {
        s.alpha(i) = arm.offset(i) + arm.rate(i) * t;
        s.alpha_dot(i) = arm.rate(i);
        s.alpha_ddot(i) = 0.0;
        if (arm.amplitude(i) == 0.0) continue;
        const double w = 2.0 * kPi * arm.frequency(i);
        const double x = w * t + arm.phase(i);
        const double sx = std::sin(x), cx = std::cos(x);
        s.alpha(i) += arm.amplitude(i) * sx;
        s.alpha_dot(i) += arm.amplitude(i) * w * cx;
        s.alpha_ddot(i) = -arm.amplitude(i) * w * w * sx;
      }
      break;
    case ArmMotionKind::kPickPlace: {
      const PickPlaceParams& q = ref.pick_place;
      // Each transition is used on the half-interval around its centre.
      if (t < 0.5 * (q.t_extend1 + q.t_retract_arm1))
        s = arm_logistic(q.arm_home, q.arm_extended, q.arm_rate, q.t_extend1, t);
      else if (t < 0.5 * (q.t_retract_arm1 + q.t_extend2))
        s = arm_logistic(q.arm_extended, q.arm_home, q.arm_rate, q.t_retract_arm1, t);
      else if (t < 0.5 * (q.t_extend2 + q.t_retract_arm2))
        s = arm_logistic(q.arm_home, q.arm_extended, q.arm_rate, q.t_extend2, t);
      else
        s = arm_logistic(q.arm_extended, q.arm_home, q.arm_rate, q.t_retract_arm2, t);
      break;
    }
  }
  return s;
}

bool payload_attached(const ReferenceParams& ref, double t) {
  if (ref.kind != ReferenceKind::kPickPlace) return false;
  return t >= ref.pick_place.t_grasp && t < ref.pick_place.t_release;
}

}  // namespace uamc
