// `uamc check`: pass/fail gates on statistics of a campaign result file, for CI.
//
// Requirements: the expressions of stat_expr.h (STAT(METRIC) OP NUMBER, failure_rate,
// failures, trials, and confidence bounds halfwidthNN/upperNN/lowerNN(...)), evaluated over
// the file's trials; statistics of a metric over the successful ones. Signal gates
// (signal_gate.h) on the stored time series of a campaign or trace file (signal_check.h).
#pragma once

#include <string>
#include <vector>

#include "stats/check_report.h"

namespace uamc {

/// Bad requirements or gates, or an incomplete file, are InputErrors (exit 2). Requirements
/// need a campaign file; signal gates take a campaign or a trace file.
CheckReport check_requirements(const std::string& results_path, const std::vector<std::string>& requirements,
                               const std::vector<std::string>& signal_gates = {});

}  // namespace uamc
