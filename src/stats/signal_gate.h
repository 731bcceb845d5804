// Requirement gates on stored time series (`uamc check --signal`, docs/CHECKS.md, "Using uamc in
// your CI"): time-domain bounds that a statistic of per-trial metrics cannot express.
//
//   gate    := FUNC "(" SIG [ "," T0 "," T1 ] ")" OP NUMBER
//            | [ "abs(" ] SIG [ ")" ] OP "envelope(" T ":" B { "," T ":" B } ")"
//   FUNC    := max | min | maxabs | final | overshoot
//   SIG     := NAME [ "[" INDEX "]" ] [ "@" CONTROLLER ]
//   OP      := < <= > >=
//   T0, T1  := NUMBER (seconds) | end     the window, both ends included (default: all)
//
// NAME is a stored signal (docs/FORMAT.md trace signals) or `tilt`, the angle between the
// body and world z axes, acos(R_WB[2][2]) = acos(cos(roll) cos(pitch)), derived from `rpy`
// (or `quat`) as the max_tilt metric does. A vector signal needs its component index.
//
// Over the samples of the window:
//   max, min, maxabs   the largest value, the smallest, the largest |value|
//   final              the value at the last sample
//   overshoot          the step-response overshoot as a fraction, as MATLAB's stepinfo
//                      defines it: max(0, max_t s·(y(t) − y_f)) / |y_f − y_0|, y_0 and y_f the
//                      first and last samples, s = sign(y_f − y_0); undefined (NaN, a FAIL)
//                      when y_f = y_0
//   envelope           a piecewise-linear bound b(t) through the points (T, B), T strictly
//                      increasing (the last may be `end`); the gate holds when y(t) OP b(t) at
//                      every sample with T_first <= t <= T_last. Its value is the worst margin
//                      y − b (the largest for < <=, the smallest for > >=).
//
// Numbers are read by the one number parser (config/number.h).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace uamc {

struct SignalGate {
  std::string text;        // as given
  std::string func;        // max min maxabs final overshoot envelope
  std::string signal;      // stored signal name or "tilt"
  int component = -1;      // index into a vector signal, -1 for none
  bool abs = false;        // envelope of |y|
  std::string controller;  // "@NAME" of a paired campaign ("" = the only one)
  double t0 = 0, t1 = 0;   // window (func != envelope); see has_window
  bool has_window = false;
  bool t1_end = true;      // the window (or the envelope) runs to the end of the series
  std::string op;
  double bound = 0;                                 // func != envelope
  std::vector<std::pair<double, double>> envelope;  // (t, b); the last t unused when t1_end
  std::string signal_text() const;                  // e.g. "p[2]@adaptive"
  /// True when larger values are worse (ops < and <=).
  bool upper() const { return op[0] == '<'; }
};

/// Parses one gate; `where` names its source in messages (e.g. "--signal"). InputError with
/// the column of the problem.
SignalGate parse_signal_gate(const std::string& text, const std::string& where);

/// The parsed gate as one JSON object, for plots of the bound (`uamc check --gate-geometry`,
/// analysis/report_gates.py): text, func, signal, component (-1: none), abs, controller, op,
/// and either bound, t0, t1 (null: no window / the end) or envelope [[t, b], ...] (t null:
/// the end of the series).
std::string gate_geometry_json(const SignalGate& g);

/// A gate's value on one series: `value` OP bound (for an envelope, the worst margin y − b,
/// compared with 0), at time `t` (NaN when the value has no time, e.g. overshoot undefined).
struct GateValue {
  double value = 0;
  double t = 0;
  bool holds = false;
  std::string note;  // why the value is undefined, "" otherwise
};

/// Evaluates a gate on samples y(t) (t increasing). A window without samples is an
/// InputError naming the gate; non-finite samples in the window give a FAIL with a note.
GateValue evaluate_gate(const SignalGate& g, const std::vector<double>& t, const std::vector<double>& y);

}  // namespace uamc
