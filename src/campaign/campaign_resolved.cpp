// The resolved campaign text (campaign.h: emit_campaign_resolved): every default spelled
// out, stored in result files and compared, as part of the record fingerprint, on resume
// and merge.
#include "campaign/campaign.h"

#include <yaml-cpp/yaml.h>

#include "config/scenario_yaml.h"

namespace uamc {

std::string emit_campaign_resolved(const Campaign& c) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << c.name;
  e << YAML::Key << "scenario" << YAML::Value << c.scenario_file;
  e << YAML::Key << "trials" << YAML::Value << c.n_trials;
  if (c.design == CampaignDesign::kSaltelli) e << YAML::Key << "saltelli_n_base" << YAML::Value << c.n_base;
  e << YAML::Key << "seed" << YAML::Value << c.seed;
  e << YAML::Key << "design" << YAML::Value << design_name(c.design);
  e << YAML::Key << "dispersions" << YAML::Value << YAML::BeginSeq;
  auto dist = [&](const Distribution& d) {
    e << YAML::Key << "distribution" << YAML::Value << std::string(to_string(d.kind));
    e << YAML::Key << "relative" << YAML::Value << d.relative;
    switch (d.kind) {
      case DistributionKind::kConstant: e << YAML::Key << "value" << YAML::Value << format_double(d.value); break;
      case DistributionKind::kUniform:
      case DistributionKind::kLogUniform:
        e << YAML::Key << "lo" << YAML::Value << format_double(d.lo) << YAML::Key << "hi" << YAML::Value << format_double(d.hi);
        break;
      case DistributionKind::kNormal:
        e << YAML::Key << "mean" << YAML::Value << format_double(d.mean) << YAML::Key << "sd" << YAML::Value << format_double(d.sd);
        break;
      case DistributionKind::kTruncatedNormal:
        e << YAML::Key << "mean" << YAML::Value << format_double(d.mean) << YAML::Key << "sd" << YAML::Value << format_double(d.sd);
        e << YAML::Key << "lo" << YAML::Value << format_double(d.lo) << YAML::Key << "hi" << YAML::Value << format_double(d.hi);
        break;
      case DistributionKind::kChoice:
        e << YAML::Key << "values" << YAML::Value << YAML::Flow << YAML::BeginSeq;
        for (double v : d.values) e << format_double(v);
        e << YAML::EndSeq;
        if (!d.weights.empty()) {
          e << YAML::Key << "weights" << YAML::Value << YAML::Flow << YAML::BeginSeq;
          for (double v : d.weights) e << format_double(v);
          e << YAML::EndSeq;
        }
        break;
    }
  };
  for (const auto& d : c.dispersions) {
    e << YAML::BeginMap << YAML::Key << "path" << YAML::Value << d.path;
    if (d.kind == DispersionKind::kScalar) {
      e << YAML::Key << "nominal" << YAML::Value << format_double(*get_numeric(c.base, d.path));
      dist(d.dist);
    } else {
      e << YAML::Key << "distribution" << YAML::Value << "inertia";
      e << YAML::Key << "scale" << YAML::Value << YAML::BeginMap;
      dist(d.inertia.scale);
      e << YAML::EndMap;
      e << YAML::Key << "max_angle_deg" << YAML::Value << format_double(d.inertia.max_angle * 180.0 / kPi);
    }
    e << YAML::Key << "design_dims" << YAML::Value << YAML::Flow << YAML::BeginSeq << d.first_dim << d.n_dims() << YAML::EndSeq;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "timeseries" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "every_nth" << YAML::Value << c.timeseries.every_nth;
  e << YAML::Key << "worst_k" << YAML::Value << c.timeseries.worst_k;
  e << YAML::Key << "worst_metric" << YAML::Value << c.timeseries.worst_metric;
  e << YAML::Key << "period" << YAML::Value << format_double(c.timeseries.period);
  e << YAML::Key << "signals" << YAML::Value << YAML::Flow << c.timeseries.signals;
  e << YAML::EndMap;
  if (!c.controllers.empty()) {  // absent for a single-controller campaign (its files are unchanged)
    e << YAML::Key << "controllers" << YAML::Value << YAML::BeginSeq;
    for (const auto& k : c.controllers) {
      e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << k.name;
      e << YAML::Key << "set" << YAML::Value << YAML::BeginMap;
      for (const auto& [path, value] : k.set) e << YAML::Key << path << YAML::Value << value;
      e << YAML::EndMap << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace uamc
