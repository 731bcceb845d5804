// What a trial gives: its outcome, its metrics and the integrator's statistics. Its own
// header so that the loop's pieces (trial_observer.h, error_controlled_loop.h) need not include the
// trial runner (trial.h) that uses them.
#pragma once

#include "integrate/adaptive_driver.h"
#include "sim/metrics.h"
#include "sim/outcome.h"

namespace uamc {

/// Work done by the error-controlled loop (physics.integrator: dopri5 or ark4; zero otherwise):
/// steps, plant + loop evaluations, and the step sizes over steps not cut by an event. Not
/// recorded: for benchmarks and tests.
using IntegratorStats = StepStatistics;

struct TrialResult {
  TrialOutcome outcome;
  TrialMetrics metrics;
  IntegratorStats stats;
  bool cancelled = false;  // stopped early by the cancel flag: not a result, do not record
};

}  // namespace uamc
