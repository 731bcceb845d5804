#pragma once

#include <CLI/CLI.hpp>

namespace uamc::cli {

/// Adds every subcommand to the app.
void register_commands(CLI::App& app);
/// Runs the subcommand that was parsed; returns the exit code.
int run_selected(CLI::App& app);

}  // namespace uamc::cli
