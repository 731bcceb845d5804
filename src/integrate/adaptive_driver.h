// The adaptive-step driver shared by the error-controlled steppers (Dormand–Prince 5(4),
// integrate/dopri5.h; ARK4(3)6L[2]SA, integrate/ark43.h): one step attempted from (t, y) and
// accepted when the weighted RMS norm of its error estimate is at most 1 (Hairer, Nørsett and
// Wanner, Solving ODEs I, eq. II.4.11), else retried shorter (Sec. II.4, step size control);
// the PI control of the next step after an accepted one (Dopri5StepControl); steps that end
// exactly on a stop (a breakpoint of the right-hand side, or the end of an interval); the
// statistics; and the end when the step would have to fall below min_step.
//
// A Method is the stepper: `Result step(t, y, k1, h, f)` (the attempt, with `y1` and `err`
// among its members), `dense(result, θ)`, `last_stage(result)` (f(t + h, y1), for first same
// as last) and `begin_step(t, y, mass_changed)` (what the method prepares at a step's start).
// The right-hand side F is `Y f(t, y)` with two more members: `begin_attempt()`, called before
// each attempt, and `failed()`, true when a stage of the attempt could not be evaluated (the
// attempt is then rejected as if its error were infinite).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "integrate/dopri5.h"

namespace uamc {

/// The error control's tolerances and the bounds of the step it chooses (physics.rtol, atol,
/// max_step, min_step).
struct StepTolerances {
  double rtol = 1e-5, atol = 1e-5, max_step = 0.02, min_step = 1e-9;
};

/// What the steps of one solve did.
struct StepStatistics {
  long accepted = 0, rejected = 0, evaluations = 0;  // steps, and right-hand-side evaluations
  double min_step = 0, max_step = 0;                 // over accepted steps not cut by a stop
};

/// Why no step could be accepted (the step had to fall below min_step).
enum class StepFailure {
  kNone,        // a step was accepted
  kStageFault,  // a stage of every attempt down to min_step failed (F::failed())
  kNonFinite,   // the solution or its error norm is not finite
  kUnderflow,   // the error control asks for a step below min_step
};

/// "step_size_underflow at t = ... s: ...": the reason given with StepFailure::kUnderflow.
std::string step_underflow_reason(double t, double h, double min_step, double err);

template <class Method>
class AdaptiveDriver {
 public:
  using Result = typename Method::Result;
  /// One attempt: from t0 over h to t1 (exactly the stop when `land`), with its error norm.
  struct Step {
    Result r;
    double t0 = 0, h = 0, t1 = 0, err = 0;
    bool land = false;
  };

  AdaptiveDriver(const StepTolerances& tol, double h0, StepStatistics& stats) : tol_(tol), stats_(stats), h_(h0) {}

  /// The step the next attempt takes (before it is cut by a stop).
  double h() const { return h_; }

  /// Attempts steps from (t, y), k1 = f(t, y), towards `t_stop` until one is accepted. A step
  /// that would end within `eps` of the stop or past it ends exactly on it. Returns kNone with
  /// the accepted step in `s`, or why none of at least min_step could be (`s` then holds the
  /// last attempt, `h()` the step it asked for).
  template <class Y, class F>
  StepFailure attempt(Method& m, double t, const Y& y, const Y& k1, double t_stop, double eps, F& f, Step& s) {
    while (true) {
      s.land = t + h_ >= t_stop - eps;
      s.h = s.land ? t_stop - t : h_;
      s.t0 = t;
      f.begin_attempt();
      s.r = m.step(t, y, k1, s.h, f);
      const bool failed = f.failed();
      s.err = failed ? std::numeric_limits<double>::infinity()
                     : dopri5_error_norm(s.r.err, y, s.r.y1, tol_.rtol, tol_.atol);
      if (s.err <= 1.0) break;
      ++stats_.rejected;  // also a NaN norm: y is left as it was
      h_ = std::isfinite(s.err) ? Dopri5StepControl::next_after_reject(s.h, s.err) : 0.25 * s.h;
      if (h_ >= tol_.min_step) continue;
      if (failed) return StepFailure::kStageFault;
      if (std::isnan(s.err) || !s.r.y1.allFinite()) return StepFailure::kNonFinite;
      return StepFailure::kUnderflow;
    }
    s.t1 = s.land ? t_stop : t + s.h;
    ++stats_.accepted;
    if (!s.land) {  // a step cut by a stop says nothing of what the error control chose
      stats_.min_step = stats_.min_step == 0 ? s.h : std::min(stats_.min_step, s.h);
      stats_.max_step = std::max(stats_.max_step, s.h);
    }
    return StepFailure::kNone;
  }

  /// Chooses the step after the accepted step `s` (PI control, at most max_step; a step cut
  /// short by a stop does not shrink the next). False when it is below min_step.
  bool choose_next(const Step& s) {
    const double h_next = std::min(control_.next_after_accept(s.h, s.err), tol_.max_step);
    h_ = s.land && s.h < h_ ? std::max(h_next, h_) : h_next;
    return h_ >= tol_.min_step;
  }

 private:
  StepTolerances tol_;
  StepStatistics& stats_;
  double h_;
  Dopri5StepControl control_;
};

}  // namespace uamc
