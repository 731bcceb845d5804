// libFuzzer target for the readers of user input: every input is read as a scenario file,
// a campaign file (over the shipped Fig. 5 scenario) and a tuning file (whose campaign is
// looked up among the shipped campaigns). The property: each either loads or is refused
// with an InputError, in bounded time and memory; any other exception, a crash, a leak or
// undefined behaviour (the build adds ASan and UBSan) is a finding.
//
// Build and run: .ci/fuzz.sh [seconds] (docs/TESTING.md, "Sanitizers and fuzzing").
#include <cstddef>
#include <cstdint>
#include <string>

#include "campaign/campaign.h"
#include "config/scenario_yaml.h"
#include "config/yaml_reader.h"
#include "tune/tune_spec.h"

#ifndef UAMC_SOURCE_DIR
#error "UAMC_SOURCE_DIR must name the source tree (for the shipped campaigns)"
#endif

namespace {

const std::string& shipped_scenario() {
  static const std::string text =
      uamc::read_input_file(std::string(UAMC_SOURCE_DIR) + "/campaigns/scenarios/fig5_figure8_moving_arm.yaml");
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)uamc::parse_scenario(uamc::load_yaml_text(text, "fuzz.yaml"), "fuzz.yaml");
  } catch (const uamc::InputError&) {
  }
  try {
    (void)uamc::load_campaign_from_text(text, "fuzz.yaml", shipped_scenario(), "fig5_figure8_moving_arm.yaml");
  } catch (const uamc::InputError&) {
  }
  try {
    (void)uamc::tune::load_tune_from_text(text, "fuzz.yaml", std::string(UAMC_SOURCE_DIR) + "/campaigns");
  } catch (const uamc::InputError&) {
  }
  return 0;
}
