// Adaptive backstepping position and yaw tracking control of the paper (Sections 3.1-3.2),
// with the corrections of shared/paper/ERRATA.md.
//
// Symbol table (paper -> code; frame; unit)
//   p, v          p_W, v_W          W   m, m/s        UAV CoM position, velocity
//   R             R_WB              -   -             body-to-world rotation
//   ω             w_B               B   rad/s         body angular velocity
//   u             u                 -   N             thrust along -b3: u = (â u) / â (eq. 18)
//   â u           a_u               -   m/s²          the thrust integral, a controller STATE:
//                                                      d(â u)/dt = e3ᵀRᵀσ (eq. 18 corrected)
//   τ             tau_B             B   N m           body torque (eq. 42)
//   â             a_hat             -   1/kg          estimate of a = 1/m
//   d̂_f           d_f_hat           W   m/s²          force-disturbance estimate per unit mass
//   Ĵ_v           J_v_hat           B   kg m²         [Jxx, Jyy, Jzz, Jxy, Jyz, Jzx]
//   d̂_τ           d_tau_hat         B   N m           torque-disturbance estimate
//   z1, z2, z3    z1, z2, z3        W   m, m/s, m/s²  backstepping errors (eqs. 6, 7, 11)
//   z4            z4                B   rad/s         ω − ω_d (after eq. 25)
//   z_ψ           z_psi             -   rad           wrap(ψ − ψ_d) to (−π, π]
//   σ1, σ2, σ     sigma1, sigma2, sigma  W            eqs. (16a), (16b), σ = σ1 + k_df σ2
//   ω_d           w_d               B   rad/s         eqs. (21), (22), (40)
//   ω̇_d           w_d_dot           B   rad/s²        Remark 1 (three modes, see OmegaDotMode)
//
// Departures from the paper (all in ERRATA.md): (13) first term is −(dâ/dt) u R e3; (18) is
// (dâ/dt) u + â u̇ = e3ᵀRᵀσ; (19)-(23) read â u for û; (34)/(42) use â u Sᵀ(e3) Rᵀ z3;
// (40) has −(sφ/cθ) ω_d2. Added: projection of â onto [a_min, a_max]; guards at cos φ,
// cos θ, â u → 0 that end the trial with a reason.
#pragma once

#include "control/controller.h"

namespace uamc {

/// The controller's integrated state (its components, in pack() order, are named by
/// AdaptiveBacksteppingController::state_components()).
struct AbcState {
  // â u rather than u: eq. (18) corrected, (dâ/dt) u + â u̇ = e3ᵀRᵀσ, is d(â u)/dt = e3ᵀRᵀσ,
  // whose right-hand side holds no dâ/dt. Integrating u instead puts −(dâ/dt) u / â into u̇,
  // and dâ/dt is stiff and only continuous inside the projection's boundary layer (â relaxes
  // onto a_min at |dâ/dt| / layer, about 5000 1/s): a step across the layer's edge then
  // integrated u̇ with an error its error estimate did not see (measured: â u 0.7 % low after
  // â reached a_min on worst3s trial 77, rms_pos_err 0.6 % off; docs/SPEED.md, "The tail: the thrust
  // integral"). In these coordinates â's stiffness stays in â alone and u follows it exactly.
  double a_u = 0.0;
  double a_hat = 0.0;
  Vec3 d_f_hat = Vec3::Zero();
  Vec6 J_v_hat = Vec6::Zero();
  Vec3 d_tau_hat = Vec3::Zero();
  Vec3 w_d_filt = Vec3::Zero();  // low-pass state of the filtered-difference ω̇_d

  AbcState& operator+=(const AbcState& o);
  AbcState operator*(double s) const;

  /// The thrust along −b3 (N): (â u) / â.
  double u() const { return a_u / a_hat; }

  static constexpr int kSize = 17;  // doubles in pack()/unpack() order
  void pack(double* out) const;
  static AbcState unpack(const double* in);
};

/// Everything the law computes at one instant: the command, the state derivative, and the
/// internal signals. A pure function of (gains, controller state, measurement, reference).
struct AbcEvaluation {
  ControlCommand cmd;
  AbcState dot;
  Vec3 z1 = Vec3::Zero(), z2 = Vec3::Zero(), z3 = Vec3::Zero(), z4 = Vec3::Zero();
  double z_psi = 0.0;
  Vec3 sigma1 = Vec3::Zero(), sigma2 = Vec3::Zero();
  Vec3 w_d = Vec3::Zero(), w_d_dot = Vec3::Zero();
  bool a_hat_at_bound = false;
  ControllerFault fault = ControllerFault::kNone;
};

/// Evaluates the law. `oracle` (true a, d_f) is required for OmegaDotMode::kExact and
/// ignored otherwise.
AbcEvaluation evaluate_abc(const ControllerParams& k, const AbcState& s, const MeasuredState& x,
                           const RefSample& r, const TrueParameters* oracle = nullptr);

/// The virtual control ω_d alone (eqs. 21, 22, 40) at the given state; for tests.
Vec3 virtual_control_w_d(const ControllerParams& k, const AbcState& s, const MeasuredState& x,
                         const RefSample& r);

/// V4,ψ (eq. 30 plus eq. 37). Terms whose adaptation gain is zero are left out (the
/// corresponding estimate is then constant and the theorem does not apply to it).
double lyapunov_abc(const ControllerParams& k, const AbcState& s, const MeasuredState& x,
                    const RefSample& r, const TrueParameters& truth);

/// Initial controller state from the configured initial estimates (u0 < 0: hover thrust
/// for the estimate, g / â(0)); the filter starts at ω_d(0) so ω̇_d(0) = 0 in that mode.
AbcState initial_abc_state(const ControllerParams& k, const MeasuredState& x, const RefSample& r);

/// The projection of â onto [a_min, a_max] when project_a_hat is set (ERRATA.md): the one
/// place where a state is mapped back into the interval. It holds the thrust integral â u:
/// eq. (18) corrected, (dâ/dt) u + â u̇ = e3ᵀ Rᵀ σ, makes â u evolve without â's rate, so
/// the law's thrust is u = (â u) / â and a state whose â lies past a bound is mapped to
/// (bound, â u), i.e. u to â u / bound. Clamping â with u held would change â u by the overshoot's ratio. The
/// overshoot is not small: inside the boundary layer â relaxes at about |dâ/dt| / layer
/// (5000 1/s when â arrives at a_min at 100 1/s with the default layer 0.02), so a step
/// longer than the layer's time scale carries â past the bound (measured: 0.287 against
/// a_min = 0.3, which made the thrust jump from 45.1 to 47.1 N; docs/SPEED.md, "The tail:
/// the thrust integral â u").
AbcState project_abc_state(const ControllerParams& k, AbcState s);

/// The law behind the Controller interface: x_c = AbcState in pack() order, the command and
/// dx_c/dt from evaluate_abc at the projected state. The non-adaptive baseline is the same
/// object with λ = k_df = k_dτ = Γ = 0.
class AdaptiveBacksteppingController final : public Controller {
 public:
  explicit AdaptiveBacksteppingController(const ControllerParams& params) : k_(params) {}
  int num_states() const override { return AbcState::kSize; }
  const std::vector<SignalSpec>& state_components() const override;
  const std::vector<SignalSpec>& telemetry_signals() const override;
  void initial_state(const MeasuredState& x, const RefSample& r, double* xc) const override;
  ControlOutput evaluate(const double* xc, const MeasuredState& x, const RefSample& r, double* xc_dot,
                         double* telemetry) const override;
  void project(double* xc) const override;
  std::string fault_context(const double* xc) const override;
  void set_truth(const TrueParameters& truth) override { truth_ = truth; }

 private:
  ControllerParams k_;
  TrueParameters truth_;  // for V4,ψ in the telemetry, and the oracle of OmegaDotMode::kExact
};

}  // namespace uamc
