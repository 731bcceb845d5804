# Gain tuning for flight: the paper's Table 3 gains fail almost every trial of
# fig5_flight_realistic.yaml (motor lag, sensor noise and delay, turbulence, a rotor fault; docs/REALISM.md,
# "Where the adaptive law starts to fail"). COBYLA searches the eight gains of the position and
# attitude loops and the adaptation (log scale) from Table 3, every candidate on the same 24
# trials of tune_fig5_flight_realistic_eval.yaml (30 s, RMS over the last 15 s). A failed trial
# costs failure_penalty / 24 in the objective (docs/TUNE.md), so the search first buys survival,
# then accuracy. The start and the best gains are then compared on 200 held-out trials of
# another seed of the full campaign fig5_flight_realistic.yaml (100 s, metrics over [20, 100] s).
#   uamc tune campaigns/tune_fig5_flight_realistic.yaml -o tune_flight.h5
name: tune_fig5_flight_realistic
campaign: tune_fig5_flight_realistic_eval.yaml
trials: 24
seed: 4242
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
algorithm:
  name: cobyla
  max_evaluations: 60
  initial_step: 0.3
  xtol_rel: 1.0e-3
  xtol_abs: 1.0e-3
  seed: 1
heldout: {campaign: fig5_flight_realistic.yaml, seed: 99, trials: 200}
