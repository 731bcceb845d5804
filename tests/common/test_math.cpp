#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "common/math.h"

using namespace uamc;

TEST_CASE("Psi(x) J_v equals J x and Phi(w) J_v equals w cross J w for random inputs", "[math]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    Mat3 A;
    for (int i = 0; i < 9; ++i) A.data()[i] = U(rng);
    const Mat3 J = A * A.transpose() + 0.1 * Mat3::Identity();  // random SPD with products
    const Vec3 x(U(rng), U(rng), U(rng)), w(U(rng), U(rng), U(rng));
    const Vec6 Jv = inertia_to_Jv(J);
    REQUIRE((Jv_to_inertia(Jv) - J).norm() < 1e-15 * (1 + J.norm()));
    REQUIRE((Psi(x) * Jv - J * x).norm() <= 1e-14 * (1 + (J * x).norm()));
    REQUIRE((Phi(w) * Jv - w.cross(J * w)).norm() <= 1e-14 * (1 + (J * w).norm()));
  }
}

TEST_CASE("Euler 3-2-1 angles round-trip through the rotation matrix", "[math]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.4, 1.4);
  for (int k = 0; k < 100; ++k) {
    const Vec3 e(U(rng), U(rng), 2.2 * U(rng));
    const Vec3 back = euler_zyx(rotation_from_euler_zyx(e(0), e(1), e(2)));
    REQUIRE((back - e).norm() < 1e-12);
  }
}

TEST_CASE("wrap_angle maps into the half-open interval from -pi to pi and preserves the angle modulo 2 pi", "[math]") {
  for (double x : {-10.0, -kPi, -3.0, 0.0, 3.0, kPi, 7.0, 100.0}) {
    const double y = wrap_angle(x);
    REQUIRE(y > -kPi);
    REQUIRE(y <= kPi);
    REQUIRE(std::abs(std::sin(y) - std::sin(x)) < 1e-12);
    REQUIRE(std::abs(std::cos(y) - std::cos(x)) < 1e-12);
  }
  REQUIRE(wrap_angle(-kPi) == Approx(kPi));
}

TEST_CASE("wrap_angle gives the bits of std::remainder, also on its shortcut", "[math]") {
  // wrap_angle returns x itself inside (-pi, pi] without calling std::remainder; the law's
  // records depend on that being the same value.
  const auto reference = [](double x) {
    double y = std::remainder(x, 2.0 * kPi);
    if (y <= -kPi) y += 2.0 * kPi;
    return y;
  };
  std::vector<double> xs = {0.0, -0.0, kPi, -kPi, 2 * kPi, -2 * kPi, 3 * kPi, -3 * kPi};
  for (const double b : {kPi, -kPi}) {
    xs.push_back(std::nextafter(b, 0.0));
    xs.push_back(std::nextafter(b, 2 * b));
  }
  for (int i = -4000; i <= 4000; ++i) xs.push_back(i * 1e-3 * kPi + 1e-7 * i);
  int differing = 0;
  for (const double x : xs)
    if (std::signbit(wrap_angle(x)) != std::signbit(reference(x)) || wrap_angle(x) != reference(x)) ++differing;
  REQUIRE(differing == 0);
}

TEST_CASE("is_physical_inertia rejects non-PD and triangle-violating tensors", "[math]") {
  REQUIRE(is_physical_inertia(Vec3(0.03, 0.03, 0.05).asDiagonal()));
  std::string why;
  REQUIRE_FALSE(is_physical_inertia(Vec3(0.03, -0.01, 0.05).asDiagonal(), &why));
  REQUIRE(why.find("positive definite") != std::string::npos);
  REQUIRE_FALSE(is_physical_inertia(Vec3(0.01, 0.01, 0.05).asDiagonal(), &why));
  REQUIRE(why.find("triangle") != std::string::npos);
}
