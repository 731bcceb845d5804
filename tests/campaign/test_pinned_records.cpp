// With every realism model off (the default), trial records keep pinned bits: every change
// must leave them unchanged while the realism sections stay at their defaults.
//
// What is pinned: the outcome, its time and every metric of the first four trials of the
// shipped campaign campaigns/ci_smoke.yaml (shortened to 3 s), once with the continuous-time
// loop, once with the sampled-data controller at the physics step and once at four physics
// steps (added at record version 2), and of the first two trials of
// campaigns/fig6_pick_place_authors.yaml (3 s). Metrics are compared by name, so adding a
// metric does not disturb the pin; removing or changing a pinned one does.
//
// The pins carry the record version (kRecordVersion, campaign/result_file.h) they were
// written at. A change of any pinned record fails this test; re-pinning (UAMC_WRITE_PINNED=1)
// is refused while kRecordVersion is the version of the pins, so that records never change
// without a new version (a resume or merge would otherwise mix the two).
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "campaign/campaign.h"
#include "campaign/result_file.h"
#include "sim/trial.h"

using namespace uamc;

namespace {

const std::string kPinned = std::string(UAMC_SOURCE_DIR) + "/tests/campaign/data/pinned_records.txt";

std::string hex(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

// label -> value, for every pinned quantity of every pinned trial.
std::map<std::string, std::string> compute_records() {
  std::map<std::string, std::string> out;
  struct Case {
    const char* campaign;
    const char* label;
    int trials;
    bool sampled;
    int controller_steps;  // sampled: controller.dt in physics steps
  };
  const Case cases[] = {{"ci_smoke.yaml", "ci_smoke", 4, false, 1},
                        {"ci_smoke.yaml", "ci_smoke_sampled", 2, true, 1},
                        {"ci_smoke.yaml", "ci_smoke_sampled4", 2, true, 4},
                        {"fig6_pick_place_authors.yaml", "fig6_authors", 2, false, 1}};
  TrialRunner runner;
  for (const Case& k : cases) {
    CampaignOverrides ov;
    ov.trials = k.trials;
    const Campaign c = load_campaign(std::string(UAMC_SOURCE_DIR) + "/campaigns/" + k.campaign, ov);
    const TrialFactory factory(c);
    for (int i = 0; i < k.trials; ++i) {
      Scenario sc = factory.make(i);
      sc.run.duration = 3.0;
      sc.physics.integrator = Integrator::kRk4;  // pinned under RK4, then the default
      if (k.sampled) {
        sc.controller.sampled = true;
        sc.controller.dt = k.controller_steps * sc.physics.dt;
      }
      const TrialResult r = runner.run(sc);
      const std::string p = std::string(k.label) + "[" + std::to_string(i) + "].";
      out[p + "outcome"] = std::to_string(static_cast<int>(r.outcome.code));
      out[p + "outcome_time"] = hex(r.outcome.time);
      for (int m = 0; m < kNumMetrics; ++m) out[p + kMetricDefs[m].name] = hex(r.metrics[m]);
    }
  }
  return out;
}

}  // namespace

/// The pins: "record_version V" and one "label value" line per pinned quantity.
struct Pins {
  std::int64_t version = -1;
  std::map<std::string, std::string> values;
};

Pins read_pins() {
  Pins p;
  std::ifstream f(kPinned);
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream is(line);
    std::string key, value;
    is >> key >> value;
    if (key.empty()) continue;
    if (key == "record_version") p.version = std::stoll(value);
    else p.values[key] = value;
  }
  return p;
}

TEST_CASE("with every realism model off, trial records are those pinned for this record version",
          "[campaign][pinned]") {
  const auto now = compute_records();
  const Pins pins = read_pins();
  if (std::getenv("UAMC_WRITE_PINNED")) {
    // Records of the pinned version must not change: re-pinning them needs a new version.
    if (pins.version == kRecordVersion && pins.values != now)
      FAIL("the pinned records changed but kRecordVersion is still " << kRecordVersion
                                                                     << ": bump it (campaign/result_file.h), then re-pin");
    std::ofstream f(kPinned);
    f << "record_version " << kRecordVersion << '\n';
    for (const auto& [k, v] : now) f << k << ' ' << v << '\n';
    WARN("wrote " << kPinned);
    return;
  }
  REQUIRE(!pins.values.empty());
  INFO("pins of record version " << pins.version << ", this uamc's record version " << kRecordVersion
                                 << ": a change of records needs a new kRecordVersion (campaign/result_file.h) and new pins "
                                    "(UAMC_WRITE_PINNED=1)");
  CHECK(pins.version == kRecordVersion);
  for (const auto& [key, value] : pins.values) {
    INFO(key);
    const auto it = now.find(key);
    REQUIRE(it != now.end());
    CHECK(it->second == value);
  }
  CHECK(pins.values.size() > 100);
}
