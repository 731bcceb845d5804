#include "common/random.h"

#include <cmath>

namespace uamc {

namespace {

// Constants and round structure of Random123's philox.h.
constexpr std::uint32_t kPhiloxM0 = 0xD2511F53u;
constexpr std::uint32_t kPhiloxM1 = 0xCD9E8D57u;
constexpr std::uint32_t kPhiloxW0 = 0x9E3779B9u;  // golden ratio
constexpr std::uint32_t kPhiloxW1 = 0xBB67AE85u;  // sqrt(3) - 1

inline PhiloxCounter philox_round(const PhiloxCounter& c, const PhiloxKey& k) {
  const std::uint64_t p0 = std::uint64_t{kPhiloxM0} * c[0];
  const std::uint64_t p1 = std::uint64_t{kPhiloxM1} * c[2];
  const auto hi0 = static_cast<std::uint32_t>(p0 >> 32), lo0 = static_cast<std::uint32_t>(p0);
  const auto hi1 = static_cast<std::uint32_t>(p1 >> 32), lo1 = static_cast<std::uint32_t>(p1);
  return {hi1 ^ c[1] ^ k[0], lo1, hi0 ^ c[3] ^ k[1], lo0};
}

}  // namespace

PhiloxCounter philox4x32_10(PhiloxCounter counter, PhiloxKey key) {
  for (int round = 0; round < 10; ++round) {
    if (round > 0) {
      key[0] += kPhiloxW0;
      key[1] += kPhiloxW1;
    }
    counter = philox_round(counter, key);
  }
  return counter;
}

std::uint64_t random_bits(std::uint64_t seed, std::uint64_t trial, std::uint32_t dim, std::uint32_t stream) {
  const PhiloxCounter out =
      philox4x32_10({static_cast<std::uint32_t>(trial), static_cast<std::uint32_t>(trial >> 32), dim, stream},
                    {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)});
  return std::uint64_t{out[0]} | (std::uint64_t{out[1]} << 32);
}

double unit_open_from_bits(std::uint64_t bits) {
  const std::uint64_t k = bits >> 11;  // 53 bits
  if (k == 0) return 0x1p-54;
  return static_cast<double>(k) * 0x1p-53;  // exact: k < 2^53
}

double standard_normal(std::uint64_t seed, std::uint64_t trial, std::uint32_t dim, std::uint32_t stream) {
  const double u1 = unit_open_from_bits(random_bits(seed, trial, dim, stream));
  const double u2 = unit_open_from_bits(random_bits(seed, trial, dim, stream + 1));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

}  // namespace uamc
