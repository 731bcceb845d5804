# Fig. 5 of the paper: as Fig. 4 (fig4_figure8_fixed_arm.yaml), with the arm moving:
# α1(t) = (π/3) sin(π t), α2(t) = (3π/2) t (joint 2 rotates continuously).
#
# Sources (paper = /work/shared/paper/adaptive-backstepping-uam.md):
#   vehicle.mass, vehicle.inertia ........ paper Table 1 (m = 1.6 kg, J = diag(0.03, 0.03, 0.05))
#   vehicle.arm.link1..3 ................. paper Table 2 (defaults of scenario.h, not repeated)
#   disturbance.force_w .................. paper Sec. 4.1: [0.3, 0.3, 0.3] N at the CoM, frame W
#   initial.p_w, v_w, rpy, w_b ........... paper Sec. 4.1: p(0) = [-2, 2, 0], v, η, ω = 0
#   controller.k1 ... k_psi, gamma ....... paper Table 3 (Γ = 0.001 I6, ERRATA.md)
#   controller.a_hat0 .................... paper Sec. 4.1: 1/(0.7 m), m = 1.6 + 3 x 0.1 = 1.9 kg
#   controller.j_v_hat0 .................. paper Sec. 4.1 (ERRATA.md: Ĵ_v(0) = 0.6 J_v)
#   controller.d_f_hat0, d_tau_hat0 ...... paper Sec. 4.1: 0
#   controller.u0 ........................ SCENARIOS.md: u(0) = m g (hover), 1.9 x 9.81 N
#   controller.project_a_hat, a_min/max .. ERRATA.md (the paper has no projection; without it
#                                          â crosses zero): the true a = 0.526 is inside
#   reference.figure8 .................... SCENARIOS.md, Scenario 1 (T = 10 s, ax 1.5, ay 1.0,
#                                          centre [0, 0, -1], ψ_d = (3π/4) cos(w t))
#   arm_motion ........................... paper Sec. 4.1 (Fig. 5): α1 = (π/3) sin(π t), i.e.
#                                          amplitude π/3 at 0.5 Hz; α2 = (3π/2) t, rate 3π/2 rad/s
#   run.duration ......................... SCENARIOS.md: 100 s (the plots show 0-20 s)
#   physics.plant ........................ project: the Bullet multibody stands in for Simscape
name: fig5_figure8_moving_arm
vehicle:
  mass: 1.6
  inertia: [0.03, 0.03, 0.05, 0, 0, 0]   # [Jxx, Jyy, Jzz, Jxy, Jyz, Jzx]
  arm:
    present: true
disturbance:
  force_w: [0.3, 0.3, 0.3]
  torque_b: [0, 0, 0]
initial:
  p_w: [-2, 2, 0]
  v_w: [0, 0, 0]
  rpy: [0, 0, 0]
  w_b: [0, 0, 0]
  alpha_from_reference: true
physics:
  plant: bullet
controller:
  k1: 0.4
  k2: 0.5
  k3: 0.5
  k4: 7
  k_df: 1
  lambda: 3
  k_dtau: 5
  k_psi: 1
  gamma: [0.001, 0.001, 0.001, 0.001, 0.001, 0.001]
  a_hat0: 0.7518796992481204              # 1 / (0.7 x 1.9)
  j_v_hat0: [0.018, 0.018, 0.03, 0, 0, 0]  # 0.6 x [0.03, 0.03, 0.05, 0, 0, 0]
  d_f_hat0: [0, 0, 0]
  d_tau_hat0: [0, 0, 0]
  u0: 18.639                              # 1.9 kg x 9.81 m/s²
  project_a_hat: true
  a_min: 0.3
  a_max: 2.0
reference:
  kind: figure8
  figure8:
    centre: [0, 0, -1]
    ax: 1.5
    ay: 1.0
    period: 10
    yaw_amplitude: 2.356194490192345       # 3π/4
arm_motion:
  kind: sinusoid
  offset: [0, 0]
  amplitude: [1.0471975511965976, 0]       # [π/3, 0]
  frequency: [0.5, 0]                      # Hz: sin(π t) = sin(2π 0.5 t)
  phase: [0, 0]
  rate: [0, 4.71238898038469]              # [0, 3π/2] rad/s
run:
  duration: 100
