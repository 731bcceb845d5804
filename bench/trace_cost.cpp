// Where the 100 Hz trace's CPU time goes. Runs the Fig. 5 trial
// (fig5_figure8_moving_arm.yaml) in three variants, interleaved, REPS times each:
//   loop      TrialRunner::run without a sink (a fresh runner, as write_trace_file uses);
//   file_1row write_trace_file with run.log_period = run.duration (the file, its metadata and
//             two rows: what a trace costs without its rows);
//   file_100  write_trace_file at the scenario's log period (100 Hz);
// and prints, per variant, the medians of getrusage(RUSAGE_THREAD) of the calling (simulation)
// thread: user and system CPU, minor page faults, voluntary and involuntary context switches;
// and the process's user + system CPU (RUSAGE_SELF: the background compression included).
// The machine is shared, so compare the variants' ratios from one run.
//   build/ci/bench/uamc_trace_cost [REPS=15] [DURATION_S=10] [INTEGRATOR=rk4]
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "campaign/trace_file.h"
#include "config/scenario_yaml.h"
#include "sim/trial.h"

using namespace uamc;

namespace {

struct Usage {
  double user = 0, sys = 0, proc = 0;  // s
  double minflt = 0, nvcsw = 0, nivcsw = 0;
};

double seconds(const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); }

Usage now() {
  rusage th{}, self{};
  getrusage(RUSAGE_THREAD, &th);
  getrusage(RUSAGE_SELF, &self);
  return {seconds(th.ru_utime), seconds(th.ru_stime), seconds(self.ru_utime) + seconds(self.ru_stime),
          static_cast<double>(th.ru_minflt), static_cast<double>(th.ru_nvcsw), static_cast<double>(th.ru_nivcsw)};
}

Usage operator-(const Usage& a, const Usage& b) {
  return {a.user - b.user, a.sys - b.sys, a.proc - b.proc, a.minflt - b.minflt, a.nvcsw - b.nvcsw, a.nivcsw - b.nivcsw};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::atoi(argv[1]) : 15;
  const double duration = argc > 2 ? std::atof(argv[2]) : 10.0;
  const std::string integrator = argc > 3 ? argv[3] : "rk4";
  Scenario sc = load_scenario_file(std::string(UAMC_SOURCE_DIR) + "/campaigns/scenarios/fig5_figure8_moving_arm.yaml",
                                   {"run.duration=" + std::to_string(duration), "physics.integrator=" + integrator});
  Scenario one_row = sc;
  one_row.run.log_period = sc.run.duration;
  const std::string path = std::filesystem::temp_directory_path() / "uamc_trace_cost.h5";
  const char* names[3] = {"loop", "file_1row", "file_100"};
  std::vector<Usage> u[3];
  for (int r = 0; r < reps + 1; ++r) {  // the first round warms up and is not counted
    for (int j = 0; j < 3; ++j) {
      const int v = (j + r) % 3;  // rotate the order
      const Usage a = now();
      if (v == 0) {
        TrialRunner runner;
        runner.run(sc);
      } else {
        write_trace_file(path, true, v == 1 ? one_row : sc, "");
      }
      const Usage d = now() - a;
      if (r > 0) u[v].push_back(d);
    }
  }
  std::filesystem::remove(path);
  std::printf("Fig. 5, %g s, %s, %d repetitions; medians per trial (the simulation thread unless noted)\n", duration,
              integrator.c_str(), reps);
  std::printf("%-10s %10s %10s %10s %12s %10s %8s %8s\n", "variant", "user ms", "sys ms", "thread ms", "process ms",
              "minflt", "nvcsw", "nivcsw");
  double base_thread = 0, base_proc = 0;
  for (int v = 0; v < 3; ++v) {
    std::vector<double> us, sy, th, pr, mf, vc, ic;
    for (const Usage& x : u[v]) {
      us.push_back(1e3 * x.user);
      sy.push_back(1e3 * x.sys);
      th.push_back(1e3 * (x.user + x.sys));
      pr.push_back(1e3 * x.proc);
      mf.push_back(x.minflt);
      vc.push_back(x.nvcsw);
      ic.push_back(x.nivcsw);
    }
    const double t = median(th), p = median(pr);
    if (v == 0) base_thread = t, base_proc = p;
    std::printf("%-10s %10.2f %10.2f %10.2f %12.2f %10.0f %8.0f %8.0f   thread %+.1f %%, process %+.1f %%\n", names[v],
                median(us), median(sy), t, p, median(mf), median(vc), median(ic), 100.0 * (t / base_thread - 1.0),
                100.0 * (p / base_proc - 1.0));
  }
  return 0;
}
