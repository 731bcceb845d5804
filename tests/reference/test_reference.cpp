#include <catch2/catch.hpp>

#include "derivative_check.h"

#include "reference/reference.h"

using namespace uamc;
using namespace uamc::testing;

TEST_CASE("figure-8 derivatives are the derivatives of the position and yaw", "[reference]") {
  ReferenceParams ref;
  ref.kind = kind_id<Figure8>;
  for (double t : {0.0, 0.37, 2.5, 4.9, 7.3, 55.1}) check_derivatives(ref, t, 10.0);
  const RefSample r = evaluate_reference(ref, 2.5);  // quarter period: x at its amplitude
  CHECK(r.p.x() == Approx(1.5));
  CHECK(r.p.y() == Approx(0.0).margin(1e-12));
  CHECK(r.p.z() == Approx(-1.0));
  CHECK(evaluate_reference(ref, 0.0).psi == Approx(0.75 * kPi));
}

TEST_CASE("point-to-point move is smooth with zero rates at both ends", "[reference]") {
  ReferenceParams ref;
  ref.kind = kind_id<PointToPoint>;
  ref.get<PointToPointParams>() = {Vec3(0, 0, 0), Vec3(1, -2, -1), 0.0, 1.0, 2.0, 4.0};
  for (double t : {2.3, 3.0, 4.1, 5.9}) check_derivatives(ref, t, 10.0);
  const RefSample s = evaluate_reference(ref, 2.0), e = evaluate_reference(ref, 6.0);
  CHECK(s.p.norm() == Approx(0.0).margin(1e-15));
  CHECK((e.p - Vec3(1, -2, -1)).norm() == Approx(0.0).margin(1e-12));
  CHECK(e.v.norm() + e.a.norm() + e.j.norm() == Approx(0.0).margin(1e-12));
  CHECK(evaluate_reference(ref, 4.0).p.x() == Approx(0.5));  // symmetric blend: half way at mid time
}

TEST_CASE("pick-and-place follows Table 4 of the paper", "[reference]") {
  ReferenceParams ref;
  ref.kind = kind_id<PickPlace>;
  const PickPlaceParams& q = ref.get<PickPlaceParams>();
  CHECK((evaluate_reference(ref, 10.0).p - q.location1).norm() < 1e-15);
  // Dip: h(t - 27) = [0, 0, 0.1 sin(π (t - 27) / 5)], deepest at 29.5 s.
  CHECK(evaluate_reference(ref, 29.5).p.z() == Approx(q.location1.z() + 0.1));
  // Transfer: half way at the logistic centre 45 s, yaw likewise.
  const RefSample mid = evaluate_reference(ref, 45.0);
  CHECK((mid.p - 0.5 * (q.location1 + q.location2)).norm() < 1e-12);
  CHECK(mid.psi == Approx(-0.25 * kPi));
  CHECK((evaluate_reference(ref, 62.0).p - q.location2).norm() < 1e-15);
  CHECK(evaluate_reference(ref, 90.0).p.norm() < 1e-15);
  for (double t : {28.0, 30.5, 41.0, 45.5, 52.0, 68.0}) check_derivatives(ref, t, 10.0);
  // Payload held from the grasp (29 s) to the release (70 s).
  CHECK_FALSE(payload_attached(ref, 28.9));
  CHECK(payload_attached(ref, 29.0));
  CHECK(payload_attached(ref, 69.9));
  CHECK_FALSE(payload_attached(ref, 70.0));
}

TEST_CASE("arm references match the paper and have consistent derivatives", "[reference]") {
  ReferenceParams ref;
  ArmMotionParams arm;
  arm.kind = ArmMotionKind::kSinusoid;  // Fig. 5: α1 = (π/3) sin(π t), α2 = (3π/2) t
  arm.amplitude = Vec2(kPi / 3, 0);
  arm.frequency = Vec2(0.5, 0);
  arm.rate = Vec2(0, 1.5 * kPi);
  const double t = 0.8, h = 1e-5;
  const ArmRefSample s = evaluate_arm_reference(arm, ref, t);
  CHECK(s.alpha(0) == Approx(kPi / 3 * std::sin(kPi * t)));
  CHECK(s.alpha(1) == Approx(1.5 * kPi * t));
  const ArmRefSample a = evaluate_arm_reference(arm, ref, t - h), b = evaluate_arm_reference(arm, ref, t + h);
  CHECK(((b.alpha - a.alpha) / (2 * h) - s.alpha_dot).norm() < 1e-6);
  CHECK(((b.alpha_dot - a.alpha_dot) / (2 * h) - s.alpha_ddot).norm() < 1e-5);

  arm.kind = ArmMotionKind::kPickPlace;  // Home until ~20 s, Extended around 30 s, Home at 50 s
  CHECK((evaluate_arm_reference(arm, ref, 10.0).alpha - ref.get<PickPlaceParams>().arm_home).norm() < 1e-6);
  CHECK((evaluate_arm_reference(arm, ref, 30.0).alpha - ref.get<PickPlaceParams>().arm_extended).norm() < 1e-3);
  CHECK((evaluate_arm_reference(arm, ref, 50.0).alpha - ref.get<PickPlaceParams>().arm_home).norm() < 1e-6);
  CHECK((evaluate_arm_reference(arm, ref, 25.0).alpha -
         0.5 * (ref.get<PickPlaceParams>().arm_home + ref.get<PickPlaceParams>().arm_extended)).norm() < 1e-12);
}

TEST_CASE("helix, circle and Lissajous derivatives up to snap agree with finite differences, in both yaw modes", "[reference]") {
  for (YawMode mode : {YawMode::kConstant, YawMode::kAlongVelocity}) {
    for (ReferenceKind kind : {kind_id<Helix>, kind_id<Circle>, kind_id<Lissajous>}) {
      ReferenceParams ref;
      ref.kind = kind;
      ref.get<CurveYawParams>().mode = mode;
      ref.get<CurveYawParams>().value = 0.3;
      ref.get<HelixParams>().phase = 0.4;
      ref.get<LissajousParams>().amplitude = Vec3(1.5, 1.0, 0.3);
      ref.get<LissajousParams>().frequency = Vec3(0.1, 0.15, 0.05);
      ref.get<LissajousParams>().phase = Vec3(0.1, 0.2, 0.3);
      INFO("kind " << static_cast<int>(kind) << ", yaw mode " << static_cast<int>(mode));
      for (double t : {0.0, 1.3, 4.2, 7.7, 33.3}) check_derivatives(ref, t, 10.0);
    }
  }
}

TEST_CASE("the circle keeps its radius and altitude, the helix climbs at its rate, and yaw follows the velocity", "[reference]") {
  ReferenceParams ref;
  ref.kind = kind_id<Circle>;
  ref.get<CurveYawParams>().mode = YawMode::kAlongVelocity;
  for (double t : {0.0, 2.0, 5.5}) {
    const RefSample r = evaluate_reference(ref, t);
    CHECK((r.p - ref.get<HelixParams>().centre).head<2>().norm() == Approx(ref.get<HelixParams>().radius));
    CHECK(r.p.z() == ref.get<HelixParams>().centre.z());
    CHECK(std::cos(r.psi) * r.v.y() - std::sin(r.psi) * r.v.x() == Approx(0.0).margin(1e-12));
    CHECK(r.psi_dot == Approx(2 * kPi / ref.get<HelixParams>().period));  // a circle turns at w
  }
  ref.kind = kind_id<Helix>;
  CHECK(evaluate_reference(ref, 10.0).p.z() == Approx(ref.get<HelixParams>().centre.z() + 10 * ref.get<HelixParams>().climb_rate));
}

TEST_CASE("the Lissajous curve with frequencies f, 2f is the figure-8", "[reference]") {
  ReferenceParams a, b;
  a.kind = kind_id<Figure8>;
  b.kind = kind_id<Lissajous>;
  b.get<CurveYawParams>().mode = YawMode::kConstant;
  for (double t : {0.0, 1.1, 3.7, 8.2}) {
    const RefSample x = evaluate_reference(a, t), y = evaluate_reference(b, t);
    CHECK((x.p - y.p).norm() < 1e-12);
    CHECK((x.v - y.v).norm() < 1e-12);
    CHECK((x.s - y.s).norm() < 1e-10);
  }
}
