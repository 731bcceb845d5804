// Signal gates of `uamc check --signal` (stats/signal_gate.h, signal_check.h): each
// function against a series with a known answer, the strict grammar, and the derived tilt
// against the trial's own max_tilt metric.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <numbers>

#include "campaign/check.h"
#include "stats/signal_gate.h"
#include "campaign/trace_file.h"
#include "common/error.h"
#include "config/scenario_yaml.h"
#include "sim/metrics.h"
#include "sim/outcome.h"
#include "campaign/campaign_fixture.h"

using namespace uamc;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

std::vector<double> grid(double t_end, double dt) {
  std::vector<double> t;
  for (int i = 0; i * dt <= t_end + 1e-12; ++i) t.push_back(i * dt);
  return t;
}

GateValue eval(const std::string& text, const std::vector<double>& t, const std::vector<double>& y) {
  return evaluate_gate(parse_signal_gate(text, "--signal"), t, y);
}

std::string parse_error(const std::string& text) {
  try {
    parse_signal_gate(text, "--signal");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("max, min and maxabs of a damped sine over a window are its known extrema", "[signal_gate]") {
  // y = e^{-t/10} sin t: y' = 0 where tan t = 10, i.e. at t* = atan 10 (a maximum) and t* + pi
  // (a minimum, smaller in magnitude by e^{-pi/10}).
  const auto t = grid(10, 1e-4);
  std::vector<double> y;
  for (double ti : t) y.push_back(std::exp(-ti / 10) * std::sin(ti));
  const double ts = std::atan(10.0), peak = std::exp(-ts / 10) * std::sin(ts);
  const GateValue mx = eval("max(pos_err) < 2", t, y);
  CHECK_THAT(mx.value, WithinAbs(peak, 1e-8));
  CHECK_THAT(mx.t, WithinAbs(ts, 1e-4));
  CHECK(mx.holds);
  const GateValue mn = eval("min(pos_err, 2, 6) > -1", t, y);
  CHECK_THAT(mn.value, WithinAbs(-peak * std::exp(-std::numbers::pi / 10), 1e-8));
  CHECK_THAT(mn.t, WithinAbs(ts + std::numbers::pi, 1e-4));
  CHECK(mn.holds);
  // On [0, 4] the minimum is at the window's end (y still falling there).
  CHECK_THAT(eval("min(pos_err, 2, 4) > -1", t, y).value, WithinAbs(std::exp(-0.4) * std::sin(4.0), 1e-12));
  const GateValue ma = eval("maxabs(pos_err, 3, end) <= 0.5", t, y);
  CHECK_THAT(ma.value, WithinAbs(peak * std::exp(-std::numbers::pi / 10), 1e-8));
  CHECK_FALSE(ma.holds);
  CHECK_THAT(eval("final(pos_err, 0, 5) > 0", t, y).value, WithinAbs(std::exp(-0.5) * std::sin(5.0), 1e-12));
}

TEST_CASE("overshoot of a second-order step response is exp(-pi zeta / sqrt(1 - zeta^2))", "[signal_gate]") {
  // y = 1 - e^{-zeta w t} (cos(w_d t) + zeta / sqrt(1 - zeta^2) sin(w_d t)), w_d = w sqrt(1 - zeta^2):
  // the unit step response of w^2 / (s^2 + 2 zeta w s + w^2), peak 1 + exp(-pi zeta / sqrt(1 - zeta^2)).
  for (const double zeta : {0.2, 0.5, 0.7}) {
    const double w = 2.0, wd = w * std::sqrt(1 - zeta * zeta);
    const auto t = grid(30, 1e-3);
    std::vector<double> y;
    for (double ti : t)
      y.push_back(1 - std::exp(-zeta * w * ti) * (std::cos(wd * ti) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * ti)));
    const double want = std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
    const GateValue v = eval("overshoot(p[2]) < 0.5", t, y);
    CHECK_THAT(v.value, WithinRel(want, 1e-5));
    CHECK_THAT(v.t, WithinAbs(std::numbers::pi / wd, 2e-3));  // the peak time
    CHECK(v.holds == (want < 0.5));
    // A falling step (negated) has the same overshoot.
    for (double& yi : y) yi = -yi;
    CHECK_THAT(eval("overshoot(p[2]) < 0.5", t, y).value, WithinRel(want, 1e-5));
  }
}

TEST_CASE("overshoot without a step is undefined and fails, naming why", "[signal_gate]") {
  const auto t = grid(1, 0.1);
  const GateValue v = eval("overshoot(u) < 1", t, std::vector<double>(t.size(), 3.0));
  CHECK(std::isnan(v.value));
  CHECK_FALSE(v.holds);
  CHECK_THAT(v.note, Contains("no step"));
}

TEST_CASE("an envelope is linear between its breakpoints and bounds only its own span", "[signal_gate]") {
  const auto t = grid(10, 0.5);
  const std::vector<double> y(t.size(), 0.5);
  // b(t) = 1 - t/10 on [0, 10]: the margin y - b = t/10 - 0.5 is worst at t = 10 (+0.5).
  const GateValue full = eval("pos_err <= envelope(0: 1, 10: 0)", t, y);
  CHECK_THAT(full.value, WithinAbs(0.5, 1e-12));
  CHECK_THAT(full.t, WithinAbs(10.0, 1e-12));
  CHECK_FALSE(full.holds);
  // On [0, 4] the bound stays >= 0.6: worst margin -0.1 at t = 4.
  const GateValue part = eval("pos_err <= envelope(0: 1, 4: 0.6)", t, y);
  CHECK_THAT(part.value, WithinAbs(-0.1, 1e-12));
  CHECK(part.holds);
  // `end` is the last sample (10 s); three breakpoints; a lower envelope on |y|.
  CHECK_THAT(eval("pos_err < envelope(0: 2, 5: 1, end: 0.6)", t, y).value, WithinAbs(-0.1, 1e-12));
  const GateValue lower = eval("abs(pos_err) >= envelope(0: 0, end: 0.4)", t, y);
  CHECK_THAT(lower.value, WithinAbs(0.1, 1e-12));
  CHECK(lower.holds);
}

TEST_CASE("a gate whose window holds no sample is refused, naming the series span", "[signal_gate]") {
  const auto t = grid(2, 0.1);
  const std::vector<double> y(t.size(), 0.0);
  CHECK_THROWS_WITH(eval("max(pos_err, 5, 8) < 1", t, y), Contains("spans [0, 2] s"));
}

TEST_CASE("a non-finite sample in the window fails the gate", "[signal_gate]") {
  std::vector<double> t = {0, 1, 2}, y = {0, std::nan(""), 0};
  const GateValue v = eval("max(pos_err) < 1", t, y);
  CHECK_FALSE(v.holds);
  CHECK(v.note == "non-finite sample");
  CHECK(eval("max(pos_err, 2, end) < 1", t, y).holds);  // outside the window it is not looked at
}

TEST_CASE("signal gates are parsed strictly, naming the column", "[signal_gate]") {
  CHECK_THAT(parse_error("max(pos_err, 5) < 1"), Contains("--signal:1:15"));
  CHECK_THAT(parse_error("max(pos_err, 5) < 1"), Contains("expected ','"));
  CHECK_THAT(parse_error("max(pos_err) == 1"), Contains("one-sided"));
  CHECK_THAT(parse_error("max(pos_err) < 0.05.9"), Contains("--signal:1:16"));
  CHECK_THAT(parse_error("max(pos_err) < 1 x"), Contains("unexpected text"));
  CHECK_THAT(parse_error("max(p[x]) < 1"), Contains("component index"));
  CHECK_THAT(parse_error("max(pos_err, 5, 2) < 1"), Contains("greater than its start"));
  CHECK_THAT(parse_error("max(pos_err, -1, 2) < 1"), Contains(">= 0"));
  CHECK_THAT(parse_error("pos_err < envelope(5: 1, 2: 0)"), Contains("strictly increasing"));
  CHECK_THAT(parse_error("pos_err < envelope(0: 1, end: 0, 9: 1)"), Contains("after 'end'"));
  CHECK_THAT(parse_error("pos_err < envelope(0: 1)"), Contains("two breakpoints"));
  CHECK_THAT(parse_error("pos_err < 0.3"), Contains("envelope"));
  CHECK_THAT(parse_error("mean(pos_err) < 1"), Contains("unknown function 'mean'"));
  CHECK(parse_error("max(p[2]@adaptive, 0, end) <= 1e-1").empty());
  const SignalGate g = parse_signal_gate("max(p[2]@adaptive, 0, end) <= 1e-1", "--signal");
  CHECK(g.signal_text() == "p[2]@adaptive");
  CHECK(g.bound == 0.1);
}

TEST_CASE("tilt derived from a trace's rpy has the maximum the trial's max_tilt metric records", "[signal_gate]") {
  const std::string dir = uamc::testing::temp_dir();
  const std::string path = dir + "/tilt.h5";
  const std::string scenario = dir + "/s.yaml";
  std::ofstream(scenario) << uamc::testing::kScenario;
  // Every physics step logged, so the trace holds every sample the metric saw.
  const Scenario sc = load_scenario_file(scenario, std::vector<std::string>{"run.log_period=0"});
  const TrialResult r = write_trace_file(path, true, sc, "");
  REQUIRE(r.outcome.code == Outcome::kSuccess);
  const double max_tilt = r.metrics[metric_index("max_tilt")];
  REQUIRE(max_tilt > 1e-3);
  std::ostringstream gate;
  gate.precision(17);
  gate << "max(tilt) <= " << max_tilt * (1 + 1e-9);
  const CheckReport pass = check_requirements(path, {}, {gate.str()});
  CHECK(pass.all_passed);
  std::ostringstream tight;
  tight.precision(17);
  tight << "max(tilt) <= " << max_tilt * (1 - 1e-9);
  const CheckReport miss = check_requirements(path, {}, {tight.str()});
  CHECK_FALSE(miss.all_passed);
  REQUIRE(miss.lines.size() == 1);
  CHECK_THAT(miss.lines[0], Contains("FAIL max(tilt)"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("the gate geometry JSON holds the parsed window, bound and envelope at full precision", "[signal_gate]") {
  const std::string w = gate_geometry_json(parse_signal_gate("maxabs(p[2]@adaptive, 5, end) <= 0.1", "--signal"));
  CHECK_THAT(w, Contains("\"func\": \"maxabs\""));
  CHECK_THAT(w, Contains("\"signal\": \"p\", \"component\": 2"));
  CHECK_THAT(w, Contains("\"controller\": \"adaptive\""));
  CHECK_THAT(w, Contains("\"bound\": 0.10000000000000001, \"t0\": 5, \"t1\": null"));  // 0.1 to 17 digits
  CHECK_THAT(gate_geometry_json(parse_signal_gate("max(tilt) < 0.3", "--signal")), Contains("\"t0\": null, \"t1\": null"));
  CHECK_THAT(gate_geometry_json(parse_signal_gate("final(psi, 2, 7.5) > -1", "--signal")), Contains("\"t0\": 2, \"t1\": 7.5"));
  const std::string e = gate_geometry_json(parse_signal_gate("abs(yaw_err) < envelope(0: 2, 3: 0.5, end: 0.25)", "--signal"));
  CHECK_THAT(e, Contains("\"abs\": true"));
  CHECK_THAT(e, Contains("\"envelope\": [[0, 2], [3, 0.5], [null, 0.25]]"));
  const std::string f = gate_geometry_json(parse_signal_gate("pos_err < envelope(0: 2, 9: 0.5)", "--signal"));
  CHECK_THAT(f, Contains("\"envelope\": [[0, 2], [9, 0.5]]"));
}
