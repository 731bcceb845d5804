// The classical fourth-order Runge–Kutta step (Kutta 1901; Hairer, Nørsett and Wanner,
// Solving Ordinary Differential Equations I, Table 1.2 of Sec. II.1), the one RK4 of uamc:
//   k1 = f(t, y),  k2 = f(t + h/2, y + h/2 k1),  k3 = f(t + h/2, y + h/2 k2),  k4 = f(t + h, y + h k3),
//   y(t + h) = y + h/6 (k1 + 2 k2 + 2 k3 + k4).
// The plants (model (4), the Bullet multibody) and the sampled-data controller all take their
// steps here. A state type Y and its derivative type K describe their vector space by two
// functions found by argument-dependent lookup:
//   Y rk4_axpy(const Y& y, double a, const K& k);                         // y + a k
//   Y rk4_combine(const Y& y, double c, const K& k1, const K& k2, const K& k3, const K& k4);
//                                                         // y + c (k1 + 2 k2 + 2 k3 + k4)
// (for each component, in exactly that order of operations, so that every state type's step
// gives the same bits for the same numbers). Constraints that the flow keeps only to
// O(h^5) (a unit quaternion, RᵀR = I) are restored by the caller after the step.
#pragma once

#include <array>
#include <type_traits>

namespace uamc {

/// One RK4 step of y' = f(y) from y0 over h. `f(stage, offset, y)` returns the derivative at
/// stage 0..3 (time offsets 0, h/2, h/2, h from the start of the step).
template <class Y, class F>
Y rk4_step(const Y& y0, double h, F&& f) {
  using K = std::decay_t<std::invoke_result_t<F&, int, double, const Y&>>;
  const K k1 = f(0, 0.0, y0);
  const K k2 = f(1, 0.5 * h, rk4_axpy(y0, 0.5 * h, k1));
  const K k3 = f(2, 0.5 * h, rk4_axpy(y0, 0.5 * h, k2));
  const K k4 = f(3, h, rk4_axpy(y0, h, k3));
  return rk4_combine(y0, h / 6.0, k1, k2, k3, k4);
}

/// A short vector of doubles whose length is known at run time (the controller and joint-loop
/// states of a closed loop), with the operations rk4_step needs.
template <int Max>
struct SmallVec {
  std::array<double, Max> v{};
  int n = 0;
  SmallVec() = default;
  SmallVec(const double* x, int size) : n(size) {
    for (int j = 0; j < size; ++j) v[j] = x[j];
  }
  double* data() { return v.data(); }
  const double* data() const { return v.data(); }
  void copy_to(double* x) const {
    for (int j = 0; j < n; ++j) x[j] = v[j];
  }
};

template <int Max>
SmallVec<Max> rk4_axpy(const SmallVec<Max>& y, double a, const SmallVec<Max>& k) {
  SmallVec<Max> r;
  r.n = y.n;
  for (int j = 0; j < y.n; ++j) r.v[j] = y.v[j] + a * k.v[j];
  return r;
}

template <int Max>
SmallVec<Max> rk4_combine(const SmallVec<Max>& y, double c, const SmallVec<Max>& k1, const SmallVec<Max>& k2,
                          const SmallVec<Max>& k3, const SmallVec<Max>& k4) {
  SmallVec<Max> r;
  r.n = y.n;
  for (int j = 0; j < y.n; ++j) r.v[j] = y.v[j] + c * (k1.v[j] + 2.0 * k2.v[j] + 2.0 * k3.v[j] + k4.v[j]);
  return r;
}

}  // namespace uamc
