"""The verification section of a campaign report: what ``uamc run --verify K`` stored
(docs/CAMPAIGN.md, "Verifying the integration"; docs/FORMAT.md, ``/verify``). The numbers
are uamc's own, read from the file, not recomputed."""
from __future__ import annotations

import math

import h5py
import numpy as np

from .report_page import esc, fmt, table


def read(path: str, group: str = "/verify"):
    """The stored verification as plain Python values, or None when the file has none."""
    with h5py.File(path, "r") as f:
        if group not in f:
            return None
        g = f[group]
        out = {"reference": str(g.attrs["reference"]), "metric": str(g.attrs["metric"]),
               "k": int(g.attrs["k"]), "outcome_mismatches": int(g.attrs["outcome_mismatches"]),
               "trials": g["trial_index"][()].tolist(), "selected_by": g["selected_by"][()].tolist(),
               "failure_time_gap": g["failure_time_gap"][()].tolist(), "metrics": {}}
        for m in g["disagreement"]:
            d = np.asarray(g["disagreement"][m][()], dtype=float)
            finite = ~np.isnan(d)
            if not finite.any():
                out["metrics"][m] = {"max": None, "at_trial": None}
                continue
            j = int(np.nanargmax(np.where(finite, d, -np.inf)))
            out["metrics"][m] = {"max": float(d[j]), "at_trial": int(out["trials"][j])}
        return out


def section(ctx):
    v = read(ctx.a.file)
    if v is None:
        return
    ctx.rep.summary["verification"] = v
    n = len(v["trials"])
    top = sum(1 for b in v["selected_by"] if b == 0)
    gaps = [g for g in v["failure_time_gap"] if not (isinstance(g, float) and math.isnan(g))]
    rows = []
    for m, e in sorted(v["metrics"].items(), key=lambda kv: -(kv[1]["max"] if kv[1]["max"] is not None else -1)):
        rows.append([f"<code>{esc(m)}</code>", fmt(e["max"]) if e["max"] is not None else "not compared",
                     "" if e["at_trial"] is None else str(e["at_trial"])])
    body = (f"<p>{n} trials flown again under {esc(v['reference'])}: the {top} with the largest "
            f"<code>{esc(v['metric'])}</code> among the successful trials and {n - top} at random. "
            f"Outcome differs in {v['outcome_mismatches']}"
            + (f"; {len(gaps)} failed under both, failure times up to {fmt(max(gaps))} s apart" if gaps else "")
            + ". The disagreement is |value − reference| / max(|reference|, 10⁻³ × its largest) "
            "(a fraction of the run: the absolute difference); <code>uamc check FILE --require "
            "'verify_error(METRIC) &lt; 0.01'</code> gates it.</p>"
            + table(["metric", "largest disagreement", "at trial"], rows))
    ctx.rep.section("verification", "Verification of the integration", body)
