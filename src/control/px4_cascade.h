// PX4's cascaded multicopter controller, as flown by PX4 (PX4-Autopilot, modules
// mc_pos_control: PositionControl.cpp and ControlMath.cpp; mc_att_control: AttitudeControl.cpp;
// mc_rate_control: RateControl.cpp), with PX4's default parameters (controller.px4.*):
//   1. position P:  v_sp = v_d + K_pos (p_d − p), speed-limited;
//   2. velocity PID with acceleration feed-forward:
//        a_sp = a_d + K_vp (v_sp − v) + i_v − K_vd v̇,   di_v/dt = K_vi e_v'
//      (e_v' = e_v with PX4's anti-windup: vertical stop at the thrust limits, horizontal
//      tracking anti-windup, Rundqwist 1990);
//   3. thrust vector from a_sp (hover thrust scaling), tilt limit, thrust limits with the
//      vertical priority, then the attitude set-point (ControlMath::bodyzToAttitude);
//   4. quaternion attitude P with the reduced (tilt-first) attitude and the yaw weight
//      (Brescianini, Hehn and D'Andrea, "Nonlinear quadrocopter attitude control", ETH
//      Zürich tech. report, 2013; PX4 AttitudeControl::update): ω_sp = K_att 2 sgn(q_e,w) q_e,xyz;
//   5. rate PID: τ_n = K_rp (ω_sp − ω) + i_ω − K_rd ω̇,  di_ω/dt = f_i K_ri (ω_sp − ω).
// PX4 runs these at discrete rates; here they are one continuous-time law whose integrators
// and derivative filters are the controller's state x_c (Px4State), so that the coupled
// (RK4-stage) and sampled (ZOH) loops of sim/trial.cpp both drive it.
//
// Scaling to this vehicle (docs/CONTROLLERS.md): PX4's velocity gains give an acceleration
// (m/s²), which PX4 turns into normalised thrust by hover_thrust / g; here the thrust in N is
// m̂ times that acceleration (m̂ = 1/a_hat0: normalised thrust 1 = m̂ g / hover_thrust).
// PX4's rate gains give a normalised torque τ_n; here τ = Ĵ (torque_authority τ_n), with
// torque_authority the angular acceleration that τ_n = 1 gives PX4's reference airframe (the
// gz x500: 2 × 8.55 N × 0.175 m / 0.0217 kg m² = 138 rad/s²), so the rate loop keeps the
// bandwidth PX4's defaults were tuned for. The D terms act on the filtered derivative of the
// measurement (PX4: the estimator's acceleration and the filtered gyro derivative).
//
// Symbol table (code; frame; unit)
//   vel_int   i_v      W   m/s²     velocity integrator (PX4 _vel_int)
//   rate_int  i_ω      B   1        rate integrator, normalised torque (PX4 _rate_int)
//   v_filt    v_f      W   m/s      low-pass of v; v̇ ≈ (v − v_f)/τ_v
//   w_filt    ω_f      B   rad/s    low-pass of ω; ω̇ ≈ (ω − ω_f)/τ_ω
// Departures: continuous time; PX4's constrainXY (velocity limit with priority to the
// position term) is a plain norm limit of v_sp; no control-allocation saturation feedback
// into the rate integrator (it is bounded by its limit); one torque scale for all three axes.
#pragma once

#include "control/controller.h"

namespace uamc {

/// The controller's integrated state, in pack() order (named by state_components()).
struct Px4State {
  Vec3 vel_int = Vec3::Zero();
  Vec3 rate_int = Vec3::Zero();
  Vec3 v_filt = Vec3::Zero();
  Vec3 w_filt = Vec3::Zero();
  static constexpr int kSize = 12;
  void pack(double* out) const;
  static Px4State unpack(const double* in);
};

/// The attitude loop (PX4 AttitudeControl::update): the body-rate set-point that turns R_WB
/// toward R_sp, tilt first (yaw weighted by yaw_weight), plus the yaw-rate feed-forward
/// about the world z axis, each component limited to rate_max.
Vec3 px4_rate_setpoint(const Px4Params& k, const Mat3& R_WB, const Mat3& R_sp, double yaw_rate_ff);

/// The rate loop (PX4 RateControl::update): normalised torque, and the derivatives of the
/// rate integrator and the rate filter.
struct Px4RateLoop {
  Vec3 torque_n = Vec3::Zero();
  Vec3 rate_int_dot = Vec3::Zero();
  Vec3 w_filt_dot = Vec3::Zero();
};
Px4RateLoop px4_rate_control(const Px4Params& k, const Vec3& rate_sp, const Vec3& w_B, const Vec3& rate_int,
                             const Vec3& w_filt);

/// The thrust stage (PX4 PositionControl::_accelerationControl and the saturations of
/// _velocityControl): the normalised thrust vector for an acceleration set-point (tilt within
/// tilt_max_deg, thrust within [thr_min, thr_max] with vertical priority), and the velocity
/// error the integrator integrates after PX4's anti-windup.
struct Px4Thrust {
  Vec3 thr_sp = Vec3::Zero();   // W, normalised (hover: [0, 0, −hover_thrust])
  Vec3 vel_err = Vec3::Zero();  // W, m/s
};
Px4Thrust px4_thrust_setpoint(const Px4Params& k, const Vec3& acc_sp, Vec3 vel_err);

/// The attitude whose b3 is body_z (normalised here) and whose heading is yaw_sp
/// (PX4 ControlMath::bodyzToAttitude).
Mat3 px4_body_z_to_attitude(const Vec3& body_z, double yaw_sp);

class Px4CascadeController final : public Controller {
 public:
  explicit Px4CascadeController(const ControllerParams& params);
  int num_states() const override { return Px4State::kSize; }
  const std::vector<SignalSpec>& state_components() const override;
  const std::vector<SignalSpec>& telemetry_signals() const override;
  void initial_state(const MeasuredState& x, const RefSample& r, double* xc) const override;
  ControlOutput evaluate(const double* xc, const MeasuredState& x, const RefSample& r, double* xc_dot,
                         double* telemetry) const override;
  void project(double* xc) const override;

 private:
  ControllerParams k_;
  double m_;  // m̂
  Mat3 J_;    // Ĵ
};

}  // namespace uamc
