"""Paired comparison of the controllers of one campaign file.

A campaign that names several controllers (``controllers:`` in docs/CAMPAIGN.md) stores one
trial table per controller, ``/controllers/<name>/trials`` (docs/FORMAT.md). Row i of every
table is trial i with the same drawn parameters (common random numbers), so the controllers
compare trial by trial:

- paired differences ``b - a`` of each metric over the trials both controllers completed
  successfully: the mean difference (t and paired-bootstrap intervals) and the difference
  of the 95th percentiles (paired bootstrap: trials resampled together);
- win rates: per trial, the controller with the lower metric wins; a controller that
  succeeds where the other fails wins; both failing, or equal values, is a tie;
- where each controller fails in parameter space (a scatter of failures by controller) and
  the sensitivity of each controller's metrics and failures to each parameter (Spearman).

``uamc report FILE`` calls :func:`paired_report` for such a file (analysis/report.py).
"""
from __future__ import annotations

import html
import math
from typing import Dict, List, Optional, Sequence

import numpy as np

from . import plotstyle as ps
from .plotstyle import plt
from . import stats as S
from .uamc_io import TrialTable, UamcFileError, _names_attr, load_trial_table, open_uamc

# Metrics compared by default (lower is better for each of them).
DEFAULT_METRICS = ("rms_pos_err", "max_pos_err", "rms_yaw_err", "settling_time", "max_tilt",
                   "effort_thrust", "effort_torque")
COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2")
MARKERS = ("x", "+", "1", "2", "3", "4", "|")


# ----------------------------------------------------------------------------------------
# Reading

def controller_names(path: str) -> List[str]:
    """The controllers of a campaign file, in the campaign's order ([] for one controller)."""
    f, _ = open_uamc(path, "uamc-campaign")
    with f:
        if "controllers" not in f.attrs:
            return []
        return _names_attr(f.attrs["controllers"])


def is_paired(path: str) -> bool:
    return len(controller_names(path)) > 0


def load_controllers(path: str, only_done: bool = True) -> Dict[str, TrialTable]:
    """Each controller's trial table, by name, in the campaign's order."""
    names = controller_names(path)
    if not names:
        raise UamcFileError(f"{path}: a single-controller campaign file (no controllers attribute)")
    f, _ = open_uamc(path, "uamc-campaign")
    with f:
        out = {}
        for n in names:
            g = f"controllers/{n}/trials"
            if g not in f:
                raise UamcFileError(f"{path}: controller {n} has no {g} group")
            out[n] = load_trial_table(f[g], only_done)
        return out


# ----------------------------------------------------------------------------------------
# Statistics (pure functions of the tables; tests/analysis/test_controllers.py)

def common_rows(a: TrialTable, b: TrialTable):
    """Trial indices done in both tables, and their row positions in each."""
    common = np.intersect1d(a.index, b.index)
    return common, a.rows_for(common), b.rows_for(common)


def win_rate(a: TrialTable, b: TrialTable, metric: str, level: float = 0.95) -> Dict:
    """How often b beats a on `metric` (lower wins) over their common trials.

    A trial where exactly one controller failed is won by the other one; a trial where both
    failed, or both have the same value, is a tie. ``rate_b`` = wins of b / trials, with a
    Clopper-Pearson interval; ``rate_b_decided`` = wins of b / (wins of a + wins of b)."""
    _, ra, rb = common_rows(a, b)
    fa, fb = a.failed[ra], b.failed[rb]
    xa, xb = a.metrics[metric][ra], b.metrics[metric][rb]
    both = ~fa & ~fb
    # a NaN metric of a successful trial counts as a tie (nothing to compare)
    lt = both & (xb < xa)
    gt = both & (xa < xb)
    wins_b = int(np.count_nonzero(lt | (fa & ~fb)))
    wins_a = int(np.count_nonzero(gt | (fb & ~fa)))
    n = int(ra.size)
    ties = n - wins_a - wins_b
    ci = S.proportion_ci(wins_b, n, level, "clopper-pearson")
    decided = wins_a + wins_b
    return {"n": n, "wins_a": wins_a, "wins_b": wins_b, "ties": ties,
            "rate_b": wins_b / n if n else float("nan"), "rate_b_ci": list(ci),
            "rate_b_decided": wins_b / decided if decided else float("nan")}


def paired_differences(a: TrialTable, b: TrialTable, metric: str, level: float = 0.95,
                       n_boot: int = 2000, seed: int = 0) -> Dict:
    """Differences b - a of `metric` over the common trials both completed successfully
    (stats.paired_comparison: mean difference with t and paired-bootstrap intervals, p95
    difference with a paired-bootstrap interval)."""
    _, ra, rb = common_rows(a, b)
    both = ~a.failed[ra] & ~b.failed[rb]
    out = S.paired_comparison(a.metrics[metric][ra][both], b.metrics[metric][rb][both],
                              level=level, n_boot=n_boot, seed=seed)
    out["n_common"] = int(ra.size)
    return out


def failure_comparison(a: TrialTable, b: TrialTable, level: float = 0.95) -> Dict:
    _, ra, rb = common_rows(a, b)
    fa, fb = a.failed[ra], b.failed[rb]
    return {"a": S.failure_probability(int(fa.sum()), int(fa.size), level),
            "b": S.failure_probability(int(fb.sum()), int(fb.size), level),
            "mcnemar": S.mcnemar(fa, fb)}


def same_trials(tables: Dict[str, TrialTable]) -> bool:
    """True when every controller's table holds the same parameters on its common trials
    (what a paired campaign guarantees; a file edited by hand might not)."""
    names = list(tables)
    ref = tables[names[0]]
    for n in names[1:]:
        t = tables[n]
        _, ra, rb = common_rows(ref, t)
        for p in ref.params:
            if p in t.params and not np.array_equal(ref.params[p][ra], t.params[p][rb],
                                                    equal_nan=True):
                return False
    return True


def sensitivity(tt: TrialTable, metric: str) -> Dict[str, Dict[str, float]]:
    """Spearman correlation of each dispersed parameter with `metric` (successful trials)
    and with the failure indicator (all trials) of one controller."""
    names = list(tt.params)
    out = {"metric": {}, "failure": {}}
    if not names:
        return out
    X = tt.param_matrix(names)
    ok = ~tt.failed
    if metric in tt.metrics and ok.sum() >= 3:
        rho, _ = S.spearman(X[ok], tt.metrics[metric][ok])
        out["metric"] = {n: float(r) for n, r in zip(names, rho)}
    if len(tt) >= 3 and 0 < tt.failed.sum() < len(tt):
        rho, _ = S.spearman(X, tt.failed.astype(float))
        out["failure"] = {n: float(r) for n, r in zip(names, rho)}
    return out


def scatter_axes(tables: Dict[str, TrialTable]) -> List[str]:
    """The two parameters most associated with failure (largest |Spearman| of any
    controller's failure indicator), or the first two parameters when nothing failed."""
    ref = next(iter(tables.values()))
    names = list(ref.params)
    if len(names) <= 2:
        return names
    score = np.zeros(len(names))
    for tt in tables.values():
        s = sensitivity(tt, "")["failure"]
        for j, n in enumerate(names):
            v = s.get(n, float("nan"))
            if np.isfinite(v):
                score[j] = max(score[j], abs(v))
    if not np.any(score > 0):
        return names[:2]
    order = np.argsort(-score, kind="stable")
    return [names[int(order[0])], names[int(order[1])]]


def compare_controllers(tables: Dict[str, TrialTable], metrics: Optional[Sequence[str]] = None,
                        level: float = 0.95, n_boot: int = 2000, seed: int = 0,
                        reference: Optional[str] = None) -> Dict:
    """Every controller against the reference (default: the first): the summary.json block."""
    names = list(tables)
    if reference is not None and reference not in tables:
        raise UamcFileError(f"--reference {reference}: not a controller of this file; expected "
                            f"one of {', '.join(names)}")
    ref = names[0] if reference is None else reference
    avail = [m for m in (metrics or DEFAULT_METRICS)
             if all(m in t.metrics for t in tables.values())]
    per = {}
    for n, t in tables.items():
        k = int(np.count_nonzero(t.failed))
        ok = ~t.failed
        per[n] = {"n": len(t), "failures": k,
                  "failure": S.failure_probability(k, len(t), level),
                  "p95": {m: (float(np.quantile(t.metrics[m][ok], 0.95)) if ok.any()
                              else float("nan")) for m in avail},
                  "mean": {m: (float(np.mean(t.metrics[m][ok])) if ok.any()
                               else float("nan")) for m in avail},
                  "sensitivity": {m: sensitivity(t, m) for m in avail[:1]}}
    pairs = []
    for j, n in enumerate([n for n in names if n != ref]):
        a, b = tables[ref], tables[n]
        pairs.append({"a": ref, "b": n, "failure": failure_comparison(a, b, level),
                      "metrics": {m: {"difference": paired_differences(
                                          a, b, m, level, n_boot, seed + 101 * j + 7 * i),
                                      "wins": win_rate(a, b, m, level)}
                                  for i, m in enumerate(avail)}})
    return {"names": names, "reference": ref, "metrics": avail,
            "same_trials": same_trials(tables), "per_controller": per, "pairs": pairs}


# ----------------------------------------------------------------------------------------
# HTML

def _fmt(x, digits: int = 4) -> str:
    try:
        x = float(x)
    except (TypeError, ValueError):
        return html.escape(str(x))
    if not math.isfinite(x):
        return "–"
    if x == 0:
        return "0"
    if abs(x) >= 1e4 or abs(x) < 1e-3:
        return f"{x:.{digits - 1}e}"
    return f"{x:.{digits}g}"


def _ci(ci) -> str:
    return f"[{_fmt(ci[0])}, {_fmt(ci[1])}]"


def _table(header: List[str], rows: List[List[str]]) -> str:
    h = "".join(f"<th>{c}</th>" for c in header)
    b = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><thead><tr>{h}</tr></thead><tbody>{b}</tbody></table>"


def failure_scatter_figure(tables: Dict[str, TrialTable], rep, fid: str = "controller_failures"):
    axes = scatter_axes(tables)
    if not axes:
        return ""
    ref = next(iter(tables.values()))
    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    x = ref.params[axes[0]]
    y = ref.params[axes[1]] if len(axes) > 1 else ref.index.astype(float)
    ax.scatter(x, y, s=6, color="#bbbbbb", label="trial", zorder=1)
    for k, (n, t) in enumerate(tables.items()):
        rows = t.rows_for(ref.index)
        ok = rows >= 0
        failed = np.zeros(ref.index.size, bool)
        failed[ok] = t.failed[rows[ok]]
        if failed.any():
            ax.scatter(x[failed], y[failed], s=40, marker=MARKERS[k % len(MARKERS)],
                       color=COLORS[k % len(COLORS)], label=f"{n} failed", zorder=2 + k)
    ax.set_xlabel(axes[0])
    ax.set_ylabel(axes[1] if len(axes) > 1 else "trial")
    ax.legend(fontsize=7, loc="best")
    return rep.figure(fig, fid, "Failures by controller in parameter space (the two "
                      "parameters most associated with failure); grey: every trial")


def ecdf_figure(tables: Dict[str, TrialTable], metrics: List[str], rep,
                fid: str = "controller_ecdf"):
    metrics = metrics[:4]
    if not metrics:
        return ""
    fig, axs = plt.subplots(1, len(metrics), figsize=(3.2 * len(metrics), 2.8), squeeze=False)
    for ax, m in zip(axs.ravel(), metrics):
        for k, (n, t) in enumerate(tables.items()):
            xs, F = S.ecdf(t.metrics[m][~t.failed])
            if xs.size:
                ax.step(xs, F, where="post", color=COLORS[k % len(COLORS)], label=n)
        ax.set_xlabel(f"{m} [{next(iter(tables.values())).metric_unit(m)}]")
        ax.set_ylabel("ECDF")
        ax.set_ylim(0, 1.02)
    axs.ravel()[0].legend(fontsize=7)
    return rep.figure(fig, fid, "Distribution of each metric over the successful trials, "
                      "by controller")


def paired_report(path: str, rep, level: float = 0.95, n_boot: int = 2000, seed: int = 0,
                  metrics: Optional[Sequence[str]] = None, reference: Optional[str] = None) -> Dict:
    """Adds the controller comparison sections to `rep` (analysis/report.py's Report) and
    its numbers to rep.summary["controllers"]. `reference`: the controller every other is
    compared with (default: the campaign's first)."""
    tables = load_controllers(path)
    cmp = compare_controllers(tables, metrics, level, n_boot, seed, reference)
    rep.summary["controllers"] = cmp
    lvl = int(round(100 * level))
    names, ms = cmp["names"], cmp["metrics"]
    esc = html.escape

    rows = []
    for n in names:
        p = cmp["per_controller"][n]
        rows.append([esc(n), str(p["n"]), f'{p["failures"]} ({_fmt(p["failure"]["estimate"])})',
                     _ci(p["failure"]["clopper_pearson"])] + [_fmt(p["p95"][m]) for m in ms])
    body = [f"<p>{len(names)} controllers flew the same trials (common random numbers: the "
            f"same drawn parameters, trial by trial). Statistics of the metrics are over "
            f"each controller's successful trials.</p>"]
    if not cmp["same_trials"]:
        body.append('<p class="warn">The stored parameters differ between the controllers\' '
                    'tables: these are not the same trials; the paired statistics are not '
                    'meaningful.</p>')
    body.append(_table(["controller", "trials", "failed", f"failure Clopper-Pearson {lvl} % CI"] +
                       [f"p95 {esc(m)}" for m in ms], rows))
    body.append(ecdf_figure(tables, ms, rep))
    rep.section("controllers", "Controllers", "".join(body))

    body = [f"<p>Each controller against the reference <b>{esc(cmp['reference'])}</b>: "
            f"differences are <i>controller − reference</i> per trial, over the trials both "
            f"completed (negative: the controller is better). Intervals: paired percentile "
            f"bootstrap at {lvl} % ({n_boot} resamples of whole trials; approximate, no "
            f"exact interval exists for these differences). Win rate: the fraction of "
            f"trials where the controller has the lower value (or succeeds where the "
            f"reference fails), with a Clopper-Pearson interval.</p>"]
    for pr in cmp["pairs"]:
        fa, fb, mc = pr["failure"]["a"], pr["failure"]["b"], pr["failure"]["mcnemar"]
        body.append(f"<h3>{esc(pr['b'])} − {esc(pr['a'])}</h3><p>Failures: {fa['n_failed']} "
                    f"vs {fb['n_failed']} of {fa['n']}; failed only with {esc(pr['a'])}: "
                    f"{mc['only_a']}, only with {esc(pr['b'])}: {mc['only_b']} (exact McNemar "
                    f"p = {_fmt(mc['p_exact'])}).</p>")
        rows = []
        for m in ms:
            d, w = pr["metrics"][m]["difference"], pr["metrics"][m]["wins"]
            rows.append([esc(m), str(d["n"]), _fmt(d["mean_diff"]), _ci(d["mean_diff_ci_boot"]),
                         _fmt(d["q_diff"]), _ci(d["q_diff_ci_boot"]),
                         f'{w["wins_b"]} / {w["wins_a"]} / {w["ties"]}',
                         f'{_fmt(w["rate_b"])} {_ci(w["rate_b_ci"])}'])
        body.append(_table(["metric", "both succeeded", "mean diff", f"{lvl} % CI",
                            "p95 diff", f"{lvl} % CI", f"wins {esc(pr['b'])} / {esc(pr['a'])} / ties",
                            f"win rate of {esc(pr['b'])}"], rows))
    rep.section("controller_pairs", "Paired differences and win rates", "".join(body))

    body = [failure_scatter_figure(tables, rep)]
    params = list(next(iter(tables.values())).params)
    if params and ms:
        m = ms[0]
        rows = []
        for p in params:
            r = [esc(p)]
            for n in names:
                s = cmp["per_controller"][n]["sensitivity"][m]
                r += [_fmt(s["metric"].get(p, float("nan")), 2), _fmt(s["failure"].get(p, float("nan")), 2)]
            rows.append(r)
        hdr = ["parameter"]
        for n in names:
            hdr += [f"{esc(n)}: ρ({esc(m)})", f"{esc(n)}: ρ(failed)"]
        body.append(f"<p>Sensitivity per controller: Spearman rank correlation of each "
                    f"dispersed parameter with {esc(m)} (successful trials) and with the "
                    f"failure indicator (all trials; – when nothing or everything failed).</p>")
        body.append(_table(hdr, rows))
    rep.section("controller_failures", "Where each controller fails", "".join(body))
    return cmp
