#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <map>

namespace uamc {
class Cluster;
}

namespace uamc::cli {

/// What each subcommand does when it is the one parsed (its exit code).
using Actions = std::map<CLI::App*, std::function<int()>>;

/// Adds every subcommand to the app; returns their actions. `run` and `tune` distribute
/// their trials over `cluster` (cluster/mpi_runner.h), which must outlive the actions.
Actions register_commands(CLI::App& app, Cluster& cluster);
/// `uamc report` (cmd_report.cpp).
void add_report(CLI::App& app, Actions& actions);
/// `uamc tune`, `uamc worst`, `uamc rare` (cmd_tune.cpp); `tune` distributes over `cluster`.
void add_tune(CLI::App& app, Actions& actions, Cluster& cluster);
void add_worst(CLI::App& app, Actions& actions);
void add_rare(CLI::App& app, Actions& actions);
/// Runs the subcommand that was parsed; returns the exit code.
int run_selected(const Actions& actions);

}  // namespace uamc::cli
