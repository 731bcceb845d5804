# Tuned against tuned, part 1 of 5 (docs/CONTROLLERS.md): the adaptive controller of compare_train.yaml
# tuned on its 8 training trials (the draws of compare_ci.yaml, the same for every tuning),
# k1 and k4 free, 12 evaluations of BOBYQA, objective p95 rms_pos_err + 10 x failure rate,
# held out on 16 other trials (seed 7, the same for every tuning; compare_tuned.yaml flies
# them all).
#   uamc tune campaigns/tune_compare_adaptive.yaml -o tune_compare_adaptive.h5
name: tune_compare_adaptive
campaign: compare_train.yaml
controller: adaptive
free:
  - {path: controller.k1, lo: 0.1, hi: 4.0, log: true}
  - {path: controller.k4, lo: 2, hi: 40, log: true}
objective:
  terms:
    - {metric: rms_pos_err, statistic: p95, weight: 1}
  failure_penalty: 10
algorithm: {name: bobyqa, max_evaluations: 12, initial_step: 0.2}
heldout: {seed: 7, trials: 16}
