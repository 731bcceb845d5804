// Anytime-valid bounds of `uamc run --until` (stats/confidence_sequence.h): the mixture
// martingale against its closed form, and the type-I error of the stopping rule of docs/CHECKS.md
// `upper95(failure_rate) < 0.01`, checked every 100 trials up to 5000, computed exactly by a
// forward recursion over the failure count (no Monte Carlo error), for the fixed-n
// Clopper-Pearson bound (what --until used before) and the confidence sequence; a seeded
// simulation of the same rule through the requirement evaluator cross-checks the recursion.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include <boost/math/distributions/binomial.hpp>

#include "stats/confidence_sequence.h"
#include "stats/intervals.h"
#include "stats/stat_expr.h"

using namespace uamc;

namespace {

/// The largest failure count k at which a rule on n trials is met (-1: none), from the rule
/// itself: met(k, n) is monotone in k (a bound that grows with the count).
template <class Met>
std::int64_t largest_met(std::int64_t n, Met met) {
  std::int64_t k = -1;
  while (k + 1 <= n && met(k + 1, n)) ++k;
  return k;
}

struct Looks {
  std::int64_t first = 100, every = 100, max = 5000;
};

struct StopLaw {
  double p_met = 0;          // P(the rule is met at some look)
  double mean_trials = 0;    // E[trials at stopping] (the maximum when never met)
};

/// Exact law of the stopping point of "stop at the first look where k <= kmax(n)" for i.i.d.
/// Bernoulli(p) trials: forward recursion over the distribution of the count k among the
/// paths not stopped yet.
StopLaw stop_law(double p, const Looks& L, const std::map<std::int64_t, std::int64_t>& kmax) {
  std::vector<double> alive(1, 1.0);  // alive[k]: P(count k at the current n, not stopped)
  std::int64_t n = 0;
  StopLaw s;
  for (std::int64_t look = L.first; look <= L.max; look += L.every) {
    const std::int64_t m = look - n;
    const boost::math::binomial_distribution<double> step(static_cast<double>(m), p);
    std::vector<double> pmf(static_cast<std::size_t>(m + 1));
    for (std::int64_t j = 0; j <= m; ++j) pmf[j] = p == 0 ? (j == 0) : boost::math::pdf(step, static_cast<double>(j));
    std::vector<double> next(alive.size() + m, 0.0);
    for (std::size_t k = 0; k < alive.size(); ++k)
      if (alive[k] > 1e-300)
        for (std::int64_t j = 0; j <= m; ++j) next[k + j] += alive[k] * pmf[j];
    n = look;
    const std::int64_t km = kmax.at(n);
    double stopped = 0;
    for (std::int64_t k = 0; k <= km && k < static_cast<std::int64_t>(next.size()); ++k) {
      stopped += next[k];
      next[k] = 0;
    }
    s.p_met += stopped;
    s.mean_trials += stopped * static_cast<double>(n);
    alive = std::move(next);
  }
  double rest = 0;
  for (double a : alive) rest += a;
  s.mean_trials += rest * static_cast<double>(L.max);
  return s;
}

/// kmax(n) at every look for `rule` on the failure rate, evaluated by the requirement code.
std::map<std::int64_t, std::int64_t> thresholds(const Requirement& rule, bool anytime, const Looks& L) {
  std::map<std::int64_t, std::int64_t> km;
  for (std::int64_t n = L.first; n <= L.max; n += L.every)
    km[n] = largest_met(n, [&](std::int64_t k, std::int64_t nn) {
      RequirementSample s;
      s.done = nn;
      s.failures = k;
      s.anytime = anytime;
      return rule.holds(evaluate(rule.term, s));
    });
  return km;
}

}  // namespace

TEST_CASE("the mixture martingale is 1 at n = 0, matches its closed form without failures, and bounds are monotone", "[cs]") {
  CHECK(mixture_log_martingale(0, 0, 0.3) == Approx(0.0).margin(1e-14));
  // k = 0: M_n(x) = int_0^1 ((1 - x t)/(1 - x))^n dt = (1 - (1-x)^(n+1)) / ((n+1) x (1-x)^n).
  for (const std::int64_t n : {1, 10, 300, 5000})
    for (const double x : {0.001, 0.01, 0.2}) {
      const double closed = std::log1p(-std::pow(1 - x, static_cast<double>(n + 1))) - std::log(static_cast<double>(n + 1) * x) -
                            static_cast<double>(n) * std::log1p(-x);
      CHECK(mixture_log_martingale(0, n, x) == Approx(closed).epsilon(1e-10));
    }
  // The anytime bound is wider than the fixed-n one, and shrinks with n at a fixed rate.
  double prev = 1;
  for (std::int64_t n = 100; n <= 5000; n += 100) {
    const std::int64_t k = n / 100;  // 1 % failures
    const double u = cs_proportion_upper(k, n, 0.95);
    CHECK(u >= clopper_pearson(k, n, 0.95, false).upper);
    CHECK(u > static_cast<double>(k) / static_cast<double>(n));
    CHECK(cs_proportion_lower(k, n, 0.95) <= clopper_pearson(k, n, 0.95, false).lower);
    CHECK(u < prev);
    prev = u;
  }
  CHECK(cs_proportion_upper(7, 7, 0.95) == 1.0);
  CHECK(cs_proportion_lower(0, 7, 0.95) == 0.0);
}

TEST_CASE("the rule upper95(failure_rate) < 0.01 checked every 100 trials to 5000 keeps its 5 % type-I error", "[cs]") {
  const Requirement rule = parse_requirement("upper95(failure_rate) < 0.01", "--until");
  const Looks L;
  const auto fixed = thresholds(rule, false, L), anytime = thresholds(rule, true, L);
  std::printf("type-I error of 'upper95(failure_rate) < 0.01', looks every 100 trials to 5000 (exact):\n");
  for (const double p : {0.010, 0.012, 0.015}) {
    const double a_fixed = stop_law(p, L, fixed).p_met, a_cs = stop_law(p, L, anytime).p_met;
    std::printf("  true p %.3f: fixed-n Clopper-Pearson %.4f, confidence sequence %.4f\n", p, a_fixed, a_cs);
    // Ville's inequality: at most 5 % for every p >= 0.01 (the rule's null hypothesis).
    CHECK(a_cs <= 0.05);
    if (p == 0.010) CHECK(a_fixed > 0.10);  // the repeated fixed-n bound does not keep its level
  }
  // What the guarantee costs: the stopping point when the truth is below the target.
  std::printf("trials to stop (mean over the exact law; 5000 = not met), and P(met by 5000):\n");
  for (const double p : {0.0, 0.002, 0.005}) {
    const StopLaw f = stop_law(p, L, fixed), c = stop_law(p, L, anytime);
    std::printf("  true p %.3f: fixed-n bound %.0f trials (P %.3f), confidence sequence %.0f trials (P %.3f), ratio %.2f\n", p,
                f.mean_trials, f.p_met, c.mean_trials, c.p_met, c.mean_trials / f.mean_trials);
    CHECK(c.mean_trials >= f.mean_trials);  // never cheaper than the (invalid) fixed-n rule
  }
  // No failure at all: the first n at which each bound is below 0.01.
  std::int64_t n_fixed = 1, n_cs = 1;
  while (clopper_pearson(0, n_fixed, 0.95, false).upper >= 0.01) ++n_fixed;
  while (cs_proportion_upper(0, n_cs, 0.95) >= 0.01) ++n_cs;
  std::printf("zero failures: the bound is below 0.01 from %lld trials (fixed-n) and %lld (confidence sequence)\n",
              static_cast<long long>(n_fixed), static_cast<long long>(n_cs));
  CHECK(n_fixed == 299);  // 1 - 0.05^(1/n) < 0.01 <=> n > log(0.05)/log(0.99) = 298.07
}

TEST_CASE("a seeded simulation of the stopping rule through the evaluator agrees with the exact recursion", "[cs]") {
  const Requirement rule = parse_requirement("upper95(failure_rate) < 0.01", "--until");
  const Looks L;
  const double p = 0.01;
  const StopLaw exact = stop_law(p, L, thresholds(rule, true, L));
  std::mt19937_64 rng(20260101);
  std::bernoulli_distribution fail(p);
  std::map<std::pair<std::int64_t, std::int64_t>, bool> memo;  // (n, k) -> met
  const int R = 4000;
  int met = 0;
  for (int rep = 0; rep < R; ++rep) {
    std::int64_t k = 0;
    for (std::int64_t n = 1; n <= L.max; ++n) {
      k += fail(rng);
      if (n % L.every) continue;
      auto it = memo.find({n, k});
      if (it == memo.end()) {
        RequirementSample s;
        s.done = n;
        s.failures = k;
        s.anytime = true;
        it = memo.emplace(std::make_pair(n, k), rule.holds(evaluate(rule.term, s))).first;
      }
      if (it->second) {
        ++met;
        break;
      }
    }
  }
  const double sim = static_cast<double>(met) / R;
  const double se = std::sqrt(std::max(exact.p_met, 1e-3) * (1 - exact.p_met) / R);
  INFO("simulated " << sim << ", exact " << exact.p_met);
  CHECK(std::abs(sim - exact.p_met) <= 4 * se);  // 4 standard errors: a real disagreement, not noise
  CHECK(sim <= 0.05 + 2 * se);
}

TEST_CASE("the anytime quantile bounds keep their level over every look", "[cs]") {
  // upper95(p95(X)) < c at the boundary xi_0.95 = c: the bound is met at n iff at most k*
  // of the n observations are >= c (confidence_sequence.h), and each is with probability
  // 0.05. The same recursion gives the probability that the rule is ever met.
  const Requirement rule = parse_requirement("upper95(p95(rms_pos_err)) < 1", "--until");
  const Looks L;
  std::map<std::int64_t, std::int64_t> km;
  for (std::int64_t n = L.first; n <= L.max; n += L.every)
    km[n] = largest_met(n, [&](std::int64_t k, std::int64_t nn) {
      RequirementSample s;  // nn - k values below the boundary c = 1, k at or above it
      s.done = nn;
      s.anytime = true;
      s.successful = [k, nn](const std::string&) {
        std::vector<double> x(static_cast<std::size_t>(nn), 0.5);
        for (std::int64_t i = 0; i < k; ++i) x[static_cast<std::size_t>(i)] = 2.0;
        return x;
      };
      return rule.holds(evaluate(rule.term, s));
    });
  const double a = stop_law(0.05, L, km).p_met;
  std::printf("type-I error of 'upper95(p95(X)) < c' at xi_0.95 = c, looks every 100 to 5000: %.4f\n", a);
  CHECK(a <= 0.05);
  CHECK(km.at(5000) >= 0);  // and it can be met: at 5000 trials with few exceedances
  // The lower bound: lower95(p5(X)) > c at xi_0.05 = c is met iff few observations are <= c,
  // each with probability 0.05.
  const Requirement low = parse_requirement("lower95(p5(rms_pos_err)) > 1", "--until");
  std::map<std::int64_t, std::int64_t> kl;
  for (std::int64_t n = L.first; n <= L.max; n += L.every)
    kl[n] = largest_met(n, [&](std::int64_t k, std::int64_t nn) {
      RequirementSample s;  // k values at or below the boundary c = 1, nn - k above it
      s.done = nn;
      s.anytime = true;
      s.successful = [k, nn](const std::string&) {
        std::vector<double> x(static_cast<std::size_t>(nn), 2.0);
        for (std::int64_t i = 0; i < k; ++i) x[static_cast<std::size_t>(i)] = 0.5;
        return x;
      };
      return low.holds(evaluate(low.term, s));
    });
  const double b = stop_law(0.05, L, kl).p_met;
  std::printf("type-I error of 'lower95(p5(X)) > c' at xi_0.05 = c, looks every 100 to 5000: %.4f\n", b);
  CHECK(b <= 0.05);
  CHECK(b == Approx(a).epsilon(1e-12));  // the mirror image of the upper bound
}
