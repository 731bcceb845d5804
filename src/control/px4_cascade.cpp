#include "control/px4_cascade.h"

#include <algorithm>
#include <cmath>

#include "common/math.h"
#include "control/telemetry_table.h"

namespace uamc {

namespace {

constexpr double kDegToRad = kPi / 180.0;

/// PX4 Quaternion::canonical(): the sign that makes the first non-negligible element positive.
Quat canonical(const Quat& q) {
  const double c[4] = {q.w(), q.x(), q.y(), q.z()};
  for (double x : c)
    if (std::abs(x) > 1e-12) return x < 0 ? Quat(-q.w(), -q.x(), -q.y(), -q.z()) : q;
  return q;
}

/// PX4 ControlMath::limitTilt: rotates the unit vector toward `up` until its angle from it is
/// at most max_angle.
Vec3 limit_tilt(const Vec3& body_unit, const Vec3& up, double max_angle) {
  const double dot = std::clamp(body_unit.dot(up), -1.0, 1.0);
  const double angle = std::min(std::acos(dot), max_angle);
  Vec3 rejection = body_unit - dot * up;
  if (rejection.squaredNorm() < 1e-12) rejection = Vec3::UnitX();  // exactly parallel
  return std::cos(angle) * up + std::sin(angle) * rejection.normalized();
}

Vec3 xy_z(double xy, double z) { return Vec3(xy, xy, z); }

/// What the telemetry is computed from (one evaluation).
struct Px4View {
  Vec3 vel_sp, acc_sp, att_err, rate_sp, torque_n, vel_int, rate_int;
};

/// The trace signals of the cascade: one table gives the names (telemetry_signals) and the
/// values (control/telemetry_table.h).
const std::vector<TelemetryRow<Px4View>>& px4_signals() {
  static const std::vector<TelemetryRow<Px4View>> t = {
      {{"vel_sp", 3, "m/s", "W", "x,y,z", "velocity set-point of the position loop"},
       [](const Px4View& v, double* o) { put_components(v.vel_sp, o); }},
      {{"acc_sp", 3, "m/s^2", "W", "x,y,z", "acceleration set-point of the velocity loop"},
       [](const Px4View& v, double* o) { put_components(v.acc_sp, o); }},
      {{"att_err", 3, "1", "B", "x,y,z", "attitude error 2 sgn(q_e,w) q_e,xyz (after the yaw weighting)"},
       [](const Px4View& v, double* o) { put_components(v.att_err, o); }},
      {{"rate_sp", 3, "rad/s", "B", "x,y,z", "body-rate set-point of the attitude loop"},
       [](const Px4View& v, double* o) { put_components(v.rate_sp, o); }},
      {{"torque_n", 3, "1", "B", "x,y,z", "normalised torque of the rate loop"},
       [](const Px4View& v, double* o) { put_components(v.torque_n, o); }},
      {{"vel_int", 3, "m/s^2", "W", "x,y,z", "velocity integrator"},
       [](const Px4View& v, double* o) { put_components(v.vel_int, o); }},
      {{"rate_int", 3, "1", "B", "x,y,z", "rate integrator"},
       [](const Px4View& v, double* o) { put_components(v.rate_int, o); }},
  };
  return t;
}

/// Zero the components of `rate` that push `x` further beyond ±lim (the integrator limits).
Vec3 stop_outward(Vec3 rate, const Vec3& x, const Vec3& lim) {
  for (int i = 0; i < 3; ++i)
    if (std::abs(x(i)) >= lim(i) && rate(i) * x(i) > 0) rate(i) = 0.0;
  return rate;
}

}  // namespace

void Px4State::pack(double* out) const {
  for (const Vec3* v : {&vel_int, &rate_int, &v_filt, &w_filt})
    for (int i = 0; i < 3; ++i) *out++ = (*v)(i);
}

Px4State Px4State::unpack(const double* in) {
  Px4State s;
  for (Vec3* v : {&s.vel_int, &s.rate_int, &s.v_filt, &s.w_filt})
    for (int i = 0; i < 3; ++i) (*v)(i) = *in++;
  return s;
}

Px4Thrust px4_thrust_setpoint(const Px4Params& k, const Vec3& acc_sp, Vec3 vel_err) {
  const double g = kGravity;
  // PositionControl::_accelerationControl: body z against the specific force, tilt-limited;
  // the vertical thrust as demanded (normalised thrust: hover_thrust at acceleration 0).
  const Vec3 body_z = limit_tilt(Vec3(-acc_sp.x(), -acc_sp.y(), g - acc_sp.z()).normalized(), Vec3::UnitZ(),
                                 k.tilt_max_deg * kDegToRad);
  const double thrust_ned_z = acc_sp.z() * (k.hover_thrust / g) - k.hover_thrust;
  Vec3 thr_sp = body_z * std::min(thrust_ned_z / body_z.z(), -k.thr_min);
  // Vertical anti-windup: stop integrating toward a thrust limit.
  if ((thr_sp.z() >= -k.thr_min && vel_err.z() >= 0.0) || (thr_sp.z() <= -k.thr_max && vel_err.z() <= 0.0))
    vel_err.z() = 0.0;
  // Vertical priority with a horizontal margin, then the horizontal thrust that is left.
  const double thr_xy = thr_sp.head<2>().norm();
  const double allocated_xy = std::min(thr_xy, k.thr_xy_margin);
  thr_sp.z() = std::max(thr_sp.z(), -std::sqrt(std::max(0.0, k.thr_max * k.thr_max - allocated_xy * allocated_xy)));
  const double thr_max_xy = std::sqrt(std::max(0.0, k.thr_max * k.thr_max - thr_sp.z() * thr_sp.z()));
  if (thr_xy > thr_max_xy) thr_sp.head<2>() *= thr_max_xy / thr_xy;
  // Horizontal tracking anti-windup (Rundqwist 1990): the integrator unwinds the saturation.
  const Vec2 acc_xy = acc_sp.head<2>(), acc_xy_produced = thr_sp.head<2>() * (g / k.hover_thrust);
  const Vec2 acc_xy_limited = acc_xy.squaredNorm() > acc_xy_produced.squaredNorm() ? acc_xy_produced : acc_xy;
  vel_err.head<2>() -= (2.0 / k.xy_vel_p) * (acc_xy - acc_xy_limited);
  return {thr_sp, vel_err};
}

Mat3 px4_body_z_to_attitude(const Vec3& body_z_in, double yaw_sp) {
  Vec3 body_z = body_z_in.squaredNorm() < 1e-12 ? Vec3::UnitZ() : body_z_in.normalized();
  const Vec3 y_C(-std::sin(yaw_sp), std::cos(yaw_sp), 0.0);  // desired heading, rotated by π/2
  Vec3 body_x = y_C.cross(body_z);
  if (body_z.z() < 0.0) body_x = -body_x;  // keep the nose to the front when inverted
  if (std::abs(body_z.z()) < 1e-6) body_x = Vec3::UnitZ();  // thrust in the horizontal plane
  body_x.normalize();
  const Vec3 body_y = body_z.cross(body_x);
  Mat3 R;
  R << body_x, body_y, body_z;
  return R;
}

Vec3 px4_rate_setpoint(const Px4Params& k, const Mat3& R_WB, const Mat3& R_sp, double yaw_rate_ff) {
  const Quat q(R_WB);
  Quat qd(R_sp);
  // Reduced desired attitude: the shortest rotation from the current to the desired thrust
  // axis, applied in the world frame (tilt first; Brescianini et al. 2013).
  const Vec3 e_z = R_WB.col(2), e_z_d = R_sp.col(2);
  Quat qd_red = Quat::FromTwoVectors(e_z, e_z_d);
  if (std::abs(qd_red.x()) > 1.0 - 1e-5 || std::abs(qd_red.y()) > 1.0 - 1e-5) {
    qd_red = qd;  // opposite thrust axes: full attitude control
  } else {
    qd_red = qd_red * q;
  }
  // Mix the full and the reduced attitude by the yaw weight.
  Quat q_mix = canonical(qd_red.inverse() * qd);
  const double w = std::clamp(q_mix.w(), -1.0, 1.0), z = std::clamp(q_mix.z(), -1.0, 1.0);
  const double yaw_w = std::clamp(k.yaw_weight, 0.0, 1.0);
  qd = qd_red * Quat(std::cos(yaw_w * std::acos(w)), 0.0, 0.0, std::sin(yaw_w * std::asin(z)));
  // Quaternion P law: e_q = 2 sgn(q_e,w) q_e,xyz with q_e = q⁻¹ q_d.
  const Vec3 e_q = 2.0 * canonical(q.inverse() * qd).vec();
  Vec3 gain = k.att_p;
  if (yaw_w > 1e-4) gain(2) /= yaw_w;  // PX4 compensates the yaw weight in the yaw gain
  Vec3 rate_sp = e_q.cwiseProduct(gain);
  rate_sp += R_WB.transpose().col(2) * yaw_rate_ff;  // yaw rate about world z, in B
  const Vec3 rate_max = k.rate_max_deg * kDegToRad;
  return rate_sp.cwiseMax(-rate_max).cwiseMin(rate_max);
}

Px4RateLoop px4_rate_control(const Px4Params& k, const Vec3& rate_sp, const Vec3& w_B, const Vec3& rate_int,
                             const Vec3& w_filt) {
  const double tau = 1.0 / (2.0 * kPi * k.rate_d_cutoff);
  Px4RateLoop o;
  o.w_filt_dot = (w_B - w_filt) / tau;  // also the filtered angular acceleration
  const Vec3 err = rate_sp - w_B;
  o.torque_n = k.rate_p.cwiseProduct(err) + rate_int - k.rate_d.cwiseProduct(o.w_filt_dot);
  Vec3 d;
  for (int i = 0; i < 3; ++i) {
    // PX4's I-term factor: less integration at large rate errors (400 deg/s scale).
    const double f = err(i) / (400.0 * kDegToRad);
    d(i) = std::max(0.0, 1.0 - f * f) * k.rate_i(i) * err(i);
  }
  o.rate_int_dot = stop_outward(d, rate_int, k.rate_int_lim);
  return o;
}

Px4CascadeController::Px4CascadeController(const ControllerParams& params)
    : k_(params), m_(1.0 / params.a_hat0), J_(Jv_to_inertia(params.J_v_hat0)) {}

const std::vector<SignalSpec>& Px4CascadeController::state_components() const {
  static const std::vector<SignalSpec> c = {
      {"vel_int", 3, "m/s^2", "W", "x,y,z", "velocity integrator (PX4 _vel_int)"},
      {"rate_int", 3, "1", "B", "x,y,z", "rate integrator, normalised torque (PX4 _rate_int)"},
      {"v_filt", 3, "m/s", "W", "x,y,z", "low-pass of v for the velocity D term"},
      {"w_filt", 3, "rad/s", "B", "x,y,z", "low-pass of w for the rate D term"},
  };
  return c;
}

const std::vector<SignalSpec>& Px4CascadeController::telemetry_signals() const {
  static const std::vector<SignalSpec> c = telemetry_specs(px4_signals());
  return c;
}

void Px4CascadeController::initial_state(const MeasuredState& x, const RefSample&, double* xc) const {
  Px4State s;
  s.v_filt = x.v_W;  // the derivative filters start at rest
  s.w_filt = x.w_B;
  s.pack(xc);
}

ControlOutput Px4CascadeController::evaluate(const double* xc, const MeasuredState& x, const RefSample& r,
                                             double* xc_dot, double* telemetry) const {
  const Px4Params& k = k_.px4;
  const Px4State s = Px4State::unpack(xc);
  const double g = kGravity;
  ControlOutput out;

  // 1. Position P (PositionControl::_positionControl): v_sp = v_d + K_pos (p_d − p), limited.
  Vec3 vel_sp = r.v + xy_z(k.xy_p, k.z_p).cwiseProduct(r.p - x.p_W);
  const double v_xy = vel_sp.head<2>().norm();
  if (v_xy > k.xy_vel_max) vel_sp.head<2>() *= k.xy_vel_max / v_xy;
  vel_sp.z() = std::clamp(vel_sp.z(), -k.z_vel_max_up, k.z_vel_max_dn);  // NED: up is −z

  // 2. Velocity PID with acceleration feed-forward (PositionControl::_velocityControl).
  const double tau_v = 1.0 / (2.0 * kPi * k.vel_d_cutoff);
  const Vec3 v_dot = (x.v_W - s.v_filt) / tau_v;
  Vec3 vel_err = vel_sp - x.v_W;
  const Vec3 acc_sp = r.a + xy_z(k.xy_vel_p, k.z_vel_p).cwiseProduct(vel_err) + s.vel_int -
                      xy_z(k.xy_vel_d, k.z_vel_d).cwiseProduct(v_dot);

  // 3. Thrust vector, with PX4's anti-windup of the velocity integrator.
  const Px4Thrust th = px4_thrust_setpoint(k, acc_sp, vel_err);
  const Vec3& thr_sp = th.thr_sp;
  vel_err = th.vel_err;

  // 4. Attitude set-point (ControlMath::thrustToAttitude) and thrust in N: normalised thrust
  //    1 = m̂ g / hover_thrust.
  const Mat3 R_sp = px4_body_z_to_attitude(-thr_sp, r.psi);
  out.cmd.u = thr_sp.norm() * (m_ * g / k.hover_thrust);
  const Vec3 rate_sp = px4_rate_setpoint(k, x.R_WB, R_sp, r.psi_dot);

  // 5. Rate PID; normalised torque to N m through Ĵ and the torque authority.
  const Px4RateLoop rl = px4_rate_control(k, rate_sp, x.w_B, s.rate_int, s.w_filt);
  out.cmd.tau_B = J_ * (k.torque_authority * rl.torque_n);

  Px4State d;
  // PX4 bounds the vertical velocity integrator to ±g.
  d.vel_int = stop_outward(xy_z(k.xy_vel_i, k.z_vel_i).cwiseProduct(vel_err), s.vel_int, Vec3(INFINITY, INFINITY, g));
  d.rate_int = rl.rate_int_dot;
  d.v_filt = v_dot;
  d.w_filt = rl.w_filt_dot;
  d.pack(xc_dot);
  if (!(std::isfinite(out.cmd.u) && out.cmd.tau_B.allFinite())) out.fault = ControllerFault::kNonFinite;

  if (telemetry) {
    const Quat qe = Quat(x.R_WB).inverse() * Quat(R_sp);
    write_telemetry(px4_signals(), Px4View{vel_sp, acc_sp, Vec3(2.0 * canonical(qe).vec()), rate_sp, rl.torque_n, s.vel_int, s.rate_int},
                    telemetry);
  }
  return out;
}

void Px4CascadeController::project(double* xc) const {
  Px4State s = Px4State::unpack(xc);
  s.vel_int.z() = std::clamp(s.vel_int.z(), -kGravity, kGravity);
  s.rate_int = s.rate_int.cwiseMax(-k_.px4.rate_int_lim).cwiseMin(k_.px4.rate_int_lim);
  s.pack(xc);
}

}  // namespace uamc
