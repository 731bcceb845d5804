# fig6_pick_and_place over the authors' own robustness ranges (SCENARIOS.md, random_initialization.m):
# ±30 % on every mass, ±40 % on the inertia (principal moments; the link inertias are not
# dispersed: independent per-axis scaling of a thin link's moments violates the triangle
# inequality), ±15 % on link lengths, disturbance components U[-0.5, 0.5] (N, N m).
# Metrics over [0, end] s unless noted. Run: uamc run campaigns/fig6_pick_place_authors.yaml -o fig6_pick_place_authors.h5
name: fig6_pick_place_authors
scenario: scenarios/fig6_pick_and_place.yaml
trials: 500
seed: 4242
design: latin_hypercube
set:
  metrics.window_start: 0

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
  - {path: payload.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
timeseries:
  every_nth: 20
  worst_k: 10
  worst_metric: rms_pos_err
  period: 0.1
