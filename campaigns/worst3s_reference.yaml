# The trials of worst3s.yaml under a converged integration: dopri5 at rtol = atol = 1e-8
# (about 3 times the default's cost). The reference of docs/SPEED.md, "The tail":
#   uamc run campaigns/worst3s.yaml --trials 10000 --verify 100 -o worst3s.h5
#   uamc run campaigns/worst3s_reference.yaml --trials 10000 -o worst3s_reference.h5
#   /usr/bin/python3 analysis/compare_runs.py worst3s.h5 worst3s_reference.h5
name: worst3s_reference
scenario: scenarios/fig5_figure8_moving_arm.yaml
trials: 200
seed: 1
design: random
set: {run.duration: 3, metrics.window_start: 0, physics.integrator: dopri5, physics.rtol: 1e-8, physics.atol: 1e-8}
dispersions:
  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: disturbance.force_w, distribution: uniform, lo: -0.5, hi: 0.5}
