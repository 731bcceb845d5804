# Tuned against tuned, part 3 of 5 (docs/CONTROLLERS.md): the geometric controller of compare_train.yaml
# tuned on its 8 training trials (the draws of compare_ci.yaml, the same for every tuning),
# k_x and k_v (controller.geometric.*) free, 12 evaluations of BOBYQA, objective p95
# rms_pos_err + 10 x failure rate, held out on 16 other trials (seed 7, the same for every
# tuning; compare_tuned.yaml flies them all).
#   uamc tune campaigns/tune_compare_geometric.yaml -o tune_compare_geometric.h5
name: tune_compare_geometric
campaign: compare_train.yaml
controller: geometric
free:
  - {path: controller.geometric.k_x, lo: 5, hi: 80, log: true}
  - {path: controller.geometric.k_v, lo: 2, hi: 30, log: true}
objective:
  terms:
    - {metric: rms_pos_err, statistic: p95, weight: 1}
  failure_penalty: 10
algorithm: {name: bobyqa, max_evaluations: 12, initial_step: 0.2}
heldout: {seed: 7, trials: 16}
