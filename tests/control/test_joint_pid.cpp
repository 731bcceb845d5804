#include <catch2/catch.hpp>

#include "control/joint_pid.h"

using namespace uamc;

TEST_CASE("joint PID drives a unit-inertia joint to its set-point and never exceeds its torque limit", "[control]") {
  JointControlParams p;
  p.kp = Vec2(20, 20);
  p.kd = Vec2(8, 8);
  p.ki = Vec2(5, 5);
  p.kff = Vec2(0, 0);
  p.torque_max = 3.0;
  JointPid pid(p);
  Vec2 q = Vec2::Zero(), qd = Vec2::Zero();
  ArmRefSample ref;
  ref.alpha = Vec2(1.0, -0.5);
  const double dt = 1e-3, load = 0.4;  // a constant load torque that the integral must cancel
  for (int i = 0; i < 20000; ++i) {
    const Vec2 tau = pid.update(q, qd, ref, dt);
    REQUIRE(tau.cwiseAbs().maxCoeff() <= p.torque_max);
    qd += dt * (tau - Vec2::Constant(load));
    q += dt * qd;
  }
  CHECK((q - ref.alpha).norm() < 1e-3);
}
