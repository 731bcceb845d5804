# Fig. 6 of the paper: pick and place (Sec. 4.2, Table 4).
#
# Sources (paper = /work/shared/paper/adaptive-backstepping-uam.md):
#   vehicle, arm ......................... paper Tables 1 and 2 (defaults of scenario.h)
#   payload .............................. paper Sec. 4.2: cube of 0.1 kg, 0.1 m at the end effector
#   disturbance .......................... none: the paper names the constant force only for
#                                          the figure-8 runs (Sec. 4.1)
#   initial.p_w .......................... paper Sec. 4.2: p(0) = [-2, 2, 0] (a step to Location 1)
#   initial.alpha_from_reference ......... the arm starts in Home, α_d(0)
#   controller ........................... paper Table 3; â(0), Ĵ_v(0) as Sec. 4.1; u(0) = m g
#                                          (SCENARIOS.md); projection as ERRATA.md
#   reference.pick_place.location1/2, yaw1/2  paper Sec. 4.2
#   reference.pick_place.dip_* ........... paper Sec. 4.2: h(t0) = [0, 0, 0.1 sin(π t0 / 5)]
#   reference.pick_place.t_* ............. paper Table 4 (0, 20, 27, 29, 32, 40, 60, 67, 70, 73, 80 s)
#   transfer_centre, transfer_rate ....... paper Table 4: 1/(1 + exp(-(t - 45)))
#   arm_home ............................. paper Sec. 4.2: (-π/4, 3π/4)
#   arm_extended, arm_rate, t_extend*,
#   t_retract_arm* ....................... SCENARIOS.md, Scenario 3 (logistic, rate 2, centres 25, 35, 65, 75 s)
#   run.duration ......................... SCENARIOS.md: 100 s
name: fig6_pick_and_place
payload:
  mass: 0.1
  size: 0.1
disturbance:
  force_w: [0, 0, 0]
  torque_b: [0, 0, 0]
initial:
  p_w: [-2, 2, 0]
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
  j_v_hat0: [0.018, 0.018, 0.03, 0, 0, 0]  # 0.6 J_v
  u0: 18.639                              # 1.9 kg x 9.81 m/s²
  project_a_hat: true
  a_min: 0.3
  a_max: 2.0
reference:
  kind: pick_place
  pick_place:
    location1: [1.4379, 2.0000, -1.4121]
    yaw1: 0
    location2: [-2, -1.4379, -0.9121]
    yaw2: -1.5707963267948966              # -π/2
    final_position: [0, 0, 0]
    final_yaw: 0
    dip_depth: 0.1
    dip_duration: 5
    t_dip1: 27
    t_grasp: 29
    t_retract1: 32
    t_transfer: 40
    transfer_centre: 45
    transfer_rate: 1
    t_arrive2: 60
    t_dip2: 67
    t_release: 70
    t_retract2: 73
    t_final: 80
    arm_home: [-0.7853981633974483, 2.356194490192345]     # [-π/4, 3π/4]
    arm_extended: [0.7853981633974483, 0.7853981633974483]  # [π/4, π/4]
    arm_rate: 2
    t_extend1: 25
    t_retract_arm1: 35
    t_extend2: 65
    t_retract_arm2: 75
arm_motion:
  kind: pick_place
run:
  duration: 100
