// Trial outcomes: a diverging trial is a recorded outcome with a reason, never a crash.
// Codes are stored in result files (docs/FORMAT.md); never renumber them.
#pragma once

#include <array>
#include <string>

namespace uamc {

enum class Outcome : int {
  kSuccess = 0,
  kNonFiniteState = 1,
  kTiltLimit = 2,
  kPositionErrorLimit = 3,
  kSingularAttitude = 4,
  kSingularThrust = 5,
  kAHatAtBound = 6,
  kControllerNonFinite = 7,
  kNotRun = 8,
  kStepSizeUnderflow = 9,  // physics.integrator dopri5 or ark4: the error control needed a step below physics.min_step
};

inline constexpr std::array<const char*, 10> kOutcomeNames = {
    "success",          "non_finite_state",  "tilt_limit",
    "position_error_limit", "singular_attitude", "singular_thrust",
    "a_hat_at_bound",   "controller_non_finite", "not_run", "step_size_underflow"};

inline const char* outcome_name(Outcome o) { return kOutcomeNames[static_cast<int>(o)]; }

struct TrialOutcome {
  Outcome code = Outcome::kSuccess;
  double time = 0.0;   // simulated time of the failure, or the run length
  std::string reason;  // human-readable detail ("tilt 1.31 rad > limit 1.3 rad at t = 4.2 s")
};

}  // namespace uamc
