// Subset simulation on a real campaign against plain Monte Carlo: at a failure probability
// of about 1e-2 (a failed trial, or rms_pos_err above a threshold, on the nominal plant with
// dispersed mass and a normal force disturbance) both estimates agree within their stated
// standard errors.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <mutex>
#include <numeric>

#include "campaign/campaign.h"
#include "campaign/engine.h"
#include "sim/metrics.h"
#include "sim/outcome.h"
#include "tune/worst.h"

using namespace uamc;
using namespace uamc::tune;

namespace {

const char* kScenario = R"(name: rare_mc
physics: {plant: nominal, dt: 0.002}
controller: {dt: 0.002}
initial: {p_w: [-0.5, 0.5, -0.3]}
run: {duration: 1, log_period: 0.1}
metrics: {window_start: 0}
)";

std::string campaign_text(std::int64_t trials) {
  return "name: rare_mc\nscenario: s.yaml\ntrials: " + std::to_string(trials) + R"(
seed: 3
design: random
dispersions:
  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: disturbance.force_w, distribution: normal, mean: 0, sd: 0.5}
)";
}

constexpr double kThreshold = 0.95;  // m; P(fail or rms_pos_err > 0.95) is about 1e-2

}  // namespace

TEST_CASE("subset simulation of a campaign agrees with plain Monte Carlo at p_fail near 1e-2", "[rare][worst]") {
  const std::int64_t n_mc = 4000;
  const Campaign mc = load_campaign_from_text(campaign_text(n_mc), "c.yaml", kScenario, "s.yaml");
  const int m = metric_index("rms_pos_err");
  std::int64_t hits = 0, done = 0;
  std::vector<std::int64_t> idx(static_cast<std::size_t>(n_mc));
  std::iota(idx.begin(), idx.end(), 0);
  std::mutex mu;
  run_trials(mc, idx, 2, {}, [&](TrialRecord&& r) {
    const std::lock_guard<std::mutex> lock(mu);  // the sink is called under the engine's lock; this keeps the test independent of that
    ++done;
    hits += r.result.outcome.code != Outcome::kSuccess || r.result.metrics[m] > kThreshold;
  }, nullptr);
  REQUIRE(done == n_mc);
  const double p_mc = static_cast<double>(hits) / static_cast<double>(n_mc);
  const double se_mc = std::sqrt(p_mc * (1 - p_mc) / static_cast<double>(n_mc));

  RareOptions opt;
  opt.metric = "rms_pos_err";
  opt.threshold = kThreshold;
  opt.subset.n_per_level = 1000;
  opt.subset.seed = 5;
  opt.threads = 2;
  const SubsetResult ss = rare_failure(mc, opt);
  REQUIRE(ss.reached);
  const double se_ss = ss.cov * ss.p_fail;
  INFO("Monte Carlo " << p_mc << " +- " << se_mc << " (" << hits << "/" << n_mc << "); subset simulation " << ss.p_fail << " +- "
                      << se_ss << " (CoV " << ss.cov << ", " << ss.evaluations << " trials)");
  CHECK(p_mc > 0.003);
  CHECK(p_mc < 0.03);
  // Two independent estimates with their stated standard errors: the difference within 2.5
  // combined standard errors (about 99 % for a normal difference).
  CHECK(std::abs(ss.p_fail - p_mc) < 2.5 * std::hypot(se_mc, se_ss));
  CHECK(ss.evaluations < n_mc);
}
