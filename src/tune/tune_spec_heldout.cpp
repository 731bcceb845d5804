#include <filesystem>
#include <set>

#include "campaign/campaign.h"
#include "common/error.h"
#include "tune/tune_spec_parts.h"

namespace uamc::tune::detail {

namespace fs = std::filesystem;

std::optional<std::string> campaign_path(Reader& rd, const YAML::Node& n, const std::string& key, const std::string& base_dir) {
  if (!n.IsScalar()) {
    rd.problem(n, key, "expected the path of a campaign file (relative to the tuning file)");
    return std::nullopt;
  }
  const fs::path cp = fs::path(base_dir) / n.Scalar();
  const std::string path = cp.lexically_normal().string();
  std::error_code ec;  // a path the OS refuses (too long, a bad component) is not a file either
  if (fs::is_regular_file(cp, ec)) return path;
  std::vector<std::string> near;
  for (const auto& e : fs::directory_iterator(cp.parent_path().empty() ? "." : cp.parent_path(), ec))
    if (e.path().extension() == ".yaml") near.push_back(e.path().filename().string());
  const std::string sug = closest_match(cp.filename().string(), near);
  rd.problem(n, key, "cannot read the campaign file " + path + (sug.empty() ? std::string() : "; did you mean '" + sug + "'?"));
  return std::nullopt;
}

void read_heldout(Reader& rd, const YAML::Node& root, TuneSpec& s, bool have_eval_campaign, const std::string& base_dir) {
  HeldoutSpec& h = s.heldout;
  h.campaign_file = s.campaign_file;
  h.trials = 4 * s.campaign.n_trials;
  h.seed = s.campaign.seed + 1;
  const YAML::Node ho = root["heldout"];
  if (ho) {
    if (!ho.IsMap()) {
      rd.problem(ho, "heldout", "expected a map with keys " + join(tune_keys().children("heldout")));
      return;
    }
    rd.check_keys(ho, "heldout");
    if (ho["campaign"])
      if (auto p = campaign_path(rd, ho["campaign"], "heldout.campaign", base_dir)) h.campaign_file = *p;
    if (ho["trials"])
      if (auto v = rd.integer(ho["trials"], "heldout.trials")) h.trials = *v;
    if (ho["seed"])
      if (auto v = rd.seed(ho["seed"], "heldout.seed")) h.seed = *v;
    if (ho["bootstrap"])
      if (auto v = rd.integer(ho["bootstrap"], "heldout.bootstrap")) h.bootstrap = *v;
    if (ho["confidence"])
      if (auto v = rd.number(ho["confidence"], "heldout.confidence")) h.confidence = *v;
  }
  // Also for another held-out campaign: the same seed and dispersions would draw the trials
  // the search saw (at another fidelity).
  if (have_eval_campaign && h.trials > 0 && h.seed == s.campaign.seed) {
    const YAML::Node at = ho && ho["seed"] ? ho["seed"] : (ho ? ho : root);
    rd.problem(at, "heldout.seed", "expected a seed different from the evaluation seed " + std::to_string(s.campaign.seed) +
                                       " (held-out trials must be trials the search never saw)");
  }
}

void load_heldout_campaign(const YAML::Node& root, TuneSpec& s) {
  if (s.heldout.trials <= 0) return;
  const YAML::Node ho = root["heldout"];
  const YAML::Node at = ho && ho["campaign"] ? ho["campaign"] : (ho ? ho : root);
  Reader rd{s.file, {}};
  try {
    s.heldout_campaign = load_campaign(s.heldout.campaign_file, {s.heldout.trials, s.heldout.seed});
    if (!s.controller.empty()) {
      const std::int64_t k = s.heldout_campaign->controller_index(s.controller);
      if (k < 0) {
        rd.problem(at, "heldout.campaign", "a campaign naming the tuned controller '" + s.controller + "'");
        throw InputError(rd.problems);
      }
      s.heldout_campaign = select_controller(*s.heldout_campaign, k);
    }
  } catch (const InputError& e) {
    std::vector<InputProblem> ps;
    for (auto p : e.problems()) {
      p.expected += " (held-out trials: " + s.heldout.campaign_file + ", seed " + std::to_string(s.heldout.seed) + ", " +
                    std::to_string(s.heldout.trials) + " trials)";
      ps.push_back(p);
    }
    throw InputError(ps);
  }
  // A free gain must be fixed there too: the held-out trials fly the start and best gains.
  std::set<std::string> dispersed;
  for (const auto& d : s.heldout_campaign->dispersions) dispersed.insert(d.path);
  for (const auto& g : s.free)
    for (const auto& t : g.targets)
      if (dispersed.count(t.path)) rd.problem(at, "heldout.campaign", "a campaign that does not disperse the free gain " + t.path);
  if (!rd.problems.empty()) throw InputError(rd.problems);
}

}  // namespace uamc::tune::detail
