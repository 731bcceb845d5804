# Robustness margin in motor time constant τ_m (s): the moving-arm figure-8 in flight
# (scenarios/fig5_flight_realistic.yaml, every other model at its nominal value, nothing else
# dispersed), swept uniformly over [0.005, 0.05] s. The margin is where the failure rate
# crosses 5 %, with a bootstrap confidence interval:
#   uamc run campaigns/margin_motor_lag.yaml -o margin_motor_lag.h5
#   PYTHONPATH=analysis /usr/bin/python3 -m uamc_analysis margin margin_motor_lag.h5 --factor actuators.motor_time_constant -o margin_motor_lag
name: margin_motor_lag
scenario: scenarios/fig5_flight_realistic.yaml
trials: 400
seed: 5151
design: latin_hypercube
set:
  run.duration: 30
  metrics.window_start: 10

dispersions:
  - {path: actuators.motor_time_constant, distribution: uniform, lo: 0.005, hi: 0.05}
