// Single-trial trace files (`uamc sim`, `uamc replay`): layout `uamc-trace` of
// docs/FORMAT.md.
#pragma once

#include <string>

#include "model/scenario.h"
#include "sim/trial.h"

namespace uamc {

/// Runs one trial with full time series and writes the trace file atomically.
TrialResult write_trace_file(const std::string& path, bool overwrite, const Scenario& sc,
                             const std::string& scenario_source);

/// Writes the /metrics group of a trace (metrics as attributes, outcome, reason, time).
namespace storage { class H5File; }
void write_metrics_group(storage::H5File& f, const std::string& group, const TrialResult& r);

}  // namespace uamc
