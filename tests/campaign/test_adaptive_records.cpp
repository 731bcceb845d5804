// The adaptive law's records, bit for bit: the file data/adaptive_records.txt is written by
// this test (UAMC_WRITE_RECORDS=path) for the record version of campaign/result_file.h. Every
// case, of the coupled loop (the default, and every shipped campaign) and of the sampled-data
// (zero-order hold) loop, is compared: outcome, failure time, every metric, a hash of every
// trace signal over the whole run and the full rows every 0.5 s. A change of these bits must
// bump kRecordVersion and re-pin.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <utility>
#include <sstream>

#include "campaign/campaign.h"
#include "../sim/capture_sink.h"
#include "config/scenario_yaml.h"
#include "sim/trial.h"

using namespace uamc;
using namespace uamc::testing;

namespace {

std::string source(const std::string& rel) { return std::string(UAMC_SOURCE_DIR) + "/" + rel; }

Scenario shipped(const std::string& name, double duration) {
  Scenario sc = load_scenario_file(source("campaigns/scenarios/" + name + ".yaml"));
  sc.run.duration = duration;
  sc.run.log_period = 0.01;
  return sc;
}

std::string hex(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%a", v);
  return b;
}

std::uint64_t fnv1a(const std::vector<double>& v) {
  std::uint64_t h = 1469598103934665603ull;
  for (double x : v) {
    unsigned char b[sizeof(double)];
    std::memcpy(b, &x, sizeof x);
    for (unsigned char c : b) h = (h ^ c) * 1099511628211ull;
  }
  return h;
}

/// One case's records as text lines, in a fixed order (built with streams: g++ 12 reports a
/// false -Wrestrict on chains of std::string +). With `signals` given, only those trace
/// signals are recorded, in trace order (a signal added after the reference was written, such
/// as the controller-state columns xc_*, has no reference value); otherwise every one.
std::vector<std::string> records(const std::string& name, const Scenario& sc, bool trace,
                                 const std::set<std::string>* signals = nullptr) {
  TrialRunner runner;
  CaptureSink sink;
  const TrialResult r = runner.run(sc, trace ? &sink : nullptr);
  std::vector<std::string> out;
  auto line = [&](auto&&... parts) {
    std::ostringstream os;
    os << name;
    ((os << ' ' << parts), ...);
    out.push_back(os.str());
  };
  line("outcome", static_cast<int>(r.outcome.code), hex(r.outcome.time));
  for (int m = 0; m < kNumMetrics; ++m) line("metric", kMetricDefs[m].name, hex(r.metrics[m]));
  if (!trace) return out;
  std::vector<std::pair<int, int>> kept;  // (offset, width) of each recorded signal
  int off = 0;
  for (const auto& s : sink.specs) {
    if (!signals || signals->count(s.name)) {
      std::vector<double> col;
      for (const auto& row : sink.rows) col.insert(col.end(), row.begin() + off, row.begin() + off + s.width);
      line("signal", s.name, s.width, fnv1a(col));
      kept.emplace_back(off, s.width);
    }
    off += s.width;
  }
  for (std::size_t i = 0; i < sink.rows.size(); i += 50) {
    std::ostringstream os;
    for (const auto& [o, w] : kept)
      for (int j = 0; j < w; ++j) os << ' ' << hex(sink.rows[i][static_cast<std::size_t>(o + j)]);
    line("row", i, os.str().substr(1));
  }
  return out;
}

struct Case {
  std::string name;
  Scenario sc;
  bool trace;
};

/// The name of the metric of a record line ("CASE metric NAME VALUE"), or "" for other lines.
std::string metric_name(const std::string& line) {
  std::istringstream is(line);
  std::string name, kind, metric;
  is >> name >> kind >> metric;
  return kind == "metric" ? metric : std::string();
}

/// Metrics are compared by name: a metric added after the reference was written (the
/// realism metrics of issue 9, for instance) has no reference value and is left out; every
/// metric of the reference is still required.
void drop_metrics_added_since(const std::vector<std::string>& want, std::vector<std::string>& got) {
  std::set<std::string> known;
  for (const auto& l : want)
    if (const std::string m = metric_name(l); !m.empty()) known.insert(m);
  std::vector<std::string> g;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const std::string m = metric_name(got[i]);
    if (!m.empty() && !known.count(m)) continue;
    g.push_back(got[i]);
  }
  got.swap(g);
}

std::vector<Case> cases() {
  std::vector<Case> c;
  // ci_smoke: every trial of the shipped CI campaign (Bullet, moving arm, dispersed).
  const Campaign smoke = load_campaign(source("campaigns/ci_smoke.yaml"));
  const TrialFactory f(smoke);
  for (std::int64_t i = 0; i < smoke.n_trials; ++i) c.push_back({"ci_smoke/" + std::to_string(i), f.make(i), false});  // NOLINT
  // Full traces of the paper's three scenarios (Bullet) and the nominal check.
  c.push_back({"fig4", shipped("fig4_figure8_fixed_arm", 3), true});
  c.push_back({"fig5", shipped("fig5_figure8_moving_arm", 3), true});
  c.push_back({"fig6", shipped("fig6_pick_and_place", 30), true});  // the grasp is at 29 s
  c.push_back({"nominal", shipped("nominal_figure8", 5), true});
  Scenario ex = shipped("nominal_figure8", 2);
  ex.controller.omega_d_dot = OmegaDotMode::kExact;
  c.push_back({"nominal_exact", ex, true});
  Scenario fd = shipped("fig5_figure8_moving_arm", 2);
  fd.controller.omega_d_dot = OmegaDotMode::kFilteredDifference;
  c.push_back({"fig5_filtered_difference", fd, true});
  // Sampled-data (zero-order hold) modes.
  Scenario s1 = shipped("fig5_figure8_moving_arm", 2);
  s1.controller.sampled = true;
  c.push_back({"fig5_sampled", s1, true});
  Scenario s4 = shipped("fig5_figure8_moving_arm", 2);
  s4.controller.dt = 4 * s4.physics.dt;
  c.push_back({"fig5_sampled_2ms", s4, true});
  Scenario ns = shipped("nominal_figure8", 2);
  ns.controller.sampled = true;
  c.push_back({"nominal_sampled", ns, true});
  for (Case& k : c) k.sc.physics.integrator = Integrator::kRk4;  // pinned under RK4, then the default
  return c;
}

}  // namespace

TEST_CASE("the adaptive law's records, coupled and sampled, are those pinned for this record version, bit for bit",
          "[sim][records]") {
  if (const char* w = std::getenv("UAMC_WRITE_RECORDS")) {
    std::ofstream o(w);
    std::size_t n = 0;
    for (const Case& c : cases())
      for (const auto& l : records(c.name, c.sc, c.trace)) o << l << '\n', ++n;
    SUCCEED("wrote " << n << " records to " << w);
    return;
  }
  std::ifstream in(source("tests/campaign/data/adaptive_records.txt"));
  REQUIRE(in);
  std::vector<std::string> want;
  std::map<std::string, std::set<std::string>> signals;  // case -> its reference's signals
  for (std::string l; std::getline(in, l);) {
    std::istringstream is(l);
    std::string name, kind, signal;
    if (is >> name >> kind >> signal && kind == "signal") signals[name].insert(signal);
    want.push_back(l);
  }
  std::vector<std::string> got;
  for (const Case& c : cases()) {
    const auto r = records(c.name, c.sc, c.trace, &signals[c.name]);
    got.insert(got.end(), r.begin(), r.end());
  }
  drop_metrics_added_since(want, got);
  REQUIRE(got.size() == want.size());
  int mismatches = 0, bit_identical = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (got[i] == want[i]) ++bit_identical;
    const bool ok = got[i] == want[i];
    if (!ok && ++mismatches <= 10) {
      INFO("expected: " << want[i].substr(0, 300));
      INFO("got:      " << got[i].substr(0, 300));
      CHECK(got[i] == want[i]);
    }
  }
  INFO(bit_identical << " of " << got.size() << " records bit-identical");
  CHECK(mismatches == 0);
}
