// `pareto:` (the weighted sweep of a Pareto front), `racing:` (successive halving over the
// grid) and the grid's own `algorithm.grid_points` of a tuning file (docs/TUNE.md).
#include <cmath>

#include "common/error.h"
#include "config/scenario_yaml.h"
#include "tune/tune_spec_parts.h"

namespace uamc::tune::detail {

namespace {

const std::vector<std::string> kParetoKeys = {"error", "effort", "weights", "max_evaluations"};
const std::vector<std::string> kRacingKeys = {"first_trials", "eta"};

bool non_negative(double v) { return v >= 0; }

}  // namespace

void read_pareto(Reader& rd, const YAML::Node& root, TuneSpec& s) {
  const YAML::Node p = root["pareto"];
  if (!p) return;
  if (!p.IsMap()) {
    rd.problem(p, "pareto", "expected a map with weights and optionally error, effort, max_evaluations");
    return;
  }
  rd.check_keys(p, "pareto", kParetoKeys);
  ParetoSpec& ps = s.pareto;
  ps.enabled = true;
  ps.max_evaluations = s.algorithm.max_evaluations;
  if (s.algorithm.name == Algorithm::kGrid)
    rd.problem(p, "pareto", "the sweep runs the NLopt algorithm; expected an NLopt algorithm.name (not grid)");
  for (const char* k : {"error", "effort"}) {
    const YAML::Node n = p[k];
    if (!n) continue;
    const std::string key = std::string("pareto.") + k;
    if (!n.IsMap()) {
      rd.problem(n, key, "expected {metric: ..., statistic: ...}, e.g. {metric: rms_pos_err, statistic: p95}");
      continue;
    }
    rd.check_keys(n, key, {"metric", "statistic"});
    if (auto st = read_stat_ref(rd, n, key)) (std::string(k) == "error" ? ps.error : ps.effort) = *st;
  }
  if (ps.error.name() == ps.effort.name()) rd.problem(p, "pareto.effort", "expected a statistic other than the error's (" + ps.error.name() + ")");
  const YAML::Node w = p["weights"];
  if (!w) rd.problem(p, "pareto.weights", "missing; expected a list of effort weights >= 0, one NLopt run each, e.g. [0, 0.001, 0.01]");
  else if (!w.IsSequence() || w.size() < 2)
    rd.problem(w, "pareto.weights", "expected a list of at least two effort weights >= 0, one NLopt run each");
  else
    for (std::size_t i = 0; i < w.size(); ++i) {
      const std::string key = "pareto.weights[" + std::to_string(i) + "]";
      if (auto v = rd.number_where(w[i], key, non_negative, "expected a finite weight >= 0")) {
        for (double prev : ps.weights)
          if (prev == *v) rd.problem(w[i], key, "weight " + format_double(*v) + " is given twice");
        ps.weights.push_back(*v);
      }
    }
  if (p["max_evaluations"])
    if (auto v = rd.integer(p["max_evaluations"], "pareto.max_evaluations", 1)) ps.max_evaluations = *v;
}

void read_racing(Reader& rd, const YAML::Node& root, TuneSpec& s) {
  if (const YAML::Node al = root["algorithm"]; al && al.IsMap()) {
    AlgorithmSpec& a = s.algorithm;
    if (al["grid_points"]) {
      if (a.name != Algorithm::kGrid) rd.problem(al["grid_points"], "algorithm.grid_points", "only algorithm.name: grid takes grid_points");
      else if (auto v = rd.integer(al["grid_points"], "algorithm.grid_points", 2, 1000)) a.grid_points = *v;
    }
    if (a.name == Algorithm::kGrid && al["multistart"])
      rd.problem(al["multistart"], "algorithm.multistart", "the grid has no starts; remove multistart (or choose an NLopt algorithm)");
  }
  if (s.algorithm.name == Algorithm::kGrid && !s.free.empty()) {
    const double c = std::pow(static_cast<double>(s.algorithm.grid_points), static_cast<double>(s.free.size()));
    if (c > 1e5) {
      const YAML::Node al = root["algorithm"];
      rd.problem(al["grid_points"] ? al["grid_points"] : al, "algorithm.grid_points",
                 "the grid would have " + format_double(c) + " candidates; expected at most 100000 (fewer points or free gains)");
    }
  }
  const YAML::Node r = root["racing"];
  if (!r) return;
  if (!r.IsMap()) {
    rd.problem(r, "racing", "expected a map with first_trials and eta, e.g. {first_trials: 4, eta: 2}");
    return;
  }
  rd.check_keys(r, "racing", kRacingKeys);
  RacingSpec& rs = s.racing;
  rs.enabled = true;
  const std::int64_t n = s.campaign.n_trials;
  rs.first_trials = std::max<std::int64_t>(2, n / 8);
  if (s.algorithm.name != Algorithm::kGrid)
    rd.problem(r, "racing", "successive halving races the candidates of a grid; expected algorithm.name: grid");
  if (r["first_trials"])
    if (auto v = rd.integer(r["first_trials"], "racing.first_trials", 1)) rs.first_trials = *v;
  if (r["eta"])
    if (auto v = rd.integer(r["eta"], "racing.eta", 2, 64)) rs.eta = *v;
  if (n > 0 && rs.first_trials >= n)
    rd.problem(r["first_trials"] ? r["first_trials"] : r, "racing.first_trials",
               "expected fewer first trials than the evaluation trials (" + std::to_string(n) + "), or no racing");
}

void emit_pareto_racing(YAML::Emitter& e, const TuneSpec& s) {
  if (s.pareto.enabled) {
    const ParetoSpec& p = s.pareto;
    e << YAML::Key << "pareto" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "error" << YAML::Value << p.error.name() << YAML::Key << "effort" << YAML::Value << p.effort.name();
    e << YAML::Key << "weights" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double w : p.weights) e << format_double(w);
    e << YAML::EndSeq << YAML::Key << "max_evaluations" << YAML::Value << p.max_evaluations << YAML::EndMap;
  }
  if (s.racing.enabled)
    e << YAML::Key << "racing" << YAML::Value << YAML::BeginMap << YAML::Key << "first_trials" << YAML::Value << s.racing.first_trials
      << YAML::Key << "eta" << YAML::Value << s.racing.eta << YAML::EndMap;
}

}  // namespace uamc::tune::detail
