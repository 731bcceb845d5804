# Robustness margin in Dryden intensity: wind speed at 20 ft (m/s): the moving-arm figure-8 in flight
# (scenarios/fig5_flight_realistic.yaml, every other model at its nominal value, nothing else
# dispersed), swept uniformly over [0, 20] m/s. The margin is where the failure rate
# crosses 5 %, with a bootstrap confidence interval:
#   uamc run campaigns/margin_turbulence.yaml -o margin_turbulence.h5
#   PYTHONPATH=analysis /usr/bin/python3 -m uamc_analysis margin margin_turbulence.h5 --factor wind.dryden.w20 -o margin_turbulence
name: margin_turbulence
scenario: scenarios/fig5_flight_realistic.yaml
trials: 400
seed: 5151
design: latin_hypercube
set:
  run.duration: 30
  metrics.window_start: 10

dispersions:
  - {path: wind.dryden.w20, distribution: uniform, lo: 0, hi: 20}
