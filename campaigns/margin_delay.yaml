# Robustness margin in transport delay of p, v, R, ω (s): the moving-arm figure-8 in flight
# (scenarios/fig5_flight_realistic.yaml, every other model at its nominal value, nothing else
# dispersed), swept uniformly over [0, 0.02] s. The margin is where the failure rate
# crosses 5 %, with a bootstrap confidence interval:
#   uamc run campaigns/margin_delay.yaml -o margin_delay.h5
#   PYTHONPATH=analysis /usr/bin/python3 -m uamc_analysis margin margin_delay.h5 --factor sensors.delay -o margin_delay
name: margin_delay
scenario: scenarios/fig5_flight_realistic.yaml
trials: 400
seed: 5151
design: latin_hypercube
set:
  run.duration: 30
  metrics.window_start: 10

dispersions:
  - {path: sensors.delay, distribution: uniform, lo: 0, hi: 0.02}
