# Gain tuning for the paper's moving-arm robustness campaign (Fig. 5 figure-8 with the arm
# moving, the authors' dispersion ranges; campaign tune_fig5_eval.yaml, 30 s, RMS over the
# last 15 s). COBYLA searches the eight gains of the position/attitude loop and the
# adaptation (log scale) from the paper's Table 3, every candidate on the same 32 trials,
# with the tilt, thrust-saturation and failure constraints passed to NLopt. The start (Table
# 3) and the best gains are then compared on 200 held-out trials of another seed, flown at full
# fidelity: the original campaign fig5_moving_arm_authors.yaml (100 s, metrics over [20, 100] s,
# the scenario's 0.5 ms sample period), not the 30-s, 1-ms evaluation campaign.
#   uamc tune campaigns/tune_fig5_moving_arm.yaml -o tune_fig5.h5      (~6 min on 2 cores)
name: tune_fig5_moving_arm
campaign: tune_fig5_eval.yaml
trials: 32
seed: 5150
free:
  - {path: controller.k1, lo: 0.1, hi: 5, log: true}
  - {path: controller.k2, lo: 0.1, hi: 5, log: true}
  - {path: controller.k3, lo: 0.1, hi: 5, log: true}
  - {path: controller.k4, lo: 1, hi: 50, log: true}
  - {path: controller.k_df, lo: 0.1, hi: 10, log: true}
  - {path: controller.lambda, lo: 0.3, hi: 30, log: true}
  - {path: controller.k_dtau, lo: 0.5, hi: 50, log: true}
  - {path: controller.gamma, lo: 1.0e-4, hi: 0.1, log: true, scalar: true}
objective:
  terms:
    - {metric: rms_pos_err, statistic: p95, weight: 1}
    - {metric: effort_torque, statistic: mean, weight: 0.002}
  failure_penalty: 10
constraints:
  - {metric: max_tilt, statistic: p95, max: 0.6}
  - {metric: thrust_limit_fraction, statistic: p95, max: 0.01}
  - {failure_rate: {max: 0}}
algorithm:
  name: cobyla
  max_evaluations: 80
  initial_step: 0.15
  xtol_rel: 1.0e-3
  xtol_abs: 1.0e-3
  seed: 1
heldout: {campaign: fig5_moving_arm_authors.yaml, seed: 99, trials: 200}
