// The adaptive law's records are those of the code before the Controller interface: the
// file data/adaptive_records.txt was written by this test (UAMC_WRITE_RECORDS=path) on main
// at c162079, before the trial loop was moved onto the Controller interface. Every case of
// the coupled loop (the default, and every shipped campaign) is compared bit for bit:
// outcome, failure time, every metric, a hash of every trace signal over the whole run and
// the full rows every 0.5 s.
//
// The sampled-data cases are compared within 1e-8 (relative, absolute below 1), because
// their arithmetic order changed: the controller's RK4 step over a period ended with four
// incremental additions (x += k1 h/6; x += k2 h/3; ...) and now ends with the one formula
// of common/rk4.h, x + h/6 (k1 + 2 k2 + 2 k3 + k4). That moves x_c by about 1 ulp per
// update, which the closed loop then amplifies; measured at the change: 4.5e-12 (0.5 ms
// period), 1.3e-9 (2 ms, near the adaptation's stiffness limit), 1.3e-13 (nominal plant).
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
/// false -Wrestrict on chains of std::string +).
std::vector<std::string> records(const std::string& name, const Scenario& sc, bool trace) {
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
  int off = 0;
  for (const auto& s : sink.specs) {
    std::vector<double> col;
    for (const auto& row : sink.rows) col.insert(col.end(), row.begin() + off, row.begin() + off + s.width);
    line("signal", s.name, s.width, fnv1a(col));
    off += s.width;
  }
  for (std::size_t i = 0; i < sink.rows.size(); i += 50) {
    std::ostringstream os;
    for (double v : sink.rows[i]) os << ' ' << hex(v);
    line("row", i, os.str().substr(1));
  }
  return out;
}

struct Case {
  std::string name;
  Scenario sc;
  bool trace;
  bool reordered = false;  // sampled-data: compared within kReorderedTolerance
};

constexpr double kReorderedTolerance = 1e-8;

/// A record line of a reordered case against its reference: same words, numbers within the
/// tolerance; signal hashes are not compared (the rows are).
bool close(const std::string& got, const std::string& want) {
  std::istringstream g(got), w(want);
  std::string a, b;
  int word = 0;
  while (true) {
    const bool ga = static_cast<bool>(g >> a), wb = static_cast<bool>(w >> b);
    if (ga != wb) return false;
    if (!ga) return true;
    if (word == 1 && a == "signal") return true;
    if (a != b) {
      if (a.find("0x") == std::string::npos || b.find("0x") == std::string::npos) return false;
      const double x = std::strtod(a.c_str(), nullptr), y = std::strtod(b.c_str(), nullptr);
      if (!(std::abs(x - y) <= kReorderedTolerance * std::max({std::abs(x), std::abs(y), 1.0}))) return false;
    }
    ++word;
  }
}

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
void drop_metrics_added_since(const std::vector<std::string>& want, std::vector<std::string>& got,
                              std::vector<bool>& reordered) {
  std::set<std::string> known;
  for (const auto& l : want)
    if (const std::string m = metric_name(l); !m.empty()) known.insert(m);
  std::vector<std::string> g;
  std::vector<bool> r;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const std::string m = metric_name(got[i]);
    if (!m.empty() && !known.count(m)) continue;
    g.push_back(got[i]);
    r.push_back(reordered[i]);
  }
  got.swap(g);
  reordered.swap(r);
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
  c.push_back({"fig5_sampled", s1, true, true});
  Scenario s4 = shipped("fig5_figure8_moving_arm", 2);
  s4.controller.dt = 4 * s4.physics.dt;
  c.push_back({"fig5_sampled_2ms", s4, true, true});
  Scenario ns = shipped("nominal_figure8", 2);
  ns.controller.sampled = true;
  c.push_back({"nominal_sampled", ns, true, true});
  return c;
}

}  // namespace

TEST_CASE("the adaptive law's metrics and traces equal those before the Controller interface: bit for bit in the coupled loop, within 1e-8 sampled",
          "[sim][records]") {
  std::vector<std::string> got;
  std::vector<bool> reordered;
  for (const Case& c : cases()) {
    const auto r = records(c.name, c.sc, c.trace);
    got.insert(got.end(), r.begin(), r.end());
    reordered.insert(reordered.end(), r.size(), c.reordered);
  }
  if (const char* w = std::getenv("UAMC_WRITE_RECORDS")) {
    std::ofstream o(w);
    for (const auto& l : got) o << l << '\n';
    SUCCEED("wrote " << got.size() << " records to " << w);
    return;
  }
  std::ifstream in(source("tests/campaign/data/adaptive_records.txt"));
  REQUIRE(in);
  std::vector<std::string> want;
  for (std::string l; std::getline(in, l);) want.push_back(l);
  drop_metrics_added_since(want, got, reordered);
  REQUIRE(got.size() == want.size());
  int mismatches = 0, bit_identical = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (got[i] == want[i]) ++bit_identical;
    const bool ok = got[i] == want[i] || (reordered[i] && close(got[i], want[i]));
    if (!ok && ++mismatches <= 10) {
      INFO("expected: " << want[i].substr(0, 300));
      INFO("got:      " << got[i].substr(0, 300));
      CHECK(got[i] == want[i]);
    }
  }
  INFO(bit_identical << " of " << got.size() << " records bit-identical");
  CHECK(mismatches == 0);
}
