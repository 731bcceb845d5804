// The waypoint spline (common/spline.h) and the waypoints kind: it interpolates, its
// derivatives are the derivatives of its position, it is C⁴ (in fact C⁸) at every waypoint
// and at rest where it starts and stops holding, and mode from_file follows the yaw column.
// Plus one test over every kind of the registry (reference/kinds.h): each kind's derivatives
// up to snap agree with finite differences, so a new kind is covered when it is registered.
#include <catch2/catch.hpp>

#include "derivative_check.h"

#include <cmath>

#include "reference/reference.h"

using namespace uamc;
using namespace uamc::testing;

namespace {

// Uneven spacing, a climb, a yaw column with a large turn: a table that exercises every
// column and the conditioning of the local-τ formulation (h from 0.4 s to 4 s).
WaypointTable sample_table() {
  return WaypointTable({{0.0, 0.0, 0.0, -1.0, 0.0},
                        {2.0, 1.0, 0.5, -1.2, 0.5},
                        {2.4, 1.3, 0.9, -1.2, 0.9},
                        {5.0, 0.0, 2.0, -1.5, 2.5},
                        {9.0, -1.5, 0.0, -1.0, 3.5},
                        {11.0, 0.0, 0.0, -1.0, 3.0}});
}

ReferenceParams waypoints_reference(YawMode mode) {
  ReferenceParams ref;
  ref.kind = kind_id<Waypoints>;
  ref.get<WaypointsParams>().points = sample_table();
  ref.get<CurveYawParams>().mode = mode;
  return ref;
}


}  // namespace

TEST_CASE("the waypoint spline passes through every waypoint, yaw included", "[reference][waypoints]") {
  const ReferenceParams ref = waypoints_reference(YawMode::kFromFile);
  for (const auto& row : ref.get<WaypointsParams>().points.rows()) {
    const RefSample r = evaluate_reference(ref, row[0]);
    INFO("t = " << row[0]);
    CHECK((r.p - Vec3(row[1], row[2], row[3])).norm() < 1e-12);
    CHECK(std::abs(r.psi - row[4]) < 1e-12);
  }
}

TEST_CASE("waypoint derivatives up to snap agree with finite differences, in every yaw mode", "[reference][waypoints]") {
  for (YawMode mode : {YawMode::kConstant, YawMode::kAlongVelocity, YawMode::kFromFile}) {
    INFO("yaw mode " << static_cast<int>(mode));
    const ReferenceParams ref = waypoints_reference(mode);
    // Inside pieces, next to knots (the difference straddles t = 2.0 and 5.0) and in the holds.
    for (double t : {-1.0, 0.3, 1.0, 1.99995, 2.2, 4.99995, 7.1, 10.5, 12.0}) check_derivatives(ref, t, 10.0);
  }
}

TEST_CASE("the waypoint spline is C4 at every waypoint and at rest where it starts and stops holding", "[reference][waypoints]") {
  const WaypointTable table = sample_table();
  const PiecewisePolynomial& s = table.spline();
  // Left and right limits of p, v, a, j, s at each interior knot: piece i-1 and piece i
  // evaluated exactly at t_i. They agree to the solver's residual; 1e-9 relative to the
  // largest value of that derivative on the path (sampled) is far above it
  // and far below any real jump (a jump of 1e-3 of the scale would fail).
  std::array<double, PiecewisePolynomial::kDerivs> scale{};
  for (double t = 0; t <= 11.0; t += 0.01) {
    const auto d = s.evaluate(t);
    for (int r = 0; r < PiecewisePolynomial::kDerivs; ++r) scale[r] = std::max(scale[r], d[r].norm());
  }
  for (int i = 1; i < s.pieces(); ++i) {
    const double t = s.knots()[i];
    const auto left = s.evaluate_piece(i - 1, t), right = s.evaluate_piece(i, t);
    for (int r = 0; r < PiecewisePolynomial::kDerivs; ++r) {
      INFO("knot " << i << " (t = " << t << " s), derivative " << r << ": left " << left[r].transpose() << ", right "
                   << right[r].transpose());
      CHECK((left[r] - right[r]).norm() <= 1e-9 * scale[r]);
    }
  }
  // At the ends the pieces meet the holds: derivatives 1..4 are zero there.
  const auto first = s.evaluate_piece(0, s.knots().front()), last = s.evaluate_piece(s.pieces() - 1, s.knots().back());
  for (int r = 1; r < PiecewisePolynomial::kDerivs; ++r) {
    INFO("derivative " << r);
    CHECK(first[r].norm() <= 1e-9 * scale[r]);
    CHECK(last[r].norm() <= 1e-9 * scale[r]);
  }
}

TEST_CASE("two waypoints give the one-piece rest-to-rest polynomial, symmetric about its middle", "[reference][waypoints]") {
  // p(τ) = 126τ⁵ − 420τ⁶ + 540τ⁷ − 315τ⁸ + 70τ⁹ is the degree-9 rest-to-rest blend; its
  // middle value is 1/2 and its velocity there 315/128 (per unit time and distance).
  ReferenceParams ref;
  ref.kind = kind_id<Waypoints>;
  ref.get<WaypointsParams>().points = WaypointTable({{1.0, 0, 0, 0}, {3.0, 2, 0, 0}});
  const RefSample mid = evaluate_reference(ref, 2.0);
  CHECK(mid.p.x() == Approx(1.0).margin(1e-12));
  CHECK(mid.v.x() == Approx(2.0 * 315.0 / 128.0 / 2.0).epsilon(1e-12));
  const double tau = 0.3, x = 126 * std::pow(tau, 5) - 420 * std::pow(tau, 6) + 540 * std::pow(tau, 7) - 315 * std::pow(tau, 8) +
                                 70 * std::pow(tau, 9);
  CHECK(evaluate_reference(ref, 1.0 + 2 * tau).p.x() == Approx(2 * x).margin(1e-12));
  CHECK(evaluate_reference(ref, 1.0 + 2 * (1 - tau)).p.x() == Approx(2 - 2 * x).margin(1e-12));
}

TEST_CASE("yaw from the file follows the yaw column, and the other modes ignore it", "[reference][waypoints]") {
  const ReferenceParams from_file = waypoints_reference(YawMode::kFromFile);
  ReferenceParams constant = waypoints_reference(YawMode::kConstant);
  constant.get<CurveYawParams>().value = 0.25;
  // Between waypoints 2.4 s (0.9 rad) and 5 s (2.5 rad) the yaw rises: ψ̇ > 0 in the middle.
  const RefSample r = evaluate_reference(from_file, 3.7);
  CHECK(r.psi > 0.9);
  CHECK(r.psi < 2.5);
  CHECK(r.psi_dot > 0);
  CHECK(evaluate_reference(constant, 3.7).psi == 0.25);
  CHECK(evaluate_reference(constant, 3.7).psi_dot == 0.0);
  // Positions do not depend on the yaw mode.
  CHECK((evaluate_reference(constant, 3.7).p - r.p).norm() == 0.0);
}

TEST_CASE("every registered reference kind's derivatives up to snap agree with finite differences", "[reference][registry]") {
  for_each_kind([]<class K>() {
    ReferenceParams ref;
    ref.kind = kind_id<K>;
    ref.get<WaypointsParams>().points = sample_table();
    ref.get<CurveYawParams>().mode = YawMode::kAlongVelocity;
    INFO("kind " << K::name);
    // Away from pick_place's switching times (27, 32, 40, ...), where its snap jumps by design.
    for (double t : {0.7, 3.3, 7.7, 28.1, 45.3}) check_derivatives(ref, t, 10.0);
  });
}
