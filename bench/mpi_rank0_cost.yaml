# Short trials of the Fig. 5 campaign (campaigns/fig5_moving_arm_wide.yaml's dispersions, its
# every_nth and series period) for bench/mpi_rank0_cost.sh: 1-s trials cost a few ms of CPU,
# so many ranks on few cores make rank 0 handle hundreds of trials per second and its cost
# per trial (receiving, decoding, writing) shows against the trials' own.
name: mpi_rank0_cost
scenario: ../campaigns/scenarios/fig5_figure8_moving_arm.yaml
trials: 3000
seed: 777
design: sobol
set:
  run.duration: 1
  metrics.window_start: 0
dispersions:
  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.5, hi: 0.5}
  - {path: vehicle.arm.link1.mass, distribution: uniform, relative: true, lo: -0.5, hi: 0.5}
  - {path: vehicle.arm.link2.mass, distribution: uniform, relative: true, lo: -0.5, hi: 0.5}
  - {path: vehicle.arm.link3.mass, distribution: uniform, relative: true, lo: -0.5, hi: 0.5}
  - path: vehicle.inertia
    distribution: inertia
    scale: {distribution: uniform, lo: -0.6, hi: 0.6}
    max_angle_deg: 15
  - {path: vehicle.arm.link1.length, distribution: uniform, relative: true, lo: -0.25, hi: 0.25}
  - {path: vehicle.arm.link2.length, distribution: uniform, relative: true, lo: -0.25, hi: 0.25}
  - {path: vehicle.arm.mount_b, distribution: uniform, lo: -0.03, hi: 0.03}
  - {path: disturbance.force_w, distribution: uniform, lo: -1.0, hi: 1.0}
  - {path: disturbance.torque_b, distribution: uniform, lo: -1.0, hi: 1.0}
  - {path: 'initial.p_w[0]', distribution: uniform, relative: true, lo: -0.5, hi: 0.5}
  - {path: 'initial.p_w[1]', distribution: uniform, relative: true, lo: -0.5, hi: 0.5}
  - {path: 'initial.rpy[2]', distribution: uniform, lo: -0.7853981633974483, hi: 0.7853981633974483}
  - {path: controller.a_hat0, distribution: log_uniform, lo: 0.351, hi: 1.053}
timeseries:
  every_nth: 20
  worst_k: 2
  period: 0.1
