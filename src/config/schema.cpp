// The scenario schema (config/schema.h): the index over the table of schema_table.cpp, the
// per-value constraints and the typed lookups.
#include "config/schema.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "config/scenario_access.h"
#include "config/schema_table.h"

namespace uamc::schema {

namespace {
struct Index {
  std::map<std::string, const Field*, std::less<>> by_path;
  std::map<std::string, std::vector<std::string>, std::less<>> children;  // section -> names
};

const Index& index() {
  static const Index idx = [] {
    Index i;
    i.children[""];
    for (const Field& f : fields()) {
      i.by_path[f.path] = &f;
      std::string parent;
      size_t start = 0;
      for (;;) {
        const size_t dot = f.path.find('.', start);
        const std::string name = f.path.substr(start, dot == std::string::npos ? dot : dot - start);
        auto& siblings = i.children[parent];
        if (std::find(siblings.begin(), siblings.end(), name) == siblings.end())
          siblings.push_back(name);
        if (dot == std::string::npos) break;
        parent = f.path.substr(0, dot);
        i.children[parent];
        start = dot + 1;
      }
    }
    return i;
  }();
  return idx;
}

}  // namespace

bool Constraint::admits(double x) const {
  switch (kind) {
    case Kind::kFinite:
    case Kind::kPhysicalInertia:
      return true;
    case Kind::kPositive:
    case Kind::kPrincipalInertia:
      return x > 0;
    case Kind::kNonNegative:
      return x >= 0;
    case Kind::kRange:
      return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  return false;
}

std::string Constraint::describe() const {
  switch (kind) {
    case Kind::kFinite:
      return "";
    case Kind::kPositive:
      return "> 0";
    case Kind::kNonNegative:
      return ">= 0";
    case Kind::kRange:
      if (!label.empty()) return "in " + label;
      return std::string("in ") + (lo_open ? "(" : "[") + format_double(lo) + ", " +
             format_double(hi) + (hi_open ? ")" : "]");
    case Kind::kPhysicalInertia:
      return "symmetric positive definite, principal moments satisfying the triangle inequality";
    case Kind::kPrincipalInertia:
      return "each > 0, satisfying the triangle inequality";
  }
  return "";
}

int Field::components() const {
  switch (type) {
    case FieldType::kDouble: return 1;
    case FieldType::kVec2: return 2;
    case FieldType::kVec3: return 3;
    case FieldType::kVec6: return 6;
    case FieldType::kMat3: return 9;
    default: return 0;
  }
}

const std::vector<Field>& fields() {
  static const std::vector<Field> table = detail::build_table();
  return table;
}

const Field* find_field(std::string_view path) {
  const auto& m = index().by_path;
  const auto it = m.find(path);
  return it == m.end() ? nullptr : it->second;
}

bool is_section(std::string_view path) {
  const auto& c = index().children;
  return c.find(path) != c.end() && find_field(path) == nullptr;
}

const std::vector<std::string>& section_children(std::string_view section) {
  static const std::vector<std::string> none;
  const auto& c = index().children;
  const auto it = c.find(section);
  return it == c.end() ? none : it->second;
}

std::string type_name(const Field& f) {
  switch (f.type) {
    case FieldType::kDouble: return "number";
    case FieldType::kBool: return "bool";
    case FieldType::kString: return "string";
    case FieldType::kEnum: return "enum";
    case FieldType::kVec2: return "vec2";
    case FieldType::kVec3: return "vec3";
    case FieldType::kVec6: return "vec6";
    case FieldType::kMat3: return "mat3";
    case FieldType::kWaypoints: return "waypoint table";
  }
  return "?";
}

FieldRef cref(const Field& f, const Scenario& s) {
  // The accessor takes a non-const Scenario only so that one table serves parse and emit;
  // callers of cref() only read through the returned reference, which is well-defined.
  return f.ref(const_cast<Scenario&>(s));
}

double component(const FieldRef& r, int i) {
  return std::visit(
      [i](const auto& x) -> double {
        using X = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<X, double*>) return *x;
        else if constexpr (std::is_same_v<X, Vec2*> || std::is_same_v<X, Vec3*> ||
                           std::is_same_v<X, Vec6*>)
          return (*x)(i);
        else if constexpr (std::is_same_v<X, Mat3*>) return (*x)(i / 3, i % 3);
        else return 0.0;
      },
      r);
}

}  // namespace uamc::schema
