# Waypoints from a CSV file (waypoints_survey.csv, next to this file): the adaptive law of
# Fig. 4 (fixed arm, Bullet multibody) follows a C⁸ spline through them, facing each leg
# (yaw from the file's yaw column). Everything else is fig4_figure8_fixed_arm.yaml:
#   vehicle.mass, vehicle.inertia ........ paper Table 1 (m = 1.6 kg, J = diag(0.03, 0.03, 0.05))
#   disturbance.force_w .................. paper Sec. 4.1: [0.3, 0.3, 0.3] N at the CoM, frame W
#   initial.p_w .......................... paper Sec. 4.1: p(0) = [-2, 2, 0]
#   controller ........................... paper Table 3 and Sec. 4.1 with ERRATA.md
#   reference.waypoints.points ........... project: the CSV above (t in s, x y z in m, yaw in rad)
#   run.duration ......................... the last waypoint (36 s) plus 4 s of hold
name: waypoints_survey
vehicle:
  mass: 1.6
  inertia: [0.03, 0.03, 0.05, 0, 0, 0]
  arm:
    present: true
disturbance:
  force_w: [0.3, 0.3, 0.3]
initial:
  p_w: [-2.0, 2.0, 0.0]
controller:
  k1: 0.4
  k2: 0.5
  k3: 0.5
  k4: 7.0
  k_df: 1.0
  lambda: 3.0
  k_dtau: 5.0
  k_psi: 1.0
  gamma: [0.001, 0.001, 0.001, 0.001, 0.001, 0.001]
  a_hat0: 0.7518796992481204   # 1/(0.7 x 1.9 kg)
  j_v_hat0: [0.018, 0.018, 0.03, 0, 0, 0]
  u0: 18.639                   # hover, 1.9 kg x 9.81
reference:
  kind: waypoints
  yaw:
    mode: from_file
  waypoints:
    points: waypoints_survey.csv
arm_motion:
  kind: fixed
  fixed: [0, 0]
run:
  duration: 40
