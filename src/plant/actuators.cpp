#include "plant/actuators.h"

namespace uamc {

Actuators::Actuators(const RotorParams& p) : rotors_(p), lag_(p.motor_time_constant > 0) {}

void Actuators::initial_states(double u, const Vec3& tau_B, double* x) const {
  if (!lag_) return;
  const Allocation a = rotors_.allocate(u, tau_B);
  for (int i = 0; i < 4; ++i) x[i] = rotor_speed_for_thrust(rotors_.params(), a.f(i));
}

ActuatorSample Actuators::evaluate(double t, double u, const Vec3& tau_B, const double* x, double* x_dot) const {
  const RotorParams& p = rotors_.params();
  ActuatorSample s;
  s.alloc = rotors_.allocate(u, tau_B);
  s.allocated = rotors_.wrench(s.alloc.f);
  if (lag_) {
    for (int i = 0; i < 4; ++i) {
      x_dot[i] = motor_speed_rate(p, x[i], rotor_speed_for_thrust(p, s.alloc.f(i)));
      s.f(i) = p.thrust_coefficient * x[i] * x[i];
    }
  } else {
    s.f = s.alloc.f;
  }
  if (p.loe.rotor != RotorId::kNone && t >= p.loe.time) {
    const int i = static_cast<int>(p.loe.rotor) - 1;
    s.f(i) *= 1.0 - p.loe.fraction;
  }
  s.applied = rotors_.wrench(s.f);
  return s;
}

}  // namespace uamc
