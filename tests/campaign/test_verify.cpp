// `uamc run --verify K` (campaign/verify.h): which trials are verified, what is stored, and
// that check's verify_error gate and the integrity check see it.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>

#include "campaign/check.h"
#include "campaign/engine.h"
#include "campaign/result_file.h"
#include "campaign/verify.h"
#include "campaign_fixture.h"
#include "sim/metrics.h"
#include "storage/h5file.h"

using namespace uamc;
using namespace uamc::testing;

TEST_CASE("verification takes the k largest values, then k others at random, reproducibly and without repeats",
          "[campaign][verify]") {
  std::vector<double> m(200);
  std::vector<std::uint8_t> done(200, 1);
  std::vector<std::int32_t> outcome(200, 0);
  outcome[9] = 2;  // failed: never among the largest, may be drawn at random
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = std::sin(0.37 * static_cast<double>(i));  // no ties
  m[5] = std::numeric_limits<double>::quiet_NaN();  // never chosen
  done[7] = 0;                                      // not done: never chosen
  m[7] = 10.0;
  const VerifySelection s = select_for_verification(m, done, outcome, 6, 42);
  REQUIRE(s.trials.size() == 12);
  std::vector<double> sorted;
  for (std::size_t i = 0; i < m.size(); ++i)
    if (done[i] && outcome[i] == 0 && !std::isnan(m[i])) sorted.push_back(m[i]);
  std::sort(sorted.rbegin(), sorted.rend());
  for (int r = 0; r < 6; ++r) {
    CHECK(s.by[r] == 0);
    CHECK(m[s.trials[r]] == sorted[r]);  // the largest, in decreasing order
  }
  const std::set<std::int64_t> distinct(s.trials.begin(), s.trials.end());
  CHECK(distinct.size() == 12);
  CHECK(distinct.count(5) == 0);
  CHECK(distinct.count(7) == 0);
  for (int r = 6; r < 12; ++r) {
    CHECK(s.by[r] == 1);
    CHECK(m[s.trials[r]] < sorted[5]);  // the random ones come from the rest
  }
  const VerifySelection again = select_for_verification(m, done, outcome, 6, 42);
  CHECK(again.trials == s.trials);
  const VerifySelection other = select_for_verification(m, done, outcome, 6, 43);
  CHECK(std::vector<std::int64_t>(other.trials.begin() + 6, other.trials.end()) !=
        std::vector<std::int64_t>(s.trials.begin() + 6, s.trials.end()));
  CHECK(std::find(s.trials.begin(), s.trials.begin() + 6, 9) == s.trials.begin() + 6);
  // More than there are: every candidate once (the failed trial 9 among them).
  CHECK(select_for_verification(m, done, outcome, 500, 1).trials.size() == 198);
}

TEST_CASE("the disagreement is relative above the floor, absolute in units of it below, and infinite for a non-finite value",
          "[campaign][verify]") {
  CHECK(verify_disagreement(1.0, 1.0, 1e-3) == 0.0);
  CHECK(verify_disagreement(1.01, 1.0, 1e-3) == Approx(0.01).epsilon(1e-12));
  CHECK(verify_disagreement(0.0, 1e-9, 1e-3) == Approx(1e-6).epsilon(1e-12));
  CHECK(std::isinf(verify_disagreement(std::numeric_limits<double>::quiet_NaN(), 1.0, 1e-3)));
}

TEST_CASE("a verified run stores the reference's metrics, recomputable disagreements, and a gate on them",
          "[campaign][verify]") {
  const std::string dir = temp_dir();
  const std::string path = dir + "/v.h5";
  const Campaign c = test_campaign(12);
  RunOptions opt;
  opt.output = path;
  opt.progress = false;
  opt.threads = 2;
  opt.verify.k = 2;
  const RunSummary sum = run_campaign(c, opt);
  REQUIRE(sum.complete);

  double worst = 0;
  {
    storage::H5File f = storage::H5File::open_ro(path);
    verify_result_file(f);  // the verification's checksum holds
    const std::optional<Verification> v = read_verification(f, "/trials");
    REQUIRE(v);
    REQUIRE(v->trials.size() == 4);
    const storage::TrialTable table = storage::TrialTable::open(f, "/trials");
    const int im = metric_index("rms_pos_err");
    const std::vector<double> mine = table.read_metric("rms_pos_err");

    // The reference values are those of the trial flown under reference_integration.
    TrialFactory factory(c);
    TrialRunner runner;
    for (std::size_t r = 0; r < v->trials.size(); ++r) {
      Scenario sc = factory.make(v->trials[r]);
      reference_integration(sc);
      REQUIRE(sc.physics.integrator == Integrator::kRk4);
      REQUIRE(sc.physics.substeps == 8);
      const TrialResult ref = runner.run(sc);
      CHECK(ref.metrics[im] == v->reference_values[static_cast<std::size_t>(im)][r]);
    }
    // The stored disagreement recomputes from the two tables.
    double largest = 0;
    for (double x : v->reference_values[static_cast<std::size_t>(im)]) largest = std::max(largest, std::abs(x));
    for (std::size_t r = 0; r < v->trials.size(); ++r) {
      const double d = verify_disagreement(mine[static_cast<std::size_t>(v->trials[r])],
                                           v->reference_values[static_cast<std::size_t>(im)][r], 1e-3 * largest);
      CHECK(d == v->disagreement[static_cast<std::size_t>(im)][r]);
      worst = std::max(worst, d);
    }
    CHECK(v->max_disagreement("rms_pos_err") == worst);
  }  // the file's objects closed

  // The gate: a bound above the largest disagreement passes, one below fails.
  const auto text = [](double x) {
    std::ostringstream os;
    os.precision(17);
    os << x;
    return os.str();
  };
  const std::string above = "verify_error(rms_pos_err) < " + text(worst * 2 + 1e-12);
  const std::string below = "verify_error(rms_pos_err) < " + text(worst / 2);
  CHECK(check_requirements(path, {above}, {}).all_passed);
  if (worst > 0) CHECK_FALSE(check_requirements(path, {below}, {}).all_passed);

  // One changed reference value is damage, named by the integrity check.
  {
    storage::H5File rw = storage::H5File::open_rw(path);
    std::vector<double> ref = rw.read_array_double("/verify/reference/rms_pos_err").data;
    ref[0] += 1e-9;
    rw.remove("/verify/reference/rms_pos_err");
    rw.write_array<double>("/verify/reference/rms_pos_err", ref);
  }
  storage::H5File g = storage::H5File::open_ro(path);
  CHECK_THROWS_AS(verify_result_file(g), DamagedFile);
  std::filesystem::remove_all(dir);
}

TEST_CASE("verify_error on a file without a verification is refused, naming the file", "[campaign][verify]") {
  const std::string dir = temp_dir();
  const std::string path = dir + "/n.h5";
  RunOptions opt;
  opt.output = path;
  opt.progress = false;
  REQUIRE(run_campaign(test_campaign(3), opt).complete);
  try {
    (void)check_requirements(path, {"verify_error(rms_pos_err) < 0.01"}, {});
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find(path) != std::string::npos);
    CHECK(std::string(e.what()).find("--verify") != std::string::npos);
  }
  std::filesystem::remove_all(dir);
}
