// BulletPlant: the UAM (quadrotor + 2-DoF arm + optional payload) as a Bullet floating-base
// btMultiBody, stepped directly (no btMultiBodyDynamicsWorld, no collision detection).
//
// Symbols (paper -> code; frames as in common/types.h, P = principal frame of J_B, see
// plant/bullet_model.h):
// | paper      | code                   | frame | unit   | meaning                           |
// |------------|------------------------|-------|--------|-----------------------------------|
// | p          | PlantState::p_W        | W     | m      | UAV CoM position                  |
// | v          | PlantState::v_W        | W     | m/s    | UAV CoM velocity                  |
// | R          | PlantState::R_WB       | B->W  | -      | attitude                          |
// | ω          | PlantState::w_B        | B     | rad/s  | body angular velocity             |
// | α1, α2     | PlantState::alpha      | -     | rad    | joint angles about +b2            |
// | u          | PlantInput::u          | -b3   | N      | thrust, force −u R e3 at UAV CoM  |
// | τ          | PlantInput::tau_B      | B     | N m    | body torque                       |
// | τ_j        | PlantInput::joint_torque | b2  | N m    | joint torques (internal)          |
// | d_f m      | PlantInput::force_ext_W | W    | N      | external force at the UAV CoM     |
// | d_τ        | PlantInput::torque_ext_B | B   | N m    | external torque                   |
// | g          | set_gravity(g)         | +e3 W | m/s²   | gravity, m g e3 on every body     |
// | J_v        | vehicle.inertia_B      | B     | kg m²  | UAV inertia (products allowed)    |
//
// Integrators (PhysicsParams::integrator):
//  - kAuto (the default): what the trial's closed loop resolves it to (resolved_integrator in
//    model/scenario.h); this class, stepped on its own, takes kRk4 for it.
//  - kRk4: classical RK4 over the flat state (plant/flat_rk4.h) and Bullet's articulated-body accelerations. At each of the
//    four stages the stage state is written into the multibody, all forces are cleared and
//    re-applied (thrust and body torques follow the stage attitude), and the ABA is evaluated
//    with dt = 0, so Bullet never applies (or clamps) a velocity update itself. The base
//    orientation is the unit quaternion q_WP integrated in R⁴ with q̇ = ½ (0, ω_W) ⊗ q (a
//    linear, norm-preserving ODE): stage quaternions are used unnormalised in this ODE
//    (normalising them would cost the method its fourth order) and normalised wherever they
//    define a rotation; the result is renormalised after each step (a change of O(h⁵)).
//  - kDopri5: not stepped here; the trial loop (sim/error_controlled_loop.h) takes Dormand–Prince steps
//    of the flat state (get_flat/set_flat/flat_derivative: the same stage evaluation as RK4's),
//    and step()/step_coupled() refuse it.
//  - kArk4: the same, with the IMEX pair of integrate/ark43.h; flat_joint_torque_response gives
//    the joint servo's implicit part.
//  - kSemiImplicitEuler: Bullet's own scheme, v += h a(q, v) (computeAccelerations with dt),
//    then q += h v⁺ (stepPositionsMultiDof, base orientation by the exponential map).
//
// Departures and choices, stated once:
//  - The payload is a fixed link at E while it is attached. Detached, the plant steps a
//    second multibody without that link: a zero-mass fixed leaf adds exact zeros to Bullet's
//    ABA, so this gives the same bits as the link with zero mass and inertia (checked by
//    tests/plant/test_arm.cpp), and saves the ABA's work for one of five bodies.
//    Attaching/detaching changes only the mass distribution: velocities are kept
//    (no grasp impulse is modelled). With arm.present = false there is no E and
//    set_payload_attached does nothing.
//  - With arm.present = false, state().alpha and alpha_dot are zero and joint torques are
//    ignored.
//  - Gravity set with set_gravity persists across reset().
//  - Thrust and torques are applied as given (the caller clamps them).
#pragma once

#include <memory>

#include "plant/plant.h"

class btMultiBody;

namespace uamc {

class BulletPlant final : public Plant {
 public:
  BulletPlant();
  ~BulletPlant() override;
  BulletPlant(const BulletPlant&) = delete;
  BulletPlant& operator=(const BulletPlant&) = delete;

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

  /// Selects the integrator (reset() takes it from PhysicsParams::integrator).
  void set_integrator(Integrator integrator);
  Integrator integrator() const;
  bool payload_attached() const;
  /// End effector E (tip of link 3) in W; the UAV CoM when there is no arm.
  Vec3 end_effector_W() const;
  /// CoM of arm link i (0, 1, 2 = links 1..3; 3 = payload) in W.
  Vec3 link_com_W(int i) const;
  /// The multibody, holding the current state (for tests and diagnostics); without the
  /// payload link while the payload is detached.
  const btMultiBody& multibody() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uamc
