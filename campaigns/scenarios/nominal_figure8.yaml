# The figure-8 on the nominal model (4), as "Measured on the nominal model" in
# /work/shared/paper/ERRATA.md (an independent reference implementation). Expected:
# V4,ψ decreasing at every step (16.3 at t = 0, 0.53 at 10 s, 0.41 at 20 s) and
# |p - p_d| = 0.39 m at 5 s, 0.093 m at 10 s, 0.037 m at 20 s.
#
# Sources:
#   physics.plant nominal ................ ERRATA.md: model (4) as one rigid body
#   m = 1.9 kg ........................... vehicle.mass 1.6 with the arm present and
#                                          physics.nominal.lump_arm_mass: the nominal plant
#                                          uses m = 1.6 + 3 x 0.1 (NominalModelParams)
#   J = diag(0.03, 0.03, 0.05) ........... vehicle.inertia with use_vehicle_inertia
#   disturbance.force_w .................. ERRATA.md: d_f = [0.3, 0.3, 0.3] / m, i.e. a force of
#                                          [0.3, 0.3, 0.3] N (the plant forms d_f = force a)
#   disturbance.torque_b ................. ERRATA.md: d_τ = [0.02, -0.01, 0.01] N m
#   controller gains ..................... paper Table 3
#   controller.a_hat0, j_v_hat0 .......... ERRATA.md: 1/(0.7 m), 0.6 J_v
#   controller.u0 ........................ ERRATA.md (18): hover for the estimate, g / â(0) (u0 < 0)
#   controller.a_min, a_max .............. ERRATA.md: projection onto [0.3, 2.0] (true a = 0.526)
#   controller.omega_d_dot exact ......... ERRATA.md: "ω̇_d exact"
#   physics.dt, controller.dt ............ ERRATA.md: classical RK4 at 0.2-0.5 ms
#   reference.figure8 .................... SCENARIOS.md, Scenario 1
#   run.duration ......................... ERRATA.md: figures quoted up to 20 s
name: nominal_figure8
vehicle:
  mass: 1.6
  inertia: [0.03, 0.03, 0.05, 0, 0, 0]
  arm:
    present: true
physics:
  plant: nominal
  integrator: rk4
  dt: 0.0005
  nominal:
    lump_arm_mass: true
    use_vehicle_inertia: true
disturbance:
  force_w: [0.3, 0.3, 0.3]
  torque_b: [0.02, -0.01, 0.01]
initial:
  p_w: [-2, 2, 0]
  v_w: [0, 0, 0]
  rpy: [0, 0, 0]
  w_b: [0, 0, 0]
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
  omega_d_dot: exact
  project_a_hat: true
  a_min: 0.3
  a_max: 2.0
  a_hat0: 0.7518796992481204              # 1 / (0.7 x 1.9)
  j_v_hat0: [0.018, 0.018, 0.03, 0, 0, 0]  # 0.6 J_v
  d_f_hat0: [0, 0, 0]
  d_tau_hat0: [0, 0, 0]
  u0: -1                                  # g / â(0)
  dt: 0.0005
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
  duration: 20
