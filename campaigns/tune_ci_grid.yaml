# Grid tuning for comparison with racing (docs/TUNE.md, "Grid and racing"): the CI smoke
# campaign (moving-arm figure-8, authors' dispersions, 10 s) on 16 trials per candidate, k1
# and k4 on a 5 x 5 grid (log scale), every candidate on every trial, held out on 32 other
# trials. tune_ci_race.yaml is the same grid raced by successive halving.
#   uamc tune campaigns/tune_ci_grid.yaml -o tune_ci_grid.h5
name: tune_ci_grid
campaign: ci_smoke.yaml
trials: 16
seed: 7
free:
  - {path: controller.k1, lo: 0.1, hi: 2.0, log: true}
  - {path: controller.k4, lo: 2, hi: 30, log: true}
objective:
  terms:
    - {metric: rms_pos_err, statistic: p95, weight: 1}
    - {metric: effort_torque, statistic: mean, weight: 0.001}
  failure_penalty: 10
constraints:
  - {metric: max_tilt, statistic: p95, max: 0.8}
  - {failure_rate: {max: 0}}
algorithm: {name: grid, grid_points: 5}
heldout: {seed: 8, trials: 32}
