# Small campaign for the MPI and shard tests (tests/cluster/test_mpi.sh, test_merge.cpp):
# 18 trials of 4 s on the Bullet plant; the dispersed tilt limit makes some trials
# fail early, so trial lengths are unequal (what the MPI load balancing must cope with).
name: mpi_test
scenario: ../../../campaigns/scenarios/fig5_figure8_moving_arm.yaml
trials: 18
seed: 7
design: latin_hypercube
set:
  run.duration: 4
dispersions:
  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}
  - {path: vehicle.arm.link2.length, distribution: uniform, relative: true, lo: -0.15, hi: 0.15}
  - {path: disturbance.force_w, distribution: uniform, lo: -0.5, hi: 0.5}
  - {path: metrics.max_tilt, distribution: uniform, lo: 0.05, hi: 0.6}
timeseries:
  every_nth: 4
  worst_k: 3
  period: 0.1
