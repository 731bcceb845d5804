# A Pareto front of p95 rms_pos_err against mean effort_torque (docs/TUNE.md, "Pareto
# front"): tune_ci.yaml's problem (the CI smoke campaign, 10 s, 6 trials per candidate, k1 and
# k4 free), then one BOBYQA run of 10 evaluations per effort weight, every candidate on the
# same 6 trials; the front is written to /pareto/front, printed, and drawn by uamc report.
#   uamc tune campaigns/tune_ci_pareto.yaml -o tune_ci_pareto.h5
name: tune_ci_pareto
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
pareto:
  error: {metric: rms_pos_err, statistic: p95}
  effort: {metric: effort_torque, statistic: mean}
  weights: [0, 0.03, 0.1, 0.3]
  max_evaluations: 10
heldout: {seed: 8, trials: 12}
