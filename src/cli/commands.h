#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <map>

namespace uamc::cli {

/// Adds every subcommand to the app.
void register_commands(CLI::App& app);
/// `uamc report` (cmd_report.cpp).
void add_report(CLI::App& app, std::map<CLI::App*, std::function<int()>>& actions);
/// Runs the subcommand that was parsed; returns the exit code.
int run_selected(CLI::App& app);

}  // namespace uamc::cli
