#include "work_precision.h"

#include <time.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "config/scenario_yaml.h"
#include "sim/trial.h"

namespace uamc::bench {

namespace {

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Setting {
  std::string label;
  Integrator integrator;
  double dt;           // the step (dopri5: the sample period of metrics)
  double rtol = 0;     // dopri5 only (atol = rtol)
};

struct Run {
  TrialResult result;
  double cpu_ms_per_s = 0;
};

Run run(const Scenario& base, const Setting& s) {
  Scenario sc = base;
  sc.physics.integrator = s.integrator;
  sc.physics.dt = sc.controller.dt = s.dt;
  if (s.integrator == Integrator::kDopri5 || s.integrator == Integrator::kArk4) sc.physics.rtol = sc.physics.atol = s.rtol;
  TrialRunner runner;
  const double c0 = thread_cpu_seconds();
  Run r;
  r.result = runner.run(sc);
  r.cpu_ms_per_s = 1e3 * (thread_cpu_seconds() - c0) / sc.run.duration;
  return r;
}

// Metrics whose value is a time fraction (often exactly 0): compared by absolute difference.
bool is_fraction(int i) {
  const std::string n = kMetricDefs[i].name;
  return n == "thrust_limit_fraction" || n == "a_hat_bound_fraction";
}

}  // namespace

void print_work_precision_table(double duration, const std::string& filter) {
  const double kDefaultDt = 0.0005;
  const std::vector<Setting> settings = {
      {"RK4 0.25 ms", Integrator::kRk4, 0.00025}, {"RK4 0.5 ms", Integrator::kRk4, 0.0005},
      {"RK4 1 ms", Integrator::kRk4, 0.001},      {"RK4 1.25 ms", Integrator::kRk4, 0.00125},
      {"RK4 2 ms", Integrator::kRk4, 0.002},      {"semi-implicit Euler 0.5 ms", Integrator::kSemiImplicitEuler, 0.0005},
      {"semi-implicit Euler 0.125 ms", Integrator::kSemiImplicitEuler, 0.000125},
      {"dopri5 rtol 1e-4, samples 0.5 ms", Integrator::kDopri5, 0.0005, 1e-4},
      {"dopri5 rtol 1e-5, samples 0.5 ms", Integrator::kDopri5, 0.0005, 1e-5},
      {"dopri5 rtol 1e-6, samples 0.5 ms", Integrator::kDopri5, 0.0005, 1e-6},
      {"dopri5 rtol 1e-7, samples 0.5 ms", Integrator::kDopri5, 0.0005, 1e-7},
      {"dopri5 rtol 1e-5, samples 0.0625 ms", Integrator::kDopri5, 0.0000625, 1e-5},
      {"dopri5 rtol 1e-6, samples 0.0625 ms", Integrator::kDopri5, 0.0000625, 1e-6},
      {"ark4 rtol 1e-4, samples 0.5 ms", Integrator::kArk4, 0.0005, 1e-4},
      {"ark4 rtol 1e-5, samples 0.5 ms (the default, auto)", Integrator::kArk4, 0.0005, 1e-5},
      {"ark4 rtol 1e-6, samples 0.5 ms", Integrator::kArk4, 0.0005, 1e-6},
      {"ark4 rtol 1e-5, samples 0.0625 ms", Integrator::kArk4, 0.0000625, 1e-5},
  };
  std::printf("\nWork-precision table: %g s per run; reference RK4 at dt/8 = %g ms; error = largest |m - m_ref| / |m_ref|\n"
              "over the metrics (time fractions: largest absolute difference).\n\n",
              duration, 1e3 * kDefaultDt / 8);
  std::printf("| scenario | setting | CPU ms per simulated s | largest relative metric error | (metric) | fractions, abs | "
              "dopri5 steps per s (rejected), evaluations per s, step range ms |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const char* name : {"fig4_figure8_fixed_arm", "fig5_figure8_moving_arm", "fig6_pick_and_place"}) {
    Scenario sc = load_scenario_file(std::string(UAMC_SOURCE_DIR) + "/campaigns/scenarios/" + name + ".yaml");
    sc.run.duration = duration;
    const Run ref = run(sc, {"reference", Integrator::kRk4, kDefaultDt / 8});
    std::printf("| %s | reference RK4 %g ms | %.2f | 0 | | 0 | |\n", name, 1e3 * kDefaultDt / 8, ref.cpu_ms_per_s);
    for (const Setting& s : settings) {
      if (s.label.find(filter) == std::string::npos) continue;
      const Run r = run(sc, s);
      if (r.result.outcome.code != Outcome::kSuccess) {
        std::printf("| %s | %s | %.2f | fails: %s at %.3g s (%s) | | | |\n", name, s.label.c_str(), r.cpu_ms_per_s,
                    outcome_name(r.result.outcome.code), r.result.outcome.time, r.result.outcome.reason.c_str());
        continue;
      }
      double worst = 0, worst_frac = 0;
      int which = 0;
      for (int i = 0; i < kNumMetrics; ++i) {
        if (std::string(kMetricDefs[i].name) == "sim_time") continue;
        const double a = r.result.metrics[i], b = ref.result.metrics[i];
        if (is_fraction(i)) {
          worst_frac = std::max(worst_frac, std::abs(a - b));
        } else {
          const double e = std::abs(a - b) / std::max(std::abs(b), 1e-300);
          if (e > worst) worst = e, which = i;
        }
      }
      std::printf("| %s | %s | %.2f | %.3f %% | %s | %.1e |", name, s.label.c_str(), r.cpu_ms_per_s, 100 * worst,
                  kMetricDefs[which].name, worst_frac);
      const IntegratorStats& st = r.result.stats;
      if (s.integrator == Integrator::kDopri5 || s.integrator == Integrator::kArk4)
        std::printf(" %.0f (%.0f), %.0f, %.3g-%.3g |\n", st.accepted / duration, st.rejected / duration,
                    st.evaluations / duration, 1e3 * st.min_step, 1e3 * st.max_step);
      else
        std::printf(" |\n");
      std::fflush(stdout);
    }
  }
}

void print_dopri5_step_limits(double duration) {
  std::printf("\nWhat bounds the dopri5 step on Fig. 4 (rtol 1e-5, %g s): accepted steps per simulated s, largest step.\n\n",
              duration);
  std::printf("| variant | steps per s (rejected) | largest step, ms |\n|---|---|---|\n");
  Scenario base = load_scenario_file(std::string(UAMC_SOURCE_DIR) + "/campaigns/scenarios/fig4_figure8_fixed_arm.yaml");
  base.run.duration = duration;
  base.physics.integrator = Integrator::kDopri5;
  base.physics.rtol = base.physics.atol = 1e-5;
  Scenario soft = base;
  soft.joints.kp /= 10;
  soft.joints.kd /= 10;
  Scenario ark4 = base;  // the joint servo implicit (physics.integrator: ark4)
  ark4.physics.integrator = Integrator::kArk4;
  Scenario nominal = base;
  nominal.physics.plant = PlantKind::kNominal;
  Scenario moving = load_scenario_file(std::string(UAMC_SOURCE_DIR) + "/campaigns/scenarios/fig5_figure8_moving_arm.yaml");
  moving.run.duration = duration;
  moving.physics.integrator = Integrator::kDopri5;
  moving.physics.rtol = moving.physics.atol = 1e-5;
  for (const auto& [label, sc] : {std::pair<const char*, const Scenario&>{"Fig. 4 as shipped", base},
                                  {"Fig. 4, joint gains kp, kd / 10", soft},
                                  {"Fig. 4 on the nominal plant (no arm dynamics)", nominal},
                                  {"Fig. 4 with ark4 (the joint servo implicit)", ark4},
                                  {"Fig. 5 (arm moving)", moving}}) {
    TrialRunner runner;
    const TrialResult r = runner.run(sc);
    std::printf("| %s | %.0f (%.0f) | %.3g |\n", label, r.stats.accepted / duration, r.stats.rejected / duration,
                1e3 * r.stats.max_step);
    std::fflush(stdout);
  }
}

}  // namespace uamc::bench
