"""Per-trial comparison of two result files of the same campaign run with two integrations
(for example the default and a converged reference): for every metric, the largest per-trial
disagreement, its trial, and the largest disagreement among the 10 largest values of the
metric. The disagreement is the one ``uamc run --verify`` stores (docs/CAMPAIGN.md):
|x - r| / max(|r|, 1e-3 max |r|), and the absolute difference for a fraction of the run
(unit "1"); trials whose outcomes differ are counted, trials that fail in both are left out.

    /usr/bin/python3 -m uamc_analysis compare RUN.h5 REFERENCE.h5 [--markdown]
"""
from __future__ import annotations

import argparse
import sys

import numpy as np

from .uamc_io import UamcFileError, load_campaign


def compare(a_path: str, b_path: str):
    a = load_campaign(a_path).trials
    b = load_campaign(b_path).trials
    common = np.intersect1d(a.index, b.index)
    ia, ib = np.searchsorted(a.index, common), np.searchsorted(b.index, common)
    both_ok = (a.outcome[ia] == 0) & (b.outcome[ib] == 0)
    rows = []
    for m in a.metrics:
        if m not in b.metrics or m == "sim_time":
            continue
        x, r = a.metrics[m][ia][both_ok], b.metrics[m][ib][both_ok]
        if x.size == 0:
            continue
        unit = a.metric_meta.get(m, {}).get("unit", "")
        floor = 1.0 if unit == "1" else max(1e-3 * float(np.max(np.abs(r))), np.finfo(float).tiny)
        d = np.where(x == r, 0.0, np.abs(x - r) / np.maximum(np.abs(r), floor))
        j = int(np.argmax(d))
        top = np.argsort(-x, kind="stable")[:10]
        rows.append((m, float(d[j]), int(common[both_ok][j]), float(d[top].max())))
    return len(common), int(np.count_nonzero(a.outcome[ia] != b.outcome[ib])), rows


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python3 -m uamc_analysis compare", description=__doc__.splitlines()[0])
    p.add_argument("run")
    p.add_argument("reference")
    p.add_argument("--markdown", action="store_true", help="a Markdown table")
    a = p.parse_args(argv)
    try:
        n, differ, rows = compare(a.run, a.reference)
    except UamcFileError as e:
        print(f"compare_runs: {e}", file=sys.stderr)
        return 2
    print(f"{n} trials in both, outcome differs in {differ}")
    if a.markdown:
        print("| metric | largest disagreement | at trial | largest among its 10 largest values |\n|---|---|---|---|")
        for m, d, t, top in rows:
            print(f"| `{m}` | {d:.2e} | {t} | {top:.2e} |")
    else:
        for m, d, t, top in rows:
            print(f"{m:28s} {d:10.2e} (trial {t}), among its 10 largest {top:.2e}")
    return 0

