#include "sampling/sampling.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <boost/random/detail/sobol_table.hpp>

namespace uamc {

// ---------------------------------------------------------------------------------------
// Philox4x32-10 lives in common/random.h (the trial's noise processes use it too).

namespace {

inline std::uint64_t philox_bits(std::uint64_t seed, std::uint64_t a, std::uint32_t b,
                                 std::uint32_t stream) {
  return random_bits(seed, a, b, stream);
}

constexpr std::uint32_t stream_id(RandomStream s) { return static_cast<std::uint32_t>(s); }

}  // namespace

double uniform01(std::uint64_t seed, std::uint64_t trial, std::uint32_t dim,
                 std::uint32_t stream) {
  return unit_open_from_bits(random_bits(seed, trial, dim, stream));
}

// ---------------------------------------------------------------------------------------
// Keyed permutation: balanced Feistel network on 2h bits + cycle walking

namespace {
constexpr int kFeistelRounds = 8;
}

KeyedPermutation::KeyedPermutation(std::uint64_t n, std::uint64_t seed, std::uint32_t dim)
    : n_(n), seed_(seed), dim_(dim) {
  if (n == 0) throw std::invalid_argument("KeyedPermutation: n must be at least 1");
  // Smallest even bit count 2h with 2^(2h) >= n (h >= 1); 2h <= 64.
  const unsigned bits = n <= 1 ? 1u : static_cast<unsigned>(std::bit_width(n - 1));
  half_bits_ = (bits + 1) / 2;
  half_mask_ = half_bits_ >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << half_bits_) - 1;
}

std::uint64_t KeyedPermutation::feistel(std::uint64_t x) const {
  std::uint64_t left = x >> half_bits_;
  std::uint64_t right = x & half_mask_;
  for (std::uint32_t r = 0; r < kFeistelRounds; ++r) {
    // Round function: Philox keyed by the seed, counter = (right half, round, dim, stream).
    const std::uint64_t f =
        philox_bits(seed_, right | (std::uint64_t{r} << 32), dim_,
                    stream_id(RandomStream::kLatinPermutation)) & half_mask_;
    const std::uint64_t new_right = left ^ f;
    left = right;
    right = new_right;
  }
  return (left << half_bits_) | right;
}

std::uint64_t KeyedPermutation::operator()(std::uint64_t i) const {
  if (i >= n_) throw std::out_of_range("KeyedPermutation: index out of range");
  if (n_ == 1) return 0;
  // Cycle walking: the Feistel network permutes [0, 2^(2h)); iterating it from i < n until
  // it lands in [0, n) is a bijection of [0, n) (Black and Rogaway 2002). 2^(2h) < 4 n, so
  // fewer than 4 passes are needed on average.
  std::uint64_t x = feistel(i);
  while (x >= n_) x = feistel(x);
  return x;
}

// ---------------------------------------------------------------------------------------
// Sobol

std::array<std::uint64_t, 64> sobol_direction_numbers(std::uint32_t dim) {
  using Table = boost::random::detail::qrng_tables::sobol;
  static_assert(Table::max_dimension == kSobolMaxDims);
  if (dim >= kSobolMaxDims) throw std::out_of_range("sobol_direction_numbers: dimension too large");
  constexpr unsigned kBits = 64;
  std::array<std::uint64_t, 64> m{};
  if (dim == 0) {
    m.fill(1);  // van der Corput
  } else {
    // Same recurrence as boost::random::qrng_detail::sobol_lattice::resize (Bratley and Fox
    // 1988, section 2): m_j = m_{j-s} ^ (m_{j-s} << s) ^ XOR_k a_k (m_{j-s+k} << (s-k)).
    const std::uint64_t poly = Table::polynomial(dim - 1);
    const unsigned degree = static_cast<unsigned>(std::bit_width(poly)) - 1;  // msb
    for (unsigned k = 0; k < degree; ++k) m[k] = Table::minit(dim - 1, k);
    for (unsigned j = degree; j < kBits; ++j) {
      std::uint64_t p = poly;
      m[j] = m[j - degree];
      for (unsigned k = 0; k < degree; ++k, p >>= 1) {
        const unsigned rem = degree - k;
        m[j] ^= ((p & 1) * m[j - rem]) << rem;
      }
    }
  }
  // m_j has j + 1 significant bits; align its leading bit with bit 63 - j.
  for (unsigned j = 0; j < kBits; ++j) m[j] <<= (kBits - 1 - j);
  return m;
}

std::uint64_t sobol_raw(const std::array<std::uint64_t, 64>& v, std::uint64_t index) {
  std::uint64_t x = 0;
  for (unsigned r = 0; index != 0; ++r, index >>= 1)
    if (index & 1) x ^= v[r];
  return x;
}

std::uint64_t owen_scramble(std::uint64_t x, std::uint64_t seed, std::uint32_t dim) {
  // Bit b (b = 0 is the 1/2 bit, i.e. bit 63) is flipped by a random bit of the tree node
  // (depth b, the b leading bits of x). Node id = 2^b + prefix is unique over all depths.
  std::uint64_t out = 0;
  for (unsigned b = 0; b < 53; ++b) {
    const std::uint64_t prefix = b == 0 ? 0 : x >> (64 - b);
    const std::uint64_t node = (std::uint64_t{1} << b) | prefix;
    const std::uint64_t flip =
        philox_bits(seed, node, dim, stream_id(RandomStream::kSobolScramble)) >> 63;
    const std::uint64_t bit = ((x >> (63 - b)) & 1) ^ flip;
    out |= bit << (63 - b);
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Designs

std::string_view to_string(DesignKind kind) {
  switch (kind) {
    case DesignKind::kRandom: return "random";
    case DesignKind::kLatinHypercube: return "latin_hypercube";
    case DesignKind::kSobol: return "sobol";
  }
  return "?";
}

std::optional<DesignKind> design_kind_from_string(std::string_view name) {
  for (DesignKind k : {DesignKind::kRandom, DesignKind::kLatinHypercube, DesignKind::kSobol})
    if (name == to_string(k)) return k;
  return std::nullopt;
}

namespace {
constexpr std::uint64_t kMaxLatinTrials = std::uint64_t{1} << 32;
}

std::optional<std::string> validate_design(const DesignSpec& spec) {
  if (spec.n_trials < 1) return "n_trials must be at least 1";
  if (spec.kind == DesignKind::kLatinHypercube && spec.n_trials > kMaxLatinTrials)
    return "latin_hypercube supports at most 2^32 trials (n_trials = " +
           std::to_string(spec.n_trials) + ")";
  if (spec.kind == DesignKind::kSobol && spec.n_dims > kSobolMaxDims)
    return "sobol supports at most " + std::to_string(kSobolMaxDims) +
           " dimensions (the Joe-Kuo table of Boost.Random), got " +
           std::to_string(spec.n_dims);
  return std::nullopt;
}

Design::Design(const DesignSpec& spec) : spec_(spec) {
  if (auto problem = validate_design(spec)) throw std::invalid_argument(*problem);
  if (spec.kind == DesignKind::kSobol) {
    sobol_v_.reserve(spec.n_dims);
    for (std::uint32_t d = 0; d < spec.n_dims; ++d) sobol_v_.push_back(sobol_direction_numbers(d));
  } else if (spec.kind == DesignKind::kLatinHypercube) {
    lhs_perm_.reserve(spec.n_dims);
    for (std::uint32_t d = 0; d < spec.n_dims; ++d)
      lhs_perm_.emplace_back(spec.n_trials, spec.seed, d);
  }
}

double Design::u(std::uint64_t trial, std::uint32_t dim) const {
  if (trial >= spec_.n_trials || dim >= spec_.n_dims)
    throw std::out_of_range("Design::u: (trial " + std::to_string(trial) + ", dim " +
                            std::to_string(dim) + ") outside the " +
                            std::to_string(spec_.n_trials) + " x " +
                            std::to_string(spec_.n_dims) + " design");
  switch (spec_.kind) {
    case DesignKind::kRandom:
      return uniform01(spec_.seed, trial, dim, stream_id(RandomStream::kDesign));
    case DesignKind::kLatinHypercube: {
      const std::uint64_t n = spec_.n_trials;
      const std::uint64_t k = lhs_perm_[dim](trial);
      const double v = uniform01(spec_.seed, trial, dim, stream_id(RandomStream::kLatinOffset));
      const double nd = static_cast<double>(n);  // exact: n <= 2^32
      const double lo = static_cast<double>(k) / nd;
      const double hi = static_cast<double>(k + 1) / nd;
      double x = (static_cast<double>(k) + v) / nd;
      // Keep the point in its stratum [lo, hi) despite rounding (and hence inside (0,1)).
      if (x >= hi) x = std::nextafter(hi, 0.0);
      if (x < lo) x = lo;
      return x;
    }
    case DesignKind::kSobol:
      return unit_open_from_bits(owen_scramble(sobol_raw(sobol_v_[dim], trial), spec_.seed, dim));
  }
  return 0.5;  // unreachable
}

void Design::row(std::uint64_t trial, std::span<double> out) const {
  if (out.size() != spec_.n_dims)
    throw std::invalid_argument("Design::row: output size " + std::to_string(out.size()) +
                                " != n_dims " + std::to_string(spec_.n_dims));
  for (std::uint32_t d = 0; d < spec_.n_dims; ++d) out[d] = u(trial, d);
}

std::vector<double> Design::row(std::uint64_t trial) const {
  std::vector<double> out(spec_.n_dims);
  row(trial, out);
  return out;
}

// ---------------------------------------------------------------------------------------
// Saltelli

namespace {

/// Total u-dimensions of a Saltelli spec (0 when the group sizes do not fit 32 bits).
std::uint64_t saltelli_dims(const SaltelliSpec& spec) {
  if (spec.group_dims.empty()) return spec.k;
  std::uint64_t D = 0;
  for (auto g : spec.group_dims) D += g;
  return D;
}

}  // namespace

std::optional<std::string> validate_saltelli(const SaltelliSpec& spec) {
  if (spec.k < 1) return "the Saltelli design needs at least one input (k >= 1)";
  if (spec.n_base < 1) return "the Saltelli design needs at least one base sample (N >= 1)";
  if (spec.n_base > std::numeric_limits<std::uint64_t>::max() / (std::uint64_t{spec.k} + 2))
    return "N (k + 2) overflows 64 bits";
  if (!spec.group_dims.empty()) {
    if (spec.group_dims.size() != spec.k)
      return "group_dims must have one entry per input (" + std::to_string(spec.k) +
             " inputs, " + std::to_string(spec.group_dims.size()) + " entries)";
    for (std::size_t j = 0; j < spec.group_dims.size(); ++j)
      if (spec.group_dims[j] == 0)
        return "input " + std::to_string(j) + " has no u-dimension (group_dims must be >= 1)";
  }
  const std::uint64_t D = saltelli_dims(spec);
  if (2 * D > std::numeric_limits<std::uint32_t>::max())
    return "too many u-dimensions (2D = " + std::to_string(2 * D) + " overflows 32 bits)";
  if (auto p = validate_design(
          {spec.base_kind, spec.seed, spec.n_base, static_cast<std::uint32_t>(2 * D)}))
    return "the Saltelli base design has 2D = " + std::to_string(2 * D) + " dimensions: " + *p;
  return std::nullopt;
}

namespace {

SaltelliSpec checked(const SaltelliSpec& spec) {
  if (auto problem = validate_saltelli(spec)) throw std::invalid_argument(*problem);
  return spec;
}

std::vector<std::uint32_t> inputs_of_dims(const SaltelliSpec& spec) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t j = 0; j < spec.k; ++j) {
    const std::uint32_t g = spec.group_dims.empty() ? 1 : spec.group_dims[j];
    out.insert(out.end(), g, j);
  }
  return out;
}

}  // namespace

SaltelliDesign::SaltelliDesign(const SaltelliSpec& spec)
    : spec_(checked(spec)),
      input_of_dim_(inputs_of_dims(spec_)),
      base_(DesignSpec{spec_.base_kind, spec_.seed, spec_.n_base,
                       static_cast<std::uint32_t>(2 * input_of_dim_.size())}) {}

SaltelliRow SaltelliDesign::locate(std::uint64_t row) const {
  if (row >= n_rows())
    throw std::out_of_range("SaltelliDesign::locate: row " + std::to_string(row) + " >= " +
                            std::to_string(n_rows()));
  const std::uint64_t stride = std::uint64_t{spec_.k} + 2;
  const std::uint64_t s = row / stride;
  const std::uint64_t b = row % stride;
  if (b == 0) return {SaltelliBlock::kA, 0, s};
  if (b == stride - 1) return {SaltelliBlock::kB, 0, s};
  return {SaltelliBlock::kAB, static_cast<std::uint32_t>(b - 1), s};
}

std::uint64_t SaltelliDesign::row_index(const SaltelliRow& where) const {
  if (where.sample >= spec_.n_base || (where.block == SaltelliBlock::kAB && where.j >= spec_.k))
    throw std::out_of_range("SaltelliDesign::row_index: no such row");
  const std::uint64_t stride = std::uint64_t{spec_.k} + 2;
  switch (where.block) {
    case SaltelliBlock::kA: return where.sample * stride;
    case SaltelliBlock::kB: return where.sample * stride + stride - 1;
    case SaltelliBlock::kAB: return where.sample * stride + 1 + where.j;
  }
  return 0;  // unreachable
}

double SaltelliDesign::u(std::uint64_t row, std::uint32_t dim) const {
  const std::uint32_t D = n_dims();
  if (dim >= D) throw std::out_of_range("SaltelliDesign::u: dim out of range");
  const SaltelliRow w = locate(row);
  const bool from_b = w.block == SaltelliBlock::kB ||
                      (w.block == SaltelliBlock::kAB && input_of_dim_[dim] == w.j);
  return base_.u(w.sample, from_b ? D + dim : dim);
}

void SaltelliDesign::row(std::uint64_t r, std::span<double> out) const {
  if (out.size() != n_dims())
    throw std::invalid_argument("SaltelliDesign::row: output size != n_dims()");
  for (std::uint32_t d = 0; d < n_dims(); ++d) out[d] = u(r, d);
}

std::vector<double> SaltelliDesign::row(std::uint64_t r) const {
  std::vector<double> out(n_dims());
  row(r, out);
  return out;
}

}  // namespace uamc
