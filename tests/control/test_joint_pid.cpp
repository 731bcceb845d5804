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

TEST_CASE("joint PID is its reference torque plus its gradient times the state, flat where it saturates",
          "[control]") {
  // What the IMEX step (physics.integrator: ark4) takes implicitly: torque = reference_torque
  // + gradient · (α, α̇, ∫e) joint by joint while unsaturated; a saturated joint has gradient 0.
  JointControlParams p;  // the defaults: kp (20, 10), kd (2, 0.8), ki (10, 5), kff
  const JointPid pid(p);
  ArmRefSample ref;
  ref.alpha = Vec2(0.3, -0.2);
  ref.alpha_dot = Vec2(0.5, 1.0);
  ref.alpha_ddot = Vec2(-2.0, 3.0);
  const Vec2 alpha(0.25, -0.1), alpha_dot(0.4, 0.7), integral(0.02, -0.03);
  const Vec2 tau = pid.torque(alpha, alpha_dot, ref, integral, nullptr);
  REQUIRE(tau.cwiseAbs().maxCoeff() < p.torque_max);  // unsaturated here
  const JointPidGradient g = pid.gradient(alpha, alpha_dot, ref, integral);
  const Vec2 lin = pid.reference_torque(ref) + g.d_alpha.cwiseProduct(alpha) + g.d_alpha_dot.cwiseProduct(alpha_dot) +
                   g.d_integral.cwiseProduct(integral);
  CHECK((lin - tau).norm() < 1e-13);
  // A finite difference of the law agrees with the gradient (it is linear: to rounding).
  const double e = 1e-6;
  const Vec2 da = (pid.torque(alpha + Vec2(e, e), alpha_dot, ref, integral, nullptr) - tau) / e;
  CHECK((da - g.d_alpha).norm() < 1e-6);
  // Joint 1 saturated (a large error), joint 2 not: joint 1's gradient is zero.
  const Vec2 far(-2.0, -0.1);
  const JointPidGradient gs = pid.gradient(far, alpha_dot, ref, integral);
  CHECK(std::abs(pid.torque(far, alpha_dot, ref, integral, nullptr)(0)) == p.torque_max);
  CHECK(gs.d_alpha(0) == 0.0);
  CHECK(gs.d_alpha_dot(0) == 0.0);
  CHECK(gs.d_integral(0) == 0.0);
  CHECK(gs.d_alpha_dot(1) == -p.kd(1));
}
