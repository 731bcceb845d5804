# Small tuning for the MPI test (tests/cluster/test_mpi.sh): the MPI test campaign's trials
# (some fail early), two free gains, a few evaluations, a small held-out set.
name: mpi_tune_test
campaign: mpi_campaign.yaml
trials: 6
seed: 3
free:
  - {path: controller.k1, lo: 0.1, hi: 2.0, log: true}
  - {path: controller.k4, lo: 2, hi: 30, log: true}
objective:
  terms:
    - {metric: rms_pos_err, statistic: p95, weight: 1}
  failure_penalty: 10
algorithm: {name: bobyqa, max_evaluations: 5, initial_step: 0.2}
heldout: {seed: 4, trials: 6}
