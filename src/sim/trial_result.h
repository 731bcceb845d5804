// What a trial gives: its outcome, its metrics and the integrator's statistics. Its own
// header so that the loop's pieces (trial_observer.h, dopri5_loop.h) need not include the
// trial runner (trial.h) that uses them.
#pragma once

#include "sim/metrics.h"
#include "sim/outcome.h"

namespace uamc {

/// Work done by the error-controlled loop (physics.integrator: dopri5 or ark4; zero otherwise). Not
/// recorded: for benchmarks and tests.
struct IntegratorStats {
  long accepted = 0, rejected = 0, evaluations = 0;  // steps, and plant + loop evaluations
  double min_step = 0, max_step = 0;                 // s, over accepted steps not cut by an event
};

struct TrialResult {
  TrialOutcome outcome;
  TrialMetrics metrics;
  IntegratorStats stats;
  bool cancelled = false;  // stopped early by the cancel flag: not a result, do not record
};

}  // namespace uamc
