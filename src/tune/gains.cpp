#include "tune/gains.h"

#include <algorithm>
#include <cmath>
#include <variant>


#include "config/scenario_access.h"

namespace uamc::tune {

double* GainField::at(Scenario& s) const {
  const schema::FieldRef r = field->ref(s);
  if (auto* p = std::get_if<double*>(&r)) return *p;
  if (auto* p = std::get_if<Vec2*>(&r)) return (*p)->data();
  if (auto* p = std::get_if<Vec3*>(&r)) return (*p)->data();
  if (auto* p = std::get_if<Vec6*>(&r)) return (*p)->data();
  return nullptr;  // gain_fields() holds no other type
}

double GainField::value(const Scenario& s, int component) const { return schema::component(schema::cref(*field, s), component); }

const std::vector<GainField>& gain_fields() {
  static const std::vector<GainField> fields = [] {
    std::vector<GainField> out;
    for (const schema::Field& f : schema::fields()) {
      if (f.path.rfind("controller.", 0) != 0 && f.path.rfind("joints.", 0) != 0) continue;
      const bool vec = f.type == schema::FieldType::kVec2 || f.type == schema::FieldType::kVec3 || f.type == schema::FieldType::kVec6;
      if (f.type != schema::FieldType::kDouble && !vec) continue;
      out.push_back({f.path, f.components(), &f});
    }
    return out;
  }();
  return fields;
}

std::vector<std::string> gain_paths() {
  std::vector<std::string> out;
  for (const auto& f : gain_fields()) {
    out.push_back(f.path);
    if (f.size > 1)
      for (int i = 0; i < f.size; ++i) out.push_back(std::string(f.path) + "[" + std::to_string(i) + "]");
  }
  return out;
}

std::vector<GainTarget> resolve_gain_path(const std::string& path) {
  std::vector<GainTarget> out;
  for (const auto& f : gain_fields()) {
    const std::string base = f.path;
    if (path == base) {
      if (f.size == 1) out.push_back({&f, 0, base});
      else
        for (int i = 0; i < f.size; ++i) out.push_back({&f, i, base + "[" + std::to_string(i) + "]"});
      return out;
    }
    if (f.size > 1)
      for (int i = 0; i < f.size; ++i)
        if (path == base + "[" + std::to_string(i) + "]") return {{&f, i, path}};
  }
  return out;
}

double FreeGain::to_physical(double x) const {
  if (x == x0) return start;  // bitwise: the start candidate is exactly the start gains
  x = std::clamp(x, 0.0, 1.0);
  if (log) return std::exp(std::log(lo) + x * (std::log(hi) - std::log(lo)));
  return lo + x * (hi - lo);
}

double FreeGain::to_unit(double v) const {
  const double u = log ? (std::log(v) - std::log(lo)) / (std::log(hi) - std::log(lo)) : (v - lo) / (hi - lo);
  return std::clamp(u, 0.0, 1.0);
}

void apply_gains(const std::vector<FreeGain>& free, const std::vector<double>& gains, Scenario& s) {
  for (std::size_t j = 0; j < free.size(); ++j)
    for (const auto& t : free[j].targets) t.field->at(s)[t.component] = gains[j];
}

void require_valid_gains(const std::vector<FreeGain>& free, const std::vector<double>& gains, const Scenario& base,
                         const schema::Origins& base_origins, const std::string& tuning_file) {
  Scenario s = base;
  apply_gains(free, gains, s);
  if (schema::violations(s).empty()) return;
  schema::Origins o = base_origins;
  for (std::size_t j = 0; j < free.size(); ++j)
    for (const auto& t : free[j].targets)
      o.record(t.path, {SourceLocation{tuning_file + " (candidate gains of free gain " + free[j].name + ")"}, format_double(gains[j])});
  throw InputError(schema::validate(s, o));
}

double read_target(const GainTarget& t, const Scenario& s) { return t.field->value(s, t.component); }

}  // namespace uamc::tune
