// reference.waypoints.points from a CSV file or inline rows: read relative to the file that
// names it, every bad input located at the CSV's file:line:col with the cell and what was
// expected, and stored as data (a resolved scenario replays without the CSV).
#include <catch2/catch.hpp>

#include <filesystem>

#include "config/scenario_yaml.h"
#include "config_test_util.h"

using namespace uamc;
using namespace uamc::test;
using Catch::Matchers::Contains;

namespace {

std::string scenario_naming(const std::string& csv_name) {
  return "reference:\n  kind: waypoints\n  yaw:\n    mode: from_file\n  waypoints:\n    points: " + csv_name + "\n";
}

// Writes the CSV and a scenario naming it by its bare name (so the path resolves relative to
// the scenario's directory); returns the single problem of loading it.
InputProblem single_csv_problem(const std::string& csv_text) {
  const std::string csv = write_temp("wp.csv", csv_text);
  const std::string name = std::filesystem::path(csv).filename().string();
  const std::string scenario = write_temp("wp.yaml", scenario_naming(name));
  try {
    load_scenario_file(scenario);
  } catch (const InputError& e) {
    REQUIRE(e.problems().size() == 1);
    const InputProblem& p = e.problems().front();
    CHECK(p.key == "reference.waypoints.points");
    return p;
  }
  FAIL("no error");
  return {};
}

}  // namespace

TEST_CASE("waypoints are read from a CSV file relative to the scenario file, with a header and comments", "[config][waypoints]") {
  const std::string csv = write_temp("ok.csv", "# a square\nt, x, y, z, yaw\n0, 0, 0, -1, 0\n\n2.5, 1, 0, -1, 0.5\r\n4,1,1,-1,1\n");
  const std::string scenario = write_temp("ok.yaml", scenario_naming(std::filesystem::path(csv).filename().string()));
  const Scenario s = load_scenario_file(scenario);
  const auto& rows = s.reference.get<WaypointsParams>().points.rows();
  REQUIRE(rows.size() == 3);
  CHECK(rows[1] == std::vector<double>{2.5, 1, 0, -1, 0.5});
  CHECK(s.reference.get<WaypointsParams>().points.has_yaw());
}

TEST_CASE("a resolved waypoint scenario carries the rows and replays without the CSV file", "[config][waypoints]") {
  const std::string csv = write_temp("gone.csv", "0,0,0,-1,0\n1.5,0.3333333333333333,0,-1,0.1\n3,1,1,-1.25,0.2\n");
  const std::string scenario = write_temp("gone.yaml", scenario_naming(std::filesystem::path(csv).filename().string()));
  const Scenario s = load_scenario_file(scenario);
  const std::string resolved = emit_scenario(s);
  std::filesystem::remove(csv);
  const Scenario back = parse_scenario(YAML::Load(resolved), "resolved.yaml");
  CHECK(differing_fields(s, back).empty());
  CHECK_THAT(resolved, Contains("[1.5, 0.3333333333333333, 0, -1, 0.1]"));
}

TEST_CASE("inline waypoint rows are read like the CSV, and their problems are located in the scenario", "[config][waypoints]") {
  const auto ok = problems_of("reference:\n  kind: waypoints\n  waypoints:\n    points: [[0, 0, 0, -1], [2, 1, 0, -1]]\n");
  CHECK(ok.empty());
  const auto bad = problems_of("reference:\n  kind: waypoints\n  waypoints:\n    points:\n      - [0, 0, 0, -1]\n      - [0, 1, 0, -1]\n");
  REQUIRE(bad.size() == 1);
  CHECK(bad[0].key == "reference.waypoints.points[1]");
  CHECK(bad[0].where.line == 6);
  CHECK_THAT(bad[0].expected, Contains("expected t > 0 s"));
}

TEST_CASE("a missing CSV file is an error at the scenario's value, naming the resolved path", "[config][waypoints][bad]") {
  const std::string scenario = write_temp("missing.yaml", scenario_naming("no_such.csv"));
  try {
    load_scenario_file(scenario);
    FAIL("no error");
  } catch (const InputError& e) {
    REQUIRE(e.problems().size() == 1);
    const InputProblem& p = e.problems().front();
    CHECK(p.where.file == scenario);
    CHECK(p.where.line == 6);
    CHECK(p.where.column == 13);
    CHECK(p.value == "no_such.csv");
    CHECK_THAT(p.expected, Contains("expected a readable CSV file"));
    CHECK_THAT(p.expected, Contains((std::filesystem::path(scenario).parent_path() / "no_such.csv").string()));
  }
}

TEST_CASE("bad CSV cells and rows are errors at the CSV's file:line:col with the value and what was expected", "[config][waypoints][bad]") {
  SECTION("a non-numeric cell") {
    const InputProblem p = single_csv_problem("0,0,0,-1\n1, abc ,0,-1\n");
    CHECK(p.where.line == 2);
    CHECK(p.where.column == 4);
    CHECK(p.value == "abc");
    CHECK_THAT(p.expected, Contains("expected a number (m) in column x"));
    CHECK_THAT(p.where.file, Contains("wp.csv"));
  }
  SECTION("non-increasing t") {
    const InputProblem p = single_csv_problem("t,x,y,z\n0,0,0,-1\n2,1,0,-1\n2,2,0,-1\n");
    CHECK(p.where.line == 4);
    CHECK(p.where.column == 1);
    CHECK(p.value == "2");
    CHECK_THAT(p.expected, Contains("expected t > 2 s"));
  }
  SECTION("fewer than 2 rows") {
    const InputProblem p = single_csv_problem("t,x,y,z,yaw\n0,0,0,-1,0\n");
    CHECK(p.where.line == 2);
    CHECK_THAT(p.expected, Contains("expected at least 2 waypoints"));
  }
  SECTION("NaN") {
    const InputProblem p = single_csv_problem("0,0,0,-1\n1,0,.nan,-1\n");
    CHECK(p.where.line == 2);
    CHECK(p.where.column == 5);
    CHECK_THAT(p.expected, Contains("expected a finite number in column y"));
  }
  SECTION("a row of another width") {
    const InputProblem p = single_csv_problem("0,0,0,-1\n1,0,0\n");
    CHECK(p.where.line == 2);
    CHECK_THAT(p.expected, Contains("expected 4 values like the first row"));
  }
  SECTION("a wrong header") {
    const InputProblem p = single_csv_problem("time,x,y,z\n0,0,0,-1\n1,0,0,-1\n");
    CHECK(p.where.line == 1);
    CHECK_THAT(p.expected, Contains("expected the header t,x,y,z or t,x,y,z,yaw"));
  }
}

TEST_CASE("kind waypoints needs points, and yaw from_file needs a yaw column", "[config][waypoints][bad]") {
  const auto none = problems_of("reference:\n  kind: waypoints\n");
  REQUIRE(none.size() == 1);
  CHECK(none[0].key == "reference.kind");  // reported where the kind was written: points were not
  CHECK(none[0].where.line == 2);
  CHECK_THAT(none[0].expected, Contains("expected reference.waypoints.points"));
  const auto no_yaw = problems_of("reference:\n  kind: waypoints\n  yaw: {mode: from_file}\n  waypoints:\n    points: [[0, 0, 0, -1], [2, 1, 0, -1]]\n");
  REQUIRE(no_yaw.size() == 1);
  CHECK(no_yaw[0].key == "reference.yaw.mode");
  CHECK_THAT(no_yaw[0].expected, Contains("expected a yaw column"));
  const auto helix = problems_of("reference:\n  kind: helix\n  yaw: {mode: from_file}\n");
  REQUIRE(helix.size() == 1);
  CHECK(helix[0].key == "reference.yaw.mode");
}
