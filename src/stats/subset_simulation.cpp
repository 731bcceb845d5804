#include "stats/subset_simulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include <boost/math/distributions/normal.hpp>

namespace uamc {

namespace {

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// The generator of one chain of one level (level 0: one per sample).
std::mt19937_64 stream(std::uint64_t seed, std::uint64_t level, std::uint64_t chain) {
  return std::mt19937_64(splitmix(splitmix(splitmix(seed) ^ level) ^ chain));
}

/// delta_j^2 of a level's conditional probability from chain-major samples (eq. 27-29):
/// `ind` holds n_chains chains of `len` indicator values each (len = 1: independent samples).
double level_cov2(const std::vector<std::uint8_t>& ind, std::int64_t n_chains, std::int64_t len) {
  const double N = static_cast<double>(ind.size());
  const double P = std::accumulate(ind.begin(), ind.end(), 0.0) / N;
  if (P <= 0) return std::numeric_limits<double>::infinity();
  double gamma = 0;
  const double R0 = P * (1 - P);
  if (len > 1 && R0 > 0) {
    for (std::int64_t k = 1; k < len; ++k) {
      double s = 0;
      for (std::int64_t c = 0; c < n_chains; ++c)
        for (std::int64_t t = 0; t + k < len; ++t) s += ind[c * len + t] * ind[c * len + t + k];
      const double Rk = s / (N - static_cast<double>(k * n_chains)) - P * P;
      gamma += 2.0 * (1.0 - static_cast<double>(k) / static_cast<double>(len)) * Rk / R0;
    }
  }
  return (1 - P) / (P * N) * (1 + gamma);
}

}  // namespace

SubsetResult subset_simulation(const BatchLimitState& g, int d, const SubsetOptions& opt) {
  const std::int64_t N = opt.n_per_level;
  const std::int64_t n_chains = std::llround(static_cast<double>(N) * opt.p0);
  const std::int64_t len = std::llround(1.0 / opt.p0);
  SubsetResult r;
  std::vector<std::vector<double>> z(N, std::vector<double>(d));
  for (std::int64_t k = 0; k < N; ++k) {
    auto gen = stream(opt.seed, 0, static_cast<std::uint64_t>(k));
    std::normal_distribution<double> n01;
    for (auto& v : z[k]) v = n01(gen);
  }
  std::vector<double> gz = g(z);
  r.evaluations = N;
  std::int64_t chains_now = N, len_now = 1;  // chain structure of the current samples
  double p = 1.0, var = 0.0;
  for (int level = 0;; ++level) {
    std::vector<std::int64_t> order(N);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::int64_t a, std::int64_t b) { return gz[a] < gz[b]; });
    const std::int64_t n_fail = std::count_if(gz.begin(), gz.end(), [](double v) { return v <= 0; });
    const bool last = n_fail >= n_chains || level == opt.max_levels;
    const double b = last ? 0.0 : 0.5 * (gz[order[n_chains - 1]] + gz[order[n_chains]]);
    std::vector<std::uint8_t> ind(N);
    for (std::int64_t k = 0; k < N; ++k) ind[k] = gz[k] <= b;
    const double d2 = level_cov2(ind, chains_now, len_now);
    r.level_cov.push_back(std::sqrt(d2));
    var += d2;
    if (last) {
      p *= static_cast<double>(n_fail) / static_cast<double>(N);
      r.thresholds.push_back(0.0);
      r.reached = n_fail >= n_chains;  // else max_levels ran out: p is a rough tail estimate
      break;
    }
    p *= opt.p0;
    r.thresholds.push_back(b);
    // Seeds: the n_chains samples below b; each grows a chain of `len` states (seed first).
    std::vector<std::vector<double>> cur(n_chains), next_z(N);
    std::vector<double> cur_g(n_chains), next_g(N);
    for (std::int64_t c = 0; c < n_chains; ++c) {
      cur[c] = z[order[c]];
      cur_g[c] = gz[order[c]];
      next_z[c * len] = cur[c];
      next_g[c * len] = cur_g[c];
    }
    std::vector<std::mt19937_64> gens;
    for (std::int64_t c = 0; c < n_chains; ++c) gens.push_back(stream(opt.seed, static_cast<std::uint64_t>(level + 1), static_cast<std::uint64_t>(c)));
    for (std::int64_t t = 1; t < len; ++t) {
      std::vector<std::vector<double>> cand;
      std::vector<std::int64_t> who;
      for (std::int64_t c = 0; c < n_chains; ++c) {
        std::normal_distribution<double> n01;
        std::uniform_real_distribution<double> u01(0.0, 1.0);
        std::vector<double> x = cur[c];
        bool moved = false;
        for (int i = 0; i < d; ++i) {
          const double xi = cur[c][i] + opt.proposal_sd * n01(gens[c]);
          const double ratio = std::exp(-0.5 * (xi * xi - cur[c][i] * cur[c][i]));
          if (u01(gens[c]) < ratio) {
            x[i] = xi;
            moved = true;
          }
        }
        if (moved) {
          cand.push_back(std::move(x));
          who.push_back(c);
        }
      }
      const std::vector<double> gc = cand.empty() ? std::vector<double>{} : g(cand);
      r.evaluations += static_cast<std::int64_t>(cand.size());
      for (std::size_t k = 0; k < who.size(); ++k)
        if (gc[k] <= b) {
          cur[who[k]] = cand[k];
          cur_g[who[k]] = gc[k];
        }
      for (std::int64_t c = 0; c < n_chains; ++c) {
        next_z[c * len + t] = cur[c];
        next_g[c * len + t] = cur_g[c];
      }
    }
    z = std::move(next_z);
    gz = std::move(next_g);
    chains_now = n_chains;
    len_now = len;
  }
  r.p_fail = p;
  r.cov = std::sqrt(var);
  for (double dj : r.level_cov) r.cov_bound += dj;
  return r;
}

SubsetInterval subset_interval(const SubsetResult& r, double c) {
  const double z = boost::math::quantile(boost::math::normal_distribution<double>(), 0.5 + c / 2);
  const double s = std::sqrt(std::log1p(r.cov_bound * r.cov_bound));
  if (!(r.p_fail > 0) || !std::isfinite(s)) return {0.0, 1.0};
  return {r.p_fail * std::exp(-z * s), std::min(1.0, r.p_fail * std::exp(z * s))};
}

}  // namespace uamc
