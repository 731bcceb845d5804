// Properties of the counter-based random source and of the sampling designs.
#include <omp.h>

#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include <boost/random/sobol.hpp>

#include "sampling/pearson.h"
#include "sampling/sampling.h"
#include "common/types.h"

using namespace uamc;
using uamc::test::pearson;

namespace {

// Recorded outputs of the version 1 algorithms (see the golden-bits test). GOLDEN_UNIFORM
// was also reproduced by an independent Python implementation of the layout documented in
// sampling.h (Philox4x32-10, counter {trial lo, trial hi, dim, stream}, key {seed lo, hi}).
constexpr std::uint64_t GOLDEN_UNIFORM = 0x3fe6c044b68cb3deULL;  // uniform01(42, 7, 3)
constexpr std::uint64_t GOLDEN_LHS = 0x3fed799d9126e269ULL;
constexpr std::uint64_t GOLDEN_SOBOL = 0x3fd11c4a53cebd92ULL;

std::uint64_t bits_of(double x) { return std::bit_cast<std::uint64_t>(x); }

/// The stratum k with fl(k/n) <= u < fl((k+1)/n), the definition the Latin hypercube keeps.
std::uint64_t stratum_of(double u, std::uint64_t n) {
  const double nd = static_cast<double>(n);
  auto k = static_cast<std::uint64_t>(std::floor(u * nd));
  if (k >= n) k = n - 1;
  while (k > 0 && u < static_cast<double>(k) / nd) --k;
  while (k + 1 < n && u >= static_cast<double>(k + 1) / nd) ++k;
  return k;
}

/// Kolmogorov-Smirnov statistic of a sample against U(0,1).
double ks_uniform(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    d = std::max(d, static_cast<double>(i + 1) / n - x[i]);
    d = std::max(d, x[i] - static_cast<double>(i) / n);
  }
  return d;
}

/// Every elementary interval [a 2^-p, (a+1) 2^-p) x [b 2^-q, (b+1) 2^-q) with p + q = m - t
/// holds exactly 2^t of the n = 2^m points (x_i, y_i), given as binary fractions.
bool is_tms_net_2d(const std::vector<std::uint64_t>& x, const std::vector<std::uint64_t>& y,
                   unsigned m, unsigned t) {
  const unsigned s = m - t;
  for (unsigned p = 0; p <= s; ++p) {
    const unsigned q = s - p;
    std::vector<std::uint32_t> count(std::size_t{1} << s, 0);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const std::uint64_t a = p == 0 ? 0 : x[i] >> (64 - p);
      const std::uint64_t b = q == 0 ? 0 : y[i] >> (64 - q);
      ++count[(a << q) | b];
    }
    for (auto c : count)
      if (c != (1u << t)) return false;
  }
  return true;
}

unsigned t_value_2d(const std::vector<std::uint64_t>& x, const std::vector<std::uint64_t>& y,
                    unsigned m) {
  unsigned t = 0;
  while (t < m && !is_tms_net_2d(x, y, m, t)) ++t;
  return t;
}

/// The binary fraction of a design coordinate u = k 2^-53 (k = 0 written as 2^-54).
std::uint64_t fraction_bits(double u) {
  return static_cast<std::uint64_t>(std::ldexp(u, 53)) << 11;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Random source

TEST_CASE("Philox4x32-10 reproduces the Random123 known-answer vectors", "[sampling]") {
  // Random123 tests/kat_vectors: any deviation from the published algorithm changes these.
  CHECK(philox4x32_10({0, 0, 0, 0}, {0, 0}) ==
        PhiloxCounter{0x6627e8d5u, 0xe169c58du, 0xbc57ac4cu, 0x9b00dbd8u});
  CHECK(philox4x32_10({0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu},
                      {0xffffffffu, 0xffffffffu}) ==
        PhiloxCounter{0x408f276du, 0x41c83b0eu, 0xa20bc7c6u, 0x6d5451fdu});
  CHECK(philox4x32_10({0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u},
                      {0xa4093822u, 0x299f31d0u}) ==
        PhiloxCounter{0xd16cfe09u, 0x94fdccebu, 0x5001e420u, 0x24126ea1u});
}

TEST_CASE("unit_open_from_bits maps every bit pattern strictly inside the unit interval and keeps the leading bits", "[sampling]") {
  const std::vector<std::uint64_t> patterns = {0,
                                               1,
                                               (std::uint64_t{1} << 11) - 1,
                                               std::uint64_t{1} << 11,
                                               std::uint64_t{1} << 63,
                                               ~std::uint64_t{0} - (std::uint64_t{1} << 11),
                                               ~std::uint64_t{0}};
  for (auto b : patterns) {
    const double u = unit_open_from_bits(b);
    CAPTURE(b, u);
    REQUIRE(u > 0.0);
    REQUIRE(u < 1.0);
    // floor(u 2^m) is exactly the top m bits, which the designs' stratification relies on.
    for (unsigned m = 1; m <= 53; ++m)
      REQUIRE(static_cast<std::uint64_t>(std::floor(std::ldexp(u, static_cast<int>(m)))) ==
              (b >> (64 - m)));
  }
  CHECK(unit_open_from_bits(0) == 0x1p-54);
  CHECK(unit_open_from_bits(~std::uint64_t{0}) == 1.0 - 0x1p-53);
  // Distinct 53-bit prefixes give distinct doubles; the low 11 bits are ignored.
  CHECK(unit_open_from_bits(std::uint64_t{1} << 11) != unit_open_from_bits(0));
  CHECK(unit_open_from_bits(0x7ff) == unit_open_from_bits(0));
}

TEST_CASE("uniform01 gives the same bits whatever the call order and thread count", "[sampling][determinism]") {
  constexpr std::uint64_t kTrials = 2000;
  constexpr std::uint32_t kDims = 16;
  const std::uint64_t seed = 0x0123456789abcdefULL;
  std::vector<std::uint64_t> ref(kTrials * kDims);
  for (std::uint64_t i = 0; i < kTrials; ++i)
    for (std::uint32_t d = 0; d < kDims; ++d) ref[i * kDims + d] = bits_of(uniform01(seed, i, d));

  // Shuffled order on one thread.
  std::vector<std::uint64_t> order(ref.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937_64(99));
  for (auto idx : order)
    REQUIRE(bits_of(uniform01(seed, idx / kDims, static_cast<std::uint32_t>(idx % kDims))) ==
            ref[idx]);

  // Reverse order on 1, 2 and 4 threads with dynamic scheduling.
  for (int threads : {1, 2, 4}) {
    std::vector<std::uint64_t> got(ref.size());
    const auto n = static_cast<std::int64_t>(ref.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic, 7)
    for (std::int64_t k = n - 1; k >= 0; --k) {
      const auto idx = static_cast<std::uint64_t>(k);
      got[idx] = bits_of(uniform01(seed, idx / kDims, static_cast<std::uint32_t>(idx % kDims)));
    }
    CAPTURE(threads);
    REQUIRE(got == ref);
  }
}

TEST_CASE("uniform01 differs between seeds trials dims and streams", "[sampling]") {
  // 53-bit values: an accidental collision among 4 x 10^4 draws has probability ~1e-7, so
  // any collision means two coordinates share a counter.
  std::set<std::uint64_t> seen;
  std::size_t count = 0;
  for (std::uint64_t seed : {0ULL, 1ULL, 2ULL, 1ULL << 32})
    for (std::uint64_t i = 0; i < 500; ++i)
      for (std::uint32_t d = 0; d < 10; ++d)
        for (std::uint32_t stream : {0u, 1u}) {
          seen.insert(bits_of(uniform01(seed, i, d, stream)));
          ++count;
        }
  CHECK(seen.size() == count);
  // High words of the seed and trial matter too.
  CHECK(uniform01(5, 7, 0) != uniform01(5 | (1ULL << 40), 7, 0));
  CHECK(uniform01(5, 7, 0) != uniform01(5, 7 | (1ULL << 40), 0));
}

TEST_CASE("uniform01 passes the Kolmogorov-Smirnov test at the 1 percent level", "[sampling][statistics]") {
  constexpr std::size_t n = 10000;
  // Asymptotic 1 % critical value of sqrt(n) D_n is 1.6276 (Kolmogorov distribution); at
  // n = 10^4 the finite-n correction is below 0.1 %. A correct generator fails this with
  // probability 1 % per (seed, dim): the cases are fixed, so the outcome is deterministic.
  const double critical = 1.6276 / std::sqrt(static_cast<double>(n));
  for (auto [seed, dim] : {std::pair<std::uint64_t, std::uint32_t>{20240601, 0}, {1, 5}, {0, 63}}) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = uniform01(seed, i, dim);
    const double D = ks_uniform(x);
    CAPTURE(seed, dim, D, critical);
    CHECK(D < critical);
  }
}

TEST_CASE("uniform01 dimensions neighbouring trials and neighbouring seeds are uncorrelated", "[sampling][statistics]") {
  constexpr std::size_t n = 10000;
  constexpr std::uint32_t kDims = 8;
  std::vector<std::vector<double>> col(kDims, std::vector<double>(n));
  for (std::uint32_t d = 0; d < kDims; ++d)
    for (std::size_t i = 0; i < n; ++i) col[d][i] = uniform01(3, i, d);
  // Under independence r ~ N(0, 1/n), sd 0.01; 4.5 sd over the ~30 pairs gives a false alarm
  // probability of about 2e-4, while a shared or shifted counter gives |r| near 1.
  const double limit = 4.5 / std::sqrt(static_cast<double>(n));
  for (std::uint32_t a = 0; a < kDims; ++a)
    for (std::uint32_t b = a + 1; b < kDims; ++b) {
      CAPTURE(a, b);
      CHECK(std::abs(pearson(col[a], col[b])) < limit);
    }
  std::vector<double> lag0(col[0].begin(), col[0].end() - 1), lag1(col[0].begin() + 1, col[0].end());
  CHECK(std::abs(pearson(lag0, lag1)) < limit);
  std::vector<double> other_seed(n);
  for (std::size_t i = 0; i < n; ++i) other_seed[i] = uniform01(4, i, 0);
  CHECK(std::abs(pearson(col[0], other_seed)) < limit);
}

// ---------------------------------------------------------------------------------------
// Latin hypercube

TEST_CASE("keyed permutation is a bijection of the integers below n and depends on the key", "[sampling][lhs]") {
  for (std::uint64_t n : {1ULL, 2ULL, 3ULL, 4ULL, 5ULL, 7ULL, 8ULL, 16ULL, 17ULL, 100ULL, 1000ULL,
                          4097ULL, 65537ULL}) {
    for (std::uint32_t dim : {0u, 1u, 2u}) {
      const KeyedPermutation p(n, 42, dim);
      std::vector<char> hit(n, 0);
      std::uint64_t fixed_points = 0;
      for (std::uint64_t i = 0; i < n; ++i) {
        const std::uint64_t k = p(i);
        REQUIRE(k < n);
        REQUIRE(hit[k] == 0);
        hit[k] = 1;
        fixed_points += (k == i);
      }
      // A random permutation has 1 fixed point on average (Poisson(1)): more than 8 has
      // probability 1e-6; the identity would have n.
      CAPTURE(n, dim, fixed_points);
      if (n >= 16) CHECK(fixed_points <= 8);
    }
    if (n >= 100) {
      const KeyedPermutation p0(n, 42, 0), p1(n, 42, 1), q0(n, 43, 0);
      std::uint64_t same_dim = 0, same_seed = 0;
      for (std::uint64_t i = 0; i < n; ++i) {
        same_dim += p0(i) == p1(i);
        same_seed += p0(i) == q0(i);
      }
      // Two independent random permutations agree in Poisson(1) places.
      CHECK(same_dim <= 8);
      CHECK(same_seed <= 8);
    }
  }
}

TEST_CASE("Latin hypercube puts exactly one point in each stratum of every dimension", "[sampling][lhs]") {
  for (std::uint64_t n : {1ULL, 2ULL, 10ULL, 97ULL, 1000ULL, 4096ULL}) {
    const Design design({DesignKind::kLatinHypercube, 7, n, 12});
    for (std::uint32_t d = 0; d < 12; ++d) {
      std::vector<int> count(n, 0);
      for (std::uint64_t i = 0; i < n; ++i) {
        const double u = design.u(i, d);
        REQUIRE(u > 0.0);
        REQUIRE(u < 1.0);
        ++count[stratum_of(u, n)];
      }
      CAPTURE(n, d);
      REQUIRE(std::all_of(count.begin(), count.end(), [](int c) { return c == 1; }));
    }
  }
}

TEST_CASE("Latin hypercube integrates a nearly additive function better than random points", "[sampling][lhs]") {
  // f = prod_d (1 + (x_d - 0.5)/d), integral 1; its variance is mostly additive, which Latin
  // hypercube sampling removes (Stein 1987), so its RMSE over seeds must be well below the
  // random one. Factor 2 is conservative: the additive part is ~95 % of the variance.
  constexpr std::uint64_t n = 1024;
  constexpr std::uint32_t D = 6;
  auto rmse = [&](DesignKind kind) {
    double sum_sq = 0;
    for (std::uint64_t seed = 1; seed <= 16; ++seed) {
      const Design design({kind, seed, n, D});
      double mean = 0;
      for (std::uint64_t i = 0; i < n; ++i) {
        double f = 1;
        for (std::uint32_t d = 0; d < D; ++d) f *= 1 + (design.u(i, d) - 0.5) / (d + 1);
        mean += f / n;
      }
      sum_sq += (mean - 1) * (mean - 1);
    }
    return std::sqrt(sum_sq / 16);
  };
  const double e_random = rmse(DesignKind::kRandom), e_lhs = rmse(DesignKind::kLatinHypercube);
  CAPTURE(e_random, e_lhs);
  CHECK(e_lhs * 2 < e_random);
}

// ---------------------------------------------------------------------------------------
// Sobol

TEST_CASE("raw Sobol points match the Boost sobol engine in Gray code order", "[sampling][sobol]") {
  // boost::random::sobol_engine's k-th vector is the point with index gray(k + 1); checking
  // the direction numbers against it verifies our reading of Boost's Joe-Kuo table.
  constexpr std::uint32_t D = 70;
  boost::random::sobol_engine<std::uint64_t, 64> engine(D);
  std::vector<std::array<std::uint64_t, 64>> v;
  for (std::uint32_t d = 0; d < D; ++d) v.push_back(sobol_direction_numbers(d));
  for (std::uint64_t k = 0; k < 2048; ++k) {
    const std::uint64_t g = (k + 1) ^ ((k + 1) >> 1);
    for (std::uint32_t d = 0; d < D; ++d) {
      CAPTURE(k, d);
      REQUIRE(engine() == sobol_raw(v[d], g));
    }
  }
  // Far into the sequence and in the last dimension of the table.
  engine.seed(1000000);
  const std::uint64_t g = 1000001 ^ (1000001 >> 1);
  for (std::uint32_t d = 0; d < D; ++d) REQUIRE(engine() == sobol_raw(v[d], g));
  boost::random::sobol_engine<std::uint64_t, 64> wide(kSobolMaxDims);
  const auto v_last = sobol_direction_numbers(kSobolMaxDims - 1);
  wide.discard(std::uint64_t{kSobolMaxDims} * 5);  // skip 5 vectors; now at k = 5
  for (std::uint32_t d = 0; d + 1 < kSobolMaxDims; ++d) wide();
  REQUIRE(wide() == sobol_raw(v_last, 6 ^ (6 >> 1)));
}

TEST_CASE("scrambled Sobol points stratify each of 64 dimensions exactly for n a power of two", "[sampling][sobol]") {
  constexpr std::uint32_t D = 64;
  const Design design({DesignKind::kSobol, 2024, 1u << 12, D});
  for (unsigned m = 0; m <= 12; ++m) {
    const std::uint64_t n = std::uint64_t{1} << m;
    for (std::uint32_t d = 0; d < D; ++d) {
      std::vector<int> count(n, 0);
      for (std::uint64_t i = 0; i < n; ++i) {
        const double u = design.u(i, d);
        REQUIRE(u > 0.0);
        REQUIRE(u < 1.0);
        ++count[static_cast<std::uint64_t>(std::ldexp(u, static_cast<int>(m)))];  // exact
      }
      CAPTURE(m, d);
      REQUIRE(std::all_of(count.begin(), count.end(), [](int c) { return c == 1; }));
    }
  }
}

TEST_CASE("Owen scrambling keeps the t value of every 2-D projection of the first 8 Sobol dimensions", "[sampling][sobol]") {
  // Dimensions 0 and 1 of Sobol form a (0,m,2)-net for every m; other pairs have t >= 0 of
  // their own. Owen scrambling maps elementary intervals to elementary intervals, so the
  // scrambled t must equal the raw t, pair by pair and m by m.
  constexpr std::uint32_t D = 8;
  constexpr unsigned kMaxM = 10;
  const Design design({DesignKind::kSobol, 77, 1u << kMaxM, D});
  std::vector<std::array<std::uint64_t, 64>> v;
  for (std::uint32_t d = 0; d < D; ++d) v.push_back(sobol_direction_numbers(d));
  for (unsigned m = 1; m <= kMaxM; ++m) {
    const std::size_t n = std::size_t{1} << m;
    std::vector<std::vector<std::uint64_t>> raw(D, std::vector<std::uint64_t>(n)), scr = raw;
    for (std::uint32_t d = 0; d < D; ++d)
      for (std::size_t i = 0; i < n; ++i) {
        raw[d][i] = sobol_raw(v[d], i);
        scr[d][i] = fraction_bits(design.u(i, d));
      }
    for (std::uint32_t a = 0; a < D; ++a)
      for (std::uint32_t b = a + 1; b < D; ++b) {
        const unsigned t_raw = t_value_2d(raw[a], raw[b], m);
        const unsigned t_scr = t_value_2d(scr[a], scr[b], m);
        CAPTURE(m, a, b, t_raw, t_scr);
        REQUIRE(t_scr == t_raw);
        if (a == 0 && b == 1) REQUIRE(t_scr == 0);
      }
  }
}

TEST_CASE("scrambled Sobol integrates a smooth product function at least 10 times more accurately than random points", "[sampling][sobol]") {
  // f = prod_{d=1..D} (1 + (x_d - 0.5)/d), integral exactly 1. Random points: RMSE =
  // sd(f)/sqrt(n) ~ 6e-3 at n = 4096; Owen-scrambled Sobol: O(n^-3/2) for smooth f. The
  // required factor 10 is far below the expected ~100, so it holds for any seed set.
  constexpr std::uint64_t n = 4096;
  constexpr std::uint32_t D = 10;
  constexpr int kSeeds = 8;
  auto rmse = [&](DesignKind kind) {
    double sum_sq = 0;
    for (int s = 0; s < kSeeds; ++s) {
      const Design design({kind, 1000 + static_cast<std::uint64_t>(s), n, D});
      double mean = 0;
      for (std::uint64_t i = 0; i < n; ++i) {
        double f = 1;
        for (std::uint32_t d = 0; d < D; ++d) f *= 1 + (design.u(i, d) - 0.5) / (d + 1);
        mean += f;
      }
      mean /= static_cast<double>(n);
      sum_sq += (mean - 1) * (mean - 1);
    }
    return std::sqrt(sum_sq / kSeeds);
  };
  const double e_random = rmse(DesignKind::kRandom), e_sobol = rmse(DesignKind::kSobol);
  CAPTURE(e_random, e_sobol);
  CHECK(e_sobol * 10 < e_random);
}

TEST_CASE("scrambled Sobol points differ between seeds and are not the unscrambled points", "[sampling][sobol]") {
  const Design a({DesignKind::kSobol, 1, 64, 4}), b({DesignKind::kSobol, 2, 64, 4});
  int same = 0, unscrambled = 0;
  const auto v0 = sobol_direction_numbers(0);
  for (std::uint64_t i = 0; i < 64; ++i) {
    same += a.u(i, 0) == b.u(i, 0);
    unscrambled += fraction_bits(a.u(i, 0)) == (sobol_raw(v0, i) & ~std::uint64_t{0x7ff});
  }
  CHECK(same == 0);
  CHECK(unscrambled == 0);
  // The first point is a uniform point, not the origin (no skip is needed).
  CHECK(a.u(0, 0) > 0x1p-20);
}

// ---------------------------------------------------------------------------------------
// All designs

TEST_CASE("every design kind gives the same bits whatever the evaluation order and thread count", "[sampling][determinism]") {
  constexpr std::uint64_t n = 500;
  constexpr std::uint32_t D = 9;
  for (DesignKind kind : {DesignKind::kRandom, DesignKind::kLatinHypercube, DesignKind::kSobol}) {
    const Design design({kind, 31337, n, D});
    std::vector<std::uint64_t> ref(n * D);
    for (std::uint64_t i = 0; i < n; ++i)
      for (std::uint32_t d = 0; d < D; ++d) ref[i * D + d] = bits_of(design.u(i, d));
    // A second, independently constructed design (another process would do this).
    const Design again({kind, 31337, n, D});
    for (int threads : {1, 2, 4}) {
      std::vector<std::uint64_t> got(n * D);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 3)
      for (std::int64_t k = static_cast<std::int64_t>(n) - 1; k >= 0; --k) {
        const auto i = static_cast<std::uint64_t>(k);
        const std::vector<double> row = again.row(i);
        for (std::uint32_t d = 0; d < D; ++d) got[i * D + d] = bits_of(row[d]);
      }
      CAPTURE(to_string(kind), threads);
      REQUIRE(got == ref);
    }
  }
}

TEST_CASE("design outputs keep the recorded bits of the version 1 algorithms", "[sampling][determinism]") {
  // Golden values recorded when the algorithms were written. A change here silently changes
  // every past campaign's trials: if it is intended, bump kSamplingAlgorithmVersion (which
  // campaign outputs record) and re-record.
  STATIC_REQUIRE(kSamplingAlgorithmVersion == 1);
  CHECK(bits_of(uniform01(42, 7, 3)) == GOLDEN_UNIFORM);
  CHECK(bits_of(Design({DesignKind::kLatinHypercube, 42, 1000, 5}).u(7, 3)) == GOLDEN_LHS);
  CHECK(bits_of(Design({DesignKind::kSobol, 42, 1000, 5}).u(7, 3)) == GOLDEN_SOBOL);
}

TEST_CASE("design validation names the problem and designs refuse indices outside them", "[sampling]") {
  CHECK(validate_design({DesignKind::kRandom, 0, 0, 3}).value() == "n_trials must be at least 1");
  CHECK(validate_design({DesignKind::kSobol, 0, 8, 4000}).value().find("at most 3667") !=
        std::string::npos);
  CHECK(validate_design({DesignKind::kLatinHypercube, 0, (1ULL << 32) + 1, 3})
            .value()
            .find("2^32") != std::string::npos);
  CHECK_FALSE(validate_design({DesignKind::kSobol, 0, 8, kSobolMaxDims}).has_value());
  CHECK_THROWS_AS(Design({DesignKind::kRandom, 0, 0, 3}), std::invalid_argument);
  const Design design({DesignKind::kLatinHypercube, 0, 10, 3});
  CHECK_THROWS_AS(design.u(10, 0), std::out_of_range);
  CHECK_THROWS_AS(design.u(0, 3), std::out_of_range);
  CHECK(design_kind_from_string("latin_hypercube") == DesignKind::kLatinHypercube);
  CHECK(design_kind_from_string("sobol") == DesignKind::kSobol);
  CHECK(design_kind_from_string("random") == DesignKind::kRandom);
  CHECK_FALSE(design_kind_from_string("halton").has_value());
}
