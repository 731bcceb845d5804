#include "cli/commands.h"

#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "campaign/output_file.h"
#include "campaign/trace_file.h"
#include "config/scenario_yaml.h"
#include "sim/metrics.h"

namespace uamc::cli {

namespace {

std::map<CLI::App*, std::function<int()>> g_actions;

/// Applies `--set path=value` overrides to a scenario tree (InputError on a bad one).
void apply_overrides(YAML::Node& root, const std::vector<std::string>& sets) {
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos)
      throw InputError(InputProblem{{"--set", 0, 0}, "", s, "expected PATH=VALUE, e.g. controller.k4=12"});
    const std::string path = s.substr(0, eq), text = s.substr(eq + 1);
    if (auto problem = check_path(path)) throw InputError(InputProblem{{"--set", 0, 0}, path, text, *problem});
    double v = 0;
    try {
      size_t used = 0;
      v = std::stod(text, &used);
      if (used != text.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw InputError(InputProblem{{"--set", 0, 0}, path, text, "expected a number"});
    }
    if (!set_numeric(root, path, v)) throw InputError(InputProblem{{"--set", 0, 0}, path, text, "cannot set this path"});
  }
}

void print_result(const TrialResult& r) {
  std::cout << "outcome: " << outcome_name(r.outcome.code);
  if (!r.outcome.reason.empty()) std::cout << " (" << r.outcome.reason << ")";
  std::cout << '\n';
  for (int i = 0; i < kNumMetrics; ++i)
    std::cout << "  " << kMetricDefs[i].name << " = " << r.metrics[i] << ' ' << kMetricDefs[i].unit << '\n';
}

void add_sim(CLI::App& app) {
  struct Opts {
    std::string scenario, out;
    bool overwrite = false;
    std::vector<std::string> sets;
    double log_period = -1;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand("sim", "Run one closed-loop trial and write its trace (HDF5)");
  c->add_option("scenario", o->scenario, "scenario file (YAML)")->required();
  c->add_option("-o,--output", o->out, "trace file to write (HDF5)")->required();
  c->add_flag("--overwrite", o->overwrite, "replace an existing output file");
  c->add_option("--set", o->sets, "override a scenario value, PATH=VALUE (repeatable)");
  c->add_option("--log-period", o->log_period, "log period in s (0 = every physics step)");
  g_actions[c] = [o]() {
    YAML::Node root = load_yaml_file(o->scenario);
    apply_overrides(root, o->sets);
    if (o->log_period >= 0) {
      if (!root.IsMap()) root = YAML::Node(YAML::NodeType::Map);
      root["run"]["log_period"] = o->log_period;
    }
    const Scenario sc = parse_scenario(root, o->scenario);
    const TrialResult r = write_trace_file(o->out, o->overwrite, sc, read_text_file(o->scenario));
    print_result(r);
    std::cout << "wrote " << o->out << '\n';
    return 0;
  };
}

}  // namespace

void register_commands(CLI::App& app) {
  add_sim(app);
}

int run_selected(CLI::App& app) {
  for (auto& [cmd, action] : g_actions)
    if (cmd->parsed()) return action();
  return 2;
}

}  // namespace uamc::cli
