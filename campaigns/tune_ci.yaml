# Quick gain tuning for continuous integration (well under a minute on 2 cores): the CI
# smoke campaign (moving-arm figure-8, authors' dispersions, 10 s) on 6 trials per
# candidate, k1 and k4 free, 16 evaluations of BOBYQA, held out on 12 other trials.
#   uamc tune campaigns/tune_ci.yaml -o tune_ci.h5
name: tune_ci
campaign: ci_smoke.yaml
trials: 6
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
algorithm: {name: bobyqa, max_evaluations: 16, initial_step: 0.2}
heldout: {seed: 8, trials: 12}
