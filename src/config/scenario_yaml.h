// Scenario files: YAML <-> Scenario, validation, documentation and dispersion support.
//
// Everything here is derived from the one schema table in config/schema.h; the key
// reference generated from it is docs/SCENARIO.md (`schema_markdown()`).
//
// Paths. A field is addressed by its dotted key path, `vehicle.mass`,
// `vehicle.arm.link2.length`. A component of a vector field is addressed with a 0-based
// index, `disturbance.force_w[0]`, `controller.gamma[5]`; an entry of a 3x3 matrix field
// with row and column, `vehicle.inertia[0][1]` (0-based). Matrix fields are symmetric
// inertia tensors: setting `[i][j]` also sets `[j][i]`, and numeric_paths() lists only
// the upper triangle (i <= j). Bool, enum and string fields are not numeric paths.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/error.h"
#include "config/scenario_access.h"
#include "config/schema.h"
#include "config/yaml_reader.h"
#include "model/scenario.h"

namespace uamc {

/// Builds a Scenario from a YAML map (absent keys keep the defaults of model/scenario.h,
/// i.e. the paper's values) and validates it completely (schema::validate): unknown or
/// duplicate keys, types, vector sizes, per-value constraints, inertia tensors and the
/// cross-field rules. All problems are collected and thrown together as one InputError; each
/// names `file`, the 1-based line and column, the key, the value as written and what was
/// expected. `key_prefix` is prepended to key paths in messages (for a scenario embedded in
/// another file, e.g. "base_scenario"). A null or empty document gives the default scenario.
/// `origins` (if given) receives where each value was written.
Scenario parse_scenario(const YAML::Node& root, const std::string& file,
                        const std::string& key_prefix = "", schema::Origins* origins = nullptr);

/// load_yaml_file + parse_scenario.
Scenario load_scenario_file(const std::string& path, schema::Origins* origins = nullptr);

/// The reading half of parse_scenario, without validation: the values that could be read,
/// their origins, the problems of form (types, shapes, unknown keys) and the fields whose
/// value could not be read. Campaigns read a base scenario this way, apply their `set:` and
/// validate once.
struct ScenarioReading {
  Scenario scenario;
  schema::Origins origins;
  std::vector<InputProblem> problems;
  std::set<std::string> unread;
};
ScenarioReading read_scenario(const YAML::Node& root, const std::string& file, const std::string& key_prefix = "");

/// Validates a reading (schema::validate, skipping its unread fields) and returns its
/// scenario; throws one InputError with the reading's problems and the violations, in file
/// order. `origins` (if given) receives the reading's origins.
Scenario validated(ScenarioReading reading, schema::Origins* origins = nullptr);

/// load_scenario_file with `--set PATH=VALUE` arguments applied (set_argument) before the
/// one validation: a problem names the file:line:col or the argument its value came from.
Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& set_arguments,
                            schema::Origins* origins = nullptr);

/// set(Scenario&, path, value): sets the value at `path` (any field, or one numeric component
/// path[i] / path[i][j]) from a YAML value read exactly as the scenario file's value for that
/// key: numbers, whole vectors and matrices, booleans, enum names, strings. Returns the
/// problems of form (unknown path, wrong type or shape), located at the value's node in
/// `origin.file` when origin.line > 0, else at `origin` itself (a command-line argument).
/// The value's origin is recorded in `origins`; its constraints are checked later by
/// schema::validate, which then names that origin.
std::vector<InputProblem> set_value(Scenario& s, const std::string& path, const YAML::Node& value,
                                    const SourceLocation& origin, schema::Origins& origins);

/// set_value from a command-line `--set PATH=VALUE` argument (VALUE is YAML: 12,
/// true, nominal, [0.001, 0, 0, 0, 0, 0]); problems name the argument.
std::vector<InputProblem> set_argument(Scenario& s, const std::string& argument, schema::Origins& origins);

/// The complete resolved scenario (every field, in schema order, each with a comment
/// giving unit and meaning) as YAML text. Doubles are written in their shortest form that
/// round-trips exactly: parse_scenario(YAML::Load(emit_scenario(s)), "") == s, bit for bit,
/// for every valid s.
std::string emit_scenario(const Scenario& s);

// ---------------------------------------------------------------------------------------
// Documentation

/// The generated key reference (one table per section: key, type, default, unit,
/// constraint, description; then the cross-field rules). docs/SCENARIO.md embeds it
/// between the markers below; tests/config checks it is up to date.
std::string schema_markdown();

inline constexpr const char* kSchemaBeginMarker = "<!-- BEGIN GENERATED: schema_markdown() -->";
inline constexpr const char* kSchemaEndMarker = "<!-- END GENERATED: schema_markdown() -->";

}  // namespace uamc
