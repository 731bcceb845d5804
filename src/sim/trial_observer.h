// What a trial does at each sample instant, whatever integrator produced the state: the trace
// row, the failure limits and the metrics. The fixed-step loop (sim/trial.cpp) samples at
// every physics step; the error-controlled loop (sim/error_controlled_loop.h) samples its dense output
// on the same grid t_k = k · physics.dt, so metrics and logs do not depend on its steps.
#pragma once

#include <string>
#include <vector>

#include "control/controller.h"
#include "model/scenario.h"
#include "plant/plant.h"
#include "reference/reference.h"
#include "sim/metrics.h"
#include "sim/plant_side.h"
#include "sim/trace_sink.h"
#include "sim/trial_result.h"

namespace uamc {

/// What the loop computed at one sample instant t.
struct TrialSample {
  double t;
  const PlantState& st;
  const RefSample& r;
  const ArmRefSample& ar;
  const PlantInput& in;    // the inputs applied at t
  const ControlOutput& out;  // the controller's output at t
  const ActuatorSample& act;
  bool attached;
  const double* xc;  // the controller's state x_c at its evaluation for t (num_states() values)
};

class TrialObserver {
 public:
  /// `row` is the runner's reusable trace row (resized here when `sink` is set).
  TrialObserver(const Scenario& sc, const Controller& c, const PlantSide& side, TraceSink* sink,
                std::vector<double>& row);
  /// Where the controller writes its telemetry at a logged sample (null without a sink).
  double* telemetry() const { return telemetry_; }
  bool logging() const { return sink_ != nullptr; }
  /// Appends the trace row when `log_now`, checks the failure limits on the state at s.t (a
  /// failure is written to `res` and false returned) and, unless `last`, adds the sample to
  /// the metrics with weight dt (the rectangle rule of docs/FORMAT.md).
  bool observe(const TrialSample& s, bool log_now, bool last, double dt, TrialResult& res);
  TrialMetrics finish(double t_end) const { return acc_.finish(t_end); }
  void end() const;

 private:
  const Scenario& sc_;
  const PlantSide& side_;
  TraceSink* sink_;
  std::vector<double>& row_;
  double* telemetry_ = nullptr;
  int head_w_ = 0, tel_w_ = 0, tail_w_ = 0, xc_w_ = 0;
  MetricsAccumulator acc_;
  double bound_time_ = 0;  // how long â has been at its bound, s
};

/// The recorded failure at t.
void fail_trial(TrialResult& res, Outcome code, double t, std::string why);
/// A controller fault as a recorded failure (with what of x_c explains it and the tilt).
void fail_controller_fault(TrialResult& res, const Controller& c, ControllerFault f, double t, const double* xc,
                           const Mat3& R_WB);

}  // namespace uamc
