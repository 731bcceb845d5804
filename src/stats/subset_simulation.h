// Subset simulation (Au and Beck 2001, "Estimation of small failure probabilities in high
// dimensions by subset simulation", Probabilistic Engineering Mechanics 16(4)) for
// p_fail = P(g(Z) <= 0), Z standard normal in R^d.
//
// Level 0 draws N samples of Z. Each level sets its threshold b_j at the p0-quantile of g
// over its samples (so P(g <= b_j | g <= b_{j-1}) = p0), keeps the N p0 samples below it as
// seeds, and grows each seed into a Markov chain of 1/p0 states by the component-wise
// ("modified") Metropolis algorithm of the paper's sec. 3 (proposal per component
// N(z_i, sigma^2), accepted with min(1, phi(x)/phi(z_i)); the candidate is then accepted only
// if g <= b_j). It stops at the first level whose threshold would be <= 0:
//   p_fail = p0^m * (number of level-m samples with g <= 0) / N.
// Coefficient of variation (paper eqs. (19), (27)-(29)): delta^2 = sum_j delta_j^2 with
// delta_0^2 = (1 - P_0)/(P_0 N) and delta_j^2 = (1 - P_j)/(P_j N) (1 + gamma_j), gamma_j
// from the chains' estimated indicator autocorrelations (eq. 29). As the paper says, this
// treats the levels as uncorrelated, so it is an approximation (it tends to be low).
//
// Confidence interval (subset_interval): the levels' estimates are positively correlated
// (each level's chains start from the previous level's samples), and with full correlation
// the CoV is at most sum_j delta_j (Au and Beck 2001, sec. 5: the upper bound of the c.o.v.
// of the product when the level estimates are fully correlated). The interval treats
// log p_fail as normal with that CoV:
//   [p exp(-z s), p exp(z s)],  s^2 = log(1 + (sum_j delta_j)^2),  z = Phi^-1((1 + c)/2)
// (log-normal, so the lower end stays positive). Its coverage is checked against the exact
// p_fail of a linear limit state (test_subset_simulation).
//
// Randomness: every number is drawn from (seed, level, chain) streams, and g is evaluated in
// batches (one sample per chain and step), so the result is the same for any parallel
// evaluation of a batch.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace uamc {

struct SubsetOptions {
  std::int64_t n_per_level = 1000;  // N
  double p0 = 0.1;                  // level probability (N p0 and 1/p0 integers)
  double proposal_sd = 1.0;         // sigma of the component-wise proposal
  int max_levels = 12;              // p_fail down to p0^max_levels
  std::uint64_t seed = 1;
};

struct SubsetResult {
  double p_fail = 0;
  double cov = 0;                       // estimated coefficient of variation of p_fail
  double cov_bound = 0;                 // sum_j delta_j: the CoV with fully correlated levels
  std::vector<double> thresholds;       // b_1, ..., b_m (0 last when reached)
  std::vector<double> level_cov;        // delta_j
  std::int64_t evaluations = 0;
  bool reached = true;                  // false when max_levels ran out before g <= 0
};

/// g over a batch of points (each of dimension d); evaluate them in any order or in parallel.
using BatchLimitState = std::function<std::vector<double>(const std::vector<std::vector<double>>& z)>;

SubsetResult subset_simulation(const BatchLimitState& g, int d, const SubsetOptions& opt);

/// The confidence interval of p_fail at level c (e.g. 0.95) above: [lower, upper].
struct SubsetInterval {
  double lower = 0, upper = 0;
};
SubsetInterval subset_interval(const SubsetResult& r, double c);

}  // namespace uamc
