// `uamc check`: pass/fail gates on statistics of a campaign result file, for CI.
//
// Requirement grammar:  EXPR OP NUMBER, OP one of < <= > >= == !=, EXPR either
//   STAT(METRIC)    STAT: mean median std min max pNN cvarNN (statistics.h), over the
//                   successful trials; METRIC: a per-trial metric (docs/FORMAT.md)
//   failure_rate    failed trials / done trials
//   failures        number of failed trials
//   trials          number of done trials
#pragma once

#include <string>
#include <vector>

namespace uamc {

struct CheckReport {
  bool all_passed = true;
  std::vector<std::string> lines;  // one per requirement: "PASS p95(rms_pos_err) = 0.031 < 0.05"
};

/// Bad requirements or an incomplete file are InputErrors (exit 2).
CheckReport check_requirements(const std::string& results_path, const std::vector<std::string>& requirements);

}  // namespace uamc
