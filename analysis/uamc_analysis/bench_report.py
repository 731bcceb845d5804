"""Benchmark: the wall and CPU time of the campaign report of given files.

Usage:
    /usr/bin/python3 -m uamc_analysis bench CAMPAIGN.h5 [--compare OTHER.h5] [--budget 60]
        [--keep DIR]

Runs ``python3 -m uamc_analysis report`` on the file as a separate process (interpreter
start and imports included) and prints its wall time; with ``--compare`` the comparison
report of the two files is timed too. The report is single-threaded, so its CPU time (user +
system, also printed) is its wall time on an idle machine; on a loaded machine (concurrent
builds) the wall time is longer. Exit code 1 when a report needs more than --budget seconds
of both wall and CPU time (the target is < 60 s for 10,000 trials on the 2-core development
machine). The 10,000-trial synthetic files of that target are written by the test fixture
(analysis/README.md, "Benchmark").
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

#: the folder holding this package: the child report imports it from there
PACKAGE_PARENT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def timed_report(args, out):
    path = os.pathsep.join(p for p in (PACKAGE_PARENT, os.environ.get("PYTHONPATH", "")) if p)
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=path)
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "uamc_analysis", "report", *args, "-o", out],
                       capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    if r.returncode != 0:
        sys.stderr.write(r.stderr)
        raise SystemExit(f"uamc_analysis report failed with exit code {r.returncode}")
    with open(os.path.join(out, "summary.json")) as fh:
        s = json.load(fh)
    return wall, cpu, s


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m uamc_analysis bench",
                                 description=__doc__.split("\n")[0])
    ap.add_argument("campaign", help="campaign file to report")
    ap.add_argument("--compare", help="also time the comparison with this paired campaign")
    ap.add_argument("--keep", help="write the reports here instead of a temp dir")
    ap.add_argument("--budget", type=float, default=60.0, help="seconds allowed per report")
    a = ap.parse_args(argv)
    for p in (a.campaign, a.compare):
        if p and not os.path.isfile(p):
            print(f"uamc_analysis bench: error: {p}: no such file", file=sys.stderr)
            return 2

    tmp = None
    if a.keep:
        d = a.keep
        os.makedirs(d, exist_ok=True)
    else:
        tmp = tempfile.TemporaryDirectory(prefix="uamc_bench_")
        d = tmp.name
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = float("nan")
    print(f"machine: {os.cpu_count()} cores, load average {load:.1f} before the run")

    ok = True
    wall, cpu, s = timed_report([a.campaign], os.path.join(d, "report"))
    print(f"campaign report: {wall:.1f} s wall, {cpu:.1f} s CPU (user + system; the wall "
          f"time on an idle machine), {len(s['figures'])} figures")
    ok &= min(wall, cpu) <= a.budget
    if a.compare:
        wall, cpu, s = timed_report([a.campaign, "--compare", a.compare],
                                    os.path.join(d, "report_compare"))
        print(f"campaign report with --compare: {wall:.1f} s wall, {cpu:.1f} s CPU, "
              f"{len(s['figures'])} figures")
        ok &= min(wall, cpu) <= a.budget
    if tmp is not None:
        tmp.cleanup()
    if not ok:
        print(f"over the budget of {a.budget:.0f} s", file=sys.stderr)
    return 0 if ok else 1
