// `uamc report FILE.h5 -o DIR [--compare OTHER.h5] [-- extra options]`: runs the Python
// report (analysis/report.py, Debian's numpy/scipy/matplotlib/h5py under /usr/bin/python3).
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "campaign/output_file.h"
#include "campaign/result_file.h"
#include "cli/commands.h"
#include "common/error.h"

namespace uamc::cli {

namespace {

/// analysis/ next to the sources this binary was built from, or $UAMC_ANALYSIS_DIR.
std::string analysis_dir() {
  if (const char* env = std::getenv("UAMC_ANALYSIS_DIR")) return env;
  return std::string(UAMC_SOURCE_DIR) + "/analysis";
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
  // one value per --require, so that `-- extra options` still reach analysis/report.py
  c->add_option("--require", o->reqs,
                "requirement shown in the report's summary, evaluated by uamc check (repeatable)")
      ->allow_extra_args(false);
  c->add_option("--signal", o->gates,
                "signal gate evaluated by uamc check --signal, its bound drawn on the stored trials (repeatable)")
      ->allow_extra_args(false);
  c->add_option("--python", o->python, "Python interpreter with numpy, scipy, matplotlib, h5py");
  c->add_option("extra", o->extra, "further options for analysis/report.py (after --)");
  actions[c] = [o]() {
    const std::string script = analysis_dir() + "/report.py";
    if (!std::filesystem::exists(script))
      throw InputError(InputProblem{{script, 0, 0}, "", "", "analysis/report.py not found; set UAMC_ANALYSIS_DIR to the analysis folder"});
    check_output_path(o->out, {o->file, o->compare}, "-o", /*folder=*/true);
    // The one verification check does (verify_complete_results: every checksum, a campaign
    // complete and consistent), before Python starts: the same refusals, messages and exit
    // codes (analysis/uamc_io.py checks the checksums too, for scripts run directly).
    for (const auto& file : {o->file, o->compare})
      if (!file.empty()) (void)verify_complete_results(file);
    std::vector<std::string> args = {o->python, script, o->file, "-o", o->out};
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
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
      args.push_back("--uamc");
      args.push_back(self.string());
    }
    for (const auto& e : o->extra) args.push_back(e);
    const bool existed = std::filesystem::exists(o->out);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
      execv(argv[0], argv.data());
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
