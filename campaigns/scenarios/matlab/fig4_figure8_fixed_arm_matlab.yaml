# Fig. 4 (figure-8, arm fixed) with the values of the authors' public MATLAB files
# (ANCL/UAM_control, Trajectory/figure8trajectory.m) instead of the paper's tables, as
# collected in /work/shared/paper/SCENARIOS.md. Differences from ../fig4_figure8_fixed_arm.yaml:
#
#   vehicle.mass 1.8, vehicle.inertia diag(0.0169572, 0.0169572, 0.0338078)
#       SCENARIOS.md "MATLAB: body 1.8 kg, J = diag(...)". (The script itself sets
#       quadrotor_mass = 1.6, moi [0.03 0.03 0.05] and uses m = 1.6 + 0.1 + 0.1 = 1.8 and this J
#       as the controller's nominal values; SCENARIOS.md reads the Simscape model.)
#   vehicle.arm.link1.length, link2.length 0.3
#       SCENARIOS.md: both links 0.30 m bricks (2 x 1 x 30 cm); Table 2's inertias
#       [7.508, 7.533, 0.0417]e-4 are exactly those of a 0.1 kg 2 x 1 x 30 cm brick, kept.
#   vehicle.arm.link3 kept as Table 2 (0.1 kg, 0.1 m): the model always has a link 3, whereas
#       the MATLAB total is 2.0 kg (body + two links). Here the total is 2.1 kg. A documented
#       departure; the MATLAB joint-1 limit of ±120° has no field and is not modelled either.
#   disturbance.force_w m·[0.2, 0.2, 0.2] N with m = 1.8 kg (the script's m: d_f = 0.2 [1 1 1])
#   disturbance.torque_b [0.2, 0.2, 0.2] N m, frame B (the script's d_tau)
#   controller.k4 12, gamma 0.01 I6 (the script's gains; others as Table 3, k5 is unused)
#   controller.a_hat0 1/(0.7 x 1.8) (the script's hat_a0 = 1/m0, m0 = 0.7 m)
#   controller.j_v_hat0 0.6 J_v with the J above (the script's Jv0)
#   controller.u0 m g = 1.8 x 9.81 (SCENARIOS.md: u(0) = m g, hover)
#   controller.project_a_hat: ERRATA.md (MATLAB has none); true a = 1/2.1 is inside [0.3, 2]
#   reference, initial state, duration: as Scenario 1 of SCENARIOS.md (the script's p_0 etc.)
name: fig4_figure8_fixed_arm_matlab
vehicle:
  mass: 1.8
  inertia: [0.0169572, 0.0169572, 0.0338078, 0, 0, 0]
  arm:
    present: true
    link1:
      length: 0.3
    link2:
      length: 0.3
disturbance:
  force_w: [0.36, 0.36, 0.36]             # 1.8 kg x 0.2 m/s²
  torque_b: [0.2, 0.2, 0.2]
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
  k4: 12
  k_df: 1
  lambda: 3
  k_dtau: 5
  k_psi: 1
  gamma: [0.01, 0.01, 0.01, 0.01, 0.01, 0.01]
  a_hat0: 0.7936507936507936                         # 1 / (0.7 x 1.8)
  j_v_hat0: [0.01017432, 0.01017432, 0.02028468, 0, 0, 0]  # 0.6 J_v
  d_f_hat0: [0, 0, 0]
  d_tau_hat0: [0, 0, 0]
  u0: 17.658                                         # 1.8 kg x 9.81 m/s²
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
  kind: fixed
  fixed: [0, 0]
run:
  duration: 100
