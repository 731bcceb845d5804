// The outcome of `uamc check`: one PASS/FAIL line per requirement or gate (campaign/check.h
// evaluates requirements, stats/signal_check.h the signal gates).
#pragma once

#include <string>
#include <vector>

namespace uamc {

struct CheckReport {
  bool all_passed = true;
  std::vector<std::string> lines;  // one per requirement: "PASS p95(rms_pos_err) = 0.031 < 0.05"
};

}  // namespace uamc
