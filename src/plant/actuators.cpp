#include "plant/actuators.h"

namespace uamc {

Actuators::Actuators(const RotorParams& p) : rotors_(p), lag_(p.motor_time_constant > 0) {}

void Actuators::initial_states(double u, const Vec3& tau_B, double* x) const {
  if (!lag_) return;
  const Allocation a = rotors_.allocate(u, tau_B);
  for (int i = 0; i < 4; ++i) x[i] = rotor_speed_for_thrust(rotors_.params(), a.f(i));
}

MotorCommand Actuators::mix(double u, const Vec3& tau_B) const {
  MotorCommand m;
  m.alloc = rotors_.allocate(u, tau_B);
  if (lag_)
    for (int i = 0; i < 4; ++i) m.speed_cmd(i) = rotor_speed_for_thrust(rotors_.params(), m.alloc.f(i));
  return m;
}

Wrench Actuators::respond(double t, const MotorCommand& m, const double* x, double* x_dot, Vec4& f) const {
  const RotorParams& p = rotors_.params();
  if (lag_) {
    for (int i = 0; i < 4; ++i) {
      x_dot[i] = motor_speed_rate(p, x[i], m.speed_cmd(i));
      f(i) = p.thrust_coefficient * x[i] * x[i];
    }
  } else {
    f = m.alloc.f;
  }
  if (p.loe.rotor != RotorId::kNone && t >= p.loe.time) {
    const int i = static_cast<int>(p.loe.rotor) - 1;
    f(i) *= 1.0 - p.loe.fraction;
  }
  return rotors_.wrench(f);
}

ActuatorSample Actuators::evaluate(double t, double u, const Vec3& tau_B, const double* x, double* x_dot) const {
  const MotorCommand m = mix(u, tau_B);
  ActuatorSample s;
  s.alloc = m.alloc;
  s.applied = respond(t, m, x, x_dot, s.f);
  return s;
}

}  // namespace uamc
