// `uamc replay --export-scenario`: a trial's resolved scenario, read back as a scenario file,
// runs the campaign's record of that trial bit for bit (outcome, failure time, every metric).
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>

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

TEST_CASE("trials over a waypoint CSV replay and export bit for bit after the CSV is gone",
          "[replay][export][waypoints]") {
  // The CSV is named by the base scenario, or by the campaign's `set:` (which replay must not
  // apply again from disk: the stored resolved base already holds the rows).
  const bool named_in_set = GENERATE(false, true);
  INFO((named_in_set ? "named in the campaign's set:" : "named in the scenario"));
  const std::string dir = temp_dir();
  const std::string csv = dir + "/path.csv";
  std::ofstream(csv) << "t,x,y,z,yaw\n0,-2,2,-1,0\n1,-1.5,2,-1.2,0.3\n2,-1,1.5,-1.2,0.5\n";
  const std::string scenario_file = dir + "/wp.yaml";
  const std::string reference = "reference: {kind: waypoints, yaw: {mode: from_file}, waypoints: {points: path.csv}}\n";
  const std::string set =
      "set:\n  reference.kind: waypoints\n  reference.yaw.mode: from_file\n  reference.waypoints.points: path.csv\n";
  const std::string scenario = std::string(kScenario) + (named_in_set ? "" : reference);
  const Campaign c = load_campaign_from_text(campaign_text(2) + (named_in_set ? set : ""), dir + "/test.yaml", scenario,
                                             scenario_file);
  REQUIRE(c.base.reference.get<WaypointsParams>().points.rows().size() == 3);
  const std::string out = dir + "/c.h5";
  RunOptions o;
  o.output = out;
  o.threads = 1;
  o.progress = false;
  run_campaign(c, o);
  // The CSV changes, then disappears: the stored campaign no longer depends on it.
  std::ofstream(csv) << "t,x,y,z,yaw\n0,0,0,-1,0\n1,5,5,-1,0\n";
  const ReplayResult changed = replay_trial(out, 1, dir + "/r1.h5", false);
  CHECK(changed.recorded);
  CHECK(changed.identical);
  fs::remove(csv);
  const ReplayResult gone = replay_trial(out, 0, dir + "/r0.h5", false);
  CHECK(gone.identical);
  const Scenario exported = parse_scenario(load_yaml_text(trial_scenario_text(out, 0), "exported.yaml"), "exported.yaml");
  CHECK(exported.reference.get<WaypointsParams>().points == c.base.reference.get<WaypointsParams>().points);
  fs::remove_all(dir);
}
