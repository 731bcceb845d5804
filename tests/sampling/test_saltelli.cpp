// Properties of the Saltelli layout of the sampling designs (sampling/sampling.h): the row
// index, the A/B/AB blocks, grouped inputs, and the Sobol indices it recovers.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <set>
#include <vector>

#include "sampling/pearson.h"
#include "sampling/sampling.h"
#include "common/types.h"

using namespace uamc;
using uamc::test::pearson;

// ---------------------------------------------------------------------------------------
// Saltelli

TEST_CASE("Saltelli row index and block location round-trip", "[sampling][saltelli]") {
  const SaltelliDesign s({DesignKind::kSobol, 5, 16, 5, {}});
  REQUIRE(s.n_rows() == 16 * 7);
  std::vector<int> seen(s.n_rows(), 0);
  std::uint64_t a = 0, b = 0, ab = 0;
  for (std::uint64_t r = 0; r < s.n_rows(); ++r) {
    const SaltelliRow w = s.locate(r);
    REQUIRE(s.row_index(w) == r);
    a += w.block == SaltelliBlock::kA;
    b += w.block == SaltelliBlock::kB;
    ab += w.block == SaltelliBlock::kAB;
  }
  CHECK(a == 16);
  CHECK(b == 16);
  CHECK(ab == 16 * 5);
  for (std::uint64_t smp = 0; smp < 16; ++smp) {
    ++seen[s.row_index({SaltelliBlock::kA, 0, smp})];
    ++seen[s.row_index({SaltelliBlock::kB, 0, smp})];
    for (std::uint32_t j = 0; j < 5; ++j) ++seen[s.row_index({SaltelliBlock::kAB, j, smp})];
  }
  CHECK(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; }));
  // The documented (SALib) layout: A_s, AB_0..AB_{k-1}, B_s.
  CHECK(s.locate(0) == SaltelliRow{SaltelliBlock::kA, 0, 0});
  CHECK(s.locate(1) == SaltelliRow{SaltelliBlock::kAB, 0, 0});
  CHECK(s.locate(5) == SaltelliRow{SaltelliBlock::kAB, 4, 0});
  CHECK(s.locate(6) == SaltelliRow{SaltelliBlock::kB, 0, 0});
  CHECK(s.locate(7) == SaltelliRow{SaltelliBlock::kA, 0, 1});
  CHECK_THROWS_AS(s.locate(s.n_rows()), std::out_of_range);
}

TEST_CASE("Saltelli AB rows equal A except column j which comes from B", "[sampling][saltelli]") {
  constexpr std::uint32_t k = 4;
  const SaltelliDesign s({DesignKind::kLatinHypercube, 9, 32, k, {}});
  for (std::uint64_t smp = 0; smp < 32; ++smp) {
    const auto A = s.row(s.row_index({SaltelliBlock::kA, 0, smp}));
    const auto B = s.row(s.row_index({SaltelliBlock::kB, 0, smp}));
    for (std::uint32_t j = 0; j < k; ++j) {
      const auto AB = s.row(s.row_index({SaltelliBlock::kAB, j, smp}));
      for (std::uint32_t d = 0; d < k; ++d) REQUIRE(AB[d] == (d == j ? B[d] : A[d]));
    }
  }
}

TEST_CASE("Saltelli grouped inputs swap all the u-dimensions of one input together", "[sampling][saltelli]") {
  // Inputs: a scalar (1 u), an inertia (6 u's), a vector3 (3 u's): D = 10 u-dimensions.
  const SaltelliDesign s({DesignKind::kSobol, 3, 16, 3, {1, 6, 3}});
  REQUIRE(s.n_dims() == 10);
  REQUIRE(s.n_inputs() == 3);
  REQUIRE(s.n_rows() == 16 * 5);
  REQUIRE(s.base().n_dims() == 20);
  const std::vector<std::uint32_t> input = {0, 1, 1, 1, 1, 1, 1, 2, 2, 2};
  for (std::uint32_t d = 0; d < 10; ++d) REQUIRE(s.input_of_dim(d) == input[d]);
  for (std::uint64_t smp = 0; smp < 16; ++smp) {
    const auto A = s.row(s.row_index({SaltelliBlock::kA, 0, smp}));
    const auto B = s.row(s.row_index({SaltelliBlock::kB, 0, smp}));
    for (std::uint32_t d = 0; d < 10; ++d) REQUIRE(A[d] != B[d]);
    for (std::uint32_t j = 0; j < 3; ++j) {
      const auto AB = s.row(s.row_index({SaltelliBlock::kAB, j, smp}));
      for (std::uint32_t d = 0; d < 10; ++d) REQUIRE(AB[d] == (input[d] == j ? B[d] : A[d]));
    }
  }
  CHECK(validate_saltelli({DesignKind::kSobol, 0, 16, 3, {1, 6}}).value().find("one entry per input") !=
        std::string::npos);
  CHECK(validate_saltelli({DesignKind::kSobol, 0, 16, 2, {1, 0}}).value().find("no u-dimension") !=
        std::string::npos);
}

TEST_CASE("Saltelli A and B blocks are independent stratified designs", "[sampling][saltelli]") {
  constexpr std::uint64_t N = 256;
  constexpr std::uint32_t k = 4;
  const SaltelliDesign s({DesignKind::kSobol, 11, N, k, {}});
  std::vector<std::vector<double>> A(k, std::vector<double>(N)), B = A;
  for (std::uint64_t smp = 0; smp < N; ++smp)
    for (std::uint32_t d = 0; d < k; ++d) {
      A[d][smp] = s.u(s.row_index({SaltelliBlock::kA, 0, smp}), d);
      B[d][smp] = s.u(s.row_index({SaltelliBlock::kB, 0, smp}), d);
    }
  auto stratified = [&](const std::vector<double>& x) {
    std::vector<int> c(N, 0);
    for (double u : x) ++c[static_cast<std::size_t>(std::ldexp(u, 8))];
    return std::all_of(c.begin(), c.end(), [](int v) { return v == 1; });
  };
  // Independent columns would give r ~ N(0, 1/N); 4 sd = 0.25 over 16 pairs (false alarm
  // 1e-3). A and B share no coordinate, so an accidental reuse of dimensions gives r = 1.
  const double limit = 4.0 / std::sqrt(static_cast<double>(N));
  for (std::uint32_t a = 0; a < k; ++a) {
    CHECK(stratified(A[a]));
    CHECK(stratified(B[a]));
    for (std::uint32_t b = 0; b < k; ++b) {
      CAPTURE(a, b);
      CHECK(std::abs(pearson(A[a], B[b])) < limit);
    }
  }
}

TEST_CASE("Saltelli layout with the documented estimators recovers the Sobol indices of the Ishigami function", "[sampling][saltelli]") {
  // Ishigami f = sin x1 + 7 sin^2 x2 + 0.1 x3^4 sin x1 on [-pi, pi]^3 (a = 7, b = 0.1) has
  // S = (0.3139, 0.4424, 0), ST = (0.5576, 0.4424, 0.2437) (Saltelli et al. 2008, 4.5).
  // With N = 2^13 scrambled Sobol base samples the estimators' errors are a few 1e-3 (1.3e-3
  // observed); 0.02 leaves room for other seeds and still rejects a wrong layout (swapping
  // A and B or taking AB_j's column from the wrong block gives errors of order 0.1 to 0.5).
  constexpr std::uint64_t N = 1 << 13;
  constexpr std::uint32_t k = 3;
  const SaltelliDesign s({DesignKind::kSobol, 2718, N, k, {}});
  std::vector<double> Y(s.n_rows());
  for (std::uint64_t r = 0; r < s.n_rows(); ++r) {
    const auto u = s.row(r);
    const double x1 = -kPi + 2 * kPi * u[0], x2 = -kPi + 2 * kPi * u[1],
                 x3 = -kPi + 2 * kPi * u[2];
    Y[r] = std::sin(x1) + 7 * std::sin(x2) * std::sin(x2) + 0.1 * std::pow(x3, 4) * std::sin(x1);
  }
  // Exactly the Python reader's view: Y.reshape(N, k + 2).
  auto y = [&](std::uint64_t smp, std::uint64_t col) { return Y[smp * (k + 2) + col]; };
  double mean = 0, var = 0;
  for (std::uint64_t smp = 0; smp < N; ++smp) mean += y(smp, 0) + y(smp, k + 1);
  mean /= 2.0 * N;
  for (std::uint64_t smp = 0; smp < N; ++smp)
    var += (y(smp, 0) - mean) * (y(smp, 0) - mean) + (y(smp, k + 1) - mean) * (y(smp, k + 1) - mean);
  var /= 2.0 * N;
  const double S_true[3] = {0.3139, 0.4424, 0.0}, ST_true[3] = {0.5576, 0.4424, 0.2437};
  for (std::uint32_t j = 0; j < k; ++j) {
    double first = 0, total = 0;
    for (std::uint64_t smp = 0; smp < N; ++smp) {
      const double fA = y(smp, 0), fB = y(smp, k + 1), fAB = y(smp, 1 + j);
      first += fB * (fAB - fA);
      total += (fA - fAB) * (fA - fAB);
    }
    const double S = first / N / var, ST = total / (2.0 * N) / var;
    CAPTURE(j, S, ST);
    CHECK(std::abs(S - S_true[j]) < 0.02);
    CHECK(std::abs(ST - ST_true[j]) < 0.02);
  }
}

TEST_CASE("Saltelli validation names the problem", "[sampling][saltelli]") {
  CHECK(validate_saltelli({DesignKind::kSobol, 0, 16, 0, {}}).value().find("k >= 1") != std::string::npos);
  CHECK(validate_saltelli({DesignKind::kSobol, 0, 0, 3, {}}).value().find("N >= 1") != std::string::npos);
  CHECK(validate_saltelli({DesignKind::kSobol, 0, 16, 2000, {}}).value().find("at most 3667") !=
        std::string::npos);
  CHECK_THROWS_AS(SaltelliDesign({DesignKind::kSobol, 0, 16, 0, {}}), std::invalid_argument);
}
