# Tuned against tuned, part 5 of 5 (docs/CONTROLLERS.md): the px4 controller of compare_train.yaml tuned
# on its 8 training trials (the draws of compare_ci.yaml, the same for every tuning), xy_p
# and xy_vel_p (controller.px4.*: MPC_XY_P, MPC_XY_VEL_P_ACC) free, 12 evaluations of
# BOBYQA, objective p95 rms_pos_err + 10 x failure rate, held out on 16 other trials (seed
# 7, the same for every tuning; compare_tuned.yaml flies them all).
#   uamc tune campaigns/tune_compare_px4.yaml -o tune_compare_px4.h5
name: tune_compare_px4
campaign: compare_train.yaml
controller: px4
free:
  - {path: controller.px4.xy_p, lo: 0.3, hi: 4, log: true}
  - {path: controller.px4.xy_vel_p, lo: 0.5, hi: 8, log: true}
objective:
  terms:
    - {metric: rms_pos_err, statistic: p95, weight: 1}
  failure_penalty: 10
algorithm: {name: bobyqa, max_evaluations: 12, initial_step: 0.2}
heldout: {seed: 7, trials: 16}
