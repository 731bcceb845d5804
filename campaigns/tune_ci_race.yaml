# The grid of tune_ci_grid.yaml raced by successive halving (docs/TUNE.md, "Grid and racing"):
# every candidate runs the first 2 of the 16 trials, the best half goes on to twice as many,
# and so on; the survivors run all 16. The CI smoke campaign (10 s), k1 and k4 on a 5 x 5
# grid (log scale), held out on 32 other trials.
#   uamc tune campaigns/tune_ci_race.yaml -o tune_ci_race.h5
name: tune_ci_race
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
racing: {first_trials: 2, eta: 2}
