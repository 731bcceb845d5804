# fig5_figure8_moving_arm over the authors' own robustness ranges (SCENARIOS.md, random_initialization.m):
# ±30 % on every mass, ±40 % on the inertia (principal moments; the link inertias are not
# dispersed: independent per-axis scaling of a thin link's moments violates the triangle
# inequality), ±15 % on link lengths, disturbance components U[-0.5, 0.5] (N, N m).
# Metrics over [20, end] s unless noted. Run: uamc run campaigns/fig5_moving_arm_authors.yaml -o fig5_moving_arm_authors.h5
name: fig5_moving_arm_authors
scenario: scenarios/fig5_figure8_moving_arm.yaml
trials: 1000
seed: 4242
design: latin_hypercube
set:
  metrics.window_start: 20

dispersions:
  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: vehicle.arm.link1.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: vehicle.arm.link2.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: vehicle.arm.link3.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - path: vehicle.inertia
    distribution: inertia
    scale: {distribution: uniform, lo: -0.4, hi: 0.4}
    max_angle_deg: 0
  - {path: vehicle.arm.link1.length, distribution: uniform, relative: true, lo: -0.15, hi: 0.15}
  - {path: vehicle.arm.link2.length, distribution: uniform, relative: true, lo: -0.15, hi: 0.15}
  - {path: vehicle.arm.link3.length, distribution: uniform, relative: true, lo: -0.15, hi: 0.15}
  - {path: disturbance.force_w, distribution: uniform, lo: -0.5, hi: 0.5}
  - {path: disturbance.torque_b, distribution: uniform, lo: -0.5, hi: 0.5}

timeseries:
  every_nth: 20
  worst_k: 10
  worst_metric: rms_pos_err
  period: 0.1
