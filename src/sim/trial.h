// One closed-loop trial: plant + controller + arm joint loop + references + metrics.
#pragma once

#include <atomic>
#include <memory>

#include "control/controller.h"
#include "model/scenario.h"
#include "plant/plant.h"
#include "plant/wind.h"
#include "sensing/sensors.h"
#include "sim/metrics.h"
#include "sim/outcome.h"
#include "sim/trace_sink.h"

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

/// The constants of model (4) that the scenario implies (plant/nominal_plant.h,
/// nominal_constants), as the controller's TrueParameters: used for V4,ψ in traces (on the
/// Bullet plant they are the lumped-mass approximation) and by the exact-ω̇_d oracle.
TrueParameters scenario_truth(const Scenario& sc, bool payload_attached);

/// True when the true a = 1/m of model (4) (with and, in pick-and-place, without the
/// payload) lies outside [controller.a_min, controller.a_max]: the adaptive law's theorem
/// then does not apply (the projection holds â at a bound). Recorded as the metric
/// `a_outside_bounds`.
bool a_outside_bounds(const Scenario& sc);

/// A per-thread workspace: owns one plant of each kind and reuses them across trials.
class TrialRunner {
 public:
  TrialRunner();
  ~TrialRunner();
  /// Runs the scenario to its end or its first failure. `sink` may be null (no logging).
  /// `cancel`, when given, is polled every 1000 steps (dopri5: every 64 accepted steps); a cancelled trial returns with
  /// `cancelled` set (an interrupted campaign abandons its trials in flight).
  TrialResult run(const Scenario& sc, TraceSink* sink = nullptr, const std::atomic<bool>* cancel = nullptr);

 private:
  std::unique_ptr<Plant> bullet_, nominal_;
  WindField wind_;  // the trial's wind realisation (storage reused across trials)
  Sensors sensors_;
  std::vector<double> row_;
};

}  // namespace uamc
