# Reduced-size campaign for continuous integration: the paper's moving-arm figure-8 over
# the authors' dispersion ranges, 16 trials of 10 s. Gate it with, e.g.,
#   uamc check results.h5 --require 'failure_rate == 0' --require 'p95(rms_pos_err) < 1.0'
name: ci_smoke
scenario: scenarios/fig5_figure8_moving_arm.yaml
trials: 16
seed: 20261213
design: latin_hypercube
set:
  run.duration: 10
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
  - {path: disturbance.force_w, distribution: uniform, lo: -0.5, hi: 0.5}
  - {path: disturbance.torque_b, distribution: uniform, lo: -0.5, hi: 0.5}
timeseries:
  every_nth: 4
  worst_k: 2
  period: 0.05
