// The campaign model (campaign.h): a campaign's controllers and groups, its column names,
// and the trial factory that builds a trial's scenario from the design. Reading a campaign
// file: campaign_reader.cpp; its resolved text: campaign_resolved.cpp.
#include "campaign/campaign.h"

#include <span>
#include <sstream>

#include "config/scenario_access.h"
#include "config/schema.h"
#include "control/controller.h"

namespace uamc {

std::string design_name(CampaignDesign d) {
  switch (d) {
    case CampaignDesign::kRandom: return "random";
    case CampaignDesign::kLatinHypercube: return "latin_hypercube";
    case CampaignDesign::kSobol: return "sobol";
    case CampaignDesign::kSaltelli: return "saltelli";
  }
  return "";
}

namespace {

std::string upper_entry(const std::string& path, int i, int j) {
  return path + "[" + std::to_string(i) + "][" + std::to_string(j) + "]";
}

}  // namespace

std::int64_t Campaign::controller_index(const std::string& name) const {
  for (std::size_t k = 0; k < controllers.size(); ++k)
    if (controllers[k].name == name) return static_cast<std::int64_t>(k);
  return -1;
}

std::string Campaign::trials_group(std::int64_t k) const {
  return controllers.empty() ? "/trials" : "/controllers/" + controllers[static_cast<std::size_t>(k)].name + "/trials";
}

std::string Campaign::timeseries_group(std::int64_t k) const {
  return controllers.empty() ? "/timeseries" : "/controllers/" + controllers[static_cast<std::size_t>(k)].name + "/timeseries";
}

std::vector<std::string> unread_dispersions(const Campaign& c) {
  std::vector<std::string> out;
  for (const Dispersion& d : c.dispersions)
    if (d.path == "controller.kind") return out;  // each trial's law is drawn: nothing to say
  const schema::Field* kind = schema::find_field("controller.kind");
  const auto check = [&](const Scenario& s, const std::string& who) {
    for (const Dispersion& d : c.dispersions) {
      if (law_reads(s.controller.kind, d.path)) continue;
      // A stream, not a chain of std::string +: g++ 12 reports a false -Wrestrict on those.
      std::ostringstream w;
      w << (d.where.file.empty() ? "<input>" : d.where.file);
      if (d.where.line > 0) w << ':' << d.where.line << ':' << d.where.column;
      w << ": warning: " << d.key << " varies " << d.path << ", which " << who << " (controller.kind "
        << kind->enum_names[static_cast<std::size_t>(s.controller.kind)] << ") does not read: its trials vary it for nothing";
      out.push_back(w.str());
    }
  };
  if (c.controllers.empty()) check(c.base, "the campaign's controller");
  for (const ControllerEntry& e : c.controllers) check(e.base, "controller " + e.name);
  return out;
}

Campaign select_controller(const Campaign& c, std::int64_t k) {
  Campaign s = c;
  if (c.controllers.empty()) return s;
  const ControllerEntry& e = c.controllers[static_cast<std::size_t>(k)];
  s.base = e.base;
  s.base_origins = e.origins;
  s.controllers.clear();
  return s;
}

std::vector<std::string> Campaign::param_names() const {
  std::vector<std::string> out;
  for (const auto& d : dispersions) {
    if (d.kind == DispersionKind::kScalar) out.push_back(d.path);
    else
      for (int i = 0; i < 3; ++i)
        for (int j = i; j < 3; ++j) out.push_back(upper_entry(d.path, i, j));
  }
  return out;
}

std::vector<std::string> Campaign::design_dim_names() const {
  std::vector<std::string> out;
  for (const auto& d : dispersions) {
    if (d.kind == DispersionKind::kScalar) out.push_back(d.path);
    else {
      for (int i = 0; i < 3; ++i) out.push_back(d.path + ".moment_scale[" + std::to_string(i) + "]");
      for (int i = 0; i < 3; ++i) out.push_back(d.path + ".rotation[" + std::to_string(i) + "]");
    }
  }
  return out;
}

TrialFactory::TrialFactory(const Campaign& c) : c_(c) {
  if (c.design == CampaignDesign::kSaltelli) {
    saltelli_.emplace(SaltelliSpec{DesignKind::kSobol, c.seed, static_cast<std::uint64_t>(c.n_base), c.n_dims, {}});
  } else {
    const DesignKind k = c.design == CampaignDesign::kRandom           ? DesignKind::kRandom
                         : c.design == CampaignDesign::kLatinHypercube ? DesignKind::kLatinHypercube
                                                                       : DesignKind::kSobol;
    design_.emplace(DesignSpec{k, c.seed, static_cast<std::uint64_t>(c.n_trials), c.n_dims});
  }
}

std::vector<double> TrialFactory::design_row(std::int64_t index) const {
  std::vector<double> u(c_.n_dims);
  if (c_.n_dims == 0) return u;
  if (saltelli_) saltelli_->row(static_cast<std::uint64_t>(index), u);
  else design_->row(static_cast<std::uint64_t>(index), u);
  return u;
}

Scenario TrialFactory::make(std::int64_t index, std::vector<double>* params, std::int64_t controller) const {
  Scenario s = make_from_design(design_row(index), params, controller);
  s.noise_key = {c_.seed, static_cast<std::uint64_t>(index)};  // the trial's noise streams, the same for every controller
  return s;
}

Scenario TrialFactory::make_from_design(const std::vector<double>& u, std::vector<double>* params, std::int64_t controller) const {
  // Nominal values come from the campaign's base: a controller overrides no dispersed path,
  // so the drawn values are the same for every controller.
  const bool paired = !c_.controllers.empty();
  const ControllerEntry* e = paired ? &c_.controllers[static_cast<std::size_t>(controller)] : nullptr;
  Scenario s = e ? e->base : c_.base;
  if (params) params->clear();
  for (const auto& d : c_.dispersions) {
    if (d.kind == DispersionKind::kScalar) {
      const double nominal = *get_numeric(c_.base, d.path);
      const double v = sample(d.dist, u[d.first_dim], nominal);
      set_numeric(s, d.path, v);
      if (params) params->push_back(v);
    } else {
      const Mat3 J0 = *get_matrix(c_.base, d.path);
      const InertiaDraw draw = disperse_inertia(J0, d.inertia, std::span<const double, kInertiaDims>(u.data() + d.first_dim, kInertiaDims));
      for (int i = 0; i < 3; ++i)
        for (int j = i; j < 3; ++j) set_numeric(s, upper_entry(d.path, i, j), draw.J(i, j));
      if (params)
        for (int i = 0; i < 3; ++i)
          for (int j = i; j < 3; ++j) params->push_back(draw.J(i, j));
    }
  }
  if (!schema::violations(s).empty()) {
    // Blame each drawn value on its dispersion entry in the campaign file.
    schema::Origins o = e ? e->origins : c_.base_origins;
    for (const auto& d : c_.dispersions)
      o.record(d.path, {d.where, d.kind == DispersionKind::kScalar ? format_double(*get_numeric(s, d.path)) : field_text(*schema::find_field(d.path), s)});
    throw InputError(schema::validate(s, o));
  }
  return s;
}

}  // namespace uamc
