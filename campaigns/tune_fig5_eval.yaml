# Evaluation campaign of the shipped gain tuning (tune_fig5_moving_arm.yaml): the paper's
# moving-arm figure-8 (Fig. 5) over the authors' own dispersion ranges (SCENARIOS.md,
# "The authors' own robustness study": ±30 % masses, ±40 % inertia, ±15 % link lengths,
# d_f, d_τ ~ U[-0.5, 0.5] per component; the dispersions of fig5_moving_arm_authors.yaml),
# shortened to 30 s (three laps of the figure-8) with the RMS errors over the last 15 s
# (SCENARIOS.md: "RMSE ... over the last 15 s") and physics.dt = 1 ms (under the default
# integrator auto: ark4, metrics sampled every 1 ms), so that one candidate on 32 trials
# costs some 1.5-3 s on 2 cores (docs/TUNE.md, "Tuning gains"). The tuning overrides the trial count and the seed; the
# held-out trials use another seed and more trials.
name: tune_fig5_eval
scenario: scenarios/fig5_figure8_moving_arm.yaml
trials: 32
seed: 5150
design: latin_hypercube
set:
  run.duration: 30
  physics.dt: 0.001
  controller.dt: 0.001
  metrics.window_start: 15
dispersions:
  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: vehicle.arm.link1.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: vehicle.arm.link2.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: vehicle.arm.link3.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - path: vehicle.inertia
    distribution: inertia
    scale: {distribution: uniform, lo: -0.4, hi: 0.4}
    max_angle_deg: 0
  - {path: vehicle.arm.link1.length, distribution: uniform, relative: true, lo: -0.15, hi: 0.15}
  - {path: vehicle.arm.link2.length, distribution: uniform, relative: true, lo: -0.15, hi: 0.15}
  - {path: vehicle.arm.link3.length, distribution: uniform, relative: true, lo: -0.15, hi: 0.15}
  - {path: disturbance.force_w, distribution: uniform, lo: -0.5, hi: 0.5}
  - {path: disturbance.torque_b, distribution: uniform, lo: -0.5, hi: 0.5}
