// The UAV controller interface. Independent of Bullet and of the plant: it takes a measured
// state and a reference sample and returns thrust and body torque. Controller states are
// integrated inside the controller with its own period (zero-order hold in between).
#pragma once

#include <memory>
#include <string>

#include "common/types.h"
#include "model/scenario.h"
#include "reference/reference.h"

namespace uamc {

struct MeasuredState {
  double t = 0.0;
  Vec3 p_W = Vec3::Zero(), v_W = Vec3::Zero();
  Mat3 R_WB = Mat3::Identity();
  Vec3 w_B = Vec3::Zero();
};

struct ControlCommand {
  double u = 0.0;            // thrust, N (along -b3)
  Vec3 tau_B = Vec3::Zero(); // body torque, N m
};

/// Why a controller cannot continue (a recorded trial outcome, never an exception).
enum class ControllerFault {
  kNone = 0,
  kSingularAttitude,  // |cos φ| or |cos θ| below the guard
  kSingularThrust,    // â u below the guard
  kNonFinite,         // a controller state became NaN/inf
};

/// Internals exposed for logging; a controller that has none leaves them NaN.
struct ControllerTelemetry {
  double a_hat = 0.0;
  Vec3 d_f_hat = Vec3::Zero(), d_tau_hat = Vec3::Zero();
  Vec6 J_v_hat = Vec6::Zero();
  Vec3 z1 = Vec3::Zero(), z2 = Vec3::Zero(), z3 = Vec3::Zero(), z4 = Vec3::Zero();
  double z_psi = 0.0;
  Vec3 w_d_B = Vec3::Zero(), w_d_dot_B = Vec3::Zero();
  bool a_hat_at_bound = false;
};

/// The true constants of model (4), known only in simulation: used for V4,ψ and by the
/// exact-ω̇_d oracle on the nominal plant.
struct TrueParameters {
  double a = 1.0 / 1.9;
  Vec6 J_v = Vec6::Zero();
  Vec3 d_f = Vec3::Zero();
  Vec3 d_tau = Vec3::Zero();
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// Resets controller states to their configured initial values.
  virtual void reset(const MeasuredState& x, const RefSample& r) = 0;
  /// Computes the command for the current (held) controller state, then advances the
  /// controller state by dt with x and r held.
  virtual ControlCommand update(const MeasuredState& x, const RefSample& r, double dt) = 0;
  virtual ControllerFault fault() const = 0;
  virtual const ControllerTelemetry& telemetry() const = 0;
  /// The Lyapunov function V4,ψ of the paper (eq. 30 + 37) at the current state, given
  /// the true parameters; NaN when the controller has none.
  virtual double lyapunov(const MeasuredState& x, const RefSample& r, const TrueParameters& truth) const = 0;
};

}  // namespace uamc
