// The adaptive-step driver (integrate/adaptive_driver.h): steps end exactly on their stop, a
// step too long for the tolerance is rejected and retried shorter, the solution then meets
// the tolerance, and a step that must fall below min_step ends the solve with the reason.
#include <catch2/catch.hpp>

#include <cmath>

#include "integrate/adaptive_driver.h"
#include "integrate/ark43.h"

using namespace uamc;

namespace {

using Y1 = Eigen::Matrix<double, 1, 1>;

// y' = −λ y, y(0) = 1: exact solution exp(−λ t). `fail_after`: stage evaluations after which
// every stage fails (as a controller fault does).
struct Decay {
  double lambda = 1.0;
  long evaluations = 0, fail_after = -1;
  bool failing = false;
  Y1 operator()(double, const Y1& y) {
    ++evaluations;
    if (fail_after >= 0 && evaluations > fail_after) failing = true;
    return -lambda * y;
  }
  void begin_attempt() { failing = false; }
  bool failed() const { return failing; }
};

// Solves to t_end through the given stops; returns y(t_end) and counts how many accepted
// steps ended exactly on a stop.
template <class Method>
Y1 solve(Method& m, Decay& f, const StepTolerances& tol, double h0, std::vector<double> stops, double t_end,
         StepStatistics& stats, int* landed_exactly = nullptr, StepFailure* failure = nullptr) {
  stops.push_back(t_end);
  AdaptiveDriver<Method> d(tol, h0, stats);
  typename AdaptiveDriver<Method>::Step s;
  double t = 0;
  Y1 y = Y1::Constant(1.0), k1 = f(0.0, y);
  std::size_t next = 0;
  while (t < t_end) {
    const StepFailure why = d.attempt(m, t, y, k1, stops[next], 1e-12, f, s);
    if (failure) *failure = why;
    if (why != StepFailure::kNone) return y;
    if (s.land) {
      if (landed_exactly && s.t1 == stops[next]) ++*landed_exactly;
      ++next;
    }
    t = s.t1;
    y = s.r.y1;
    k1 = Method::last_stage(s.r);
    d.choose_next(s);
  }
  return y;
}

}  // namespace

TEST_CASE("the adaptive driver ends steps exactly on every stop and meets its tolerance", "[integrate][driver]") {
  Dopri5Stepper<Y1> m;
  Decay f;
  f.lambda = 3.0;
  StepStatistics stats;
  int landed = 0;
  const StepTolerances tol{1e-8, 1e-10, 0.5, 1e-12};
  const std::vector<double> stops{0.1, 0.35, 1.0 / 3.0 + 0.5, 1.7};
  const Y1 y = solve(m, f, tol, 0.01, stops, 2.0, stats, &landed);
  CHECK(landed == static_cast<int>(stops.size()) + 1);  // every stop and the end
  INFO("y(2) = " << y(0) << ", exact " << std::exp(-6.0));
  CHECK(std::abs(y(0) - std::exp(-6.0)) < 1e-6 * std::exp(-6.0));
  CHECK(stats.accepted > 0);
  CHECK(stats.min_step > 0);
  CHECK(stats.max_step <= tol.max_step);
}

TEST_CASE("a step too long for the tolerance is rejected and retried shorter", "[integrate][driver]") {
  Ark43Stepper<Y1, ZeroLinearPart> m;
  Decay f;
  f.lambda = 50.0;
  StepStatistics stats;
  const StepTolerances tol{1e-6, 1e-12, 1.0, 1e-12};
  const Y1 y = solve(m, f, tol, 1.0, {}, 0.2, stats);  // a first step of 1 s at λ = 50
  CHECK(stats.rejected >= 1);
  CHECK(stats.accepted > 1);
  CHECK(std::abs(y(0) - std::exp(-10.0)) < 1e-4 * std::exp(-10.0));
}

TEST_CASE("a step that must fall below min_step ends the solve as an underflow or a stage fault",
          "[integrate][driver]") {
  {
    Dopri5Stepper<Y1> m;
    Decay f;
    f.lambda = 1e4;
    StepStatistics stats;
    StepFailure why = StepFailure::kNone;
    solve(m, f, StepTolerances{1e-10, 1e-12, 1.0, 1e-3}, 1e-2, {}, 1.0, stats, nullptr, &why);
    CHECK(why == StepFailure::kUnderflow);
    CHECK(stats.rejected >= 1);
    CHECK(step_underflow_reason(0.0, 1e-4, 1e-3, 2.0).find("physics.min_step") != std::string::npos);
  }
  {
    Dopri5Stepper<Y1> m;
    Decay f;
    f.fail_after = 20;  // every stage from the 21st evaluation on fails
    StepStatistics stats;
    StepFailure why = StepFailure::kNone;
    solve(m, f, StepTolerances{1e-6, 1e-9, 0.1, 1e-6}, 0.01, {}, 10.0, stats, nullptr, &why);
    CHECK(why == StepFailure::kStageFault);
    CHECK(stats.accepted >= 1);
  }
}
