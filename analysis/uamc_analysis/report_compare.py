"""Paired comparison of two trial tables (campaign --compare, tuning held-out trials)."""
from __future__ import annotations

import math
from typing import Dict, List

import numpy as np

from . import plotstyle as ps
from .plotstyle import plt
from . import stats as S
from .report_page import (SUCCESS_COLOR, Report, axis_label, esc, fmt, fmt_ci, fmt_p,
                         pretty_unit, table, wants_log)
from .uamc_io import TrialTable


def compare_tables(a: TrialTable, b: TrialTable, metrics: List[str], level: float,
                   n_boot: int, seed: int, only_success: bool) -> Dict:
    """Paired comparison of two trial tables on their common trial indices (b - a)."""
    common = np.intersect1d(a.index, b.index)
    ra, rb = a.rows_for(common), b.rows_for(common)
    out = {"n_common": int(common.size), "n_a": len(a), "n_b": len(b), "metrics": {}}
    # are the dispersed parameters really the same trials?
    shared = [p for p in a.params if p in b.params]
    mx = 0.0
    for p in shared:
        da, db = a.params[p][ra], b.params[p][rb]
        ok = np.isfinite(da) & np.isfinite(db)
        if ok.any():
            mx = max(mx, float(np.max(np.abs(da[ok] - db[ok]))))
    out["shared_params"] = len(shared)
    out["max_param_difference"] = mx
    out["same_trials"] = bool(mx <= 1e-9)
    fa, fb = a.failed[ra], b.failed[rb]
    out["failure"] = {"a": S.failure_probability(int(fa.sum()), int(fa.size), level),
                      "b": S.failure_probability(int(fb.sum()), int(fb.size), level),
                      "mcnemar": S.mcnemar(fa, fb)}
    keep = (~fa & ~fb) if only_success else np.ones(common.size, bool)
    out["metrics_on"] = ("the common trials where both succeeded" if only_success else
                         "all common trials, failed ones included (their metrics stop at "
                         "the failure time)")
    for i, m in enumerate(metrics):
        if m not in a.metrics or m not in b.metrics:
            continue
        out["metrics"][m] = S.paired_comparison(a.metrics[m][ra][keep], b.metrics[m][rb][keep],
                                                level=level, n_boot=n_boot,
                                                seed=seed + 17 * i)
    return out


def comparison_html(cmp: Dict, name_a: str, name_b: str, units) -> str:
    fa, fb, mc = cmp["failure"]["a"], cmp["failure"]["b"], cmp["failure"]["mcnemar"]
    parts = [f"<p>{cmp['n_common']} trials present in both ({esc(name_a)}: {cmp['n_a']} done, "
             f"{esc(name_b)}: {cmp['n_b']} done). Differences are <b>{esc(name_b)} − "
             f"{esc(name_a)}</b> per trial; a negative difference of an error metric means "
             f"{esc(name_b)} is better. Metric statistics: over "
             f"{esc(cmp.get('metrics_on', 'the common trials'))}.</p>"]
    if not cmp["same_trials"]:
        parts.append(f'<p class="warn">The dispersed parameters differ between the files '
                     f'(max |Δ| = {fmt(cmp["max_param_difference"])} over '
                     f'{cmp["shared_params"]} shared parameters): these are not the same '
                     f'trials, and the paired statistics below are not meaningful.</p>')
    lvl = int(round(100 * fa["level"]))
    parts.append(table(
        ["", "failed / n", "failure probability", f"Clopper-Pearson {lvl} % CI",
         f"Clopper-Pearson {lvl} % CI"],
        [[esc(nm), f"{f['n_failed']} / {f['n']}", fmt(f["estimate"]), fmt_ci(f["clopper_pearson"]),
          fmt_ci(f["clopper_pearson"])] for nm, f in ((name_a, fa), (name_b, fb))]))
    parts.append(f"<p>Exact McNemar test of the paired outcomes: failed only in "
                 f"{esc(name_a)}: {mc['only_a']}, only in {esc(name_b)}: {mc['only_b']}, "
                 f"p = {fmt_p(mc['p_exact'])}.</p>")
    rows = []
    for m, c in cmp["metrics"].items():
        rows.append([esc(m), esc(pretty_unit(units(m))), str(c["n"]), fmt(c["mean_a"]),
                     fmt(c["mean_b"]), fmt(c["mean_diff"]), fmt_ci(c["mean_diff_ci_t"]),
                     fmt_ci(c["mean_diff_ci_boot"]), fmt_p(c["p_ttest"]),
                     fmt_p(c["p_wilcoxon"]), fmt(c["q_a"]), fmt(c["q_b"]), fmt(c["q_diff"]),
                     fmt_ci(c["q_diff_ci_boot"]),
                     "<b>yes</b>" if c["significant"] else "no"])
    parts.append(table(["metric", "unit", "n", f"mean {esc(name_a)}", f"mean {esc(name_b)}",
                        "mean diff", f"{lvl} % CI (t)", f"approx. {lvl} % CI (bootstrap)",
                        "p (paired t)", "p (Wilcoxon)", f"p95 {esc(name_a)}",
                        f"p95 {esc(name_b)}", "p95 diff", f"approx. {lvl} % CI (paired bootstrap)",
                        "mean differs"], rows))
    return "".join(parts)


def cdf_overlay_figure(a: TrialTable, b: TrialTable, metrics, name_a, name_b, rep: Report,
                       fid: str, caption: str, only_success: bool = True) -> str:
    """Empirical CDFs of each metric in both tables (successful trials of each unless
    ``only_success`` is False); constant metrics are left out."""
    def varies(m):
        x = np.concatenate([a.metrics[m], b.metrics[m]])
        x = x[np.isfinite(x)]
        return x.size > 0 and np.ptp(x) > 0
    metrics = [m for m in metrics if m in a.metrics and m in b.metrics and varies(m)]
    if not metrics:
        return ""
    nc = min(4, len(metrics))
    nr = int(math.ceil(len(metrics) / nc))
    fig, axes = plt.subplots(nr, nc, figsize=(3.2 * nc, 2.6 * nr + 0.4), squeeze=False)
    for ax in axes.ravel()[len(metrics):]:
        ax.set_visible(False)
    for ax, m in zip(axes.ravel(), metrics):
        for tt, nm, col in ((a, name_a, SUCCESS_COLOR), (b, name_b, "#ff7f0e")):
            x, F = S.ecdf(tt.metrics[m][~tt.failed] if only_success else tt.metrics[m])
            if x.size:
                ax.step(x, F, where="post", color=col, label=nm)
        if wants_log(np.concatenate([a.metrics[m], b.metrics[m]])):
            ps.logscale(ax, "x")
        ax.set_xlabel(axis_label(m, a.metric_unit(m)))
        ax.set_ylabel("ECDF")
        ax.set_ylim(0, 1.02)
    ps.legend_above(axes.ravel()[min(nc, len(metrics)) - 1], ncol=2)
    return rep.figure(fig, fid, caption)


# ----------------------------------------------------------------------------------------
# Campaign report

