// The scenario schema: one table of field descriptors, from which the YAML parser, the
// emitter, the validation, the reference documentation (docs/SCENARIO.md) and the list of
// dispersible numeric paths are all derived. Nothing about a key is written twice: to add
// a parameter, add a member to model/scenario.h and one row to the table in schema.cpp.
//
// A field is addressed by its dotted path (snake_case, mirroring the structs of
// model/scenario.h: `vehicle.arm.link2.length`, `controller.gamma`). Frame suffixes of the
// C++ members are lower-cased in keys (`force_W` -> `force_w`, `p_W` -> `p_w`).
//
// Cross-field rules (thrust_min < thrust_max, controller dt a multiple of physics dt, ...)
// live in a second, smaller table next to it, so that they are documented from the same
// place they are checked.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "model/scenario.h"

namespace uamc::schema {

/// The value types of the schema. The order is the order of the FieldRef alternatives.
enum class FieldType { kDouble, kBool, kString, kEnum, kVec2, kVec3, kVec6, kMat3 };

/// Type-erased reference to an enum member (enums are stored as their index in
/// Field::enum_names, which must list the names in the enum's declaration order).
struct EnumRef {
  void* object;
  int (*get)(const void* object);
  void (*set)(void* object, int value);
};

/// A reference to the Scenario member a field describes.
using FieldRef = std::variant<double*, bool*, std::string*, EnumRef, Vec2*, Vec3*, Vec6*, Mat3*>;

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
  FieldRef (*ref)(Scenario&);          // the member this field describes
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

}  // namespace uamc::schema
