// One closed-loop trial: plant + controller + arm joint loop + references + metrics.
#pragma once

#include <atomic>
#include <memory>

#include "control/controller.h"
#include "model/scenario.h"
#include "plant/plant.h"
#include "plant/wind.h"
#include "sensing/sensors.h"
#include "sim/trace_sink.h"
#include "sim/trial_result.h"
#include "sim/truth.h"

namespace uamc {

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
