"""Failure rate against the factors that matter most for failure: for the (up to) three
parameters with the largest |PRCC| on the failure indicator (report_sensitivity.py, significant
after Holm-Bonferroni), the binned failure rate with Clopper-Pearson intervals, the logistic fit of the
failure rate over that parameter, and where it crosses 5 % with its bootstrap interval
(margin.py's margin()).

In a campaign that disperses several factors at once this is a marginal margin: the failure
rate averaged over the other factors' draws. A one-factor margin, with the others held at
their nominal values, is what a sweep campaign measures (campaigns/margin_*.yaml and
margin.py)."""
from __future__ import annotations

import numpy as np

from . import margin as M
from .plotstyle import plt
from .report_page import esc, fmt, table

LEVEL = 0.05
N_BOOT = 1000


def factors(sens, n: int = 3):
    """The parameters ranked by |PRCC| on `failed`, significant after Holm, at most n."""
    pr = sens["prcc"]["failed"]
    ranked = sorted((p for p in sens["parameters"] if np.isfinite(pr["r"][p])),
                    key=lambda p: -abs(pr["r"][p]))
    return [p for p in ranked if np.isfinite(pr["p_holm"][p]) and pr["p_holm"][p] < 0.05][:n]


def section(ctx):
    tt, rep = ctx.tt, ctx.rep
    sens = rep.summary.get("sensitivity")
    failed = np.asarray(tt.failed, float)
    if not sens or "failed" not in sens["metrics"] or failed.min() == failed.max():
        rep.summary["margins"] = None
        return
    chosen = factors(sens)
    out = {"level": LEVEL, "kind": "marginal over the other dispersed parameters",
           "factors": {}}
    rows = []
    if chosen:
        fig, axes = plt.subplots(1, len(chosen), figsize=(4.6 * len(chosen), 3.6), squeeze=False)
        for ax, p in zip(axes[0], chosen):
            x = np.asarray(tt.params[p], float)
            res = M.margin(x, failed, LEVEL, N_BOOT)
            res["unit"] = tt.param_unit(p)
            res["prcc_failed"] = sens["prcc"]["failed"]["r"][p]
            out["factors"][p] = res
            M.draw(ax, x, failed, res, p, res["unit"])
            lo, hi = res["crossing_ci"]
            rows.append([esc(p), fmt(res["prcc_failed"]),
                         "none in the range" if res["crossing"] is None else
                         f"{fmt(res['crossing'])} {esc(res['unit'])}",
                         f"[{'open' if lo is None else fmt(lo)}, {'open' if hi is None else fmt(hi)}]",
                         f"[{fmt(res['swept_range'][0])}, {fmt(res['swept_range'][1])}]"])
        fig.tight_layout()
        figure = rep.figure(fig, "margins", "Failure rate against each factor: binned rate with "
                            "95 % Clopper-Pearson intervals, logistic fit, and its 5 % crossing with a "
                            "approximate 95 % bootstrap interval")
    rep.summary["margins"] = out
    body = ("<p>Where the failure rate crosses 5 % along each of the parameters that matter "
            "most for failure (largest |PRCC| on <code>failed</code>, significant after "
            "Holm-Bonferroni). This is a marginal margin: the failure rate averaged over "
            "the other parameters' draws. A one-factor margin, the others held at their "
            "nominal values, is what a sweep campaign measures "
            "(<code>campaigns/margin_*.yaml</code>, <code>python3 -m uamc_analysis margin</code>).</p>")
    if not chosen:
        body += "<p>No parameter is significantly associated with failure.</p>"
    else:
        body += table(["parameter", "PRCC on failed", "5 % crossing", "approx. 95 % bootstrap CI",
                       "dispersed range"], rows) + figure
    rep.section("margins", "Failure margins", body)
