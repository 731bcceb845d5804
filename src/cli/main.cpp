// uamc: robustness campaigns and gain tuning for an aerial manipulator's adaptive
// backstepping controller. Subcommands are implemented in cmd_*.cpp.
//
// Exit codes: 0 success; 1 a requirement missed (`check`) or a runtime failure (a full
// disk, an unreadable or damaged file, an output another process is writing); 2 bad input
// only (file, line, column, key, value and expectation printed; no output written); 130
// interrupted by SIGINT/SIGTERM (the message says how to resume). Errors are one line;
// --verbose adds HDF5's whole error stack.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cluster/mpi_runner.h"
#include "campaign/output_file.h"
#include "cli/commands.h"
#include "common/error.h"
#include "common/version.h"
#include "storage/h5file.h"

int main(int argc, char** argv) {
  uamc::storage::skip_library_cleanup_at_exit();
  // The processes of this command: in the MPI build every process is an MPI process (a
  // singleton without mpirun); otherwise this process alone.
  uamc::Cluster cluster(argc, argv);
  CLI::App app{"uamc: how robust is this aerial manipulator controller, and which gains make it better?"};
  app.set_version_flag("--version", std::string(uamc::kVersion) + " (" + uamc::kGitRevision + ")");
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "on errors, print the whole HDF5 error stack");
  app.fallthrough();  // --verbose after the subcommand too
  const uamc::cli::Actions actions = uamc::cli::register_commands(app, cluster);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  // Under mpirun only `run` and `tune` are distributed; any other command runs on rank 0
  // alone (the other ranks must not write files or print).
  if (!cluster.is_root() && !app.got_subcommand("run") && !app.got_subcommand("tune")) return 0;
  try {
    return uamc::cli::run_selected(actions);
  } catch (const uamc::SilentExit& e) {
    return e.code;  // another MPI rank reported the error
  } catch (const uamc::InputError& e) {
    std::cerr << e.what() << '\n';
    return 2;
  } catch (const uamc::storage::StorageError& e) {
    std::cerr << "uamc: error: " << e.what() << '\n';
    if (verbose && !e.chain().empty()) std::cerr << "HDF5 error stack:\n" << e.chain();
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "uamc: error: " << e.what() << '\n';
    return 1;
  }
}
