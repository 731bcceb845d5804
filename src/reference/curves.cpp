#include "reference/curves.h"

#include <algorithm>
#include <cmath>

namespace uamc {

namespace {

void apply_yaw(const CurveYawParams& y, RefSample& r) {
  if (y.mode == YawMode::kConstant) {
    r.psi = y.value;
    r.psi_dot = r.psi_ddot = 0.0;
    return;
  }
  const double vx = r.v.x(), vy = r.v.y(), ax = r.a.x(), ay = r.a.y(), jx = r.j.x(), jy = r.j.y();
  const double D = std::max(vx * vx + vy * vy, 1e-12);
  const double N = vx * ay - vy * ax;
  const double N_dot = vx * jy - vy * jx;
  const double D_dot = 2 * (vx * ax + vy * ay);
  r.psi = std::atan2(vy, vx) + y.value;
  r.psi_dot = N / D;
  r.psi_ddot = (N_dot * D - N * D_dot) / (D * D);
}

}  // namespace

RefSample helix(const HelixParams& h, const CurveYawParams& yaw, double t, bool circle) {
  RefSample r;
  const double w = 2 * kPi / h.period, x = w * t + h.phase;
  const double c = std::cos(x), s = std::sin(x), R = h.radius;
  const double climb = circle ? 0.0 : h.climb_rate;
  // d/dt [cos, sin] = w [-sin, cos]
  r.p = h.centre + Vec3(R * c, R * s, climb * t);
  r.v = Vec3(-R * w * s, R * w * c, climb);
  r.a = Vec3(-R * w * w * c, -R * w * w * s, 0);
  r.j = Vec3(R * w * w * w * s, -R * w * w * w * c, 0);
  r.s = Vec3(R * w * w * w * w * c, R * w * w * w * w * s, 0);
  apply_yaw(yaw, r);
  return r;
}

RefSample lissajous(const LissajousParams& l, const CurveYawParams& yaw, double t) {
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
  apply_yaw(yaw, r);
  return r;
}

}  // namespace uamc
