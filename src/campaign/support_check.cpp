#include "campaign/support_check.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "config/scenario_access.h"

namespace uamc {

namespace {

using schema::Constraint;

std::string range_text(const Interval& iv) { return "[" + format_double(iv.lo) + ", " + format_double(iv.hi) + "]"; }

std::string unit_of(const schema::Field& f) { return f.unit.empty() ? "" : " (" + f.unit + ")"; }

/// The per-component constraint of a field (inertia kinds: principal moments > 0; tensor
/// entries have none of their own).
Constraint component_constraint(const schema::Field& f) {
  Constraint c = f.constraint;
  if (c.kind == Constraint::Kind::kPrincipalInertia) c.kind = Constraint::Kind::kPositive;
  if (c.kind == Constraint::Kind::kPhysicalInertia) c.kind = Constraint::Kind::kFinite;
  return c;
}

/// The range of values a dispersion can draw (support_check.h).
Interval drawable(const Distribution& d, double nominal) {
  const Interval iv = value_support(d, nominal);
  if (std::isfinite(iv.lo) && std::isfinite(iv.hi)) return iv;
  constexpr double kUMinDesign = 0x1p-54, kUMaxDesign = 1.0 - 0x1p-53;  // sampling.h
  const double a = sample(d, kUMinDesign, nominal), b = sample(d, kUMaxDesign, nominal);
  return {std::min(a, b), std::max(a, b)};
}

struct Scalar {
  const Dispersion* d;
  schema::Target t;
  Interval range;
};

std::string field_of(const std::string& path) { return path.substr(0, path.find('[')); }

}  // namespace

std::vector<InputProblem> check_dispersion_support(const Campaign& c) {
  std::vector<InputProblem> out;
  std::vector<Scalar> box;  // dispersed scalars with a finite range
  for (const auto& d : c.dispersions) {
    if (d.kind != DispersionKind::kScalar) continue;
    const auto t = schema::resolve(d.path, true, nullptr);
    if (!t) continue;  // reported by the parser
    const schema::Field& f = *t->field;
    const double nominal = schema::get(c.base, *t);
    const Interval iv = drawable(d.dist, nominal);
    const Constraint con = component_constraint(f);
    const std::string how = std::string(d.dist.relative ? "relative " : "") + std::string(to_string(d.dist.kind)) +
                            (d.dist.relative ? " of nominal " + format_double(nominal) : "");
    if (!con.admits(iv.lo) || !con.admits(iv.hi)) {
      out.push_back({d.where, d.key + " (" + d.path + ")", how,
                     "can draw values in " + range_text(iv) + ", but " + d.path + " must be " + con.describe() + unit_of(f) +
                         "; narrow or truncate the distribution"});
      continue;
    }
    box.push_back({&d, *t, iv});
  }
  if (!out.empty() || box.empty()) return out;

  // Corner checks: one group per dispersed field, one per rule that involves a dispersed value.
  struct Group {
    std::set<std::string> fields;
    const schema::Rule* rule = nullptr;
  };
  std::vector<Group> groups;
  std::set<std::string> dispersed_fields;
  for (const auto& s : box) dispersed_fields.insert(field_of(s.d->path));
  for (const auto& f : dispersed_fields) groups.push_back({{f}, nullptr});
  for (const auto& r : schema::rules()) {
    Group g{{r.paths.begin(), r.paths.end()}, &r};
    if (std::any_of(dispersed_fields.begin(), dispersed_fields.end(), [&](const std::string& f) { return g.fields.count(f) > 0; }))
      groups.push_back(std::move(g));
  }
  constexpr std::size_t kMaxFullCorners = 10;
  for (const Group& g : groups) {
    std::vector<const Scalar*> in;
    for (const auto& s : box)
      if (g.fields.count(field_of(s.d->path))) in.push_back(&s);
    const std::size_t n = in.size();
    std::vector<std::vector<bool>> corners;  // true = the high end
    if (n <= kMaxFullCorners) {
      for (std::size_t m = 0; m < (std::size_t{1} << n); ++m) {
        std::vector<bool> hi(n);
        for (std::size_t k = 0; k < n; ++k) hi[k] = (m >> k) & 1u;
        corners.push_back(hi);
      }
    } else {
      corners.push_back(std::vector<bool>(n, false));
      corners.push_back(std::vector<bool>(n, true));
      for (std::size_t k = 0; k < n; ++k)
        for (bool all : {false, true}) {
          std::vector<bool> hi(n, all);
          hi[k] = !all;
          corners.push_back(hi);
        }
    }
    for (const auto& hi : corners) {
      Scenario s = c.base;
      for (std::size_t k = 0; k < n; ++k) schema::set(s, in[k]->t, hi[k] ? in[k]->range.hi : in[k]->range.lo);
      const schema::Violation* bad = nullptr;
      const auto vs = schema::violations(s);
      for (const auto& v : vs)
        if (g.rule ? v.rule == g.rule : (v.field && g.fields.count(v.field->path))) bad = &v;
      if (!bad) continue;
      std::string corner;
      for (std::size_t k = 0; k < n; ++k)
        corner += (k ? ", " : "") + in[k]->d->path + " = " + format_double(hi[k] ? in[k]->range.hi : in[k]->range.lo);
      out.push_back({in.front()->d->where, in.front()->d->key + " (" + in.front()->d->path + ")", corner,
                     "the dispersions can draw this combination (a corner of their ranges), which the scenario rejects: " +
                         bad->expected + "; narrow the distributions"});
      break;
    }
  }
  return out;
}

}  // namespace uamc
