# The worst-case comparison of docs/CHECKS.md ("Worst-case search"): 3 s of the moving-arm figure-8,
# the error window from t = 0, the vehicle mass ±30 % and a constant force disturbance
# U[-0.5, 0.5]^3 N (4 dimensions).
#   uamc worst campaigns/worst3s.yaml -o w.yaml --budget 60 [--method crs2]
name: worst3s
scenario: scenarios/fig5_figure8_moving_arm.yaml
trials: 200
seed: 1
design: random         # Monte Carlo's first 60 trials are a prefix of its 200
set: {run.duration: 3, metrics.window_start: 0}
dispersions:
  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: disturbance.force_w, distribution: uniform, lo: -0.5, hi: 0.5}
