// Properties of the parameter distributions and of the inertia dispersion.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>
#include <boost/math/distributions/normal.hpp>

#include "sampling/distributions.h"
#include "sampling/sampling.h"
#include "common/math.h"

using namespace uamc;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kUMin = 0x1p-54;        // smallest u a design produces
constexpr double kUMax = 1.0 - 0x1p-53;  // largest u a design produces

const boost::math::normal_distribution<double> N01;

/// Sample quantile (type 7, linear interpolation) of a copy of x.
double sample_quantile(std::vector<double> x, double p) {
  std::sort(x.begin(), x.end());
  const double h = (static_cast<double>(x.size()) - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, x.size() - 1);
  return x[lo] + (h - static_cast<double>(lo)) * (x[hi] - x[lo]);
}

/// u grid: 1000 interior points plus the extreme values a design can produce.
std::vector<double> u_grid() {
  std::vector<double> u = {kUMin, 1e-12, 1e-6};
  for (int k = 0; k < 1000; ++k) u.push_back((k + 0.5) / 1000.0);
  for (double v : {1 - 1e-6, 1 - 1e-12, kUMax}) u.push_back(v);
  return u;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Validation, support, parsing

TEST_CASE("validate_distribution names the violated constraint and the offending field", "[distributions]") {
  auto check = [](const Distribution& d, const std::string& field, const std::string& message) {
    const auto p = validate_distribution(d);
    REQUIRE(p.has_value());
    CHECK(p->field == field);
    CHECK(p->message == message);
  };
  check(Distribution::uniform(1, 1), "hi", "hi must be greater than lo");
  check(Distribution::uniform(2, 1), "hi", "hi must be greater than lo");
  check(Distribution::uniform(std::nan(""), 1), "lo", "lo must be a finite number");
  check(Distribution::normal(0, 0), "sd", "sd must be positive");
  check(Distribution::normal(0, -1), "sd", "sd must be positive");
  check(Distribution::normal(kInf, 1), "mean", "mean must be a finite number");
  check(Distribution::truncated_normal(0, 0, -1, 1), "sd", "sd must be positive");
  check(Distribution::truncated_normal(0, 1, 1, -1), "hi", "hi must be greater than lo");
  check(Distribution::truncated_normal(0, 1, kInf, kInf), "lo", "lo must be a number below +inf");
  check(Distribution::log_uniform(0, 1), "lo", "log_uniform needs lo > 0");
  check(Distribution::log_uniform(-1, 1), "lo", "log_uniform needs lo > 0");
  check(Distribution::log_uniform(2, 1), "hi", "hi must be greater than lo");
  check(Distribution::choice({}), "values", "choice needs at least one value");
  check(Distribution::choice({1, 2}, {0, 0}), "weights", "weights must be non-negative and not all zero");
  check(Distribution::choice({1, 2}, {1, -1}), "weights", "weights must be non-negative and not all zero");
  check(Distribution::choice({1, 2, 3}, {1, 1}), "weights",
        "weights must have one entry per value (3 values, 2 weights)");
  check(Distribution::constant(std::nan("")), "value", "value must be a finite number");

  CHECK_FALSE(validate_distribution(Distribution::uniform(-0.3, 0.3, true)).has_value());
  CHECK_FALSE(validate_distribution(Distribution::normal(1, 0.1)).has_value());
  CHECK_FALSE(validate_distribution(Distribution::truncated_normal(0, 1, -kInf, kInf)).has_value());
  CHECK_FALSE(validate_distribution(Distribution::truncated_normal(0, 1, 2, kInf)).has_value());
  CHECK_FALSE(validate_distribution(Distribution::log_uniform(0.1, 10)).has_value());
  CHECK_FALSE(validate_distribution(Distribution::choice({1, 2}, {0, 1})).has_value());
  CHECK_FALSE(validate_distribution(Distribution::constant(3)).has_value());
}

TEST_CASE("support reports the closed range of the draw including infinite tails", "[distributions]") {
  auto same = [](Interval a, Interval b) { return a.lo == b.lo && a.hi == b.hi; };
  CHECK(same(support(Distribution::uniform(-1, 2)), {-1, 2}));
  CHECK(same(support(Distribution::normal(5, 1)), {-kInf, kInf}));
  CHECK(same(support(Distribution::truncated_normal(0, 1, 0, kInf)), {0, kInf}));
  CHECK(same(support(Distribution::log_uniform(0.5, 4)), {0.5, 4}));
  CHECK(same(support(Distribution::constant(3)), {3, 3}));
  // A zero-weight value is never drawn, so it is outside the support.
  CHECK(same(support(Distribution::choice({5, -7, 2}, {1, 0, 1})), {2, 5}));
  // Relative: nominal (1 + x); a negative nominal swaps the ends.
  CHECK(same(value_support(Distribution::uniform(-0.3, 0.3, true), 2.0), {2.0 * 0.7, 2.0 * 1.3}));
  CHECK(same(value_support(Distribution::uniform(-0.3, 0.3, true), -2.0), {-2.0 * 1.3, -2.0 * 0.7}));
  CHECK(same(value_support(Distribution::uniform(-0.3, 0.3, false), -2.0), {-0.3, 0.3}));
}

TEST_CASE("distribution kinds parse from their campaign-file names", "[distributions]") {
  for (auto k : {DistributionKind::kConstant, DistributionKind::kUniform, DistributionKind::kNormal,
                 DistributionKind::kTruncatedNormal, DistributionKind::kLogUniform,
                 DistributionKind::kChoice})
    CHECK(distribution_kind_from_string(to_string(k)) == k);
  CHECK(to_string(DistributionKind::kTruncatedNormal) == "truncated_normal");
  CHECK_FALSE(distribution_kind_from_string("gaussian").has_value());
}

// ---------------------------------------------------------------------------------------
// Quantiles

TEST_CASE("uniform quantile is affine in u and stays inside its bounds", "[distributions]") {
  const auto d = Distribution::uniform(-1.0, 3.0);
  for (double u : u_grid()) {
    const double x = quantile(d, u);
    REQUIRE(x >= -1.0);
    REQUIRE(x <= 3.0);
    REQUIRE(x == Approx(-1.0 + 4.0 * u).margin(1e-15));  // a couple of ulps of the range
  }
  CHECK(quantile(d, 0.5) == 1.0);
  CHECK(quantile(d, 0.25) == 0.0);
}

TEST_CASE("normal quantiles match the analytic values and the sample median and 95th percentile", "[distributions]") {
  const double mean = 2.0, sd = 0.5;
  const auto d = Distribution::normal(mean, sd);
  // Deterministic quantiles against the tabulated normal quantiles.
  CHECK(quantile(d, 0.5) == Approx(mean).margin(1e-15));
  CHECK(quantile(d, 0.95) == Approx(mean + sd * 1.6448536269514722).epsilon(1e-14));
  CHECK(quantile(d, 0.025) == Approx(mean - sd * 1.959963984540054).epsilon(1e-14));
  CHECK(quantile(d, 1e-10) == Approx(mean - sd * 6.361340902404056).epsilon(1e-13));
  // Extreme design values stay finite (about 8.2 sd).
  CHECK(std::isfinite(quantile(d, kUMin)));
  CHECK(std::isfinite(quantile(d, kUMax)));
  CHECK(quantile(d, kUMax) > mean + 8 * sd);

  // Through a random design: the sample median has standard error 1.2533 sd / sqrt(n) and the
  // sample 95th percentile sqrt(0.95 * 0.05) / (sqrt(n) phi(1.645)) sd = 0.0211 sd at
  // n = 10^4; the tolerances are 4 standard errors.
  constexpr std::uint64_t n = 10000;
  const Design design({DesignKind::kRandom, 123, n, 1});
  std::vector<double> x(n);
  for (std::uint64_t i = 0; i < n; ++i) x[i] = sample(d, design.u(i, 0), 0.0);
  const double se_median = 1.2533 * sd / 100.0, se_p95 = 0.0211 * sd;
  CHECK(std::abs(sample_quantile(x, 0.5) - mean) < 4 * se_median);
  CHECK(std::abs(sample_quantile(x, 0.95) - (mean + 1.6448536269514722 * sd)) < 4 * se_p95);
}

TEST_CASE("truncated normal stays inside its bounds exactly and its CDF matches the Boost normal CDF", "[distributions]") {
  struct Case {
    double mean, sd, lo, hi;
  };
  const std::vector<Case> cases = {
      {0, 1, -1, 2},        {0, 1, 2, 3},       {0, 1, -3, -2},     {0, 1, 5, kInf},
      {0, 1, -kInf, -6},    {10, 2, -kInf, kInf}, {0, 1, 8, 8.5},   {0, 1, 20, kInf},
      {0, 1, 29.9, 30.5},   {1, 0.1, 0.9, 0.9 + 1e-9}, {0, 1, -kInf, 0}, {-3, 1e-3, -3.002, -2.9995}};
  for (const auto& c : cases) {
    const auto d = Distribution::truncated_normal(c.mean, c.sd, c.lo, c.hi);
    const double a = (c.lo - c.mean) / c.sd, b = (c.hi - c.mean) / c.sd;
    const bool upper = a > 0;
    // Truncated CDF with Boost, in the complement form when both bounds are in the upper half.
    auto F = [&](double x) {
      const double z = (x - c.mean) / c.sd;
      if (upper) {
        const double Qa = cdf(complement(N01, a)), Qb = cdf(complement(N01, b));
        return (Qa - cdf(complement(N01, z))) / (Qa - Qb);
      }
      const double Pa = cdf(N01, a), Pb = cdf(N01, b);
      return (cdf(N01, z) - Pa) / (Pb - Pa);
    };
    double prev = -kInf;
    for (double u : u_grid()) {
      const double x = quantile(d, u);
      CAPTURE(c.mean, c.sd, c.lo, c.hi, u, x);
      REQUIRE(std::isfinite(x));
      REQUIRE(x >= c.lo);  // exact, not approximately
      REQUIRE(x <= c.hi);
      REQUIRE(x >= prev);  // monotone in u
      prev = x;
      // The inverse is computed to a few ulps of the standardised value; through the CDF
      // slope that is at most ~1e-12 in probability for these truncations (density times
      // width <= ~4e3 for the narrowest case at 1e-9 sd is handled by the bound check only).
      if (c.hi - c.lo > 1e-6 * c.sd) CHECK(F(x) == Approx(u).margin(1e-11));
    }
  }
}

TEST_CASE("truncated normal tail algorithm agrees with the Boost complement form where both are representable", "[distributions]") {
  // Between 8 and 30 sd both the Mills-ratio Newton iteration and Boost's complement
  // quantile are accurate; they must agree to ~1e-12 in z (a few ulps of z near 30 is 1e-14;
  // Boost's erfc_inv is accurate to a few ulps of the tail probability, i.e. ~1e-16/z in z).
  for (double a : {8.0, 10.0, 15.0, 22.0, 29.0}) {
    for (double w : {1e-3, 0.1, 1.0, kInf}) {
      const double b = a + w;
      const double Qa = cdf(complement(N01, a)), Qb = std::isinf(b) ? 0.0 : cdf(complement(N01, b));
      for (double u : {1e-9, 0.01, 0.3, 0.5, 0.9, 0.999999}) {
        const double z_boost = quantile(complement(N01, Qa - u * (Qa - Qb)));
        const double z_tail = truncated_normal_upper_tail_quantile(a, b, u);
        CAPTURE(a, w, u, z_boost, z_tail);
        CHECK(z_tail == Approx(z_boost).margin(1e-12));
      }
    }
  }
}

TEST_CASE("truncated normal far in the tail matches the exponential asymptote and its mirror image", "[distributions]") {
  // For a >= 38 the tail mass underflows in double, so Boost cannot be the reference. The
  // asymptote: with t = z - a and E = -log(1 - u), a t = E - t^2/2 - log(R(a)/R(a + t)), so
  // |a t - E| <= (E^2 / 2 + E) / a^2 to leading order (R the Mills ratio, R'/R ~ -1/a^2 t);
  // 1.5 times that, plus the rounding of z = a + t to one ulp of z, amplified by a.
  for (double a : {40.0, 100.0, 1e4}) {
    const auto d = Distribution::truncated_normal(0, 1, a, kInf);
    const auto mirror = Distribution::truncated_normal(0, 1, -kInf, -a);
    for (double u : {1e-9, 0.1, 0.5, 0.9, 0.99}) {
      const double z = quantile(d, u), E = -std::log1p(-u);
      CAPTURE(a, u, z, E);
      REQUIRE(z >= a);
      CHECK(std::abs(a * (z - a) - E) <= 1.5 * (E * E / 2 + E) / (a * a) + 2 * a * z * 0x1p-52);
      // Mirror symmetry: F_{-Z}(-z) = 1 - F_Z(z); 1 - u is exact on this u set to 1 ulp.
      CHECK(quantile(mirror, 1.0 - u) == Approx(-z).epsilon(1e-13));
    }
    CHECK(std::isfinite(quantile(d, kUMax)));
    CHECK(quantile(d, kUMin) >= a);
  }
  // A narrow window far out: stays inside and is near-uniform in it (density ratio across
  // the window exp(-a w) = 0.96 for a = 40, w = 1e-3).
  const auto narrow = Distribution::truncated_normal(0, 1, 40, 40.001);
  CHECK(quantile(narrow, 0.5) > 40.0004);
  CHECK(quantile(narrow, 0.5) < 40.0006);
  CHECK(quantile(narrow, kUMax) <= 40.001);
}

TEST_CASE("log uniform draws have a uniform logarithm and the geometric mean as median", "[distributions]") {
  const auto d = Distribution::log_uniform(0.1, 10.0);
  CHECK(quantile(d, 0.5) == Approx(1.0).epsilon(1e-15));
  for (double u : u_grid()) {
    const double x = quantile(d, u);
    REQUIRE(x >= 0.1);
    REQUIRE(x <= 10.0);
    // log x = log 0.1 + u log 100; exp/log errors are ~1 ulp.
    REQUIRE(std::log(x) == Approx(std::log(0.1) + u * std::log(100.0)).margin(1e-14));
  }
}

TEST_CASE("choice picks each value with the frequency of its weight and never a zero-weight value", "[distributions]") {
  // On the grid u_k = (k + 0.5)/M the count of each value is exact to +-1.
  constexpr int M = 4000;
  const auto weighted = Distribution::choice({10, 20, 30}, {1, 0, 3});
  const auto equal = Distribution::choice({10, 20, 30, 40});
  std::array<int, 3> cw{};
  std::array<int, 4> ce{};
  for (int k = 0; k < M; ++k) {
    const double u = (k + 0.5) / M;
    ++cw[choice_index(weighted, u)];
    ++ce[choice_index(equal, u)];
    REQUIRE(quantile(weighted, u) == weighted.values[choice_index(weighted, u)]);
  }
  CHECK(std::abs(cw[0] - 1000) <= 1);
  CHECK(cw[1] == 0);
  CHECK(std::abs(cw[2] - 3000) <= 1);
  for (int c : ce) CHECK(std::abs(c - 1000) <= 1);
  for (double u : {kUMin, kUMax}) {
    CHECK(choice_index(weighted, u) != 1);
    CHECK(choice_index(equal, u) < 4);
  }
  CHECK(choice_index(Distribution::choice({1, 2, 3}, {0, 1, 0}), kUMax) == 1);
  CHECK(choice_index(Distribution::choice({1, 2, 3}, {0, 1, 0}), kUMin) == 1);
}

TEST_CASE("relative distributions scale the nominal by one plus the draw and absolute ones ignore it", "[distributions]") {
  const std::vector<Distribution> kinds = {
      Distribution::constant(0.1),           Distribution::uniform(-0.3, 0.3),
      Distribution::normal(0, 0.1),          Distribution::truncated_normal(0, 0.1, -0.2, 0.2),
      Distribution::log_uniform(0.5, 2.0),   Distribution::choice({-0.1, 0.0, 0.1})};
  for (Distribution d : kinds) {
    for (double u : {0.01, 0.3, 0.77}) {
      d.relative = false;
      const double x = quantile(d, u);
      CHECK(sample(d, u, 2.5) == x);
      CHECK(sample(d, u, -7.0) == x);
      d.relative = true;
      CHECK(sample(d, u, 2.5) == 2.5 * (1.0 + x));
      CHECK(sample(d, u, -7.0) == -7.0 * (1.0 + x));
    }
  }
  // +-30 %: the ends of a relative uniform(-0.3, 0.3) on nominal 2 are 1.4 and 2.6.
  const auto pct = Distribution::uniform(-0.3, 0.3, true);
  CHECK(sample(pct, kUMin, 2.0) == Approx(1.4).epsilon(1e-15));
  CHECK(sample(pct, kUMax, 2.0) == Approx(2.6).epsilon(1e-15));
  CHECK(sample(pct, 0.5, 2.0) == 2.0);
  // Zero relative dispersion returns the nominal bit for bit.
  CHECK(sample(Distribution::constant(0.0, true), 0.42, 0.123456789) == 0.123456789);
}

TEST_CASE("vector3 dispersion applies the distribution per component with one u each", "[distributions]") {
  const Vec3 nominal(1.0, -2.0, 0.5);
  const auto d = Distribution::uniform(-0.1, 0.1, true);
  const std::array<double, kVector3Dims> u{0.1, 0.5, 0.9};
  const Vec3 v = disperse_vector3(nominal, d, u);
  for (int k = 0; k < 3; ++k) CHECK(v(k) == sample(d, u[k], nominal(k)));
}

// ---------------------------------------------------------------------------------------
// Inertia dispersion

namespace {

Mat3 rotated(const Vec3& moments, const Vec3& axis, double angle) {
  const Mat3 R = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  const Mat3 J = R * moments.asDiagonal() * R.transpose();
  return 0.5 * (J + J.transpose());
}

Vec3 eigenvalues(const Mat3& J) { return Eigen::SelfAdjointEigenSolver<Mat3>(J).eigenvalues(); }

}  // namespace

TEST_CASE("dispersed inertia is always physical for 40 percent scale and 30 degree rotations", "[distributions][inertia]") {
  const std::vector<std::pair<const char*, Mat3>> nominals = {
      {"vehicle", Vec3(0.03, 0.03, 0.05).asDiagonal()},
      {"with products", rotated(Vec3(0.02, 0.03, 0.045), Vec3(1, 2, 3), 0.7)},
      {"thin rod", rotated(Vec3(1e-5, 1.0, 1.0), Vec3(0, 1, 1), 0.3)},
      {"flat plate on the triangle boundary", Vec3(1.0, 2.0, 3.0).asDiagonal()},
  };
  InertiaDispersion disp;
  disp.scale = Distribution::uniform(-0.4, 0.4, true);
  disp.max_angle = 30.0 * kPi / 180.0;
  constexpr std::uint64_t n = 10000;
  const Design design({DesignKind::kRandom, 8, n, kInertiaDims});
  for (const auto& [name, J0] : nominals) {
    REQUIRE_FALSE(validate_inertia_dispersion(disp, J0).has_value());
    const Vec3 I = eigenvalues(J0);
    std::uint64_t fixed = 0;
    for (std::uint64_t i = 0; i < n; ++i) {
      std::array<double, kInertiaDims> u;
      design.row(i, u);
      const InertiaDraw draw = disperse_inertia(J0, disp, u);
      std::string why;
      CAPTURE(name, i, why);
      REQUIRE(is_physical_inertia(draw.J, &why));
      REQUIRE(draw.J == draw.J.transpose());  // exactly symmetric
      // The tensor has the reported principal moments (to rounding of the products).
      Vec3 m = draw.moments;
      std::sort(m.data(), m.data() + 3);
      REQUIRE((eigenvalues(draw.J) - m).norm() <= 1e-13 * m.maxCoeff());
      // The fix is applied exactly when the scaled moments break a triangle inequality.
      Vec3 s;
      for (int k = 0; k < 3; ++k) s(k) = sample(disp.scale, u[k], I(k));
      const bool broken = s.sum() < 2 * s.maxCoeff();
      REQUIRE(draw.triangle_fixed == broken);
      if (!broken) REQUIRE(draw.moments == s);
      fixed += draw.triangle_fixed;
    }
    CAPTURE(name, fixed);
    // The test must exercise the fix: +-40 % breaks the plate's (tight) inequality in about
    // half of the draws.
    if (std::string(name) == "flat plate on the triangle boundary") CHECK(fixed > n / 4);
  }
}

TEST_CASE("dispersed inertia equals the nominal bit for bit with zero scale and zero angle", "[distributions][inertia]") {
  const Mat3 J0 = rotated(Vec3(0.02, 0.03, 0.045), Vec3(1, -1, 2), 0.4);
  InertiaDispersion none;  // constant(0) relative, max_angle 0
  const std::array<double, kInertiaDims> u{0.1, 0.9, 0.5, 0.3, 0.7, 0.99};
  const InertiaDraw draw = disperse_inertia(J0, none, u);
  CHECK(draw.J == J0);
  CHECK_FALSE(draw.triangle_fixed);
  // A nonzero range evaluated at its midpoint (x = 0 exactly) also gives the nominal.
  InertiaDispersion mid;
  mid.scale = Distribution::uniform(-0.4, 0.4, true);
  const std::array<double, kInertiaDims> half{0.5, 0.5, 0.5, 0.3, 0.7, 0.0};
  CHECK(disperse_inertia(J0, mid, half).J == J0);
}

TEST_CASE("triangle fix moves the moments the least distance toward the nominal ratios", "[distributions][inertia]") {
  const Vec3 nominal(1.0, 1.0, 1.9);
  const Vec3 scaled(0.6, 0.6, 1.4 * 1.9);  // 1.2 < 2.66: violates I1 + I2 >= I3
  double t = -1;
  const Vec3 fixed = fix_principal_moments(scaled, nominal, &t);
  CAPTURE(t, fixed.transpose());
  REQUIRE(t > 0);
  REQUIRE(t < 1);
  // On the boundary of the violated inequality (to rounding) and valid.
  CHECK(fixed(0) + fixed(1) == Approx(fixed(2)).epsilon(1e-14));
  CHECK(is_physical_inertia(fixed.asDiagonal()));
  // Same trace and on the segment toward the nominal ratios at that trace.
  CHECK(fixed.sum() == Approx(scaled.sum()).epsilon(1e-15));
  const Vec3 target = nominal * (scaled.sum() / nominal.sum());
  CHECK((fixed - ((1 - t) * scaled + t * target)).norm() < 1e-15);
  // Minimal: any smaller step still violates the inequality.
  const Vec3 less = (1 - (t - 1e-6)) * scaled + (t - 1e-6) * target;
  CHECK(less(0) + less(1) < less(2));
  // Valid moments pass through untouched, bit for bit.
  const Vec3 ok(0.5, 0.6, 0.7);
  CHECK(fix_principal_moments(ok, nominal, &t) == ok);
  CHECK(t == 0);
  // Deterministic: the same input gives the same bits.
  CHECK(fix_principal_moments(scaled, nominal) == fixed);
}

TEST_CASE("inertia rotation keeps the principal moments and turns the axes by at most the maximum angle", "[distributions][inertia]") {
  const Vec3 moments(2.0, 3.0, 4.0);  // distinct, so each principal axis is defined
  const Mat3 J0 = moments.asDiagonal();
  InertiaDispersion disp;
  disp.max_angle = 30.0 * kPi / 180.0;
  const Design design({DesignKind::kSobol, 5, 1024, kInertiaDims});
  double largest = 0;
  for (std::uint64_t i = 0; i < 1024; ++i) {
    std::array<double, kInertiaDims> u;
    design.row(i, u);
    const Mat3 J = disperse_inertia(J0, disp, u).J;
    Eigen::SelfAdjointEigenSolver<Mat3> es(J);
    REQUIRE((es.eigenvalues() - moments).norm() < 1e-13);
    // The angle of the rotation carrying the nominal axes to the new ones; eigenvectors
    // have arbitrary signs, so make each column point like the nominal axis first.
    Mat3 V = es.eigenvectors();
    for (int k = 0; k < 3; ++k)
      if (V(k, k) < 0) V.col(k) *= -1;
    const double angle = Eigen::AngleAxisd(V).angle();
    REQUIRE(angle <= disp.max_angle + 1e-9);
    largest = std::max(largest, angle);
  }
  // The angle is uniform in [0, max]: the largest of 1024 draws is within 1 % of the max.
  CHECK(largest > 0.99 * disp.max_angle);
}

TEST_CASE("validate_inertia_dispersion refuses dispersions that can make a moment non-positive", "[distributions][inertia]") {
  const Mat3 J0 = Vec3(0.03, 0.03, 0.05).asDiagonal();
  InertiaDispersion d;
  d.scale = Distribution::normal(0, 0.1, true);
  CHECK(validate_inertia_dispersion(d, J0)->field == "scale");
  d.scale = Distribution::uniform(-1.2, 0.2, true);
  CHECK(validate_inertia_dispersion(d, J0)->message.find("need > -1") != std::string::npos);
  d.scale = Distribution::uniform(0.01, 0.05, false);
  CHECK(validate_inertia_dispersion(d, J0)->message.find("must be relative") != std::string::npos);
  d.scale = Distribution::truncated_normal(0, 0.1, -0.5, 0.5, true);
  CHECK_FALSE(validate_inertia_dispersion(d, J0).has_value());
  d.max_angle = 4.0;
  CHECK(validate_inertia_dispersion(d, J0)->field == "max_angle");
  d.max_angle = 0.1;
  CHECK(validate_inertia_dispersion(d, Vec3(0.01, 0.01, 0.05).asDiagonal())->field == "inertia");
  const std::array<double, kInertiaDims> u{0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
  CHECK_THROWS_AS(disperse_inertia(Vec3(0.01, 0.01, 0.05).asDiagonal(), d, u), std::invalid_argument);
}
