# Paired campaign for the MPI test (tests/cluster/test_mpi.sh): three controllers of
# different state sizes (adaptive 17, geometric_integral 6, px4_cascade 12) on the same
# 6 trials of 2 s; under mpirun every controller's table must equal the single process's.
name: mpi_paired
scenario: ../../../campaigns/scenarios/fig5_figure8_moving_arm.yaml
trials: 6
seed: 11
design: latin_hypercube
set:
  run.duration: 2
controllers:
  - {name: adaptive}
  - {name: geometric_integral, set: {controller.kind: geometric_integral}}
  - {name: px4, set: {controller.kind: px4_cascade}}
dispersions:
  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: disturbance.force_w, distribution: uniform, lo: -0.5, hi: 0.5}
timeseries:            # each controller stores its own signals: a_hat for the adaptive law
  every_nth: 2         # only, and each law's telemetry
  worst_k: 1
  period: 0.1
  signals: [pos_err, p, p_d, u, tau, a_hat, telemetry]
