// The key table of campaign files (campaign.h: campaign_keys()): what the reader accepts
// (campaign_reader.cpp) and the key reference of docs/CAMPAIGN.md.
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "sim/metrics.h"

namespace uamc {

namespace {

using keys::Key;
using keys::KeyType;
using keys::non_negative;
using keys::positive;
using keys::range;

std::vector<std::string> design_words() {
  std::vector<std::string> w;
  for (auto d : {CampaignDesign::kRandom, CampaignDesign::kLatinHypercube, CampaignDesign::kSobol, CampaignDesign::kSaltelli})
    w.push_back(design_name(d));
  return w;
}

std::vector<std::string> distribution_words(bool inertia) {
  std::vector<std::string> w;
  for (auto d : {DistributionKind::kConstant, DistributionKind::kUniform, DistributionKind::kNormal, DistributionKind::kTruncatedNormal,
                 DistributionKind::kLogUniform, DistributionKind::kChoice})
    w.emplace_back(to_string(d));
  if (inertia) w.emplace_back("inertia");
  return w;
}

std::vector<std::string> metric_words() {
  std::vector<std::string> w;
  for (const auto& m : kMetricDefs) w.push_back(m.name);
  return w;
}

/// The keys of one distribution map (a dispersion entry, or an inertia scale), under `at`.
void distribution_keys(std::vector<Key>& k, const std::string& at, bool entry) {
  k.push_back({at + ".distribution", KeyType::kWord, "required", "the distribution (docs/CAMPAIGN.md, Distributions)", {}, "",
               distribution_words(entry)});
  k.push_back({at + ".relative", KeyType::kBool, "false",
               entry ? "the drawn x scales the base value: v = v0 (1 + x)" : "always true for a scale: J_i = J_i0 (1 + x)"});
  k.push_back({at + ".value", KeyType::kNumber, "", "constant: the value"});
  k.push_back({at + ".lo", KeyType::kNumber, "", "uniform, log_uniform, truncated_normal: the lower bound"});
  k.push_back({at + ".hi", KeyType::kNumber, "", "uniform, log_uniform, truncated_normal: the upper bound"});
  k.push_back({at + ".mean", KeyType::kNumber, "", "normal, truncated_normal: the mean"});
  k.push_back({at + ".sd", KeyType::kNumber, "", "normal, truncated_normal: the standard deviation"});
  k.push_back({at + ".values", KeyType::kList, "", "choice: the values", {}, "", {}, "number"});
  k.push_back({at + ".weights", KeyType::kList, "equal", "choice: their relative weights", {}, "", {}, "number"});
}

keys::Table make() {
  std::vector<Key> k;
  k.push_back({"name", KeyType::kText, "the file name", "the campaign's name, stored in the result file"});
  k.push_back({"scenario", KeyType::kFile, "required", "the base scenario file, relative to the campaign file"});
  k.push_back({"trials", KeyType::kInteger, "100", "trials (saltelli: the base sample count N)", range(1, static_cast<double>(kMaxTrials))});
  k.push_back({"seed", KeyType::kInteger, "0", "the campaign seed: trial i's draws depend on (seed, i) only", non_negative()});
  k.push_back({"design", KeyType::kWord, "random", "the sampling design (Designs, below)", {}, "", design_words()});
  k.push_back({"set", KeyType::kScenarioMap, "", "fixed overrides of the base scenario, read as the scenario file reads them"});
  k.push_back({"dispersions", KeyType::kList, "", "the dispersed parameters"});
  k.push_back({"dispersions[].path", KeyType::kText, "required",
               "a numeric scenario path (a vector: each component; a tensor: with distribution inertia)"});
  distribution_keys(k, "dispersions[]", true);
  k.push_back({"dispersions[].scale", KeyType::kMap, "constant 0", "inertia: the relative scale of each principal moment"});
  distribution_keys(k, "dispersions[].scale", false);
  k.push_back({"dispersions[].max_angle_deg", KeyType::kNumber, "0", "inertia: the largest rotation of the principal axes", range(0, 180),
               "degrees"});
  k.push_back({"controllers", KeyType::kList, "", "several controllers flown on the same trials (paired comparisons)"});
  k.push_back({"controllers[].name", KeyType::kText, "required", "letters, digits, _ and -; unique"});
  k.push_back({"controllers[].set", KeyType::kScenarioMap, "", "overrides of controller.* and joints.* (no dispersed path)"});
  k.push_back({"timeseries", KeyType::kMap, "", "down-sampled time series stored in the result file"});
  k.push_back({"timeseries.every_nth", KeyType::kInteger, "0", "store trials 0, n, 2n, ... (1 = all, 0 = none)", non_negative()});
  k.push_back({"timeseries.worst_k", KeyType::kInteger, "0", "store the k worst trials by worst_metric, replayed at the end", non_negative()});
  k.push_back({"timeseries.worst_metric", KeyType::kWord, "rms_pos_err", "the metric ranking the worst trials (docs/FORMAT.md)", {}, "",
               metric_words()});
  k.push_back({"timeseries.period", KeyType::kNumber, "0.1", "the sampling period, at least the physics step", positive(), "s"});
  k.push_back({"timeseries.signals", KeyType::kList, "pos_err, yaw_err, p, p_d, psi, psi_d, u, tau, a_hat",
               "trace signals (docs/FORMAT.md, docs/CONTROLLERS.md); telemetry: every telemetry signal", {}, "", {}, "signal name"});
  return keys::Table("campaign", std::move(k));
}

}  // namespace

const keys::Table& campaign_keys() {
  static const keys::Table t = make();
  return t;
}

}  // namespace uamc
