# Fig. 6 (pick and place) in flight: everything of fig6_pick_and_place.yaml, plus rotors, motors, sensors, wind and
# rotor drag. Run one trial: uamc sim campaigns/scenarios/fig6_pick_place_realistic.yaml -o trace.h5
#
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
name: fig6_pick_place_realistic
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
  sampled: true                           # the sensors deliver samples
  dt: 0.0005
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
# --- flight realism (docs/SCENARIO.md; the campaign disperses most of these) ---------------
# actuators .......... PX4 SITL Iris (1.5 kg) of PX4-Autopilot's Gazebo models, iris.sdf:
#                      motorConstant 5.84e-6 N/(rad/s)², momentConstant 0.06 m,
#                      timeConstantUp 0.0125 s (timeConstantDown 0.025 s), rotors at
#                      (±0.13, ±0.22) m; f_max = vehicle.thrust_max / 4.
# sensors ............ gyro: Bosch BMI088 datasheet (BST-BMI088-DS001): noise density
#                      0.014 °/s/√Hz, over a 200-Hz bandwidth σ = 0.014 √200 °/s = 3.5e-3 rad/s;
#                      resolution at ±2000 °/s, 16 bit: 0.061 °/s = 1.065e-3 rad/s.
#                      p, v, R: an estimator's output (assumed: 1-2 cm, 2-3 cm/s, 0.5°-1°);
#                      encoders: 12 bit (2π/4096 rad).
# wind, aero ......... Dryden low-altitude form at 2 m with W20 = 3.86 m/s (half of
#                      MIL-F-8785C's "light" 15 kt); the rotor-drag coefficients are assumed.
actuators:
  enabled: true
  layout: x
  arm_length: 0.255
  thrust_coefficient: 5.84e-6
  drag_torque_coefficient: 3.504e-7
  f_min: 0
  f_max: 15
  motor_time_constant: 0.0125
  loe: {rotor: 1, fraction: 0, time: 50}
sensors:
  enabled: true
  position_sigma: [0.01, 0.01, 0.02]
  velocity_sigma: [0.02, 0.02, 0.03]
  attitude_sigma: [0.0087, 0.0087, 0.0175]
  gyro_sigma: [0.0035, 0.0035, 0.0035]
  gyro_bias: [0, 0, 0]
  gyro_bias_walk: [0.0001, 0.0001, 0.0001]
  gyro_quantum: 1.065e-3
  delay: 0.005
  sample_period: 0.0025
  joint_sigma: [0.001, 0.001]
  joint_quantum: 0.001534
wind:
  mean_w: [2, 1, 0]
  dryden: {enabled: true, w20: 3.86, altitude: 2, airspeed: 3, sample_period: 0.01}
  gust: {amplitude_w: [0, 3, 0], onset: 50, duration: 2}
aero:
  drag: [0.3, 0.3, 0.05]
