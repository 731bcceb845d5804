// The one located reader of user YAML files (scenario, campaign and tuning files).
//
// load_yaml_text() is the only way text becomes a YAML tree in uamc. Before building the
// tree it walks the event stream once and refuses, with file:line:col:
//   - bytes that are not UTF-8, and NUL characters (raw or escaped): result files declare
//     their strings UTF-8;
//   - a key written twice in one map (the key path and the first occurrence are named);
//   - more than one document;
//   - a tree of more than kMaxYamlNodes nodes once aliases are expanded (a "billion laughs"
//     alias bomb is refused in time and memory linear in the text), and an alias to its own
//     enclosing node (a cycle);
//   - a file larger than kMaxInputBytes, a directory, an unreadable file.
// Every number read from a tree goes through config/number.h; a quoted scalar ("0.5") is
// text, never a number, in every file.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"

namespace uamc {

inline constexpr std::uint64_t kMaxYamlNodes = 100000;            // after alias expansion
inline constexpr std::uint64_t kMaxInputBytes = 16u * 1024 * 1024;  // per input file

/// The text of an input file: refuses a directory, a missing or unreadable file and one
/// larger than kMaxInputBytes (InputError naming the file).
std::string read_input_file(const std::string& path);

/// Parses one YAML document with the checks above (InputError with every problem found).
/// An empty text gives a null node.
YAML::Node load_yaml_text(const std::string& text, const std::string& file);

/// read_input_file + load_yaml_text.
YAML::Node load_yaml_file(const std::string& path);

/// Position of a node as a 1-based location in `file` (line 0 when the node has none).
SourceLocation node_location(const std::string& file, const YAML::Node& n);

/// True for a scalar written in quotes ('...' or "..."): text, never a number or a bool.
inline bool is_quoted(const YAML::Node& n) { return n.IsScalar() && n.Tag() == "!"; }

/// Collects problems while reading a YAML file (campaign, tuning), with 1-based
/// locations: file:line:col, key, value as written and what was expected.
struct Reader {
  std::string file;
  std::vector<InputProblem> problems;

  SourceLocation at(const YAML::Node& n) const { return node_location(file, n); }
  static std::string text(const YAML::Node& n);
  void problem(const YAML::Node& n, const std::string& key, const std::string& expected);
  /// "unknown ...; did you mean 'x'?" or the list of accepted words.
  static std::string suggest(const std::string& what, const std::string& word, const std::vector<std::string>& allowed);
  void check_keys(const YAML::Node& map, const std::string& prefix, const std::vector<std::string>& allowed);
  /// A number (YAML .inf / -.inf accepted; NaN and quoted text refused). `unit_hint` is
  /// appended to the expectation, e.g. " (s)".
  std::optional<double> number(const YAML::Node& n, const std::string& key, const char* unit_hint = "");
  /// A finite number satisfying `ok`, else a problem with `expected`.
  std::optional<double> number_where(const YAML::Node& n, const std::string& key, bool (*ok)(double), const std::string& expected);
  /// An integer in [min, max].
  std::optional<std::int64_t> integer(const YAML::Node& n, const std::string& key, std::int64_t min,
                                      std::int64_t max = INT64_MAX);
  std::optional<std::uint64_t> seed(const YAML::Node& n, const std::string& key);
  std::optional<std::string> string(const YAML::Node& n, const std::string& key);
  /// true / false (also True, TRUE, False, FALSE), as in scenario files.
  std::optional<bool> boolean(const YAML::Node& n, const std::string& key);
};

}  // namespace uamc
