#!/usr/bin/python3
"""Benchmark: build the campaign report of a large synthetic campaign.

Usage:
    /usr/bin/python3 analysis/bench_report.py [--trials 10000] [--params 15]
        [--series 100] [--samples 1001] [--compare] [--keep DIR] [--budget 60]

Writes a synthetic campaign (13 metrics, --params dispersed parameters, /timeseries for
--series trials) into a temporary directory, then runs ``report.py`` on it as a separate
process (interpreter start and imports included) and prints the wall time; with
``--compare`` a second, paired campaign is written and the comparison report timed too.
The report is single-threaded, so its CPU time (user + system, also printed) is its wall
time on an idle machine; on a loaded machine (concurrent builds) the wall time is longer.
Exit code 1 when a report needs more than --budget seconds of both wall and CPU time (the
target is < 60 s for 10,000 trials on the 2-core development machine).
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import synthetic  # noqa: E402


def timed_report(args, out):
    env = dict(os.environ, MPLBACKEND="Agg")
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    r = subprocess.run(["/usr/bin/python3", os.path.join(HERE, "report.py"), *args, "-o", out],
                       capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    if r.returncode != 0:
        sys.stderr.write(r.stderr)
        raise SystemExit(f"report.py failed with exit code {r.returncode}")
    with open(os.path.join(out, "summary.json")) as fh:
        s = json.load(fh)
    return wall, cpu, s


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="bench_report.py", description=__doc__.split("\n")[0])
    ap.add_argument("--trials", type=int, default=10_000)
    ap.add_argument("--params", type=int, default=15)
    ap.add_argument("--series", type=int, default=100, help="trials with /timeseries")
    ap.add_argument("--samples", type=int, default=1001, help="time samples per series")
    ap.add_argument("--compare", action="store_true", help="also time --compare")
    ap.add_argument("--keep", help="write files and reports here instead of a temp dir")
    ap.add_argument("--budget", type=float, default=60.0, help="seconds allowed per report")
    a = ap.parse_args(argv)

    tmp = None
    if a.keep:
        d = a.keep
        os.makedirs(d, exist_ok=True)
    else:
        tmp = tempfile.TemporaryDirectory(prefix="uamc_bench_")
        d = tmp.name
    camp = os.path.join(d, "bench_campaign.h5")
    t0 = time.perf_counter()
    synthetic.write_campaign(camp, n_trials=a.trials, n_params=a.params,
                             n_timeseries=a.series, n_samples=a.samples, duration=100.0)
    other = None
    if a.compare:
        other = os.path.join(d, "bench_campaign_other.h5")
        synthetic.write_campaign(other, n_trials=a.trials, n_params=a.params,
                                 n_timeseries=a.series, n_samples=a.samples, duration=100.0,
                                 scale={"rms_pos_err": 0.9})
    gen = time.perf_counter() - t0
    print(f"synthetic files: {a.trials} trials, {a.params} parameters, 13 metrics, "
          f"{a.series} series x {a.samples} samples ({gen:.1f} s to write)")
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = float("nan")
    print(f"machine: {os.cpu_count()} cores, load average {load:.1f} before the run")

    ok = True
    wall, cpu, s = timed_report([camp], os.path.join(d, "report"))
    print(f"campaign report: {wall:.1f} s wall, {cpu:.1f} s CPU (user + system; the wall "
          f"time on an idle machine), {len(s['figures'])} figures")
    ok &= min(wall, cpu) <= a.budget
    if other:
        wall, cpu, s = timed_report([camp, "--compare", other],
                                    os.path.join(d, "report_compare"))
        print(f"campaign report with --compare: {wall:.1f} s wall, {cpu:.1f} s CPU, "
              f"{len(s['figures'])} figures")
        ok &= min(wall, cpu) <= a.budget
    if tmp is not None:
        tmp.cleanup()
    if not ok:
        print(f"over the budget of {a.budget:.0f} s", file=sys.stderr)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
