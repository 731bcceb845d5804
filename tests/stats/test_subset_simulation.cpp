// Subset simulation (stats/subset_simulation.h) against the linear limit state in
// standard-normal space, whose failure probability is known: g(z) = beta - a.z/|a| fails
// with probability Phi(-beta) in any dimension.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include <boost/math/distributions/normal.hpp>

#include "stats/subset_simulation.h"

using namespace uamc;

namespace {

BatchLimitState linear(double beta, int d) {
  return [beta, d](const std::vector<std::vector<double>>& z) {
    std::vector<double> g;
    for (const auto& x : z) {
      double s = 0;
      for (int i = 0; i < d; ++i) s += x[i] * (1.0 + 0.1 * i);
      double n = 0;
      for (int i = 0; i < d; ++i) n += (1.0 + 0.1 * i) * (1.0 + 0.1 * i);
      g.push_back(beta - s / std::sqrt(n));
    }
    return g;
  };
}

double phi_minus(double beta) { return boost::math::cdf(boost::math::complement(boost::math::normal_distribution<double>(), beta)); }

}  // namespace

TEST_CASE("subset simulation matches the analytic p_fail of a linear limit state within its stated CoV", "[subset]") {
  const int d = 10, R = 20;
  for (const double beta : {3.7190164854556804, 4.7534243088228987}) {  // Phi(-beta) = 1e-4, 1e-6
    const double truth = phi_minus(beta);
    double sum = 0, sum2 = 0, cov_sum = 0;
    std::int64_t evals = 0;
    for (int rep = 0; rep < R; ++rep) {
      SubsetOptions o;
      o.n_per_level = 1000;
      o.seed = 100 + rep;
      const SubsetResult r = subset_simulation(linear(beta, d), d, o);
      REQUIRE(r.reached);
      sum += r.p_fail;
      sum2 += r.p_fail * r.p_fail;
      cov_sum += r.cov;
      evals += r.evaluations;
    }
    const double mean = sum / R, sd = std::sqrt((sum2 - R * mean * mean) / (R - 1));
    const double stated_cov = cov_sum / R, observed_cov = sd / truth;
    INFO("beta " << beta << ": truth " << truth << ", mean estimate " << mean << ", stated CoV " << stated_cov
                 << ", observed CoV " << observed_cov << ", evaluations per run " << evals / R);
    // The mean of R runs is within 3 standard errors (stated CoV / sqrt(R)) of the truth ...
    CHECK(std::abs(mean - truth) < 3.0 * stated_cov * truth / std::sqrt(static_cast<double>(R)));
    // ... the stated CoV describes the observed scatter (within a factor of 2: Au and Beck's
    // estimate ignores the correlation between levels, and 20 runs estimate a CoV to ~16 %) ...
    CHECK(observed_cov < 2.0 * stated_cov);
    CHECK(observed_cov > 0.5 * stated_cov);
    // ... and it costs at least 10 times fewer evaluations than plain Monte Carlo at that CoV,
    // (1-p)/(p CoV^2) (measured: 28 times at 1e-4, about 1000 times at 1e-6).
    CHECK(static_cast<double>(evals / R) < 0.1 * (1 - truth) / (truth * stated_cov * stated_cov));
  }
}

TEST_CASE("subset simulation is a pure function of its seed", "[subset]") {
  SubsetOptions o;
  o.n_per_level = 500;
  o.seed = 9;
  const SubsetResult a = subset_simulation(linear(3.5, 4), 4, o), b = subset_simulation(linear(3.5, 4), 4, o);
  CHECK(a.p_fail == b.p_fail);
  CHECK(a.thresholds == b.thresholds);
  o.seed = 10;
  CHECK(subset_simulation(linear(3.5, 4), 4, o).p_fail != a.p_fail);
}

TEST_CASE("subset simulation's 95 % interval covers the exact p_fail of a linear limit state", "[subset]") {
  // Coverage over R independent runs (seeds) for two failure probabilities. With R = 400 the
  // standard error of a coverage near 0.95 is 0.011; the interval is stated at 95 % and the
  // test asks for >= 0.93 (two standard errors below the level), so a real undercoverage
  // (the Au-Beck CoV alone gave 1 miss in 8) fails it. Each run: 500 samples per level of a
  // 6-dimensional linear limit state, no physics (about 1 ms).
  const int d = 6, R = 400;
  for (const double beta : {3.0902323061678132, 4.2648907939228247}) {  // Phi(-beta) = 1e-3, 1e-5
    const double truth = phi_minus(beta);
    int covered = 0, below = 0, covered_cov = 0;
    double width = 0;
    for (int rep = 0; rep < R; ++rep) {
      SubsetOptions o;
      o.n_per_level = 500;
      o.seed = 7000 + rep;
      const SubsetResult r = subset_simulation(linear(beta, d), d, o);
      REQUIRE(r.reached);
      const SubsetInterval iv = subset_interval(r, 0.95);
      REQUIRE(iv.lower <= r.p_fail);
      REQUIRE(r.p_fail <= iv.upper);
      covered += iv.lower <= truth && truth <= iv.upper;
      // for comparison: p (1 +- 1.96 CoV) with the Au-Beck CoV that ignores the correlation
      covered_cov += std::abs(r.p_fail - truth) <= 1.959963984540054 * r.cov * r.p_fail;
      below += iv.upper < truth;
      width += std::log(iv.upper / iv.lower);
    }
    const double coverage = static_cast<double>(covered) / R;
    INFO("p_fail " << truth << ": coverage " << coverage << " (" << below << " of " << R - covered
                   << " misses below the truth), mean log-width " << width / R);
    std::printf("subset interval: p_fail %.0e, coverage %.4f over %d runs, misses below %d, above %d, mean upper/lower %.2f "
                "(p +- 1.96 CoV: coverage %.4f)\n",
                truth, coverage, R, below, R - covered - below, std::exp(width / R), static_cast<double>(covered_cov) / R);
    CHECK(coverage >= 0.93);
  }
}
