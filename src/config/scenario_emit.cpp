// Emit, compare and document scenarios, driven by schema::fields(): the resolved YAML text
// (emit_scenario, which parse_scenario reads back bit for bit), the fields that differ, and
// the key reference of docs/SCENARIO.md (schema_markdown). Reading: scenario_yaml.cpp.
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "common/overloaded.h"
#include "config/scenario_yaml.h"
#include "config/schema.h"

namespace uamc {

using schema::Constraint;
using schema::EnumRef;
using schema::Field;
using schema::FieldRef;
using schema::FieldType;

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  size_t start = 0;
  for (;;) {
    const size_t p = s.find(sep, start);
    out.push_back(s.substr(start, p == std::string::npos ? p : p - start));
    if (p == std::string::npos) return out;
    start = p + 1;
  }
}

std::string quote_yaml(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          static constexpr char kHex[] = "0123456789abcdef";
          out += "\\x";
          out += kHex[c >> 4];
          out += kHex[c & 15];
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

template <class V>
std::string vec_text(const V& v) {
  std::string s = "[";
  for (int i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_double(v(i));
  return s + "]";
}

std::string mat_text(const Mat3& m) {
  std::string s = "[";
  for (int i = 0; i < 3; ++i) s += (i ? ", " : "") + vec_text(Vec3(m.row(i).transpose()));
  return s + "]";
}

std::string resolved_text(const Field& f, const Scenario& s) {
  return std::visit(Overloaded{
                        [](double* p) { return format_double(*p); },
                        [](bool* p) { return std::string(*p ? "true" : "false"); },
                        [](std::string* p) { return quote_yaml(*p); },
                        [&](EnumRef e) {
                          const int i = e.get(e.object);
                          return i >= 0 && i < static_cast<int>(f.enum_names.size())
                                     ? f.enum_names[i]
                                     : std::to_string(i);
                        },
                        [](Vec2* p) { return vec_text(*p); },
                        [](Vec3* p) { return vec_text(*p); },
                        [](Vec6* p) { return vec_text(*p); },
                        [](Mat3* p) { return mat_text(*p); },
                        [](WaypointTable* p) {
                          std::string t = "[";
                          for (const auto& row : p->rows()) {
                            t += t.size() > 1 ? ", [" : "[";
                            for (std::size_t k = 0; k < row.size(); ++k) t += (k ? ", " : "") + format_double(row[k]);
                            t += "]";
                          }
                          return t + "]";
                        },
                    },
                    schema::cref(f, s));
}

bool same_value(const Field& f, const Scenario& a, const Scenario& b) {
  const FieldRef ra = schema::cref(f, a), rb = schema::cref(f, b);
  if (f.numeric()) {
    for (int i = 0; i < f.components(); ++i)
      if (std::bit_cast<std::uint64_t>(schema::component(ra, i)) !=
          std::bit_cast<std::uint64_t>(schema::component(rb, i)))
        return false;
    return true;
  }
  if (f.type == FieldType::kBool) return *std::get<bool*>(ra) == *std::get<bool*>(rb);
  if (f.type == FieldType::kString) return *std::get<std::string*>(ra) == *std::get<std::string*>(rb);
  if (f.type == FieldType::kWaypoints) {
    const auto &x = std::get<WaypointTable*>(ra)->rows(), &y = std::get<WaypointTable*>(rb)->rows();
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (x[i].size() != y[i].size()) return false;
      for (std::size_t k = 0; k < x[i].size(); ++k)
        if (std::bit_cast<std::uint64_t>(x[i][k]) != std::bit_cast<std::uint64_t>(y[i][k])) return false;
    }
    return true;
  }
  const EnumRef ea = std::get<EnumRef>(ra), eb = std::get<EnumRef>(rb);
  return ea.get(ea.object) == eb.get(eb.object);
}

std::string md_escape(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else out += c;
  }
  return out;
}

}  // namespace

std::string format_double(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  // Both forms are the shortest that round-trip exactly; prefer the fixed one unless it is
  // more than two characters longer (0.0005, not 5.0e-04; but 4.17e-06).
  char buf[400];
  auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::scientific);
  std::string sci(buf, r.ptr);
  const size_t e = sci.find('e');
  if (sci.find('.') == std::string::npos) sci.insert(e, ".0");
  r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed);
  std::string fixed(buf, r.ptr);
  return fixed.size() <= sci.size() + 2 ? fixed : sci;
}

std::string field_text(const schema::Field& f, const Scenario& s) { return resolved_text(f, s); }

std::string emit_scenario(const Scenario& s) {
  std::ostringstream os;
  os << "# uamc scenario, fully resolved: every parameter after defaults.\n"
        "# Units SI; frames W (world NED), B (body FRD); keys: docs/SCENARIO.md.\n";
  std::vector<std::string> open;
  for (const Field& f : schema::fields()) {
    const auto comps = split(f.path, '.');
    size_t k = 0;
    while (k < open.size() && k + 1 < comps.size() && open[k] == comps[k]) ++k;
    open.resize(k);
    for (; k + 1 < comps.size(); ++k) {
      os << std::string(2 * k, ' ') << comps[k] << ":\n";
      open.push_back(comps[k]);
    }
    os << std::string(2 * k, ' ') << comps.back() << ": " << resolved_text(f, s) << "  # "
       << (f.unit.empty() ? "" : f.unit + "; ") << f.doc << "\n";
  }
  return os.str();
}

std::vector<std::string> differing_fields(const Scenario& a, const Scenario& b) {
  std::vector<std::string> out;
  for (const Field& f : schema::fields())
    if (!same_value(f, a, b)) out.push_back(f.path);
  return out;
}

std::string schema_markdown() {
  const Scenario defaults;
  std::ostringstream os;
  os << "## Key reference\n\n"
        "Generated from the schema table in `src/config/schema.cpp` (the `reference.*` rows from the kinds "
        "registered in `src/reference/kinds.h`) by `schema_markdown()`; "
        "do not edit by hand. Regenerate with `uamc_scenario_doc --update docs/SCENARIO.md`.\n"
        "Every key is optional; the default is the value of `src/model/scenario.h`.\n";
  std::string current;
  for (const Field& f : schema::fields()) {
    const std::string top = f.path.substr(0, f.path.find('.'));
    const std::string section = top == f.path ? "" : top;
    if (section != current || &f == &schema::fields().front()) {
      current = section;
      os << "\n### " << (section.empty() ? "Top level" : "`" + section + "`") << "\n\n"
         << "| Key | Type | Default | Unit | Constraint | Description |\n"
         << "|---|---|---|---|---|---|\n";
    }
    std::string constraint = f.constraint.describe();
    if (f.type == FieldType::kEnum) {
      std::vector<std::string> names;
      for (const auto& n : f.enum_names) names.push_back("`" + n + "`");
      constraint = "one of " + join(names, ", ");
    } else if (f.type == FieldType::kVec2 || f.type == FieldType::kVec3 ||
               f.type == FieldType::kVec6) {
      if (!constraint.empty() && f.constraint.kind != Constraint::Kind::kPrincipalInertia)
        constraint = "each " + constraint;
    }
    os << "| `" << f.path << "` | " << schema::type_name(f) << " | `"
       << md_escape(resolved_text(f, defaults)) << "` | " << md_escape(f.unit) << " | "
       << md_escape(constraint) << " | " << md_escape(f.doc) << " |\n";
  }
  os << "\n### Cross-field rules\n\n";
  for (const schema::Rule& r : schema::rules()) os << "- " << r.doc << "\n";
  os << "\n### Numeric paths\n\n"
     << numeric_paths().size()
     << " numeric paths can be set by `set_numeric` and dispersed: every number, every vector "
        "component `path[i]` and the upper triangle `path[i][j]` (i <= j) of each 3x3 matrix ("
     << join(matrix_paths(), ", ") << ").\n";
  return os.str();
}

}  // namespace uamc
