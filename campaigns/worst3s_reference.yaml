# The trials of worst3s.yaml under the reference integration, RK4 at physics.dt / 8 on the
# same sample grid (about 30 times the default's cost: 0.25 CPU-s a trial, 42 CPU-min for
# 10,000). The reference of docs/SPEED.md, "The tail":
#   uamc run campaigns/worst3s.yaml --trials 10000 --verify 100 -o worst3s.h5
#   uamc run campaigns/worst3s_reference.yaml --trials 10000 -o worst3s_reference.h5
#   PYTHONPATH=analysis /usr/bin/python3 -m uamc_analysis compare worst3s.h5 worst3s_reference.h5
name: worst3s_reference
scenario: scenarios/fig5_figure8_moving_arm.yaml
trials: 200
seed: 1
design: random
set: {run.duration: 3, metrics.window_start: 0, physics.integrator: rk4, physics.substeps: 8}
dispersions:
  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: disturbance.force_w, distribution: uniform, lo: -0.5, hi: 0.5}
