"""Sensitivity of the metrics to the dispersed parameters: Spearman and PRCC tables with a
multiple-testing note, the PRCC tornado chart, scatter plots, and Sobol indices of Saltelli
designs."""
from __future__ import annotations

from typing import Dict

import numpy as np

from . import plotstyle as ps
from .plotstyle import plt
from . import stats as S
from .report_page import (FAIL_COLOR, SUCCESS_COLOR, axis_label, esc, fmt, fmt_ci, fmt_p,
                         heat_cell, table, wants_log)


def section(ctx):
    tt, rep = ctx.tt, ctx.rep
    if not ctx.params:
        rep.summary["sensitivity"] = None
        rep.section("sensitivity", "Sensitivity", "<p>No dispersed parameters.</p>")
        return
    design_rows = np.ones(len(tt), bool)
    note = ""
    salt = None
    if "saltelli" in ctx.camp.design.lower():
        salt = saltelli_layout(ctx)
        if salt["layout"] is not None:
            # Spearman/PRCC on the independent A and B rows only
            design_rows[:] = False
            r = salt["rows"][:2].ravel()
            design_rows[r[r >= 0]] = True
            note = ("Saltelli design: Spearman and PRCC use the independent A and B rows "
                    "only. ")
    metric_rows = design_rows & ctx.mask     # successful trials by default
    varying = [m for m in ctx.metrics if m not in ctx.constant_metrics]
    outcome_outputs = ["failed", "time_to_failure"] if tt.failed[design_rows].any() else []
    out_metrics = varying + outcome_outputs
    P_all = tt.param_matrix(ctx.params)
    ttf = time_to_failure(tt)
    sp, pr, n_used = {}, {}, {}
    for m in out_metrics:
        rows = design_rows if m in outcome_outputs else metric_rows
        y = (tt.failed[rows].astype(float) if m == "failed" else ttf[rows] if m == "time_to_failure"
             else tt.metrics[m][rows])
        P = P_all[rows]
        r1, p1 = S.spearman(P, y)
        r2, p2 = S.prcc(P, y)
        ok = np.isfinite(y) & np.all(np.isfinite(P), axis=1)
        n = int(ok.sum())
        n_live = int(sum(np.ptp(P[ok, j]) > 0 for j in range(P.shape[1]))) if n else 0
        lo, hi = S.correlation_ci(r2, n, max(0, n_live - 1), ctx.level)
        n_used[m] = n
        sp[m] = {"rho": dict(zip(ctx.params, r1)), "p": dict(zip(ctx.params, p1))}
        pr[m] = {"r": dict(zip(ctx.params, r2)), "p": dict(zip(ctx.params, p2)),
                 "ci": {p: [lo[j], hi[j]] for j, p in enumerate(ctx.params)}, "n": n,
                 "n_controlled": max(0, n_live - 1)}
    # Holm-Bonferroni over every PRCC test of the table (one family)
    flat = [(m, p) for m in out_metrics for p in ctx.params]
    adj = S.holm_adjust([pr[m]["p"][p] for m, p in flat]) if flat else np.zeros(0)
    n_tests = int(np.count_nonzero(np.isfinite([pr[m]["p"][p] for m, p in flat]))) if flat \
        else 0
    for (m, p), a in zip(flat, adj):
        pr[m].setdefault("p_holm", {})[p] = a
    top = {}
    for m in out_metrics:
        score = np.array([abs(pr[m]["r"][p]) if np.isfinite(pr[m]["r"][p]) else
                          (abs(sp[m]["rho"][p]) if np.isfinite(sp[m]["rho"][p]) else -1)
                          for p in ctx.params])
        top[m] = [ctx.params[j] for j in np.argsort(-score)[:3] if score[j] >= 0]
    n_sig_raw = sum(1 for m, p in flat if np.isfinite(pr[m]["p"][p]) and pr[m]["p"][p] < 0.05)
    n_sig_holm = sum(1 for m, p in flat if np.isfinite(pr[m]["p_holm"][p]) and
                     pr[m]["p_holm"][p] < 0.05)
    sens = {"n": int(metric_rows.sum()), "n_per_metric": n_used, "parameters": ctx.params,
            "metrics": out_metrics, "metrics_on": ctx.metrics_on,
            "spearman": sp, "prcc": pr, "top3_by_abs_prcc": top,
            "multiple_testing": {"method": "holm-bonferroni", "n_tests": n_tests,
                                 "n_significant_uncorrected": n_sig_raw,
                                 "n_significant_holm": n_sig_holm, "alpha": 0.05}}
    body = (f"<p>{note}Rank correlations between each dispersed parameter (rows) and each "
            f"metric (columns) over the {esc(ctx.metrics_on)}; <code>failed</code> = the "
            f"0/1 failure indicator over every trial, and <code>time_to_failure</code> its "
            f"failure time, where the successful trials rank after every failure (censored "
            f"at the end of the run), which still ranks the factors when nearly every trial "
            f"fails. Constant metrics are left out. PRCC "
            f"controls for the other parameters. Stars: two-sided p &lt; 0.05 *, 0.01 **, "
            f"0.001 *** (uncorrected; hover a cell for its p-value).</p>")
    body += multiple_testing_note(sens["multiple_testing"])
    for label, key, coef in (("Spearman ρ", "spearman", "rho"), ("PRCC", "prcc", "r")):
        d = sens[key]
        hdr = "<tr><th>parameter</th>" + "".join(f"<th>{esc(m)}</th>" for m in out_metrics) \
            + "</tr>"
        rows = "".join("<tr><td>" + esc(p) + "</td>" +
                       "".join(heat_cell(d[m][coef][p], d[m]["p"][p]) for m in out_metrics)
                       + "</tr>" for p in ctx.params)
        body += f"<h3>{label}</h3><table class=\"heat\"><thead>{hdr}</thead><tbody>{rows}" \
                "</tbody></table>"
        prow = [[esc(p)] + [fmt_p(d[m]["p"][p]) for m in out_metrics] for p in ctx.params]
        body += (f"<details><summary>{label}: p-values</summary>" +
                 table(["parameter"] + [esc(m) for m in out_metrics], prow) + "</details>")
    key_metrics = [m for m in ctx.a.key_metrics if m in varying]
    sens["key_metrics"] = key_metrics
    sens["scatter_points_max"] = ctx.a.max_scatter
    body += tornado_figure(ctx, [m for m in key_metrics[:4]] + outcome_outputs, pr)
    for m in key_metrics:
        body += scatter_figure(ctx, m, top[m], metric_rows, pr[m], sp[m])
    rep.summary["sensitivity"] = sens
    if salt is not None:
        body += sobol_html(ctx, salt)
    rep.section("sensitivity", "Sensitivity", body)


def time_to_failure(tt) -> np.ndarray:
    """Each trial's failure time; a successful trial gets a time after every failure (only
    ranks enter Spearman and PRCC, so every success ties at the top, censored at the end)."""
    ft = np.asarray(tt.failure_time, float).copy()
    failed = np.asarray(tt.failed, bool)
    done = ft[failed & np.isfinite(ft)]
    ft[~failed] = (float(done.max()) if done.size else 0.0) + 1.0
    return ft


def multiple_testing_note(mt) -> str:
    m = mt["n_tests"]
    if m == 0:
        return ""
    expected = 0.05 * m
    return (f'<p class="note"><b>Multiple testing.</b> The PRCC table holds {m} tests. At '
            f"p &lt; 0.05 about {expected:.1f} of them would come out \"significant\" by "
            f"chance if no parameter mattered; {mt['n_significant_uncorrected']} do "
            f"uncorrected. After Holm-Bonferroni correction over all {m} tests "
            f"(family-wise error 5 %), {mt['n_significant_holm']} remain; the tornado "
            f"chart draws the others faded.</p>")


def tornado_figure(ctx, metrics, pr) -> str:
    """PRCC of each parameter with its Fisher-z CI, largest |PRCC| on top, one panel per
    metric; bars not significant after Holm correction are faded."""
    metrics = [m for m in metrics if m in pr]
    if not metrics:
        return ""
    k = len(ctx.params)
    show = min(k, 12)
    fig, axes = plt.subplots(1, len(metrics), figsize=(min(16.0, 3.6 * len(metrics) + 1.2),
                                                        0.32 * show + 1.5), squeeze=False)
    for ax, m in zip(axes[0], metrics):
        r = np.array([pr[m]["r"][p] for p in ctx.params], float)
        ci = np.array([pr[m]["ci"][p] for p in ctx.params], float)
        ph = np.array([pr[m]["p_holm"][p] for p in ctx.params], float)
        order = np.argsort(-np.nan_to_num(np.abs(r), nan=-1))[:show]
        y = np.arange(order.size)
        for yy, j in zip(y, order):
            if not np.isfinite(r[j]):
                continue
            sig = np.isfinite(ph[j]) and ph[j] < 0.05
            col = "#d62728" if r[j] > 0 else "#1f77b4"
            ax.barh(yy, r[j], color=col, alpha=0.9 if sig else 0.3, height=0.7)
            if np.all(np.isfinite(ci[j])):
                ax.plot(ci[j], [yy, yy], color="k", lw=1.0)
                ax.plot(ci[j], [yy, yy], "|", color="k", ms=6)
        ax.set_yticks(y)
        ax.set_yticklabels([ctx.params[j] for j in order], fontsize=7)
        ax.invert_yaxis()
        ax.axvline(0, color="0.3", lw=0.8)
        ax.set_xlim(-1.05, 1.05)
        ax.set_xlabel("PRCC (1)")
        ax.set_title(f"{m} (n = {pr[m]['n']})", fontsize=9, loc="left")
    lvl = int(round(100 * ctx.level))
    return ctx.rep.figure(fig, "tornado", f"Tornado chart: PRCC of each parameter with its "
                          f"{lvl} % Fisher-z CI (n − 3 − q degrees of freedom, q = parameters "
                          f"controlled for), largest |PRCC| on top; red = metric grows with "
                          f"the parameter; faded = not significant after Holm-Bonferroni "
                          f"correction.")


def scatter_figure(ctx, m, params, rows_used, pr, sp) -> str:
    tt = ctx.tt
    rows = np.nonzero(rows_used & np.isfinite(tt.metrics[m]))[0]
    n_all = rows.size
    if n_all == 0 or not params:
        return ""
    if n_all > ctx.a.max_scatter:
        rng = np.random.default_rng(ctx.a.seed)
        rows = np.sort(rng.choice(rows, ctx.a.max_scatter, replace=False))
    y = tt.metrics[m][rows]
    fail = tt.failed[rows]
    fig, axes = plt.subplots(1, len(params), figsize=(3.3 * len(params), 3.0),
                             sharey=True, squeeze=False)
    for ax, p in zip(axes[0], params):
        x = tt.params[p][rows]
        ax.plot(x[~fail], y[~fail], ".", ms=2.5, alpha=0.5, color=SUCCESS_COLOR,
                label="success")
        if fail.any():
            ax.plot(x[fail], y[fail], "x", ms=3.5, alpha=0.8, color=FAIL_COLOR,
                    label="failed")
        ax.set_xlabel(axis_label(p, tt.param_unit(p)))
        ax.set_title(f"PRCC {pr['r'][p]:+.2f}, ρ {sp['rho'][p]:+.2f}", fontsize=9)
    axes[0, 0].set_ylabel(axis_label(m, ctx.unit(m)))
    if wants_log(y):
        ps.logscale(axes[0, 0], "y")
    fig.suptitle(f"{m} against its top parameters (blue dots: successful trials"
                 + (", red crosses: failed trials)" if fail.any() else ")"), fontsize=9)
    shown = (f"{rows.size} of {n_all} trials drawn (random subsample)"
             if rows.size < n_all else f"all {n_all} trials")
    return ctx.rep.figure(fig, f"scatter_{m}", f"{m} against its top {len(params)} "
                           f"parameters by |PRCC|; {shown}.")

def saltelli_layout(ctx) -> Dict:
    """The Saltelli rows: declared by the file's saltelli_* attributes (uamc run) or
    detected from the parameter values. Returns a dict with layout (None if unknown),
    rows (k + 2, N), names of the k inputs, source, and checks."""
    tt, at = ctx.tt, ctx.camp.attrs
    if "saltelli_n_base" in at and "saltelli_k" in at:
        N, k = int(at["saltelli_n_base"]), int(at["saltelli_k"])
        text = str(at.get("saltelli_layout", "sample-major"))
        layout = "blocks" if text.strip().lower().startswith("block") else "interleaved"
        rows = S.saltelli_rows_declared(tt.index, N, k, layout)
        dims = ctx.camp.design_dims
        names = dims if len(dims) == k else [f"u[{j}]" for j in range(k)]
        # consistency check where a design dimension is itself a stored parameter:
        # AB_j must carry B's value of it and A's value of every other such parameter
        bad = []
        full = np.all(rows >= 0, axis=0)
        if full.any():
            r = rows[:, full]
            for j, nm in enumerate(names):
                if nm in tt.params:
                    col = tt.params[nm]
                    if not np.allclose(col[r[2 + j]], col[r[1]], equal_nan=True):
                        bad.append(nm)
        return {"layout": layout, "rows": rows, "names": names, "N": N, "k": k,
                "source": "declared by the file (saltelli_n_base, saltelli_k, "
                          "saltelli_layout)", "layout_text": text,
                "inconsistent_inputs": bad}
    n_total = int(at.get("n_trials", tt.n_rows_total) or tt.n_rows_total)
    layout, rows = S.saltelli_rows(tt.index, tt.param_matrix(ctx.params), n_total)
    if layout is None:
        return {"layout": None, "reason": rows}
    return {"layout": layout, "rows": rows, "names": list(ctx.params),
            "N": int(rows.shape[1]), "k": len(ctx.params),
            "source": "detected from the parameter values", "inconsistent_inputs": []}

def sobol_html(ctx, salt) -> str:
    rep, tt = ctx.rep, ctx.tt
    if salt["layout"] is None:
        rep.summary["sobol"] = {"available": False, "reason": salt["reason"]}
        return (f"<h3>Sobol indices</h3><p class=\"warn\">The design attribute says "
                f"Saltelli, but the layout was not recognised: {esc(salt['reason'])}.</p>"
                f"<pre>{esc(S.SALTELLI_DOC)}</pre>")
    layout, rows, names = salt["layout"], salt["rows"], salt["names"]
    d = len(names)
    N = rows.shape[1]
    res = {"available": True, "layout": layout, "source": salt["source"],
           "N_design": int(N), "k": d, "parameters": names, "n_boot": ctx.a.sobol_boot,
           "inconsistent_inputs": salt["inconsistent_inputs"], "metrics": {}}
    body = (f"<h3>Sobol indices</h3><p>Saltelli design ({esc(salt['source'])}), layout "
            f"<code>{layout}</code>, N = {N} base samples × (k + 2 = {d + 2}). First "
            f"order: Saltelli (2010); total: Jansen (1999); "
            f"approximate {int(round(100 * ctx.level))} % percentile-bootstrap CIs over the base "
            f"samples ({ctx.a.sobol_boot} resamples). Base samples with a missing trial "
            f"or a non-finite metric are left out.</p>")
    if salt["inconsistent_inputs"]:
        body += (f'<p class="warn">The stored parameter values do not follow the declared '
                 f'layout for: {esc(", ".join(salt["inconsistent_inputs"]))}.</p>')
    for i, m in enumerate(ctx.metrics):
        if m in ctx.constant_metrics:
            continue
        ok = rows >= 0
        vals = np.full(rows.shape, np.nan)
        vals[ok] = tt.metrics[m][rows[ok]]
        if not ctx.a.all_trials:
            fl = np.zeros(rows.shape, bool)
            fl[ok] = tt.failed[rows[ok]]
            vals[fl] = np.nan
        good = np.all(np.isfinite(vals), axis=0)
        if good.sum() < 2:
            continue
        v = vals[:, good]
        si = S.sobol_indices(v[0], v[1], v[2:].T, n_boot=ctx.a.sobol_boot,
                             level=ctx.level, seed=ctx.a.seed + 31 * i)
        res["metrics"][m] = si
    rep.summary["sobol"] = res
    if not res["metrics"]:
        return body + "<p class=\"warn\">No metric has two complete base samples.</p>"
    hdr = ["parameter"]
    for m in res["metrics"]:
        hdr += [f"{esc(m)} S<sub>1</sub>", f"{esc(m)} S<sub>T</sub>"]
    trs = []
    for j, p in enumerate(names):
        r = [esc(p)]
        for m, si in res["metrics"].items():
            r.append(f"{fmt(si['S1'][j])}<br><small>{fmt_ci(si['S1_ci'][j])}</small>")
            r.append(f"{fmt(si['ST'][j])}<br><small>{fmt_ci(si['ST_ci'][j])}</small>")
        trs.append(r)
    body += '<div class="scroll" style="max-width:100%; overflow-x:auto">' + \
        table(hdr, trs) + "</div>"
    nrow = ["N used"] + sum([[str(si["N"]), ""] for si in res["metrics"].values()], [])
    body += table(hdr, [nrow])
    keys = [m for m in ctx.a.key_metrics if m in res["metrics"]] or \
        list(res["metrics"])[:3]
    fig, axes = plt.subplots(len(keys), 1, figsize=(8.5, 2.4 * len(keys) + 0.6),
                             squeeze=False)
    x = np.arange(d)
    for ax, m in zip(axes[:, 0], keys):
        si = res["metrics"][m]
        for off, k, col in ((-0.18, "S1", "#1f77b4"), (0.18, "ST", "#ff7f0e")):
            val = np.array(si[k], float)
            ci = np.array(si[f"{k}_ci"], float)
            err = np.vstack([val - ci[:, 0], ci[:, 1] - val])
            err = np.where(np.isfinite(err), np.maximum(err, 0), 0)
            ax.bar(x + off, val, width=0.36, color=col, yerr=err, capsize=2,
                   label="first order S₁" if k == "S1" else "total S_T")
        ax.set_ylabel(f"{m}\nSobol index")
        ax.set_xticks(x)
        ax.set_xticklabels(names if ax is axes[-1, 0] else [""] * d, rotation=30,
                           ha="right")
        ax.axhline(0, color="0.4", lw=0.7)
    ps.legend_above(axes[0, 0], ncol=2)
    body += rep.figure(fig, "sobol", "Sobol first-order and total indices with bootstrap "
                       "CIs for the key metrics.")
    return body

