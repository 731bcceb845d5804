// Helpers for the config tests: scenario text written to a temporary file and parsed as a
// user's file would be, and checks on the InputProblems that come back.
#pragma once

#include <catch2/catch.hpp>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include "config/scenario_yaml.h"

namespace uamc::test {

/// Writes `text` to a fresh file in a per-process temporary directory; returns its path.
inline std::string write_temp(const std::string& name, const std::string& text) {
  static std::atomic<int> counter{0};
  const auto dir = std::filesystem::temp_directory_path() /
                   ("uamc_test_config_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / (std::to_string(counter++) + "_" + name);
  std::ofstream(path) << text;
  return path.string();
}

/// Parses `text` as the file `name`; returns the InputError's problems (empty when valid).
inline std::vector<InputProblem> problems_of(const std::string& text,
                                             const std::string& name = "bad.yaml") {
  const std::string path = write_temp(name, text);
  try {
    load_scenario_file(path);
  } catch (const InputError& e) {
    for (const auto& p : e.problems()) REQUIRE(p.where.file == path);
    return e.problems();
  }
  return {};
}

/// The one problem reported for `key`; fails the test if there is none or several.
inline InputProblem problem_for(const std::vector<InputProblem>& ps, const std::string& key) {
  std::vector<InputProblem> hits;
  for (const auto& p : ps)
    if (p.key == key) hits.push_back(p);
  std::string all;
  for (const auto& p : ps) all += p.format() + "\n";
  INFO("problems reported:\n" << all);
  REQUIRE(hits.size() == 1);
  return hits.front();
}

/// Checks that `text` is rejected with exactly one problem, at `key`, line and column
/// (1-based), whose message contains `needle`; the formatted message names file:line:col.
inline InputProblem expect_single_problem(const std::string& text, const std::string& key,
                                          int line, int column, const std::string& needle) {
  const auto ps = problems_of(text);
  std::string all;
  for (const auto& p : ps) all += p.format() + "\n";
  INFO("problems reported:\n" << all);
  REQUIRE(ps.size() == 1);
  const InputProblem& p = ps.front();
  CHECK(p.key == key);
  CHECK(p.where.line == line);
  CHECK(p.where.column == column);
  const std::string msg = p.format();
  CHECK_THAT(msg, Catch::Matchers::Contains(p.where.file + ":" + std::to_string(line) + ":" +
                                            std::to_string(column) + ": error:"));
  CHECK_THAT(msg, Catch::Matchers::Contains("key '" + key + "'"));
  CHECK_THAT(msg, Catch::Matchers::Contains(needle));
  return p;
}

}  // namespace uamc::test
