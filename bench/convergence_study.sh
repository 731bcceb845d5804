#!/usr/bin/env bash
# Physics-step convergence study (README, "Choosing the physics step"): runs the paper's
# scenarios at dt = 2, 1, 0.5, 0.25, 0.125 ms (controller evaluated at every integrator
# stage, so one dt sets both) and prints each metric's relative change on halving dt.
# Usage: bench/convergence_study.sh [path/to/uamc] [duration_s]
set -euo pipefail
UAMC=${1:-build/release/uamc}
DUR=${2:-100}
OUT=$(mktemp -d)
for sc in fig4_figure8_fixed_arm fig5_figure8_moving_arm fig6_pick_and_place; do
  for dt in 0.002 0.001 0.0005 0.00025 0.000125; do
    "$UAMC" sim "campaigns/scenarios/$sc.yaml" -o "$OUT/$sc-$dt.h5" --set physics.dt=$dt --set controller.dt=$dt \
      --set run.duration=$DUR --log-period 0.1 > /dev/null
  done
done
/usr/bin/python3 - "$OUT" <<'PY'
import sys, h5py, glob, os
out = sys.argv[1]
names = ["rms_pos_err", "max_pos_err", "final_pos_err", "rms_yaw_err", "settling_time", "effort_thrust", "effort_torque", "max_tilt"]
for sc in ["fig4_figure8_fixed_arm", "fig5_figure8_moving_arm", "fig6_pick_and_place"]:
    print(f"\n{sc}: metric values, then relative change on halving dt")
    dts = ["0.002", "0.001", "0.0005", "0.00025", "0.000125"]
    vals = {}
    for dt in dts:
        with h5py.File(os.path.join(out, f"{sc}-{dt}.h5")) as f:
            vals[dt] = {n: float(f["metrics"].attrs[n]) for n in names}
            vals[dt]["outcome"] = f["metrics"].attrs["outcome_name"]
    print("dt [ms]      " + " ".join(f"{n:>14s}" for n in names))
    for dt in dts:
        print(f"{float(dt)*1e3:8.3f}     " + " ".join(f"{vals[dt][n]:14.6g}" for n in names) + "  " + str(vals[dt]["outcome"]))
    for a, b in zip(dts, dts[1:]):
        rel = [abs(vals[b][n] - vals[a][n]) / max(abs(vals[b][n]), 1e-12) for n in names]
        print(f"{float(a)*1e3:.3f}->{float(b)*1e3:.3f} " + " ".join(f"{100*r:13.3f}%" for r in rel))
PY
rm -rf "$OUT"
