// With every realism model off (the default), trial records keep pinned bits. The pinned
// values in data/pinned_records.txt are written by this test (UAMC_WRITE_PINNED=1) for the
// record version of campaign/result_file.h (kRecordVersion). A change of any record's bits
// must bump that version and re-pin; every other change must leave them unchanged while the
// realism sections stay at their defaults.
//
// What is pinned: the outcome, its time and every metric of the first four trials of the
// shipped campaign campaigns/ci_smoke.yaml (shortened to 3 s), once with the continuous-time
// loop and once with the sampled-data controller at the physics step, and of the first two trials of
// campaigns/fig6_pick_place_authors.yaml (3 s). Metrics are compared by name, so adding a
// metric does not disturb the pin; removing or changing a pinned one does.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "campaign/campaign.h"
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
  };
  const Case cases[] = {{"ci_smoke.yaml", "ci_smoke", 4, false},
                        {"ci_smoke.yaml", "ci_smoke_sampled", 2, true},
                        {"fig6_pick_place_authors.yaml", "fig6_authors", 2, false}};
  TrialRunner runner;
  for (const Case& k : cases) {
    CampaignOverrides ov;
    ov.trials = k.trials;
    const Campaign c = load_campaign(std::string(UAMC_SOURCE_DIR) + "/campaigns/" + k.campaign, ov);
    const TrialFactory factory(c);
    for (int i = 0; i < k.trials; ++i) {
      Scenario sc = factory.make(i);
      sc.run.duration = 3.0;
      sc.physics.integrator = BulletIntegrator::kRk4;  // pinned under RK4, then the default
      if (k.sampled) {
        sc.controller.sampled = true;
        sc.controller.dt = sc.physics.dt;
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

TEST_CASE("with every realism model off, trial records keep the bits pinned before the models existed",
          "[campaign][pinned]") {
  const auto now = compute_records();
  if (std::getenv("UAMC_WRITE_PINNED")) {
    std::ofstream f(kPinned);
    for (const auto& [k, v] : now) f << k << ' ' << v << '\n';
    WARN("wrote " << kPinned);
    return;
  }
  std::ifstream f(kPinned);
  REQUIRE(f.good());
  std::string line;
  int n = 0;
  while (std::getline(f, line)) {
    std::istringstream is(line);
    std::string key, value;
    is >> key >> value;
    if (key.empty()) continue;
    ++n;
    INFO(key);
    const auto it = now.find(key);
    REQUIRE(it != now.end());
    CHECK(it->second == value);
  }
  CHECK(n > 100);
}
