# fig4_figure8_fixed_arm over ranges wider than the authors': ±50 % masses, ±60 % principal inertias with the
# principal axes rotated up to 15°, ±25 % link lengths, arm mount offset ±3 cm, disturbance
# components U[-1, 1] (N, N m), initial position ±1 m and yaw ±45°, the initial mass
# estimate â(0) from a 50 % to a 150 % mass guess, and a 1 cm CoM offset of the arm mount.
name: fig4_fixed_arm_wide
scenario: scenarios/fig4_figure8_fixed_arm.yaml
trials: 512
seed: 777
design: sobol
set:
  metrics.window_start: 20
dispersions:
  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.5, hi: 0.5}
  - {path: vehicle.arm.link1.mass, distribution: uniform, relative: true, lo: -0.5, hi: 0.5}
  - {path: vehicle.arm.link2.mass, distribution: uniform, relative: true, lo: -0.5, hi: 0.5}
  - {path: vehicle.arm.link3.mass, distribution: uniform, relative: true, lo: -0.5, hi: 0.5}
  - path: vehicle.inertia
    distribution: inertia
    scale: {distribution: uniform, lo: -0.6, hi: 0.6}
    max_angle_deg: 15
  - {path: vehicle.arm.link1.length, distribution: uniform, relative: true, lo: -0.25, hi: 0.25}
  - {path: vehicle.arm.link2.length, distribution: uniform, relative: true, lo: -0.25, hi: 0.25}
  - {path: vehicle.arm.mount_b, distribution: uniform, lo: -0.03, hi: 0.03}
  - {path: disturbance.force_w, distribution: uniform, lo: -1.0, hi: 1.0}
  - {path: disturbance.torque_b, distribution: uniform, lo: -1.0, hi: 1.0}
  - {path: 'initial.p_w[0]', distribution: uniform, relative: true, lo: -0.5, hi: 0.5}
  - {path: 'initial.p_w[1]', distribution: uniform, relative: true, lo: -0.5, hi: 0.5}
  - {path: 'initial.rpy[2]', distribution: uniform, lo: -0.7853981633974483, hi: 0.7853981633974483}
  - {path: controller.a_hat0, distribution: log_uniform, lo: 0.351, hi: 1.053}

timeseries:
  every_nth: 20
  worst_k: 10
  period: 0.1
