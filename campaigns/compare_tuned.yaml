# Tuned against tuned (docs/CONTROLLERS.md): compare_train.yaml's controllers, each with its default gains
# (Table 3 for the two backstepping laws, the scaled published gains of docs/CONTROLLERS.md
# for the others) and with the gains its tuning finds with the default integrator, auto
# (campaigns/tune_compare_*.yaml: the same 8 training trials for every tuning). Run it on the
# tunings' held-out trials (seed 7, 16 trials):
#   uamc run campaigns/compare_tuned.yaml --seed 7 --trials 16 -o tuned.h5
name: compare_tuned
scenario: scenarios/fig5_figure8_moving_arm.yaml
trials: 8
seed: 20261216
design: latin_hypercube
set:
  run.duration: 5
  metrics.window_start: 0
controllers:
  - {name: adaptive}
  - {name: nonadaptive, set: {controller.lambda: 0, controller.k_df: 0, controller.k_dtau: 0,
     'controller.gamma[0]': 0, 'controller.gamma[1]': 0, 'controller.gamma[2]': 0,
     'controller.gamma[3]': 0, 'controller.gamma[4]': 0, 'controller.gamma[5]': 0}}
  - name: adaptive_tuned         # tune_compare_adaptive.yaml, best of 12 evaluations
    set: {controller.k1: 3.3946627996559147, controller.k4: 7.313788708805625}
  - name: nonadaptive_tuned      # tune_compare_nonadaptive.yaml, best of 12 (k1 at its upper bound)
    set: {controller.k1: 3.999999999999999, controller.k4: 7.871280069784372,
          controller.lambda: 0, controller.k_df: 0, controller.k_dtau: 0,
          'controller.gamma[0]': 0, 'controller.gamma[1]': 0, 'controller.gamma[2]': 0,
          'controller.gamma[3]': 0, 'controller.gamma[4]': 0, 'controller.gamma[5]': 0}
  - {name: geometric, set: {controller.kind: geometric}}
  - name: geometric_tuned        # tune_compare_geometric.yaml, best of 12 (k_x at its upper bound)
    set: {controller.kind: geometric, controller.geometric.k_x: 79.99999999999997,
          controller.geometric.k_v: 6.982423732101925}
  - {name: geometric_integral, set: {controller.kind: geometric_integral}}
  - name: geometric_integral_tuned  # tune_compare_geometric_integral.yaml, best of 12
    set: {controller.kind: geometric_integral, controller.geometric.k_x: 37.556492796515045,
          controller.geometric.k_v: 7.42709142337183}
  - {name: px4, set: {controller.kind: px4_cascade}}
  - name: px4_tuned              # tune_compare_px4.yaml, best of 12
    set: {controller.kind: px4_cascade, controller.px4.xy_p: 1.1965838140381944,
          controller.px4.xy_vel_p: 4.8865160464401365}
dispersions:
  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: vehicle.arm.link1.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: vehicle.arm.link2.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: vehicle.arm.link3.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: disturbance.force_w, distribution: uniform, lo: -0.5, hi: 0.5}
  - {path: disturbance.torque_b, distribution: uniform, lo: -0.5, hi: 0.5}
timeseries:
  every_nth: 4
  worst_k: 1
  period: 0.05
  signals: [pos_err, yaw_err, p, p_d, psi, psi_d, u, tau, a_hat]
