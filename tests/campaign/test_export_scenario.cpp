// `uamc replay --export-scenario`: a trial's resolved scenario, read back as a scenario file,
// runs the campaign's record of that trial bit for bit (outcome, failure time, every metric).
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>

#include "campaign/replay.h"
#include "campaign/runner.h"
#include "campaign_fixture.h"
#include "config/scenario_yaml.h"
#include "config/yaml_reader.h"
#include "sim/trial.h"
#include "storage/trial_table.h"

using namespace uamc;
using namespace uamc::testing;
namespace fs = std::filesystem;

TEST_CASE("an exported trial scenario replays the campaign's record bit for bit", "[replay][export]") {
  const std::string dir = temp_dir();
  const std::string out = dir + "/c.h5";
  RunOptions o;
  o.output = out;
  o.threads = 2;
  o.progress = false;
  run_campaign(test_campaign(4), o);
  storage::H5File f = storage::H5File::open_ro(out);
  const storage::TrialTable table = storage::TrialTable::open(f, "/trials");
  TrialRunner runner;
  for (const std::int64_t trial : {0, 3}) {
    const std::string text = trial_scenario_text(out, trial);
    CHECK(text.rfind("# The resolved scenario of trial " + std::to_string(trial), 0) == 0);
    const Scenario sc = parse_scenario(load_yaml_text(text, "exported.yaml"), "exported.yaml");
    const TrialResult r = runner.run(sc);
    const storage::TrialRow row = table.read_row(trial);
    INFO("trial " << trial);
    CHECK(row.outcome == static_cast<std::int32_t>(r.outcome.code));
    CHECK(std::memcmp(&row.failure_time, &r.outcome.time, sizeof(double)) == 0);
    REQUIRE(row.metrics.size() == r.metrics.values.size());
    CHECK(std::memcmp(row.metrics.data(), r.metrics.values.data(), row.metrics.size() * sizeof(double)) == 0);
    // The dispersed values are in the file: vehicle.mass differs from trial to trial.
    CHECK(sc.vehicle.mass == row.params[table.param_column("vehicle.mass")]);
  }
  CHECK_THROWS_AS(trial_scenario_text(out, 4), InputError);
  fs::remove_all(dir);
}
