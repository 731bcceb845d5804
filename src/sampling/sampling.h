// Counter-based randomness and sampling designs for Monte Carlo campaigns.
//
// The project standard: the randomness of a trial is a pure function of (campaign seed, trial
// index). Nothing here has state that advances: every number is computed from its coordinates
// (seed, trial, dimension, stream), so a trial gives the same bits whatever the thread count,
// the rank count or the order in which trials are evaluated, and any trial can be replayed
// alone. All arithmetic is integer arithmetic except the final conversions to double (exact)
// and the Latin-hypercube division (IEEE, correctly rounded, no contraction: the project
// builds with -ffp-contract=off), so the bits are the same on any x86-64 Linux with g++.
//
// Algorithms
// ----------
// * Random source: Philox4x32-10 (Salmon, Moraes, Dror, Shaw, "Parallel random numbers: as
//   easy as 1, 2, 3", SC 2011), the counter-based generator of Random123, cuRAND and
//   numpy. It is a 10-round keyed bijection of a 128-bit counter that passes TestU01
//   BigCrush for any counter/key pattern; the implementation is checked against the
//   Random123 known-answer vectors. Layout of one call:
//     key     = {seed low 32 bits, seed high 32 bits}
//     counter = {trial low 32 bits, trial high 32 bits, dim, stream}
//     bits    = out[0] | out[1] << 32   (out[2], out[3] are not used)
//   `stream` separates independent uses of the same (seed, trial, dim): see RandomStream.
// * Bits to double: the top 53 bits k of the 64 become u = k 2^-53, except k = 0 which
//   becomes 2^-54 (the middle of the first cell). So u lies in [2^-54, 1 - 2^-53], strictly
//   inside (0,1), every one of the 2^53 bit patterns gives a distinct double, and the map is
//   monotone: the top m bits of k are exactly floor(u 2^m), which keeps the stratification
//   of the designs below exact in floating point. (A grid of 2^53 equally spaced doubles
//   strictly inside (0,1) does not exist: the spacing just below 1 is 2^-53.)
// * Latin hypercube: row i, dimension d is u = (pi_d(i) + v) / n, with v = uniform01 on the
//   stream kLatinOffset and pi_d a keyed pseudo-random permutation of [0, n): an 8-round
//   balanced Feistel network on the smallest even number of bits covering n, keyed by
//   (seed, d) through Philox, restricted to [0, n) by cycle walking (Black and Rogaway
//   2002). Cycle walking on a bijection is a bijection, so pi_d(i) costs O(1) expected
//   (fewer than 4 passes on average) without building the permutation. The result is
//   clamped into the stratum [fl(k/n), fl((k+1)/n)) so that rounding can never move a
//   point to the neighbouring stratum.
// * Sobol: the direction numbers of Boost.Random (Joe and Kuo 2008, new-joe-kuo-6, up to
//   3667 dimensions), computed exactly as boost::random::sobol_engine computes them but in
//   64 bits and for one dimension at a time, point i = XOR of the direction numbers over
//   the set bits of i (natural order; Boost's engine uses Gray-code order, which visits the
//   same 2^m points in a different order - the test checks the two agree). The points are
//   randomised by a full Owen (nested uniform) scramble: bit b of the output is bit b of
//   the point flipped by one random bit drawn for the tree node given by the b bits above
//   it, the random bit being Philox of (node, dim, stream kSobolScramble) keyed by the
//   seed. This is exact Owen scrambling (Owen 1995), not the Laine-Karras/Burley hash
//   approximation, at the price of one Philox call per output bit (53 per coordinate,
//   some 40-80 us for a 64-dimensional point on this machine; a Latin-hypercube point costs
//   about half that, a random one under 1 us - all negligible next to a closed-loop trial).
//   Owen scrambling keeps the (t,m,s)-net property of every projection, makes each point
//   uniform on (0,1)^s, gives RMSE O(n^-3/2) for smooth integrands, and makes the first
//   point (the origin before scrambling) an ordinary uniform point: scrambled points are
//   not skipped (skipping would break the net property of the first 2^m points).
// * Saltelli: see SaltelliDesign below.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/random.h"

namespace uamc {

/// Version of the algorithms below (Philox layout, bit-to-double map, Feistel permutation,
/// Sobol ordering and scrambling, Saltelli layout). Campaign outputs record it: the same
/// (version, seed, design) gives the same bits. Any change to the bits bumps it (the
/// golden-bits test in tests/sampling/test_sampling.cpp guards this).
inline constexpr int kSamplingAlgorithmVersion = 1;

// ---------------------------------------------------------------------------------------
// Counter-based random source: philox4x32_10, random_bits, unit_open_from_bits and the
// RandomStream numbers are in common/random.h.

/// A double strictly in (0,1) with 53 random bits: unit_open_from_bits(random_bits(...)).
double uniform01(std::uint64_t seed, std::uint64_t trial, std::uint32_t dim,
                 std::uint32_t stream = 0);

// ---------------------------------------------------------------------------------------
// Building blocks of the designs (public so that they can be tested and reused)

/// A pseudo-random permutation of [0, n) that is a pure function of (n, seed, dim):
/// 8-round Feistel network plus cycle walking. operator() is O(1) expected.
class KeyedPermutation {
 public:
  KeyedPermutation(std::uint64_t n, std::uint64_t seed, std::uint32_t dim);
  std::uint64_t operator()(std::uint64_t i) const;  // requires i < n
  std::uint64_t size() const { return n_; }

 private:
  std::uint64_t feistel(std::uint64_t x) const;
  std::uint64_t n_;
  std::uint64_t seed_;
  std::uint32_t dim_;
  unsigned half_bits_;
  std::uint64_t half_mask_;
};

/// Largest Sobol dimension count supported (the size of Boost's Joe-Kuo table).
inline constexpr std::uint32_t kSobolMaxDims = 3667;

/// The 64 direction numbers of Sobol dimension `dim` (0-based, < kSobolMaxDims): v[r] is
/// XORed into the point when bit r of the index is set; bit 63 is the coordinate's 1/2 bit.
std::array<std::uint64_t, 64> sobol_direction_numbers(std::uint32_t dim);

/// Unscrambled Sobol coordinate of point `index` as a 64-bit binary fraction.
std::uint64_t sobol_raw(const std::array<std::uint64_t, 64>& v, std::uint64_t index);

/// Owen (nested uniform) scramble of the top 53 bits of a binary fraction, keyed by
/// (seed, dim); the low 11 bits of the result are zero.
std::uint64_t owen_scramble(std::uint64_t x, std::uint64_t seed, std::uint32_t dim);

// ---------------------------------------------------------------------------------------
// Designs

enum class DesignKind { kRandom, kLatinHypercube, kSobol };

/// "random", "latin_hypercube", "sobol" (the campaign-file spelling).
std::string_view to_string(DesignKind kind);
std::optional<DesignKind> design_kind_from_string(std::string_view name);

struct DesignSpec {
  DesignKind kind = DesignKind::kRandom;
  std::uint64_t seed = 0;
  std::uint64_t n_trials = 1;  // >= 1; <= 2^32 for latin_hypercube
  std::uint32_t n_dims = 0;    // <= kSobolMaxDims for sobol
};

/// A human-readable problem ("n_trials must be at least 1", ...) or nullopt when valid.
std::optional<std::string> validate_design(const DesignSpec& spec);

/// An n_trials x n_dims design of points in (0,1)^n_dims. Immutable after construction and
/// shared by const& between threads; u(trial, dim) is a pure function of
/// (kind, seed, n_trials, trial, dim). For `random` and `sobol` it does not depend on
/// n_trials (a campaign can be extended with the same seed); for `latin_hypercube` it does.
class Design {
 public:
  /// Throws std::invalid_argument with validate_design()'s message when the spec is invalid.
  explicit Design(const DesignSpec& spec);

  const DesignSpec& spec() const { return spec_; }
  std::uint64_t n_trials() const { return spec_.n_trials; }
  std::uint32_t n_dims() const { return spec_.n_dims; }

  /// Coordinate `dim` of point `trial`; throws std::out_of_range outside the design.
  double u(std::uint64_t trial, std::uint32_t dim) const;
  /// The whole point; out.size() must equal n_dims().
  void row(std::uint64_t trial, std::span<double> out) const;
  std::vector<double> row(std::uint64_t trial) const;

 private:
  DesignSpec spec_;
  std::vector<std::array<std::uint64_t, 64>> sobol_v_;  // per dimension (kind sobol only)
  std::vector<KeyedPermutation> lhs_perm_;              // per dimension (latin_hypercube)
};

// ---------------------------------------------------------------------------------------
// Saltelli design for Sobol sensitivity indices

/// Saltelli (2002, 2010) design for first-order and total Sobol indices of k inputs from N
/// base samples: N (k + 2) rows.
///
/// Inputs and dimensions: input j spans group_dims[j] consecutive u-dimensions (default:
/// one each), so that a parameter drawn from several u's (a vector3 per component: 3, an
/// inertia: 6) is one input and gets one index; D = sum of group_dims u-dimensions in all.
/// Base: one Design of kind `base_kind` with N trials and 2D dimensions; for base sample s,
///   A_s  = base point s, dimensions [0, D)
///   B_s  = base point s, dimensions [D, 2D)
///   AB^(j)_s = A_s with the dimensions of input j replaced by B_s's, j = 0..k-1.
/// Row layout (sample-major, the layout of SALib's saltelli.sample with
/// calc_second_order=False, so SALib's sobol.analyze reads it unchanged; analysis/stats.py
/// calls it "interleaved"):
///   row r = s (k + 2) + b,  b = 0: A_s;  b = 1..k: AB^(b-1)_s;  b = k + 1: B_s.
/// In Python, with Y the outputs in row order: Y = Y.reshape(N, k + 2); f_A = Y[:, 0];
/// f_B = Y[:, k + 1]; f_AB_j = Y[:, 1 + j]. Estimators (Saltelli 2010, Table 2):
///   first order  S_j  = mean(f_B (f_AB_j - f_A)) / V        (Saltelli 2010)
///   total        ST_j = mean((f_A - f_AB_j)^2) / (2 V)       (Jansen 1999)
///   with V = var(concat(f_A, f_B)).
/// With base_kind sobol, take N a power of two (the net property holds for N = 2^m).
enum class SaltelliBlock { kA, kB, kAB };

struct SaltelliRow {
  SaltelliBlock block = SaltelliBlock::kA;
  std::uint32_t j = 0;        // the replaced input, for kAB only (0 otherwise)
  std::uint64_t sample = 0;   // base sample s in [0, N)
  bool operator==(const SaltelliRow&) const = default;
};

struct SaltelliSpec {
  DesignKind base_kind = DesignKind::kSobol;
  std::uint64_t seed = 0;
  std::uint64_t n_base = 1;               // N
  std::uint32_t k = 1;                    // number of inputs
  std::vector<std::uint32_t> group_dims;  // u-dimensions per input; empty = 1 each
};

std::optional<std::string> validate_saltelli(const SaltelliSpec& spec);

class SaltelliDesign {
 public:
  /// Throws std::invalid_argument with validate_saltelli()'s message when invalid.
  explicit SaltelliDesign(const SaltelliSpec& spec);

  const SaltelliSpec& spec() const { return spec_; }
  std::uint64_t n_rows() const { return spec_.n_base * (std::uint64_t{spec_.k} + 2); }
  std::uint32_t n_inputs() const { return spec_.k; }
  /// D, the number of u-dimensions of a row.
  std::uint32_t n_dims() const { return static_cast<std::uint32_t>(input_of_dim_.size()); }
  /// The input (group) that u-dimension `dim` belongs to.
  std::uint32_t input_of_dim(std::uint32_t dim) const { return input_of_dim_.at(dim); }
  const Design& base() const { return base_; }

  /// Which block and base sample row r belongs to; throws std::out_of_range if r >= n_rows().
  SaltelliRow locate(std::uint64_t row) const;
  /// Inverse of locate().
  std::uint64_t row_index(const SaltelliRow& where) const;

  double u(std::uint64_t row, std::uint32_t dim) const;
  void row(std::uint64_t row, std::span<double> out) const;
  std::vector<double> row(std::uint64_t row) const;

 private:
  SaltelliSpec spec_;
  std::vector<std::uint32_t> input_of_dim_;
  Design base_;
};

}  // namespace uamc
