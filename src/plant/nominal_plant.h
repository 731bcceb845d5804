// NominalPlant: the paper's model (4), one rigid body with constant a, J, d_f, d_τ:
//   ṗ = v,  v̇ = g e3 − a u R e3 + d_f,  Ṙ = R S(ω),  J ω̇ = −ω × Jω + τ + d_τ.
//
// | paper | code                         | frame | unit      | meaning                      |
// |-------|------------------------------|-------|-----------|------------------------------|
// | p, v  | PlantState::p_W, v_W         | W     | m, m/s    | CoM position and velocity    |
// | R     | PlantState::R_WB             | B->W  | -         | attitude                     |
// | ω     | PlantState::w_B              | B     | rad/s     | body angular velocity        |
// | a     | TrueModelConstants::a        | -     | 1/kg      | inverse mass                 |
// | J     | TrueModelConstants::J        | B     | kg m²     | inertia about the CoM        |
// | d_f   | TrueModelConstants::d_f      | W     | m/s²      | force disturbance times a    |
// | d_τ   | TrueModelConstants::d_tau    | B     | N m       | torque disturbance           |
// | u, τ  | PlantInput::u, tau_B         | -b3,B | N, N m    | thrust and body torque       |
//
// Per NominalModelParams: a = 1 / (vehicle mass [+ arm link masses if lump_arm_mass and the
// arm is present] [+ payload mass while attached]); J = vehicle.inertia_B if
// use_vehicle_inertia, else nominal.inertia_B. In step(), d_f = force_ext_W * a and
// d_τ = torque_ext_B are taken from the PlantInput, so disturbances reach both plants the
// same way; nominal_constants() gives the values implied by the Scenario's DisturbanceParams.
//
// Integration: classical RK4 over the flat state (plant/flat_rk4.h) on (p, v, R, ω) with R ∈ R^{3×3} (Ṙ = R S(ω)); after each step
// R is re-orthonormalised (polar decomposition, a change of O(h⁵) since RK4 keeps RᵀR = I to
// that order).
//
// The arm has no dynamics here: state().alpha is frozen at the alpha0 given to reset() and
// state().alpha_dot is zero (a rigidly locked arm), whatever joint torques are applied.
// invariants() are those of the single rigid body (mass 1/a, CoM = p).
#pragma once

#include "plant/plant.h"

namespace uamc {

/// The constants of model (4) for a scenario (what an oracle controller may know).
struct TrueModelConstants {
  double a = 1.0;
  Mat3 J = Mat3::Identity();
  Vec3 d_f = Vec3::Zero();
  Vec3 d_tau = Vec3::Zero();
};

TrueModelConstants nominal_constants(const Scenario& scenario, bool payload_attached);

class NominalPlant final : public Plant {
 public:
  NominalPlant();

  void reset(const Scenario& scenario, const Vec2& alpha0, const Vec2& alpha_dot0) override;
  void step(const PlantInput& in, double dt) override;
  void step_coupled(StageController& c, double* xc, double dt) override;
  PlantState state() const override;
  void set_payload_attached(bool attached) override;
  PlantInvariants invariants() const override;
  void set_gravity(double g) override;
  int flat_size() const override;
  void get_flat(double* y) const override;
  void set_flat(const double* y, double t) override;
  PlantState flat_view(const double* y, double t) const override;
  void flat_derivative(const double* y, const PlantInput& in, double* dy) override;
  void flat_joints(const double* y, Vec2& alpha, Vec2& alpha_dot) const override;

  /// a and J as currently used (d_f, d_τ set from the scenario's DisturbanceParams).
  const TrueModelConstants& constants() const { return constants_; }

  /// The integrated state of model (4) (R in R^{3×3}, re-orthonormalised after each step).
  struct State {
    Vec3 p = Vec3::Zero(), v = Vec3::Zero();
    Mat3 R = Mat3::Identity();
    Vec3 w = Vec3::Zero();
  };

 private:
  State deriv(const State& s, const PlantInput& in) const;

  TrueModelConstants constants_;
  double a_detached_ = 1.0;  // a without payload
  double payload_mass_ = 0.0;
  Vec3 force_W_ = Vec3::Zero();  // DisturbanceParams::force_W, for constants_.d_f
  Mat3 J_inv_ = Mat3::Identity();
  bool attached_ = false;
  double g_ = kGravity;
  double t_ = 0.0;
  Vec2 alpha0_ = Vec2::Zero();
  State x_;
};

}  // namespace uamc
