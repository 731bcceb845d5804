// Smooth scalar blends with their derivatives, shared by the kinds that move between
// holds (point_to_point, pick_place) and by the arm's pick-and-place schedule.
#pragma once

#include <cmath>

namespace uamc::blend {

/// Logistic σ(x) = 1/(1+e^-x) and its first four derivatives with respect to x.
struct Logistic {
  double s[5];
};
inline Logistic logistic(double x) {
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

/// Septic minimum-snap blend on τ ∈ [0,1]: zero velocity, acceleration and jerk at both ends.
/// b(τ) = 35τ⁴ − 84τ⁵ + 70τ⁶ − 20τ⁷, and its derivatives with respect to τ.
inline void septic(double tau, double b[5]) {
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

}  // namespace uamc::blend
