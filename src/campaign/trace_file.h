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

namespace storage { class H5File; }

/// Writes the /metrics group of a trace: one attribute per metric, the metric table's
/// names, units and descriptions (attributes names, units, descriptions, in table order),
/// outcome, reason, time.
void write_metrics_group(storage::H5File& f, const std::string& group, const TrialResult& r);

/// Writes `group` (e.g. /derived) with the facts of a resolved scenario that the analysis
/// needs and must not re-derive (docs/FORMAT.md, "Derived facts"): the scenario name, the
/// true a = 1/m of model (4) without and with the payload, and the metric window.
void write_derived_facts(storage::H5File& f, const std::string& group, const Scenario& sc);

}  // namespace uamc
