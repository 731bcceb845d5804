// Sequential stopping (campaign/sequential.h), its requirement expressions (stat_expr.h) and
// confidence intervals (intervals.h): each interval against a case with a known answer, and
// the user-visible guarantee that a stopped run is the fixed-N run of its length.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <random>

#include "campaign/check.h"
#include "stats/confidence_sequence.h"
#include "stats/intervals.h"
#include "campaign/sequential.h"
#include "stats/stat_expr.h"
#include "campaign_fixture.h"
#include "results_compare.h"

using namespace uamc;
using namespace uamc::testing;
namespace fs = std::filesystem;

TEST_CASE("Clopper-Pearson bounds equal the beta quantiles and the zero-failure closed form", "[intervals]") {
  // scipy.stats.beta.ppf(0.025, 3, 18), beta.ppf(0.975, 4, 17)
  const ConfidenceInterval a = clopper_pearson(3, 20, 0.95);
  CHECK(a.lower == Approx(0.0320709371854637).epsilon(1e-12));
  CHECK(a.upper == Approx(0.37892682654531396).epsilon(1e-12));
  // No failures: the one-sided upper bound is 1 - 0.05^(1/n) (the "rule of three" ~ 3/n).
  for (const std::int64_t n : {1, 16, 300, 100000}) {
    const ConfidenceInterval z = clopper_pearson(0, n, 0.95, false);
    CHECK(z.lower == 0.0);
    CHECK(z.upper == Approx(1.0 - std::pow(0.05, 1.0 / static_cast<double>(n))).epsilon(1e-12));
  }
  CHECK(clopper_pearson(20, 20, 0.95).upper == 1.0);
}

TEST_CASE("the order-statistic interval of a quantile has the textbook ranks and its coverage", "[intervals]") {
  // n = 100, median: the 95 % interval is [X_(40), X_(61)] (coverage 0.9648).
  std::vector<double> x(100);
  for (int i = 0; i < 100; ++i) x[i] = 100.0 - i;  // unsorted on purpose; X_(j) = j
  const ConfidenceInterval m = quantile_interval(x, 0.5, 0.95);
  CHECK(m.lower == 40.0);
  CHECK(m.upper == 61.0);
  // n = 60, p95: ranks 53 and 61 > n, so the upper end is unbounded (too few trials).
  x.resize(60);
  for (int i = 0; i < 60; ++i) x[i] = i + 1.0;
  const ConfidenceInterval p = quantile_interval(x, 0.95, 0.95);
  CHECK(p.lower == 53.0);
  CHECK(std::isinf(p.upper));
  CHECK(std::isinf(p.halfwidth()));
  // Coverage of the true p90 of U(0, 1) (0.9) over repeated samples of 200: at least 95 %
  // (exact coverage of these ranks is 0.956; 2000 repetitions give a s.e. of 0.005).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int covered = 0;
  for (int rep = 0; rep < 2000; ++rep) {
    std::vector<double> s(200);
    for (auto& v : s) v = u(rng);
    const ConfidenceInterval iv = quantile_interval(s, 0.9, 0.95);
    covered += iv.lower <= 0.9 && 0.9 <= iv.upper;
  }
  CHECK(covered >= 0.94 * 2000);
}

TEST_CASE("the t interval of a mean is mean +- t(0.975, n-1) s / sqrt(n)", "[intervals]") {
  const std::vector<double> x = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const ConfidenceInterval m = mean_interval(x, 0.95);
  const double h = 2.2621571627409915 * 3.0276503540974917 / std::sqrt(10.0);  // scipy t.ppf(0.975, 9)
  CHECK(m.halfwidth() == Approx(h).epsilon(1e-9));  // Boost's t quantile agrees with scipy's to ~1e-10
  CHECK((m.lower + m.upper) / 2 == Approx(5.5));
}

TEST_CASE("requirement expressions parse, evaluate, and name the column of a mistake", "[stat_expr]") {
  const Requirement r = parse_requirement("halfwidth95(p95(rms_pos_err)) < 0.002", "--until");
  CHECK(r.term.bound == "halfwidth");
  CHECK(r.term.confidence == Approx(0.95));
  CHECK(r.term.stat == "p95");
  CHECK(r.term.metric == "rms_pos_err");
  CHECK(r.term.text() == "halfwidth95(p95(rms_pos_err))");
  RequirementSample s;
  s.done = 16;
  s.failures = 0;
  s.successful = [](const std::string&) { return std::vector<double>(16, 1.0); };
  const Requirement f = parse_requirement("upper95(failure_rate) < 0.2", "--until");
  CHECK(evaluate(f.term, s) == Approx(1 - std::pow(0.05, 1.0 / 16)));
  CHECK(f.holds(evaluate(f.term, s)));
  CHECK_FALSE(f.holds(std::nan("")));
  CHECK(evaluate(parse_requirement("p95(max_tilt) < 1", "x").term, s) == 1.0);
  auto column_of = [](const std::string& text) {
    try {
      parse_requirement(text, "--until");
    } catch (const InputError& e) {
      return e.problems().front().where.column;
    }
    return -1;
  };
  CHECK(column_of("halfwidth95(std(rms_pos_err)) < 1") == 13);  // no interval for std
  CHECK(column_of("p95(rms_pos_errr) < 1") == 5);                // unknown metric
  CHECK(column_of("p95(rms_pos_err) < abc") == 20);              // not a number
  CHECK(column_of("p95(rms_pos_err) 1") == 18);                  // no comparison
  CHECK(column_of("upper95(failure_rate) < 0.01 x") == 30);      // trailing text
}

namespace {

RunOptions options(const std::string& out, int threads) {
  RunOptions o;
  o.output = out;
  o.cancel = &interrupt_flag();  // the tests interrupt through the process flag, as the CLI does
  o.threads = threads;
  o.progress = false;
  return o;
}

StoppingRule rule_upper_failure_rate() {
  StoppingRule r;
  // No failure in n trials: the anytime-valid upper95 (confidence_sequence.h) is 0.27 at
  // n = 16 and 0.19 at 24 (the fixed-n 1 - 0.05^(1/n) would be 0.17 at 16): stops at 24.
  r.until.push_back(parse_requirement("upper95(failure_rate) < 0.2", "--until"));
  r.check_every = 8;
  return r;
}

}  // namespace

TEST_CASE("a sequentially stopped run is the fixed-N run of its length, for any thread count", "[sequential]") {
  const Campaign c = test_campaign(32, "random", 3);
  const std::string d = temp_dir();
  const SequentialSummary s1 = run_campaign_until(c, options(d + "/seq1.h5", 1), rule_upper_failure_rate());
  const SequentialSummary s2 = run_campaign_until(c, options(d + "/seq2.h5", 2), rule_upper_failure_rate());
  REQUIRE(s1.run.complete);
  REQUIRE(s1.met);
  REQUIRE(cs_proportion_upper(0, 16, 0.95) >= 0.2);
  REQUIRE(cs_proportion_upper(0, 24, 0.95) < 0.2);
  REQUIRE(s1.stopped_at == 24);  // the test campaign's 2-s trials do not fail
  CHECK(s2.stopped_at == 24);
  CHECK_FALSE(fs::exists(in_progress_path(d + "/seq1.h5")));
  const Campaign fixed = test_campaign(24, "random", 3);
  run_campaign(fixed, options(d + "/fixed.h5", 2));
  CHECK(compare_results(d + "/seq1.h5", d + "/fixed.h5").empty());
  CHECK(compare_results(d + "/seq2.h5", d + "/fixed.h5").empty());
  storage::H5File f = storage::H5File::open_ro(d + "/seq1.h5");
  CHECK(f.get_attr_int64("/", "until_stopped_at") == 24);
  CHECK(f.get_attr_strings("/", "until_values").front().find("anytime-valid") != std::string::npos);
  CHECK(f.get_attr_int64("/", "until_max_trials") == 32);
  // check gates on the same expressions, with the fixed-n bound (1 - 0.05^(1/24) = 0.117).
  CHECK(check_requirements(d + "/seq1.h5", {"trials == 24", "upper95(failure_rate) < 0.2"}).all_passed);
  CHECK_FALSE(check_requirements(d + "/seq1.h5", {"upper95(failure_rate) < 0.11"}).all_passed);
  fs::remove_all(d);
}

TEST_CASE("an interrupted sequential run resumes to the same stopping point and file", "[sequential]") {
  const Campaign c = test_campaign(32, "random", 3);
  const std::string d = temp_dir();
  run_campaign_until(c, options(d + "/ref.h5", 2), rule_upper_failure_rate());
  interrupt_flag().store(false);
  RunOptions o = options(d + "/int.h5", 2);
  o.on_flush = [](std::int64_t done) {
    if (done > 8) interrupt_flag().store(true);  // during the second stage
  };
  const SequentialSummary part = run_campaign_until(c, o, rule_upper_failure_rate());
  interrupt_flag().store(false);
  REQUIRE(part.run.interrupted);
  REQUIRE(fs::exists(in_progress_path(d + "/int.h5")));
  // Another rule cannot resume it.
  RunOptions r = options(d + "/int.h5", 2);
  r.resume = true;
  StoppingRule other = rule_upper_failure_rate();
  other.check_every = 4;
  CHECK_THROWS_AS(run_campaign_until(c, r, other), InputError);
  const SequentialSummary rest = run_campaign_until(c, r, rule_upper_failure_rate());
  REQUIRE(rest.run.complete);
  CHECK(rest.stopped_at == 24);
  CHECK(compare_results(d + "/int.h5", d + "/ref.h5").empty());
  fs::remove_all(d);
}

TEST_CASE("a rule never met runs to the maximum, and count-dependent designs and shards are refused", "[sequential]") {
  const Campaign c = test_campaign(12, "random", 3);
  const std::string d = temp_dir();
  StoppingRule never;
  never.until.push_back(parse_requirement("halfwidth95(p95(rms_pos_err)) < 1e-9", "--until"));
  never.check_every = 5;
  const SequentialSummary s = run_campaign_until(c, options(d + "/max.h5", 2), never);
  REQUIRE(s.run.complete);
  CHECK_FALSE(s.met);
  CHECK(s.stopped_at == 12);
  run_campaign(c, options(d + "/fixed.h5", 2));
  CHECK(compare_results(d + "/max.h5", d + "/fixed.h5").empty());
  CHECK_THROWS_AS(run_campaign_until(test_campaign(12, "latin_hypercube"), options(d + "/lhs.h5", 1), never), InputError);
  RunOptions sh = options(d + "/sh.h5", 1);
  sh.shard = Shard{0, 2};
  CHECK_THROWS_AS(run_campaign_until(c, sh, never), InputError);
  CHECK_FALSE(fs::exists(d + "/lhs.h5.part"));
  // A bound of a mean has no anytime-valid version: refused before anything runs.
  StoppingRule mean_bound;
  mean_bound.until.push_back(parse_requirement("upper95(mean(rms_pos_err)) < 1", "--until"));
  CHECK_THROWS_AS(run_campaign_until(c, options(d + "/mean.h5", 1), mean_bound), InputError);
  CHECK_FALSE(fs::exists(d + "/mean.h5.part"));
  // Why random and sobol are allowed: their trial i is the same whatever the trial count.
  for (const char* design : {"random", "sobol"}) {
    const Campaign a = test_campaign(8, design), b = test_campaign(40, design);
    std::vector<double> pa, pb;
    for (std::int64_t i = 0; i < 8; ++i) {
      (void)TrialFactory(a).make(i, &pa);
      (void)TrialFactory(b).make(i, &pb);
      CHECK(pa == pb);
    }
  }
  fs::remove_all(d);
}
