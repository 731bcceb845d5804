# Tuned against tuned (docs/CONTROLLERS.md): the training trials of every tuning in
# campaigns/tune_compare_*.yaml. compare_ci.yaml's scenario, seed, design and dispersions
# (so its 8 trials, the same draws: a trial's randomness depends on seed, trial and
# dimension only), with the other controller kinds added at their default gains. Each tuning
# flies only its own controller on these 8 trials.
name: compare_train
scenario: scenarios/fig5_figure8_moving_arm.yaml
trials: 8
seed: 20261216
design: latin_hypercube
set:
  run.duration: 5
  metrics.window_start: 0
controllers:
  - {name: adaptive}
  - name: nonadaptive
    set: {controller.lambda: 0, controller.k_df: 0, controller.k_dtau: 0,
          'controller.gamma[0]': 0, 'controller.gamma[1]': 0, 'controller.gamma[2]': 0,
          'controller.gamma[3]': 0, 'controller.gamma[4]': 0, 'controller.gamma[5]': 0}
  - {name: geometric, set: {controller.kind: geometric}}
  - {name: geometric_integral, set: {controller.kind: geometric_integral}}
  - {name: px4, set: {controller.kind: px4_cascade}}
dispersions:
  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: vehicle.arm.link1.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: vehicle.arm.link2.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: vehicle.arm.link3.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: disturbance.force_w, distribution: uniform, lo: -0.5, hi: 0.5}
  - {path: disturbance.torque_b, distribution: uniform, lo: -0.5, hi: 0.5}
timeseries:
  every_nth: 0
  worst_k: 0
