// Reading user YAML files with complete, located error reports (shared by the campaign
// and tuning parsers; scenario files have their own schema-driven reader in src/config).
#pragma once

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"

namespace uamc {

/// Collects problems while reading a YAML file (campaign, tuning), with 1-based
/// locations: file:line:col, key, value as written and what was expected.
struct Reader {
  std::string file;
  std::vector<InputProblem> problems;

  SourceLocation at(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    if (m.line < 0) return {file, 0, 0};
    return {file, m.line + 1, m.column + 1};
  }
  static std::string text(const YAML::Node& n) {
    if (!n || !n.IsDefined()) return "";
    if (n.IsScalar()) return n.Scalar();
    if (n.IsSequence()) return "<list>";
    if (n.IsMap()) return "<map>";
    return "";
  }
  void problem(const YAML::Node& n, const std::string& key, const std::string& expected) {
    problems.push_back({at(n), key, text(n), expected});
  }
  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& a : v) s += (s.empty() ? "" : ", ") + a;
    return s;
  }
  /// "unknown ...; did you mean 'x'?" or the list of accepted words.
  static std::string suggest(const std::string& what, const std::string& word, const std::vector<std::string>& allowed) {
    const std::string s = closest_match(word, allowed);
    if (!s.empty()) return what + "; did you mean '" + s + "'?";
    return what + "; expected one of " + join(allowed);
  }
  void check_keys(const YAML::Node& map, const std::string& prefix, const std::vector<std::string>& allowed) {
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
        problems.push_back({at(it->first), prefix.empty() ? k : prefix + "." + k, k, suggest("unknown key", k, allowed)});
    }
  }
  /// A number (YAML .inf / -.inf accepted; NaN refused). `unit_hint` is appended to the
  /// expectation, e.g. " (s)".
  std::optional<double> number(const YAML::Node& n, const std::string& key, const char* unit_hint = "") {
    if (n.IsScalar()) {
      std::string t = n.Scalar();
      for (auto& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (t == ".inf" || t == "inf" || t == "+.inf") return std::numeric_limits<double>::infinity();
      if (t == "-.inf" || t == "-inf") return -std::numeric_limits<double>::infinity();
      try {
        size_t used = 0;
        const double v = std::stod(n.Scalar(), &used);
        if (used == n.Scalar().size() && !std::isnan(v)) return v;
      } catch (const std::exception&) {
      }
    }
    problem(n, key, std::string("expected a number") + unit_hint);
    return std::nullopt;
  }
  /// A finite number satisfying `ok`, else a problem with `expected`.
  std::optional<double> number_where(const YAML::Node& n, const std::string& key, bool (*ok)(double), const std::string& expected) {
    auto v = number(n, key);
    if (!v) return std::nullopt;
    if (!std::isfinite(*v) || !ok(*v)) {
      problem(n, key, expected);
      return std::nullopt;
    }
    return v;
  }
  std::optional<std::int64_t> integer(const YAML::Node& n, const std::string& key, std::int64_t min) {
    if (n.IsScalar()) {
      try {
        size_t used = 0;
        const long long v = std::stoll(n.Scalar(), &used);
        if (used == n.Scalar().size() && v >= min) return v;
      } catch (const std::exception&) {
      }
    }
    problem(n, key, "expected an integer >= " + std::to_string(min));
    return std::nullopt;
  }
  std::optional<std::uint64_t> seed(const YAML::Node& n, const std::string& key) {
    if (n.IsScalar()) {
      try {
        size_t used = 0;
        const std::string& s = n.Scalar();
        if (!s.empty() && s[0] != '-') {
          const unsigned long long v = std::stoull(s, &used);
          if (used == s.size()) return v;
        }
      } catch (const std::exception&) {
      }
    }
    problem(n, key, "expected a non-negative integer seed");
    return std::nullopt;
  }
  std::optional<std::string> string(const YAML::Node& n, const std::string& key) {
    if (n.IsScalar()) return n.Scalar();
    problem(n, key, "expected a string");
    return std::nullopt;
  }
  std::optional<bool> boolean(const YAML::Node& n, const std::string& key) {
    if (n.IsScalar()) {
      const std::string& s = n.Scalar();
      if (s == "true" || s == "yes" || s == "on") return true;
      if (s == "false" || s == "no" || s == "off") return false;
    }
    problem(n, key, "expected true or false");
    return std::nullopt;
  }
};

}  // namespace uamc
