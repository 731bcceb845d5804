// Rotors, mixer, saturation priority, motor lag and rotor faults (plant/rotors.h,
// plant/actuators.h).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "plant/actuators.h"
#include "plant/rotors.h"

using namespace uamc;

namespace {

RotorParams rotors(RotorLayout layout) {
  RotorParams p;
  p.enabled = true;
  p.layout = layout;
  return p;
}

// Classical RK4 of the motor ODE with the command held (the lag and rate-limit tests below).
double lag_rk4(const RotorParams& p, double w, double w_cmd, double dt) {
  const double k1 = motor_speed_rate(p, w, w_cmd);
  const double k2 = motor_speed_rate(p, w + 0.5 * dt * k1, w_cmd);
  const double k3 = motor_speed_rate(p, w + 0.5 * dt * k2, w_cmd);
  const double k4 = motor_speed_rate(p, w + dt * k3, w_cmd);
  return w + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
}

}  // namespace

TEST_CASE("the mixer inverts the effectiveness matrix: allocation and wrench round-trip", "[plant][rotors]") {
  for (RotorLayout layout : {RotorLayout::kX, RotorLayout::kPlus}) {
    for (bool reverse : {false, true}) {
      RotorParams p = rotors(layout);
      p.reverse_spin = reverse;
      const RotorSet r(p);
      CHECK((r.effectiveness() * r.mixer() - Mat4::Identity()).norm() < 1e-12);
      // A command well inside the limits is met exactly and round-trips.
      const double u = 18.0;
      const Vec3 tau(0.3, -0.2, 0.05);
      const Allocation a = r.allocate(u, tau);
      for (bool s : a.saturated) CHECK_FALSE(s);
      const Wrench w = r.wrench(a.f);
      CHECK(w.u == Approx(u).epsilon(1e-14));
      CHECK((w.tau_B - tau).norm() < 1e-13);
      // And rotor thrusts round-trip through the wrench.
      const Vec4 f(3.0, 4.5, 5.0, 6.5);
      const Wrench wf = r.wrench(f);
      CHECK((r.allocate(wf.u, wf.tau_B).f - f).norm() < 1e-12);
    }
  }
}

TEST_CASE("rotor geometry: thrust of a front-right rotor pitches up and rolls left, CCW rotors yaw right", "[plant][rotors]") {
  const RotorParams p = rotors(RotorLayout::kX);
  const RotorSet r(p);
  const double kappa = p.drag_torque_coefficient / p.thrust_coefficient;
  const double l = p.arm_length / std::sqrt(2.0);
  // Rotor 1 (front-right, CCW) alone, 1 N: τ = r × (−f e3) = (−y, x, 0) plus +κ about b3.
  const Wrench w = r.wrench(Vec4(1, 0, 0, 0));
  CHECK(w.u == Approx(1.0));
  CHECK(w.tau_B(0) == Approx(-l));
  CHECK(w.tau_B(1) == Approx(l));
  CHECK(w.tau_B(2) == Approx(kappa));
  // Rotor 3 (front-left, CW): rolls right, pitches up, yaws left.
  const Wrench w3 = r.wrench(Vec4(0, 0, 1, 0));
  CHECK(w3.tau_B(0) == Approx(l));
  CHECK(w3.tau_B(1) == Approx(l));
  CHECK(w3.tau_B(2) == Approx(-kappa));
  // + layout: rotor 3 is the front rotor: pitch only.
  const Wrench wp = RotorSet(rotors(RotorLayout::kPlus)).wrench(Vec4(0, 0, 1, 0));
  CHECK(std::abs(wp.tau_B(0)) < 1e-15);
  CHECK(wp.tau_B(1) == Approx(p.arm_length));
}

TEST_CASE("saturation gives up yaw first, then roll/pitch, and keeps the collective thrust", "[plant][rotors]") {
  const RotorParams p = rotors(RotorLayout::kX);
  const RotorSet r(p);
  const double u = 40.0;  // 10 N per rotor of 15

  SECTION("a yaw demand beyond the limits is reduced; thrust, roll and pitch are met exactly") {
    const Vec3 tau(0.2, -0.1, 2.0);
    const Allocation a = r.allocate(u, tau);
    CHECK(std::any_of(a.saturated.begin(), a.saturated.end(), [](bool s) { return s; }));
    CHECK(a.roll_pitch_scale == 1.0);
    CHECK(a.yaw_scale < 1.0);
    CHECK(a.yaw_scale > 0.0);
    const Wrench w = r.wrench(a.f);
    CHECK(w.u == Approx(u).epsilon(1e-14));
    CHECK(w.tau_B(0) == Approx(tau(0)).epsilon(1e-12));
    CHECK(w.tau_B(1) == Approx(tau(1)).epsilon(1e-12));
    CHECK(w.tau_B(2) > 0);
    CHECK(w.tau_B(2) < tau(2));
    // The reduced yaw is the largest that fits: some rotor sits on a limit.
    CHECK(((a.f.array() - p.f_max).abs().minCoeff() < 1e-12 || (a.f.array() - p.f_min).abs().minCoeff() < 1e-12));
  }
  SECTION("a roll/pitch demand beyond the limits is scaled along its direction; u is kept; yaw is the most that still fits") {
    for (double tz : {0.1, -0.1, 1.0}) {
      const Vec3 tau(3.0, 2.0, tz);
      const Allocation a = r.allocate(u, tau);
      CHECK(a.roll_pitch_scale < 1.0);
      const Wrench w = r.wrench(a.f);
      CHECK(w.u == Approx(u).epsilon(1e-14));
      CHECK(w.tau_B(0) / w.tau_B(1) == Approx(tau(0) / tau(1)).epsilon(1e-12));
      CHECK(w.tau_B.head<2>().norm() < tau.head<2>().norm());
      // Yaw: the full demand if it fits, else some rotor sits on the limit it moves toward.
      const Vec4 d_y = r.mixer().col(3) * tz;
      bool blocked = false;
      for (int i = 0; i < 4; ++i)
        blocked |= (d_y(i) > 0 && a.f(i) >= p.f_max - 1e-12) || (d_y(i) < 0 && a.f(i) <= p.f_min + 1e-12);
      INFO("tau_z " << tz << ": yaw scale " << a.yaw_scale);
      CHECK((a.yaw_scale == 1.0 || blocked));
      CHECK(w.tau_B(2) * tz >= 0);
    }
  }
  SECTION("every allocation stays inside the per-rotor limits") {
    for (double uu : {-5.0, 0.0, 10.0, 40.0, 59.0, 80.0})
      for (double tx : {-4.0, 0.0, 1.0})
        for (double tz : {-3.0, 0.5}) {
          const Allocation a = r.allocate(uu, Vec3(tx, 0.7 * tx, tz));
          CHECK(a.f.minCoeff() >= p.f_min);
          CHECK(a.f.maxCoeff() <= p.f_max);
          CHECK(r.wrench(a.f).u == Approx(std::clamp(uu, 4 * p.f_min, 4 * p.f_max)).margin(1e-12));
        }
  }
}

TEST_CASE("the motor step response reaches 63.2 % of the step at t = tau_m", "[plant][motors]") {
  RotorParams p = rotors(RotorLayout::kX);
  p.motor_time_constant = 0.0125;
  const double w0 = 600, w1 = 1000, dt = 1e-5;
  double w = w0;
  const int n = static_cast<int>(std::lround(p.motor_time_constant / dt));
  for (int i = 0; i < n; ++i) w = lag_rk4(p, w, w1, dt);
  CHECK((w - w0) / (w1 - w0) == Approx(1 - std::exp(-1.0)).epsilon(1e-9));

  SECTION("with a rate limit the speed ramps at the limit while the lag would be faster") {
    p.motor_rate_limit = 1e4;  // rad/s²: (w1 - w0) / tau_m = 3.2e4 initially
    double v = w0;
    for (int i = 0; i < 500; ++i) v = lag_rk4(p, v, w1, dt);  // 5 ms
    CHECK(v == Approx(w0 + 1e4 * 5e-3).epsilon(1e-12));
  }
}

TEST_CASE("actuators: steady motor speeds deliver the allocation, and a rotor fault scales that rotor from its time on", "[plant][motors]") {
  RotorParams p = rotors(RotorLayout::kX);
  p.loe.rotor = RotorId::k2;
  p.loe.fraction = 0.3;
  p.loe.time = 1.0;
  const Actuators act(p);
  REQUIRE(act.num_states() == 4);
  const double u = 20;
  const Vec3 tau(0.1, 0.2, -0.05);
  double x[4], xd[4];
  act.initial_states(u, tau, x);
  const ActuatorSample before = act.evaluate(0.5, u, tau, x, xd);
  for (double d : xd) CHECK(std::abs(d) < 1e-9);
  CHECK(before.applied.u == Approx(u).epsilon(1e-12));
  CHECK((before.applied.tau_B - tau).norm() < 1e-12);
  const ActuatorSample after = act.evaluate(1.0, u, tau, x, xd);
  CHECK(after.f(1) == Approx(0.7 * before.f(1)).epsilon(1e-14));
  CHECK(after.f(0) == before.f(0));
  CHECK(after.applied.u == Approx(u - 0.3 * before.f(1)).epsilon(1e-12));

  SECTION("without a lag there are no motor states and the allocation is applied") {
    p.motor_time_constant = 0;
    const Actuators direct(p);
    CHECK(direct.num_states() == 0);
    const ActuatorSample s = direct.evaluate(0.0, u, tau, nullptr, nullptr);
    CHECK(s.applied.u == Approx(u).epsilon(1e-14));
  }
}
