// A law's telemetry as one table: each row names a trace signal (SignalSpec) and writes its
// values from a view of one evaluation, so the names (telemetry_signals()) and the values
// (evaluate(..., telemetry)) come from the same list and cannot drift apart.
#pragma once

#include <vector>

#include "common/signal.h"

namespace uamc {

template <class View>
struct TelemetryRow {
  SignalSpec spec;
  void (*put)(const View&, double*);  // writes spec.width values
};

/// The signal specs of a table, in order.
template <class View>
std::vector<SignalSpec> telemetry_specs(const std::vector<TelemetryRow<View>>& table) {
  std::vector<SignalSpec> r;
  for (const auto& row : table) r.push_back(row.spec);
  return r;
}

/// Writes every row's values for `view`, concatenated in table order.
template <class View>
void write_telemetry(const std::vector<TelemetryRow<View>>& table, const View& view, double* out) {
  for (const auto& row : table) {
    row.put(view, out);
    out += row.spec.width;
  }
}

/// Copies the components of a fixed-size Eigen vector to o[0..size).
template <class V>
void put_components(const V& v, double* o) {
  for (int i = 0; i < v.size(); ++i) o[i] = v(i);
}

}  // namespace uamc
