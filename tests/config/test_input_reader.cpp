// The one number parser and the one located YAML reader (config/number.h, yaml_reader.h):
// one text is one number or one refusal in every file and on the command line, and
// rejecting any input is bounded in time and memory.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <string>

#include "config/number.h"
#include "config/scenario_yaml.h"
#include "config/yaml_reader.h"
#include "config_test_util.h"

using namespace uamc;
using namespace uamc::test;
using Catch::Matchers::Contains;

namespace {

/// The problems of loading `text` as a YAML file (empty when it loads).
std::vector<InputProblem> load_problems(const std::string& text, const std::string& file = "in.yaml") {
  try {
    load_yaml_text(text, file);
  } catch (const InputError& e) {
    return e.problems();
  }
  return {};
}

}  // namespace

TEST_CASE("The number parser accepts exactly the YAML decimal forms", "[config][number]") {
  CHECK(config::parse_number("0.5") == 0.5);
  CHECK(config::parse_number("-2") == -2.0);
  CHECK(config::parse_number("+3.") == 3.0);
  CHECK(config::parse_number(".25") == 0.25);
  CHECK(config::parse_number("1e-3") == 1e-3);
  CHECK(config::parse_number("6.02E+23") == 6.02e23);
  CHECK(std::isinf(*config::parse_number("-.inf")));
  CHECK(std::isinf(*config::parse_number("1e999")));  // overflow reads as inf; callers refuse it
  CHECK(std::isnan(*config::parse_number(".nan")));
  for (const char* bad : {"", " 1", "1 ", "0x10", "1e", "e3", ".", "-", "1.2.3", "0.05.9", "inf", "nan", "-.nan",
                          "1_000", "1,5", "++1", "1e+", "١"})
    CHECK_FALSE(config::parse_number(bad).has_value());
  CHECK_FALSE(config::parse_finite("1e999").has_value());
  CHECK_FALSE(config::parse_finite(".inf").has_value());
}

TEST_CASE("Integers are parsed strictly, with a short range message", "[config][number]") {
  std::string why;
  CHECK(config::parse_integer("42", 0, 100, &why) == 42);
  CHECK(config::parse_integer("-7", -10, 10, &why) == -7);
  CHECK_FALSE(config::parse_integer("1e3", 0, 10000, &why).has_value());
  CHECK(why == "expected an integer");
  CHECK_FALSE(config::parse_integer("1x", 0, 10, &why).has_value());
  CHECK_FALSE(config::parse_integer("3.0", 0, 10, &why).has_value());
  CHECK_FALSE(config::parse_integer(std::string(300, '9'), 1, 1000000000, &why).has_value());
  CHECK(why == "expected an integer in [1, 1000000000]");
  CHECK_FALSE(config::parse_integer("11", 0, 10, &why).has_value());
  // Seeds: the full unsigned range, nothing outside it, no sign.
  CHECK(config::parse_unsigned("18446744073709551615") == 18446744073709551615ull);
  CHECK_FALSE(config::parse_unsigned("18446744073709551616", &why).has_value());
  CHECK(why == "expected an integer in [0, 18446744073709551615]");
  CHECK_FALSE(config::parse_unsigned("-1").has_value());
  CHECK_FALSE(config::parse_unsigned("+1").has_value());
}

TEST_CASE("A duplicate key is refused in any YAML file, with both places", "[config][reader]") {
  const auto ps = load_problems("trials: 10\nseed: 1\ntrials: 20\n", "c.yaml");
  REQUIRE(ps.size() == 1);
  CHECK(ps[0].format() == "c.yaml:3:1: error: key 'trials': duplicate key (first at line 1, column 1)");
  const auto nested = load_problems("dispersions:\n  - path: vehicle.mass\n    path: vehicle.inertia\n");
  REQUIRE(nested.size() == 1);
  CHECK(nested[0].key == "dispersions[0].path");
  CHECK(nested[0].where.line == 3);
}

TEST_CASE("Invalid UTF-8 and NUL characters are refused at their position", "[config][reader]") {
  auto one = [](const std::string& text) {
    const auto ps = load_problems(text);
    REQUIRE(ps.size() == 1);
    return ps.front();
  };
  const InputProblem latin1 = one("name: caf\xe9\n");
  CHECK(latin1.where.line == 1);
  CHECK(latin1.where.column == 10);
  CHECK_THAT(latin1.expected, Contains("UTF-8"));
  CHECK_THAT(one(std::string("name: a\0b\n", 10)).expected, Contains("NUL"));
  CHECK_THAT(one("name: \"a\\0b\"\n").expected, Contains("NUL"));        // an escaped NUL
  CHECK_THAT(one("name: \"\\ud800\"\n").expected, Contains("unicode"));  // a lone surrogate (yaml-cpp)
  CHECK_THAT(one("x: 1\nname: \xed\xa0\x80\n").expected, Contains("UTF-8"));
  CHECK(load_problems("name: caf\xc3\xa9 \xe2\x9c\x93\n").empty());     // valid UTF-8 is text
}

TEST_CASE("A YAML alias bomb is refused in bounded time and memory", "[config][reader]") {
  // 9 levels of 10 aliases: 10^9 nodes when expanded, about 1 kB of text.
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  // (Built by append: GCC 12 warns falsely on "a" + std::to_string(i), PR 105651.)
  for (int i = 1; i <= 9; ++i) {
    const std::string name = std::to_string(i), prev = std::to_string(i - 1);
    text.append("a").append(name).append(": &a").append(name).append(" [");
    for (int k = 0; k < 10; ++k) text.append(k ? ", *a" : "*a").append(prev);
    text.append("]\n");
  }
  text += "vehicle:\n  mass: *a9\n";
  const auto t0 = std::chrono::steady_clock::now();
  const std::string path = write_temp("bomb.yaml", text);
  try {
    load_scenario_file(path);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Contains("YAML nodes with aliases expanded"));
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(seconds < 2.0);
  // An alias to its own enclosing node (a cycle) is refused too.
  const auto ps = load_problems("a: &x [1, *x]\n");
  REQUIRE(ps.size() == 1);
  CHECK_THAT(ps[0].expected, Contains("cycle"));
  // Ordinary aliases stay accepted.
  CHECK(load_problems("k: &k 0.5\nm: *k\n").empty());
}

TEST_CASE("A directory is not an input file", "[config][reader]") {
  const std::string dir = std::filesystem::path(write_temp("x", "")).parent_path().string();
  try {
    read_input_file(dir);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Contains(dir + ": error: expected a file, got a directory"));
  }
}

TEST_CASE("The campaign and tuning reader reads numbers as the scenario reader does", "[config][reader]") {
  // A quoted "0.5" used to be a number in a campaign and text in a scenario.
  Reader rd{"c.yaml", {}};
  const YAML::Node n = load_yaml_text("a: \"0.5\"\nb: 0.5\nc: 0x10\nd: 1e3\ne: yes\nf: true\n", "c.yaml");
  CHECK_FALSE(rd.any_number(n["a"], "a").has_value());
  CHECK(rd.any_number(n["b"], "b") == 0.5);
  CHECK_FALSE(rd.any_number(n["c"], "c").has_value());
  CHECK_FALSE(rd.integer(n["d"], "d", 0).has_value());
  CHECK_FALSE(rd.boolean(n["e"], "e").has_value());  // as in scenario files: true or false
  CHECK(rd.boolean(n["f"], "f") == true);
  REQUIRE(rd.problems.size() == 4);
  CHECK(rd.problems[0].format() == "c.yaml:1:4: error: key 'a': value '0.5': expected a number, got a quoted string");
  const auto sp = problems_of("vehicle:\n  mass: \"0.5\"\n");
  REQUIRE(sp.size() == 1);
  CHECK_THAT(sp[0].expected, Contains("got a quoted string"));
}
