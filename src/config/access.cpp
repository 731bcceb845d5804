// Typed access to a Scenario through the schema: path resolution, set/get of numeric
// targets, origins, and the validation of every per-value constraint and cross-field rule.
#include <algorithm>
#include <charconv>
#include <cmath>

#include "common/math.h"
#include "config/scenario_access.h"
#include "config/schema.h"

namespace uamc::schema {

namespace {

std::string index_text(int i) {
  std::string s = "[";
  s += std::to_string(i);
  s += ']';
  return s;
}

std::string unit_in_parens(const Field& f) { return f.unit.empty() ? "" : " (" + f.unit + ")"; }

std::vector<std::string> all_field_paths() {
  std::vector<std::string> v;
  for (const Field& f : fields()) v.push_back(f.path);
  return v;
}

/// The key of component k of a numeric field: "path", "path[i]" or "path[i][j]".
std::string component_key(const Field& f, int k) {
  if (f.type == FieldType::kDouble) return f.path;
  if (f.type == FieldType::kMat3) return f.path + index_text(k / 3) + index_text(k % 3);
  return f.path + index_text(k);
}

/// The field path of a key (the part before the first '[').
std::string_view field_of(std::string_view key) { return key.substr(0, key.find('[')); }

double* component_ptr(const FieldRef& r, int k) {
  return std::visit(
      [k](const auto& x) -> double* {
        using X = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<X, double*>) return x;
        else if constexpr (std::is_same_v<X, Vec2*> || std::is_same_v<X, Vec3*> || std::is_same_v<X, Vec6*>)
          return &(*x)(k);
        else if constexpr (std::is_same_v<X, Mat3*>) return &(*x)(k / 3, k % 3);
        else return nullptr;
      },
      r);
}

void check_field(const Field& f, const Scenario& s, std::vector<Violation>& out) {
  if (!f.numeric()) return;
  const FieldRef r = cref(f, s);
  bool components_ok = true;
  const bool matrix = f.type == FieldType::kMat3;
  for (int k = 0; k < f.components(); ++k) {
    const double x = component(r, k);
    const std::string key = component_key(f, k);
    if (!std::isfinite(x)) {
      out.push_back({key, &f, nullptr, "", "expected a finite number" + unit_in_parens(f)});
      components_ok = false;
    } else if (!matrix && !f.constraint.admits(x)) {
      out.push_back({key, &f, nullptr, "", "expected a number " + f.constraint.describe() + unit_in_parens(f)});
      components_ok = false;
    }
  }
  if (!components_ok) return;
  std::string why;
  if (f.constraint.kind == Constraint::Kind::kPrincipalInertia) {
    const Vec3 v = *std::get<Vec3*>(r);
    if (!is_physical_inertia(Mat3(v.asDiagonal()), &why))
      out.push_back({f.path, &f, nullptr, "",
                     "expected principal moments of inertia" + unit_in_parens(f) + ", " + f.constraint.describe() + "; diag(" +
                         format_double(v(0)) + ", " + format_double(v(1)) + ", " + format_double(v(2)) + ") " + why});
  } else if (f.constraint.kind == Constraint::Kind::kPhysicalInertia) {
    if (!is_physical_inertia(*std::get<Mat3*>(r), &why))
      out.push_back({f.path, &f, nullptr, "",
                     "expected a physical inertia tensor" + unit_in_parens(f) + ": " + f.constraint.describe() + "; this one " + why});
  }
}

}  // namespace

bool Target::numeric_scalar() const {
  return field && (field->type == FieldType::kDouble ? component <= 0 : field->numeric() && component >= 0);
}

std::optional<Target> resolve(std::string_view path_view, bool numeric_only, std::string* error) {
  const std::string path(path_view);
  auto fail = [&](std::string msg) -> std::optional<Target> {
    if (error) *error = std::move(msg);
    return std::nullopt;
  };
  const std::size_t br = path.find('[');
  const std::string base = path.substr(0, br);
  std::vector<int> idx;
  if (br != std::string::npos) {
    std::size_t p = br;
    while (p < path.size()) {
      const std::size_t close = path.find(']', p);
      if (path[p] != '[' || close == std::string::npos || close == p + 1 || close - p > 4)
        return fail("malformed index in '" + path + "': write path[i] or path[i][j], 0-based");
      int x = 0;
      const auto [ptr, ec] = std::from_chars(path.data() + p + 1, path.data() + close, x);
      if (ec != std::errc() || ptr != path.data() + close || x < 0)
        return fail("malformed index in '" + path + "': write path[i] or path[i][j], 0-based");
      idx.push_back(x);
      p = close + 1;
    }
  }
  const Field* f = find_field(base);
  if (!f) {
    std::vector<std::string> candidates = numeric_paths();
    const auto fp = all_field_paths();
    candidates.insert(candidates.end(), fp.begin(), fp.end());
    std::string msg = "unknown parameter '" + path + "'";
    if (is_section(base)) return fail(msg + ": '" + base + "' is a section; its keys are " + join(section_children(base), ", "));
    std::string near = closest_match(path, candidates);
    if (near.empty()) near = closest_match(base, fp);
    if (!near.empty()) msg += "; did you mean '" + near + "'?";
    return fail(msg);
  }
  Target t;
  t.field = f;
  t.path = path;
  if (!f->numeric()) {
    if (!idx.empty()) return fail("'" + base + "' is a " + type_name(*f) + ": write it without an index");
    if (numeric_only) {
      std::string kind = type_name(*f);
      if (f->type == FieldType::kEnum) kind += " (" + join(f->enum_names, ", ") + ")";
      const char* article = f->type == FieldType::kEnum ? "an " : "a ";
      return fail("'" + base + "' is " + article + kind + ", not a number: it cannot be set numerically");
    }
    return t;
  }
  const int n = f->components();
  if (f->type == FieldType::kDouble) {
    if (!idx.empty()) return fail("'" + base + "' is a single number: write it without an index");
    t.component = 0;
    return t;
  }
  if (idx.empty()) {
    if (!numeric_only) return t;
    if (f->type == FieldType::kMat3)
      return fail("'" + base + "' is a 3x3 matrix: address an entry as " + base +
                  "[i][j] with i, j in 0..2, or disperse it whole with distribution: inertia");
    return fail("'" + base + "' is a list of " + std::to_string(n) + " numbers: address a component as " + base +
                "[i] with i in 0.." + std::to_string(n - 1));
  }
  if (f->type == FieldType::kMat3) {
    if (idx.size() != 2)
      return fail("'" + base + "' is a 3x3 matrix: address an entry as " + base + "[i][j] with i, j in 0..2");
    if (idx[0] > 2 || idx[1] > 2) return fail("index out of range in '" + path + "': rows and columns are 0..2");
    t.i = idx[0];
    t.j = idx[1];
    t.component = 3 * idx[0] + idx[1];
    return t;
  }
  if (idx.size() != 1)
    return fail("'" + base + "' is a list of " + std::to_string(n) + " numbers: address a component as " + base +
                "[i] with i in 0.." + std::to_string(n - 1));
  if (idx[0] >= n)
    return fail("index out of range in '" + path + "': '" + base + "' has components 0.." + std::to_string(n - 1));
  t.component = idx[0];
  return t;
}

void set(Scenario& s, const Target& t, double value) {
  const FieldRef r = t.field->ref(s);
  if (t.field->type == FieldType::kMat3) {
    Mat3& m = *std::get<Mat3*>(r);
    m(t.i, t.j) = value;
    m(t.j, t.i) = value;
    return;
  }
  if (double* p = component_ptr(r, std::max(t.component, 0))) *p = value;
}

double get(const Scenario& s, const Target& t) { return component(cref(*t.field, s), std::max(t.component, 0)); }

void Origins::record(const std::string& key, Origin origin) {
  if (key.find('[') == std::string::npos) {
    // A whole field: older component origins no longer describe its value.
    const std::string prefix_key = key + "[";
    for (auto it = by_key.lower_bound(prefix_key); it != by_key.end() && it->first.compare(0, prefix_key.size(), prefix_key) == 0;)
      it = by_key.erase(it);
  }
  by_key[key] = std::move(origin);
}

const Origin* Origins::find(std::string_view key) const {
  if (auto it = by_key.find(key); it != by_key.end()) return &it->second;
  if (auto it = by_key.find(field_of(key)); it != by_key.end()) return &it->second;
  return nullptr;
}

std::vector<Violation> violations(const Scenario& s, const std::set<std::string>& unread) {
  std::vector<Violation> out;
  std::set<std::string> failed = unread;
  for (const Field& f : fields()) {
    if (unread.count(f.path)) continue;
    const std::size_t before = out.size();
    check_field(f, s, out);
    if (out.size() > before) failed.insert(f.path);
  }
  for (const Rule& r : rules()) {
    if (std::any_of(r.paths.begin(), r.paths.end(), [&](const std::string& p) { return failed.count(p) > 0; })) continue;
    if (const auto v = r.check(s)) out.push_back({"", nullptr, &r, v->at, v->expected});
  }
  return out;
}

std::vector<InputProblem> validate(const Scenario& s, const Origins& origins, const std::set<std::string>& unread) {
  std::vector<InputProblem> out;
  for (const Violation& v : violations(s, unread)) {
    std::string key = v.key;
    if (v.rule) {  // reported at the preferred key if it was written, else at the first written one
      const auto written = [&](const std::string& k) { return origins.by_key.count(k) > 0; };
      if (!v.at.empty() && written(v.at)) key = v.at;
      for (const auto& p : v.rule->paths)
        if (key.empty() && written(p)) key = p;
      if (key.empty()) key = v.at.empty() ? v.rule->paths.front() : v.at;
    }
    const Origin* o = origins.find(key);
    std::string value;
    if (o && (origins.by_key.count(key) || key.find('[') == std::string::npos)) value = o->written;
    else if (const Field* f = find_field(field_of(key))) {
      std::string error;
      const auto t = resolve(key, false, &error);
      value = t && t->component >= 0 && f->numeric() ? format_double(get(s, *t)) : field_text(*f, s);
    }
    constexpr std::size_t kMaxValue = 100;
    if (value.size() > kMaxValue) value = value.substr(0, kMaxValue - 3) + "...";
    out.push_back(InputProblem{o ? o->where : origins.fallback, origins.prefix + key, value, v.expected});
  }
  return out;
}

void require_valid(const Scenario& s, const Origins& origins) {
  auto problems = validate(s, origins);
  if (!problems.empty()) throw InputError(std::move(problems));
}

}  // namespace uamc::schema

namespace uamc {

using schema::Field;
using schema::FieldType;

std::vector<std::string> numeric_paths() {
  std::vector<std::string> out;
  for (const Field& f : schema::fields()) {
    switch (f.type) {
      case FieldType::kDouble:
        out.push_back(f.path);
        break;
      case FieldType::kVec2:
      case FieldType::kVec3:
      case FieldType::kVec6:
        for (int i = 0; i < f.components(); ++i) out.push_back(f.path + "[" + std::to_string(i) + "]");
        break;
      case FieldType::kMat3:
        for (int i = 0; i < 3; ++i)
          for (int j = i; j < 3; ++j)
            out.push_back(f.path + "[" + std::to_string(i) + "][" + std::to_string(j) + "]");
        break;
      default:
        break;
    }
  }
  return out;
}

std::vector<std::string> matrix_paths() {
  std::vector<std::string> out;
  for (const Field& f : schema::fields())
    if (f.type == FieldType::kMat3) out.push_back(f.path);
  return out;
}

std::optional<std::string> check_path(const std::string& path) {
  std::string error;
  if (schema::resolve(path, true, &error)) return std::nullopt;
  return error;
}

std::optional<double> get_numeric(const Scenario& s, const std::string& path) {
  const auto t = schema::resolve(path, true, nullptr);
  if (!t) return std::nullopt;
  return schema::get(s, *t);
}

std::optional<std::string> unit_of_path(const std::string& path) {
  const auto t = schema::resolve(path, false, nullptr);
  if (!t) return std::nullopt;
  return t->field->unit.empty() ? std::string("1") : t->field->unit;
}

std::optional<Mat3> get_matrix(const Scenario& s, const std::string& path) {
  const Field* f = schema::find_field(path);
  if (!f || f->type != FieldType::kMat3) return std::nullopt;
  return *std::get<Mat3*>(schema::cref(*f, s));
}

bool set_numeric(Scenario& s, const std::string& path, double value) {
  const auto t = schema::resolve(path, true, nullptr);
  if (!t) return false;
  schema::set(s, *t, value);
  return true;
}

}  // namespace uamc
