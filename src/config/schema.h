// The scenario schema: one table of field descriptors, from which the YAML parser, the
// emitter, the validation, the reference documentation (docs/SCENARIO.md) and the list of
// dispersible numeric paths are all derived. Nothing about a key is written twice: to add
// a parameter, add a member to model/scenario.h and one row to the table in schema.cpp (a
// reference parameter: a member and its r.add row in its section, reference/kinds/*.h).
//
// A field is addressed by its dotted path (snake_case, mirroring the structs of
// model/scenario.h: `vehicle.arm.link2.length`, `controller.gamma`). Frame suffixes of the
// C++ members are lower-cased in keys (`force_W` -> `force_w`, `p_W` -> `p_w`).
//
// Cross-field rules (thrust_min < thrust_max, controller dt a multiple of physics dt, ...)
// live in a second, smaller table next to it, so that they are documented from the same
// place they are checked.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "common/error.h"
#include "model/scenario.h"

namespace uamc::schema {

/// The value types of the schema. The order is the order of the FieldRef alternatives.
enum class FieldType { kDouble, kBool, kString, kEnum, kVec2, kVec3, kVec6, kMat3, kWaypoints };

/// Type-erased reference to an enum member (enums are stored as their index in
/// Field::enum_names, which must list the names in the enum's declaration order).
struct EnumRef {
  void* object;
  int (*get)(const void* object);
  void (*set)(void* object, int value);
};

/// A reference to the Scenario member a field describes.
using FieldRef = std::variant<double*, bool*, std::string*, EnumRef, Vec2*, Vec3*, Vec6*, Mat3*, WaypointTable*>;

/// Per-value constraint. Every number must also be finite; that is implied.
struct Constraint {
  enum class Kind {
    kFinite,            // any finite value
    kPositive,          // > 0
    kNonNegative,       // >= 0
    kRange,             // within [lo, hi], each end open or closed
    kPhysicalInertia,   // mat3: symmetric positive definite, triangle inequality
    kPrincipalInertia,  // vec3 of principal moments: each > 0, triangle inequality
  };
  Kind kind = Kind::kFinite;
  double lo = 0.0, hi = 0.0;
  bool lo_open = false, hi_open = false;
  std::string label;  // replaces the bounds in describe() (e.g. "(0, π]")

  /// The component-wise part of the constraint (inertia kinds check the whole value after).
  bool admits(double x) const;
  /// Human-readable form: "> 0", ">= 0", "in (0, 1]", "" for kFinite.
  std::string describe() const;
};

struct Field {
  std::string path;                    // dotted key path, e.g. "vehicle.arm.link1.mass"
  FieldType type;                      // derived from `ref`
  std::function<FieldRef(Scenario&)> ref;  // the member this field describes
  Constraint constraint;
  std::string unit;                    // SI unit as written in docs ("kg", "N m", "" = none)
  std::string doc;                     // one line, with the paper source of the default
  std::vector<std::string> enum_names; // kEnum only, in declaration order

  /// Number of scalar components: 1 (double), 2, 3, 6 (vectors), 9 (mat3), 0 otherwise.
  int components() const;
  bool numeric() const { return components() > 0; }
};

/// The table, in emission order (sections are contiguous).
const std::vector<Field>& fields();

/// The field with this exact dotted path, or nullptr.
const Field* find_field(std::string_view path);

/// True when `path` is a section (a map of fields), e.g. "vehicle.arm"; "" is the root.
bool is_section(std::string_view path);

/// Immediate child names (fields and subsections) of a section, in table order.
const std::vector<std::string>& section_children(std::string_view section);

/// Short type name for messages and documentation ("number", "vec3", "3x3 matrix", ...).
std::string type_name(const Field& f);

/// Read-only access to a field of a const Scenario (the FieldRef is only read from).
FieldRef cref(const Field& f, const Scenario& s);

/// Value of component `i` of a numeric field (row-major for mat3).
double component(const FieldRef& r, int i);

// ---------------------------------------------------------------------------------------
// Cross-field rules

struct RuleViolation {
  std::string expected;  // what would have been accepted, with the other values quoted
  std::string at;        // preferred key to report at ("" = first of the rule's paths present)
};

struct Rule {
  std::string doc;                 // for docs/SCENARIO.md
  std::vector<std::string> paths;  // fields involved; skipped if any of them failed to parse
  std::optional<RuleViolation> (*check)(const Scenario&);
};

const std::vector<Rule>& rules();

// ---------------------------------------------------------------------------------------
// Typed access: the one way a Scenario is changed and checked, whether its values come from
// a scenario file, a campaign's `set:`, `--set`, a dispersion or the tuner's gains
// (implemented in access.cpp; reading a value from YAML text is scenario_yaml.h's set_value).

/// A place in a scenario: a whole field (component -1) or one numeric component of it
/// (vectors: `path[i]`; matrices: `path[i][j]`, which also sets `[j][i]`).
struct Target {
  const Field* field = nullptr;
  int component = -1;  // flattened (row-major for mat3); -1 = the whole field
  int i = 0, j = 0;    // mat3 entry
  std::string path;    // as resolved, e.g. "controller.gamma[2]"
  bool numeric_scalar() const;  // a double field or one component
};

/// Resolves a path to a Target; with `numeric_only` only numeric scalars (a double field or
/// one component) are accepted. On failure returns nullopt and puts in `error` a message
/// with a "did you mean ...?" suggestion.
std::optional<Target> resolve(std::string_view path, bool numeric_only, std::string* error);

/// Sets / reads a numeric scalar target (numeric_scalar() must hold).
void set(Scenario& s, const Target& t, double value);
double get(const Scenario& s, const Target& t);

/// Where a value came from: a file position, or a command-line argument such as
/// "--set controller.k4=0" (line 0), and the value as written there.
struct Origin {
  SourceLocation where;
  std::string written;
};

/// The origins of a scenario's values, by key: a field path ("vehicle.mass") or a component
/// path ("controller.gamma[1]", "vehicle.inertia[0][1]"). Values without an origin are
/// defaults and are reported at `fallback` (the scenario file, no line).
struct Origins {
  SourceLocation fallback;
  std::string prefix;  // prepended to keys in messages (a scenario embedded in another file)
  std::map<std::string, Origin, std::less<>> by_key;
  /// Records the origin of a field (forgetting older origins of its components) or of one
  /// component key.
  void record(const std::string& key, Origin origin);
  /// The origin of `key`, else of the field it belongs to; nullptr when neither has one.
  const Origin* find(std::string_view key) const;
};

/// One broken constraint.
struct Violation {
  std::string key;           // field or component path ("" for a rule: see `rule`)
  const Field* field = nullptr;
  const Rule* rule = nullptr;
  std::string at;            // rules: the preferred key (RuleViolation::at)
  std::string expected;
};

/// Every per-value constraint (finite, Constraint, inertia) and every cross-field rule that
/// `s` breaks, in schema order. Fields in `unread` (their value could not be read; already
/// reported) are not checked, nor the rules that use them.
std::vector<Violation> violations(const Scenario& s, const std::set<std::string>& unread = {});

/// violations() as located problems: each at the origin of its value (file:line:col, or the
/// command-line argument), with the value as written; empty when `s` is valid.
std::vector<InputProblem> validate(const Scenario& s, const Origins& origins = {},
                                   const std::set<std::string>& unread = {});

/// validate(), thrown as one InputError when anything is wrong.
void require_valid(const Scenario& s, const Origins& origins = {});

}  // namespace uamc::schema
