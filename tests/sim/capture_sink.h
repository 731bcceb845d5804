#pragma once

#include <string>
#include <vector>

#include "sim/trace_sink.h"

namespace uamc::testing {

/// Keeps every logged row in memory, with column lookup by signal name.
class CaptureSink final : public TraceSink {
 public:
  void begin(const std::vector<SignalSpec>& s) override {
    specs = s;
    width = 0;
    for (const auto& x : s) width += x.width;
    rows.clear();
  }
  void append(const double* row) override { rows.emplace_back(row, row + width); }
  void end() override {}
  int column(const std::string& name) const {
    int off = 0;
    for (const auto& s : specs) {
      if (s.name == name) return off;
      off += s.width;
    }
    return -1;
  }
  /// Value of signal `name` (component k) at the first sample with t >= t0.
  double at(const std::string& name, double t0, int k = 0) const {
    for (const auto& r : rows)
      if (r[0] >= t0 - 1e-12) return r[column(name) + k];
    return rows.back()[column(name) + k];
  }
  /// Max of |signal| over [t0, t1].
  double max_abs(const std::string& name, double t0, double t1) const {
    double m = 0;
    for (const auto& r : rows)
      if (r[0] >= t0 && r[0] <= t1) m = std::max(m, std::abs(r[column(name)]));
    return m;
  }
  std::vector<SignalSpec> specs;
  std::vector<std::vector<double>> rows;
  int width = 0;
};

}  // namespace uamc::testing
