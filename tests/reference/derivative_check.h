// The finite-difference check the reference tests share: central differences of each
// derivative against the next one. With h = 1e-4 s the truncation error is O(h² |f'''|)
// ≈ 1e-8 × (derivative scale) and the round-off O(eps |f| / h) ≈ 1e-11; 1e-6 relative to
// the scale leaves a wide margin for both.
#pragma once

#include <catch2/catch.hpp>

#include <cmath>

#include "reference/reference.h"

namespace uamc::testing {

inline void check_derivatives(const ReferenceParams& ref, double t, double scale) {
  const double h = 1e-4;
  const RefSample a = evaluate_reference(ref, t - h), b = evaluate_reference(ref, t + h);
  const RefSample c = evaluate_reference(ref, t);
  const double tol = 1e-6 * scale;
  INFO("t = " << t);
  CHECK(((b.p - a.p) / (2 * h) - c.v).norm() < tol);
  CHECK(((b.v - a.v) / (2 * h) - c.a).norm() < tol);
  CHECK(((b.a - a.a) / (2 * h) - c.j).norm() < tol);
  CHECK(((b.j - a.j) / (2 * h) - c.s).norm() < tol);
  CHECK(std::abs((b.psi - a.psi) / (2 * h) - c.psi_dot) < tol);
  CHECK(std::abs((b.psi_dot - a.psi_dot) / (2 * h) - c.psi_ddot) < tol);
}

}  // namespace uamc::testing
