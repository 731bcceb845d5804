// `uamc report FILE.h5 -o DIR [--compare OTHER.h5] [-- extra options]`: runs the Python
// report (`python3 -m uamc_analysis report`, Debian's numpy/scipy/matplotlib/h5py under
// /usr/bin/python3).
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "campaign/output_file.h"
#include "campaign/result_file.h"
#include "cli/commands.h"
#include "common/error.h"

namespace uamc::cli {

namespace {

namespace fs = std::filesystem;

bool holds_package(const fs::path& dir) { return fs::exists(dir / "uamc_analysis" / "__main__.py"); }

/// The folder holding the package uamc_analysis: $UAMC_ANALYSIS_DIR when set; else
/// share/uamc/python of the prefix this binary is installed in (PREFIX/bin/uamc, found
/// through /proc/self/exe); else analysis/ of the sources a build-tree binary was built from.
fs::path analysis_dir() {
  if (const char* env = std::getenv("UAMC_ANALYSIS_DIR")) return env;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = self.parent_path().parent_path() / "share" / "uamc" / "python";
    if (holds_package(installed)) return installed;
  }
  return fs::path(UAMC_SOURCE_DIR) / "analysis";
}

}  // namespace

void add_report(CLI::App& app, Actions& actions) {
  struct Opts {
    std::string file, out, compare, python = "/usr/bin/python3";
    std::vector<std::string> extra, reqs, gates;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand("report", "Statistical HTML report and summary.json of a campaign or tuning file");
  c->add_option("file", o->file, "campaign or tuning result file (HDF5)")->required();
  c->add_option("-o,--output", o->out, "report folder (index.html, summary.json)")->required();
  c->add_option("--compare", o->compare, "a second campaign file run on the same trials");
  // one value per --require, so that `-- extra options` still reach the Python report
  c->add_option("--require", o->reqs,
                "requirement shown in the report's summary, evaluated by uamc check (repeatable)")
      ->allow_extra_args(false);
  c->add_option("--signal", o->gates,
                "signal gate evaluated by uamc check --signal, its bound drawn on the stored trials (repeatable)")
      ->allow_extra_args(false);
  c->add_option("--python", o->python, "Python interpreter with numpy, scipy, matplotlib, h5py");
  c->add_option("extra", o->extra, "further options for python3 -m uamc_analysis report (after --)");
  actions[c] = [o]() {
    const fs::path dir = analysis_dir();
    if (!holds_package(dir))
      throw InputError(InputProblem{{(dir / "uamc_analysis").string(), 0, 0}, "", "",
                                    "the Python package uamc_analysis is not there; set UAMC_ANALYSIS_DIR to the folder holding it"});
    check_output_path(o->out, {o->file, o->compare}, "-o", /*folder=*/true);
    // The one verification check does (verify_complete_results: every checksum, a campaign
    // complete and consistent), before Python starts: the same refusals, messages and exit
    // codes (uamc_analysis checks the checksums too, when run directly).
    for (const auto& file : {o->file, o->compare})
      if (!file.empty()) (void)verify_complete_results(file);
    std::vector<std::string> args = {o->python, "-m", "uamc_analysis", "report", o->file, "-o", o->out};
    if (!o->compare.empty()) {
      args.push_back("--compare");
      args.push_back(o->compare);
    }
    for (const auto& r : o->reqs) {
      args.push_back("--require");
      args.push_back(r);
    }
    for (const auto& g : o->gates) {
      args.push_back("--signal");
      args.push_back(g);
    }
    // this binary evaluates the requirements (uamc check) and runs the nominal trial (uamc sim)
    std::error_code ec;
    const auto self = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
      args.push_back("--uamc");
      args.push_back(self.string());
    }
    for (const auto& e : o->extra) args.push_back(e);
    const bool existed = std::filesystem::exists(o->out);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    // The environment with the package's folder first on PYTHONPATH (built before fork).
    std::vector<std::string> env_strings;
    const char* old_path = std::getenv("PYTHONPATH");
    env_strings.push_back("PYTHONPATH=" + dir.string() + (old_path && *old_path ? std::string(":") + old_path : ""));
    for (char** e = environ; *e; ++e)
      if (std::string_view(*e).rfind("PYTHONPATH=", 0) != 0) env_strings.emplace_back(*e);
    std::vector<char*> envp;
    for (auto& e : env_strings) envp.push_back(e.data());
    envp.push_back(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
      execve(argv[0], argv.data(), envp.data());
      std::perror(("uamc report: cannot run " + o->python).c_str());
      _exit(127);
    }
    int st = 0;
    waitpid(pid, &st, 0);
    const int code = WIFEXITED(st) ? WEXITSTATUS(st) : 1;
    if (code != 0 && !existed) {  // a failed report leaves no folder behind
      std::error_code rm;
      std::filesystem::remove_all(o->out, rm);
    }
    return code;
  };
}

}  // namespace uamc::cli
