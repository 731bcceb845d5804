#include "campaign/replay.h"

#include <cstring>

#include "campaign/result_file.h"
#include "campaign/trace_file.h"
#include "config/scenario_yaml.h"
#include "storage/trial_table.h"

namespace uamc {

Campaign campaign_from_results(const std::string& path) {
  storage::H5File f = storage::H5File::open_ro(path);
  const std::string fmt = f.has_attr("/", "format") ? f.get_attr_string("/", "format") : "";
  if (fmt != "uamc-campaign")
    throw InputError(InputProblem{{path, 0, 0}, "format", fmt, "expected a uamc-campaign result file (written by uamc run)"});
  CampaignOverrides ov;
  ov.trials = f.get_attr_int64("/", "trials_setting");
  ov.seed = static_cast<std::uint64_t>(f.get_attr_int64("/", "seed"));
  // The base scenario is read from its resolved form, not from its source: the resolved form
  // carries every value of the campaign's `set:` and everything the source and the `set:` read
  // from other files (a waypoint CSV's rows), so a trial replays from the result file alone.
  // parse(emit(s)) == s bit for bit (scenario_yaml.h). Files written before /base_scenario
  // existed apply `set:` to the source.
  const std::string source = f.read_string("/scenario_source");
  ov.base_is_resolved = f.has("/base_scenario");
  const std::string campaign_file = f.read_string("/campaign_file"), scenario_file = f.read_string("/scenario_file");
  try {
    Campaign c = load_campaign_from_text(f.read_string("/campaign_source"), campaign_file,
                                         ov.base_is_resolved ? f.read_string("/base_scenario") : source, scenario_file, ov,
                                         /*dry_run=*/false);
    c.scenario_source = source;
    return c;
  } catch (const InputError& e) {
    // The texts are the file's (their checksums hold): not the user's input, but a file this
    // uamc cannot read (exit 1), named with the dataset the text came from.
    std::string msg = path + ": the campaign stored in this file cannot be read by this uamc:";
    for (const InputProblem& p : e.problems()) {
      const std::string dataset = p.where.file == campaign_file ? "/campaign_source"
                                  : ov.base_is_resolved         ? "/base_scenario"
                                                                : "/scenario_source";
      InputProblem q = p;
      q.where.file = dataset + " (stored from " + p.where.file + ")";
      msg += " dataset " + q.format() + ";";
    }
    msg.pop_back();
    throw std::runtime_error(msg);
  }
}

std::int64_t resolve_controller(const Campaign& c, const std::string& name, const std::string& where) {
  std::vector<std::string> names;
  for (const auto& e : c.controllers) names.push_back(e.name);
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  if (c.controllers.empty()) {
    if (name.empty()) return 0;
    throw InputError(InputProblem{{where, 0, 0}, "--controller", name, "this campaign has one controller (no controllers: list); omit --controller"});
  }
  if (name.empty())
    throw InputError(InputProblem{{where, 0, 0}, "--controller", "", "this campaign has several controllers; name one with --controller (" + list + ")"});
  const std::int64_t k = c.controller_index(name);
  if (k < 0) {
    const std::string s = closest_match(name, names);
    throw InputError(InputProblem{{where, 0, 0}, "--controller", name,
                                  "unknown controller; " + (s.empty() ? "expected one of " + list : "did you mean '" + s + "'?")});
  }
  return k;
}

namespace {

void check_trial_index(const Campaign& c, const std::string& path, std::int64_t trial) {
  if (trial < 0 || trial >= c.n_trials)
    throw InputError(InputProblem{{path, 0, 0}, "--trial", std::to_string(trial),
                                  "expected a trial index from 0 to " + std::to_string(c.n_trials - 1)});
}

}  // namespace

namespace {

/// A damaged file is named as such (DamagedFile, exit 1), before its records are trusted.
void verify(const std::string& path) {
  storage::H5File f = storage::H5File::open_ro(path);
  verify_result_file(f);
}

}  // namespace

std::string trial_scenario_text(const std::string& path, std::int64_t trial, const std::string& controller) {
  verify(path);
  const Campaign c = campaign_from_results(path);
  const std::int64_t k = resolve_controller(c, controller, path);
  check_trial_index(c, path, trial);
  const Scenario sc = TrialFactory(c).make(trial, nullptr, k);
  return "# The resolved scenario of trial " + std::to_string(trial) + (c.controllers.empty() ? "" : " of controller " + controller) +
         " of campaign " + c.name + " (" + path + "),\n# written by uamc replay --export-scenario. Replay: uamc sim THIS_FILE -o trace.h5\n" +
         emit_scenario(sc);
}

ReplayResult replay_trial(const std::string& path, std::int64_t trial, const std::string& out, bool overwrite,
                          const std::string& controller) {
  verify(path);
  const Campaign c = campaign_from_results(path);
  const std::int64_t k = resolve_controller(c, controller, path);
  check_trial_index(c, path, trial);
  ReplayResult rr;
  storage::TrialRow row;
  {
    storage::H5File f = storage::H5File::open_ro(path);
    storage::TrialTable table = storage::TrialTable::open(f, c.trials_group(k));
    rr.recorded = table.status()[trial] != 0;
    if (rr.recorded) row = table.read_row(trial);
  }
  const TrialFactory factory(c);
  const Scenario sc = factory.make(trial, nullptr, k);
  rr.result = write_trace_file(out, overwrite, sc,
                               "# trial " + std::to_string(trial) + (c.controllers.empty() ? "" : " of controller " + controller) +
                                   " of campaign " + c.name + " (" + path + ")\n" +
                                   c.scenario_source);
  if (rr.recorded) {
    rr.identical = row.outcome == static_cast<std::int32_t>(rr.result.outcome.code) &&
                   std::memcmp(&row.failure_time, &rr.result.outcome.time, sizeof(double)) == 0 &&
                   row.metrics.size() == rr.result.metrics.values.size() &&
                   std::memcmp(row.metrics.data(), rr.result.metrics.values.data(), row.metrics.size() * sizeof(double)) == 0;
  }
  return rr;
}

}  // namespace uamc
