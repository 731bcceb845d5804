# Robustness margin in roll-rate gyro noise σ (rad/s): the moving-arm figure-8 in flight
# (scenarios/fig5_flight_realistic.yaml, every other model at its nominal value, nothing else
# dispersed), swept uniformly over [0, 0.2] rad/s. The margin is where the failure rate
# crosses 5 %, with a bootstrap confidence interval:
#   uamc run campaigns/margin_gyro_noise.yaml -o margin_gyro_noise.h5
#   PYTHONPATH=analysis /usr/bin/python3 -m uamc_analysis margin margin_gyro_noise.h5 --factor sensors.gyro_sigma[0] -o margin_gyro_noise
name: margin_gyro_noise
scenario: scenarios/fig5_flight_realistic.yaml
trials: 400
seed: 5151
design: latin_hypercube
set:
  run.duration: 30
  metrics.window_start: 10

dispersions:
  - {path: "sensors.gyro_sigma[0]", distribution: uniform, lo: 0, hi: 0.2}
