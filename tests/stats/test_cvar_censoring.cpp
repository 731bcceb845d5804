// The exact empirical CVaR (stats/statistics.h) and censored metrics (stats/censoring.h)
// in requirement evaluation (stat_expr.h) and `uamc check` (check.h).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <random>

#include "stats/censoring.h"
#include "campaign/check.h"
#include "stats/stat_expr.h"
#include "stats/statistics.h"
#include "campaign/campaign_fixture.h"
#include "storage/h5file.h"
#include "storage/trial_table.h"

using namespace uamc;
using namespace uamc::testing;
namespace fs = std::filesystem;

namespace {

/// Rockafellar-Uryasev's objective c + sum (x - c)_+ / ((1 - a) n).
double ru_objective(const std::vector<double>& x, double a, double c) {
  double s = 0;
  for (double v : x) s += std::max(v - c, 0.0);
  return c + s / ((1 - a) * static_cast<double>(x.size()));
}

}  // namespace

TEST_CASE("CVaR is the Rockafellar-Uryasev minimum on the sample, between VaR and the maximum", "[cvar]") {
  std::mt19937_64 g(3);
  std::lognormal_distribution<double> L(0, 1);
  for (const std::size_t n : {1u, 2u, 6u, 7u, 20u, 33u, 200u})
    for (const double a : {0.5, 0.8, 0.9, 0.95, 0.99}) {
      std::vector<double> x(n);
      for (auto& v : x) v = L(g);
      std::vector<double> s = x;
      std::sort(s.begin(), s.end());
      const double cvar = cvar_of(x, a);
      const std::size_t m = static_cast<std::size_t>(std::ceil(a * static_cast<double>(n) - 1e-9));
      const double var = s[std::max<std::size_t>(m, 1) - 1];
      INFO("n " << n << " a " << a);
      CHECK(s.front() <= var);
      CHECK(var <= cvar);
      CHECK(cvar <= s.back());
      // The minimum over c: the objective is convex and piecewise linear with kinks at the
      // sample points, so its minimum over the real line is at one of them.
      double best = INFINITY;
      for (double c : s) best = std::min(best, ru_objective(x, a, c));
      CHECK(cvar == Approx(best).epsilon(1e-12));
      // ... and no point of a fine grid beats it (up to rounding).
      for (int i = 0; i <= 400; ++i) {
        const double c = s.front() + (s.back() - s.front()) * i / 400.0;
        CHECK(ru_objective(x, a, c) >= cvar * (1 - 1e-12));
      }
    }
}

TEST_CASE("CVaR is the mean of the worst k when (1 - a) n = k, and never above the maximum", "[cvar]") {
  std::vector<double> x(40);
  std::iota(x.begin(), x.end(), 1.0);  // 1..40
  std::shuffle(x.begin(), x.end(), std::mt19937_64(1));
  CHECK(cvar_of(x, 0.95) == Approx((39.0 + 40.0) / 2));               // k = 2
  CHECK(cvar_of(x, 0.9) == Approx((37.0 + 38 + 39 + 40) / 4));        // k = 4
  CHECK(cvar_of(x, 0.5) == Approx(std::accumulate(x.begin(), x.end(), 0.0) / 40 + 10));  // mean of 21..40 = 30.5
  // The case that exceeded the maximum with an interpolated VaR: six trials at 95 %.
  const std::vector<double> six = {0.8702, 1.0114, 0.9531, 1.11601, 0.9978, 1.0802};
  CHECK(cvar_of(six, 0.95) == *std::max_element(six.begin(), six.end()));  // (1 - a) n = 0.3 < 1: the worst trial
  CHECK(statistic("cvar95", six).value() <= 1.11601);
  // A fractional atom: n = 10, a = 0.75: tail mass 2.5 = X_(10) + X_(9) + 0.5 X_(8).
  const std::vector<double> ten = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  CHECK(cvar_of(ten, 0.75) == Approx((10.0 + 9.0 + 0.5 * 8.0) / 2.5));
}

TEST_CASE("a statistic of a censored metric is a range, and a requirement holds only over all of it", "[censoring]") {
  // 10 successful trials: 7 settled at 1..7 s, 3 censored at the run's end, 15 s.
  RequirementSample s;
  s.done = 10;
  s.successful = [](const std::string&) { return std::vector<double>{1, 2, 3, 15, 4, 5, 15, 6, 7, 15}; };
  s.censored = [](const std::string&) { return std::vector<std::uint8_t>{0, 0, 0, 1, 0, 0, 1, 0, 0, 1}; };
  auto value = [&](const char* text) { return evaluate_term(parse_requirement(text, "--require").term, s); };
  const TermValue mx = value("max(settling_time) < 15.5");
  CHECK(mx.value == 15);
  CHECK(std::isinf(mx.upper));
  CHECK(mx.censored == 3);
  CHECK_FALSE(parse_requirement("max(settling_time) < 15.5", "x").holds(mx, TermValue::number(15.5)));
  CHECK(parse_requirement("max(settling_time) > 10", "x").holds(mx, TermValue::number(10)));  // at least 15 > 10: known
  CHECK(mx.note().find("3 of 10 trials did not settle") != std::string::npos);
  // A quantile below every censored value is exact ...
  const TermValue med = value("median(settling_time) < 6");
  CHECK(med.exact());
  CHECK(med.value == Approx(5.5));
  // ... one among them is not, and neither is the mean; std has no value.
  CHECK_FALSE(value("p95(settling_time) < 16").exact());
  CHECK_FALSE(parse_requirement("p95(settling_time) < 16", "x").holds(value("p95(settling_time) < 16"), TermValue::number(16)));
  CHECK(std::isinf(value("mean(settling_time) < 1").upper));
  CHECK(std::isnan(value("std(settling_time) < 1").value));
  // A confidence bound stays valid: censored values are +inf for the upper end.
  CHECK(std::isinf(value("upper95(median(settling_time)) < 100").value));  // X_(9) is censored: unbounded
  CHECK(value("lower95(median(settling_time)) > 0").value == 2.0);        // X_(2), below the censoring
  CHECK(std::isnan(value("halfwidth95(mean(settling_time)) < 1").value));  // no mean interval
}

TEST_CASE("a campaign file marks its censored metric, and check refuses to pass a gate the censoring leaves open", "[censoring]") {
  const std::string d = temp_dir();
  RunOptions o;
  o.output = d + "/c.h5";
  o.threads = 2;
  o.progress = false;
  run_campaign(test_campaign(6, "random", 0), o);
  std::vector<double> st, sim;
  std::vector<std::int32_t> oc;
  {
    storage::H5File f = storage::H5File::open_ro(o.output);
    CHECK(f.get_attr_string("/trials/metrics/settling_time", "censored_by") == "sim_time");
    CHECK(censoring_bound(f, "/trials", "settling_time") == "sim_time");
    CHECK(censoring_bound(f, "/trials", "rms_pos_err").empty());
    const storage::TrialTable t = storage::TrialTable::open(f, "/trials");
    st = t.read_metric("settling_time");
    sim = t.read_metric("sim_time");
    oc = t.read_outcome();
  }
  int ok = 0, cens = 0;
  double max_st = 0;
  for (std::size_t i = 0; i < st.size(); ++i)
    if (oc[i] == 0) {
      ++ok;
      cens += is_censored(st[i], sim[i]);
      max_st = std::max(max_st, st[i]);
    }
  INFO(cens << " of " << ok << " successful trials censored");
  REQUIRE(ok > 0);
  REQUIRE(cens > 0);  // 2-s trials of the figure-8: some never settle
  const std::string gate = "max(settling_time) < " + std::to_string(max_st + 0.5);
  const CheckReport r = check_requirements(o.output, {gate});
  CHECK_FALSE(r.all_passed);
  REQUIRE(r.lines.size() == 1);
  CHECK(r.lines[0].rfind("FAIL", 0) == 0);
  CHECK(r.lines[0].find("censored: " + std::to_string(cens) + " of " + std::to_string(ok)) != std::string::npos);
  fs::remove_all(d);
}
