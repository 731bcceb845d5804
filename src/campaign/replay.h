// `uamc replay`: re-runs one trial of a campaign result file from the texts stored in it.
#pragma once

#include <cstdint>
#include <string>

#include "campaign/campaign.h"
#include "sim/trial.h"

namespace uamc {

/// Reconstructs the campaign stored in a result file (campaign and base-scenario texts,
/// effective seed and trial count). No dry run: the file's trials were validated when run.
Campaign campaign_from_results(const std::string& results_path);

struct ReplayResult {
  TrialResult result;
  bool recorded = false;   // the file holds a record of this trial
  bool identical = false;  // and its outcome and every metric equal the replay bit for bit
};

ReplayResult replay_trial(const std::string& results_path, std::int64_t trial, const std::string& out,
                          bool overwrite);

}  // namespace uamc
