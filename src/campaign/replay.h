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

/// Replays trial `trial` of controller `controller` (a name of the file's controllers; required
/// when it has several, "" for a single-controller file).
ReplayResult replay_trial(const std::string& results_path, std::int64_t trial, const std::string& out,
                          bool overwrite, const std::string& controller = "");

/// Trial `trial` (of `controller`) of a result file as a scenario file: its fully resolved
/// scenario (every draw applied, every value spelled out at full precision) under a comment
/// naming its origin. `uamc sim` of this file runs the trial's record bit for bit.
std::string trial_scenario_text(const std::string& results_path, std::int64_t trial, const std::string& controller = "");

/// Index of a named controller of a campaign (0 for "" in a single-controller campaign);
/// an InputError naming the choices otherwise. `where` names the source (file, option).
std::int64_t resolve_controller(const Campaign& c, const std::string& name, const std::string& where);

}  // namespace uamc
