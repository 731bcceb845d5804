"""Outcomes of a campaign report: counts by outcome, the failure probability with its
confidence intervals (per reason too), and the failed trials' parameters."""
from __future__ import annotations

from typing import Dict

import numpy as np

from . import plotstyle as ps
from .plotstyle import plt
from . import stats as S
from .report_page import FAIL_COLOR, esc, fmt, fmt_ci, table
from .uamc_io import TrialTable


def outcome_counts(tt: TrialTable) -> Dict[str, int]:
    counts = {}
    for code in np.unique(tt.outcome):
        counts[tt.outcome_name(code)] = int(np.count_nonzero(tt.outcome == code))
    return counts


def assumption_summary(tt: TrialTable) -> Dict:
    """Trials that ran outside the theorem's assumptions (metric a_outside_bounds = 1: the
    true a = 1/m outside the projection bounds [a_min, a_max]), and how many of them failed.
    None when the file has no such metric (written before it existed)."""
    if "a_outside_bounds" not in tt.metrics:
        return None
    outside = np.asarray(tt.metrics["a_outside_bounds"]) == 1
    return {"n": len(tt), "outside": int(outside.sum()),
            "outside_failed": int(np.count_nonzero(outside & tt.failed)),
            "inside_failed": int(np.count_nonzero(~outside & tt.failed))}


def failure_summary(tt: TrialTable, level: float) -> Dict:
    """Failure probability of a trial table: estimate, Clopper-Pearson (and Wilson) CIs,
    the one-sided upper bound, the sentence a report prints, and counts by outcome."""
    n = len(tt)
    k = int(np.count_nonzero(tt.failed))
    out = S.failure_probability(k, n, level)
    out["upper_bound"] = S.failure_upper_bound(k, n, level)
    out["statement"] = S.failure_statement(k, n, level)
    out["counts"] = outcome_counts(tt)
    out["assumptions"] = assumption_summary(tt)
    return out


def failure_figure(ctx, fs) -> str:
    """Failure probability, overall and per reason, with its Clopper-Pearson CI; with no
    failure, the one-sided upper bound."""
    n = fs["n"]
    if n == 0:
        return ""
    rows = [("all failures", fs["n_failed"])] + \
        [(name, r["count"]) for name, r in fs.get("reasons", {}).items()]
    fig, ax = plt.subplots(figsize=(7.5, 0.45 * len(rows) + 1.3))
    top = 0.0
    for y, (name, k) in enumerate(rows):
        cp = S.proportion_ci(k, n, ctx.level, "clopper-pearson")
        top = max(top, cp[1])
        if k == 0:
            ub = S.failure_upper_bound(0, n, ctx.level)
            ax.plot([0, ub], [y, y], color=FAIL_COLOR, lw=3, solid_capstyle="butt")
            ax.plot([ub], [y], "<", color=FAIL_COLOR, ms=7)
            ax.annotate(f"p < {ub:.3g}", (ub, y), xytext=(6, 4), textcoords="offset points",
                        fontsize=8)
            top = max(top, ub)
            continue
        ax.plot(cp, [y, y], color=FAIL_COLOR, lw=4, solid_capstyle="butt", alpha=0.7)
        ax.plot([k / n], [y], "o", color="k", ms=5)
        ax.annotate(f"{k}/{n}", (k / n, y), xytext=(0, 6), textcoords="offset points",
                    fontsize=8, ha="center")
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels([r[0] for r in rows])
    ax.invert_yaxis()
    ax.set_xlim(0, min(1.0, 1.15 * top) if top > 0 else 1.0)
    ax.set_xlabel("failure probability (1)")
    lvl = int(round(100 * ctx.level))
    return ctx.rep.figure(fig, "failure_probability", f"Failure probability k/n (dot) with "
                          f"its {lvl} % Clopper-Pearson (exact) interval, "
                          f"overall and per reason; a reason never seen shows the one-sided "
                          f"{lvl} % upper bound 1 − (1 − {ctx.level:g})^(1/n).")


def sequential_note(ctx) -> str:
    """A file that `uamc run --until` stopped: its rule, where it stopped, the anytime-valid
    values it stopped on, and why the fixed-n intervals of this page are not those."""
    attrs = getattr(getattr(ctx, "camp", None), "attrs", {}) or {}
    if "until" not in attrs:
        return ""
    rule = attrs.get("until")
    rule = [rule] if isinstance(rule, str) else list(rule)
    values = attrs.get("until_values")
    values = [] if values is None else ([values] if isinstance(values, str) else list(values))
    met = bool(attrs.get("until_met", 0))
    return ("<p class=\"note\"><b>Sequential stopping.</b> This campaign ran with "
            + ", ".join(f"<code>--until '{esc(str(r))}'</code>" for r in rule) +
            f" and {'stopped' if met else 'reached its maximum'} at "
            f"{esc(str(attrs.get('until_stopped_at', '?')))} trials. The rule's bounds are "
            "anytime-valid (a confidence sequence, valid however often it was checked): "
            + "; ".join(f"<code>{esc(str(v).strip())}</code>" for v in values) +
            ". The intervals on this page are the fixed-n ones, as <code>uamc check</code> "
            "computes them; after a data-dependent stop they are approximate.</p>")


def section(ctx):
    tt = ctx.tt
    fs = failure_summary(tt, ctx.level)
    failed_rows = np.nonzero(tt.failed)[0]
    cap = 1000
    ftrials = []
    for r in failed_rows[:cap]:
        ftrials.append({"index": int(tt.index[r]), "outcome": tt.outcome_name(tt.outcome[r]),
                        "failure_time": float(tt.failure_time[r]),
                        "params": {p: float(tt.params[p][r]) for p in ctx.params}})
    ft = tt.failure_time[failed_rows]
    reasons = {}
    for code in np.unique(tt.outcome[failed_rows]):
        sel = tt.outcome[failed_rows] == code
        reasons[tt.outcome_name(code)] = {
            "count": int(sel.sum()),
            "failure_time_median": float(np.nanmedian(ft[sel])) if sel.any() else None,
            "failure_time_min": float(np.nanmin(ft[sel])) if sel.any() else None}
    fs["reasons"] = reasons
    fs["failed_trials"] = ftrials
    fs["failed_trials_truncated"] = bool(failed_rows.size > cap)
    ctx.rep.summary["outcomes"] = fs
    lvl = int(round(100 * ctx.level))
    n = fs["n"]
    body = table(["outcome", "trials", "fraction"],
                 [[esc(k), str(v), fmt(v / n if n else float("nan"))]
                  for k, v in fs["counts"].items()])
    body += (f"<p><b>{esc(fs['statement'])}</b>; {lvl} % Clopper-Pearson CI "
             f"{fmt_ci(fs['clopper_pearson'])}; one-sided {lvl} % upper "
             f"bound {fmt(fs['upper_bound'])}. Failed trials are counted here and left out "
             f"of the metric statistics"
             f"{' (except with --all-trials, as now)' if ctx.a.all_trials else ''}.</p>")
    body += sequential_note(ctx)
    a = fs["assumptions"]
    if a is not None:
        body += (f"<p>Outside the theorem's assumptions (true a = 1/m outside [a_min, a_max], "
                 f"metric <code>a_outside_bounds</code>): <b>{a['outside']} of {a['n']} trials</b>"
                 f"; {a['outside_failed']} of them failed, and {a['inside_failed']} of the "
                 f"{a['n'] - a['outside']} inside.</p>")
    body += failure_figure(ctx, fs)
    if reasons:
        body += "<h3>Failure reasons</h3>" + table(
            ["reason", "trials", "median failure time [s]", "earliest [s]"],
            [[esc(k), str(v["count"]), fmt(v["failure_time_median"]),
              fmt(v["failure_time_min"])] for k, v in reasons.items()])
        shown = ftrials[:50]
        body += (f"<h3>Failed trials' parameters</h3><p class=\"note\">"
                 f"{len(shown)} of {failed_rows.size} failed trials shown (all "
                 f"{len(ftrials)} in summary.json); replay one with <code>uamc replay "
                 f"{esc(ctx.a.file)} --trial N -o trial_N.h5</code>.</p>")
        hdr = ["trial", "outcome", "failure time [s]"] + [esc(p) for p in ctx.params]
        rows = [[str(t["index"]), esc(t["outcome"]), fmt(t["failure_time"])] +
                [fmt(t["params"][p]) for p in ctx.params] for t in shown]
        body += '<div class="scroll">' + table(hdr, rows) + "</div>"
        body += failed_param_figure(ctx)
    ctx.rep.section("outcomes", "Outcomes", body)

def failed_param_figure(ctx) -> str:
    tt = ctx.tt
    if not ctx.params:
        return ""
    P = tt.param_matrix(ctx.params)
    lo, hi = np.nanmin(P, axis=0), np.nanmax(P, axis=0)
    span = np.where(hi > lo, hi - lo, 1.0)
    Z = (P - lo) / span
    fail = tt.failed
    k = len(ctx.params)
    fig, ax = plt.subplots(figsize=(8.5, 0.32 * k + 1.6))
    ypos = np.arange(k)
    ax.boxplot([Z[:, j] for j in range(k)], positions=ypos, vert=False, widths=0.6,
               showfliers=False, patch_artist=True,
               boxprops=dict(facecolor="#dde7f3", edgecolor="#7a9cc6"),
               medianprops=dict(color="#1f4e8c"), whiskerprops=dict(color="#7a9cc6"),
               capprops=dict(color="#7a9cc6"))
    rng = np.random.default_rng(ctx.a.seed)
    fz = Z[fail]
    if fz.shape[0] > 400:
        fz = fz[rng.choice(fz.shape[0], 400, replace=False)]
    for j in range(k):
        ax.plot(fz[:, j], j + rng.uniform(-0.22, 0.22, fz.shape[0]), ".", ms=3,
                color=FAIL_COLOR, alpha=0.6, label="failed trial" if j == 0 else None)
    ax.set_yticks(ypos)
    ax.set_yticklabels(ctx.params)
    ax.invert_yaxis()
    ax.set_xlabel("parameter, normalised to its range over the campaign [0 = min, 1 = max]")
    ax.set_xlim(-0.03, 1.03)
    if fail.any():
        ps.legend_above(ax)
    return ctx.rep.figure(fig, "failed_params",
                           "Dispersed parameters: box = all completed trials, red = failed "
                           "trials (at most 400 drawn).")

