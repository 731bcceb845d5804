// The plant interface: something that integrates the UAM's dynamics under given inputs.
// The plant knows nothing of the controller; it reads VehicleParams, PayloadParams,
// DisturbanceParams, InitialState and PhysicsParams from the Scenario.
#pragma once

#include <memory>

#include "common/types.h"
#include "model/scenario.h"

namespace uamc {

/// What the plant measures (exact, no sensor model).
struct PlantState {
  double t = 0.0;
  Vec3 p_W = Vec3::Zero();   // UAV CoM position, W
  Vec3 v_W = Vec3::Zero();   // UAV CoM velocity, W
  Mat3 R_WB = Mat3::Identity();
  Vec3 w_B = Vec3::Zero();   // body angular velocity, B
  Vec2 alpha = Vec2::Zero();      // arm joint angles
  Vec2 alpha_dot = Vec2::Zero();  // arm joint rates
};

/// Inputs held constant over one physics step (zero-order hold).
struct PlantInput {
  double u = 0.0;                   // thrust along -b3, N (already clamped by the caller)
  Vec3 tau_B = Vec3::Zero();        // body torque, N m
  Vec2 joint_torque = Vec2::Zero(); // arm joint torques, N m
  Vec3 force_ext_W = Vec3::Zero();  // external disturbance force at the UAV CoM, W
  Vec3 torque_ext_B = Vec3::Zero(); // external disturbance torque, B
};

/// Momentum and energy of the whole multibody (for the conservation tests).
struct PlantInvariants {
  Vec3 linear_momentum_W = Vec3::Zero();
  Vec3 angular_momentum_W = Vec3::Zero();  // about the world origin
  double kinetic_energy = 0.0;
  double potential_energy = 0.0;           // -m g z summed over bodies (NED: z down)
  Vec3 com_W = Vec3::Zero();
  double total_mass = 0.0;
};

/// A controller evaluated at every stage of the plant's integrator, whose own states are
/// integrated together with the plant's: the continuous-time closed loop of the paper's
/// theorems (no zero-order hold). The plant does not know what the controller is.
class StageController {
 public:
  // Room for a controller's states (Controller::kMaxStates = 28), the joint loop's two
  // integrals and four motor speeds.
  static constexpr int kMaxStates = 40;
  virtual ~StageController() = default;
  virtual int num_states() const = 0;
  /// Inputs at stage time `t` for the plant stage state `s` and controller stage state
  /// `xc`; writes the controller state derivative to `xc_dot`. `stage` is 0 for the first
  /// evaluation of a step (the state at the start of the step).
  virtual PlantInput evaluate(int stage, double t, const PlantState& s, const double* xc, double* xc_dot) = 0;
};

class Plant {
 public:
  virtual ~Plant() = default;
  /// (Re)builds the model for a scenario and sets the initial state. May be called again
  /// with another scenario; implementations reuse their allocations.
  virtual void reset(const Scenario& scenario, const Vec2& alpha0, const Vec2& alpha_dot0) = 0;
  /// Advances by dt with inputs held constant.
  virtual void step(const PlantInput& in, double dt) = 0;
  /// Advances plant and controller together by dt: the controller is evaluated at each
  /// stage of the integrator (four for RK4, one for semi-implicit Euler, whose controller
  /// states then take an explicit Euler step). `xc` holds c.num_states() values.
  virtual void step_coupled(StageController& c, double* xc, double dt) = 0;
  virtual PlantState state() const = 0;
  /// Attaches (true) or releases (false) the payload at the end effector.
  virtual void set_payload_attached(bool attached) = 0;
  virtual PlantInvariants invariants() const = 0;
  /// Gravity magnitude used (9.81 by default; tests may set 0).
  virtual void set_gravity(double g) = 0;

  // The integrated state as a flat vector, for an integrator outside the plant (the
  // error-controlled step of sim/error_controlled_loop.h). The layout is the plant's own: callers only
  // copy, combine, weigh and store it. A rejected step is undone by not calling set_flat.
  static constexpr int kMaxFlatStates = 18;
  virtual int flat_size() const = 0;
  virtual void get_flat(double* y) const = 0;
  /// Makes y the state at time t (the rotation re-normalised): the end of an accepted step.
  virtual void set_flat(const double* y, double t) = 0;
  /// The PlantState of the flat state y at time t (rotation normalised where the plant's own
  /// stages normalise it), for evaluating the inputs at a stage or an interpolated instant.
  virtual PlantState flat_view(const double* y, double t) const = 0;
  /// dy/dt at the flat state y under the inputs `in` (the current payload and gravity).
  /// Leaves state() unchanged; the Bullet plant's multibody holds y afterwards until set_flat.
  virtual void flat_derivative(const double* y, const PlantInput& in, double* dy) = 0;
  /// The joint angles and rates held in the flat vector y (a linear read: y may be a
  /// difference or a derivative of flat states). Zero without an arm.
  virtual void flat_joints(const double* y, Vec2& alpha, Vec2& alpha_dot) const = 0;
  /// ∂(dy/dt)/∂τ_j at the flat state y: column j (flat_size() values at d_dtau + j ·
  /// flat_size()) is the response of the derivative to a unit torque at joint j. The
  /// dynamics are affine in the joint torques (M(q) q̈ = τ − c(q, q̇)), so the difference of
  /// flat_derivative with and without the unit torque is exact up to rounding. Used by the
  /// IMEX step (sim/error_controlled_loop.h, physics.integrator: ark4). Zero without an arm.
  void flat_joint_torque_response(const double* y, double* d_dtau);
};

std::unique_ptr<Plant> make_plant(PlantKind kind);


}  // namespace uamc
