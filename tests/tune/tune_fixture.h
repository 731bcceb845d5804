// Small tuning problems for the tune tests: the nominal plant, 4 s, 1 ms step, 4 trials per
// candidate, in a temporary folder with the scenario `s.yaml` and the campaign `c.yaml`.
#pragma once

#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "campaign/interrupt.h"
#include "tune/tuner.h"

namespace uamc::tune::testing {

namespace fs = std::filesystem;

inline const char* kScenario = R"(name: small
physics: {plant: nominal, dt: 0.001}
controller: {dt: 0.001}
disturbance: {force_w: [0.3, 0.3, 0.3]}
initial: {p_w: [-1, 1, -0.5]}
run: {duration: 4}
)";

inline const char* kCampaign = R"(name: small_campaign
scenario: s.yaml
trials: 4
seed: 11
design: latin_hypercube
dispersions:
  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: disturbance.force_w, distribution: uniform, lo: -0.5, hi: 0.5}
)";

inline std::string temp_dir() {
  char tmpl[] = "/tmp/uamc_tune_test_XXXXXX";
  const char* d = mkdtemp(tmpl);
  REQUIRE(d != nullptr);
  return d;
}

inline void write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

/// A folder with the scenario, the campaign and a tuning file `t.yaml` of the given text.
struct Problem {
  std::string dir = temp_dir();
  explicit Problem(const std::string& tune_text) {
    write(dir + "/s.yaml", kScenario);
    write(dir + "/c.yaml", kCampaign);
    write(dir + "/t.yaml", tune_text);
  }
  ~Problem() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  TuneSpec spec() const { return load_tune_file(dir + "/t.yaml"); }
  std::string out(const char* name) const { return dir + "/" + name; }
};

/// The problems of an InputError thrown by loading `tune_text` (empty when it loads).
inline std::vector<InputProblem> problems_of(const std::string& tune_text) {
  Problem p(tune_text);
  try {
    (void)p.spec();
  } catch (const InputError& e) {
    return e.problems();
  }
  return {};
}

inline TuneSummary tune_to(const TuneSpec& spec, const std::string& out, bool resume = false, int threads = 2,
                    std::function<void(std::int64_t)> hook = {}) {
  TuneOptions o;
  o.output = out;
  o.resume = resume;
  o.threads = threads;
  o.progress = false;
  o.on_evaluation = std::move(hook);
  o.cancel = &interrupt_flag();  // the tests interrupt through the process flag, as the CLI does
  return run_tune(spec, o);
}

}  // namespace uamc::tune::testing
