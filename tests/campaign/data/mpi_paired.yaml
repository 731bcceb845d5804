# Paired campaign for the MPI test (tests/campaign/test_mpi.sh): three controllers of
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
timeseries:            # none: the default signal list names a_hat, which only the adaptive
  every_nth: 0         # law logs, and a paired file with series then fails (reported, issue 10)
  worst_k: 0
