// `uamc check --signal`: the gates of signal_gate.h evaluated on the time series a result
// file stores.
//
// - A trace file (uamc sim, uamc replay): on its one trial. A failed trial fails every gate
//   (its series stop at the failure).
// - A campaign file (uamc run with `timeseries:`): on every stored trial that succeeded (the
//   every-n-th rows and the worst-k rows, each trial once); the gate holds when it holds on
//   each, and the line names the worst trial. Failed trials are left out, as in the
//   statistics of `--require` (gate them with failure_rate); the line says how many.
#pragma once

#include <string>
#include <vector>

#include "stats/check_report.h"
#include "common/error.h"

namespace uamc {

namespace storage { class H5File; }

/// Appends one PASS/FAIL line per gate to `rep`; problems (bad gates, unknown signals,
/// empty windows) are appended to `problems`. `format` is the file's root "format".
void check_signals(storage::H5File& f, const std::string& format, const std::vector<std::string>& gates, CheckReport& rep, std::vector<InputProblem>& problems);

}  // namespace uamc
