"""Metric statistics of a campaign report and their convergence with the number of trials.

Statistics are over the successful trials by default, as `uamc check` and the tuner compute
them (a failed trial's metrics stop at its failure time); --all-trials includes the failed
ones, and every table and caption says which. A metric constant over those trials is listed
once and not drawn. A censored metric (settling_time of a trial that never settles: the
metric holds the time reached) is reported with its censored trials counted and every
statistic the censoring leaves unknown shown as a bound.
"""
from __future__ import annotations

from typing import Dict

import numpy as np

import plotstyle as ps
from plotstyle import plt
import stats as S
from report_page import (FAIL_COLOR, axis_label, esc, fmt, fmt_ci, pretty_unit, table,
                         wants_log)

#: metric -> the metric that holds its censoring bound (value >= bound: censored), for files
#: written before the result file declared it (attribute censored_by on the metric's
#: dataset; src/stats/censoring.h, the same rule)
CENSORED_BY = {"settling_time": "sim_time"}
#: what a censored trial did not do, for the report's words
CENSORED_MISSING = {"settling_time": "did not settle before the run ended"}
STAT_KEYS = ("mean", "p5", "median", "p95", "p99", "max", "cvar95")


def censoring_bound(tt, m):
    """The metric holding m's censoring bound: the file's attribute, else CENSORED_BY."""
    declared = getattr(tt, "metric_meta", {}).get(m, {}).get("censored_by")
    return str(declared) if declared else CENSORED_BY.get(m)


def censored_rows(tt, m) -> np.ndarray:
    """True where metric m is right-censored (settling_time reached the end of the run):
    value >= (1 - 1e-9) bound, as censoring.cpp's is_censored."""
    bound = censoring_bound(tt, m)
    if bound is None or bound not in tt.metrics:
        return np.zeros(len(tt), bool)
    x, b = tt.metrics[m], tt.metrics[bound]
    with np.errstate(invalid="ignore"):
        return np.isfinite(x) & np.isfinite(b) & (x >= b * (1 - 1e-9))


def constant_metrics(tt, mask, metrics) -> Dict[str, float]:
    """Metrics whose finite values over the rows in ``mask`` are all equal: {name: value}.
    A censored metric is never constant: a value that is a bound is not an observation
    (censored_metrics_note says what is known)."""
    out = {}
    for m in metrics:
        x = tt.metrics[m][mask]
        ok = np.isfinite(x)
        if censored_rows(tt, m)[mask][ok].any():
            continue
        x = x[ok]
        if x.size and np.ptp(x) == 0:
            out[m] = float(x[0])
    return out


def show(d, key) -> str:
    """A statistic as the table prints it: '≥ x' for a lower bound of censored data."""
    v = d.get(key)
    return ("≥ " if d.get("bounds", {}).get(key) == "lower" else "") + fmt(v)


def show_ci(d, key) -> str:
    """An interval as the report prints it; an unbounded end says why: "censored" (it is a
    censored value), "n too small" (fewer trials than a bound at that level needs)."""
    ci = d["ci"].get(key)
    if ci is None or (ci[0] is None and ci[1] is None):
        return "–"
    why = "censored" if d.get("n_censored") else "n too small"
    lo = fmt(ci[0]) if ci[0] is not None else "n too small"
    hi = fmt(ci[1]) if ci[1] is not None else why
    return f"[{lo}, {hi}]"


def section(ctx):
    tt, rep = ctx.tt, ctx.rep
    out, rows, figs = {}, [], []
    for i, m in enumerate(ctx.metrics):
        if m in ctx.constant_metrics:
            continue
        x = tt.metrics[m][ctx.mask]
        cens = censored_rows(tt, m)[ctx.mask]
        d = S.describe_censored(x, cens, level=ctx.level, n_boot=ctx.a.n_boot,
                                seed=ctx.a.seed + i)
        d["unit"] = ctx.unit(m)
        out[m] = d
        rows.append([esc(m), esc(pretty_unit(d["unit"])), str(d["n"]),
                     str(d["n_censored"]) if d["n_censored"] else "",
                     show(d, "mean"), fmt(d["sd"]), fmt(d["min"])] +
                    [f"{show(d, k)}<br><small>{show_ci(d, k)}</small>"
                     for k in ("p5", "median", "p95", "p99")] +
                    [show(d, "max"), f"{show(d, 'cvar95')}<br><small>{show_ci(d, 'cvar95')}"
                     f"</small>"])
        figs.append(metric_figure(ctx, m, x, cens, d))
    rep.summary["metrics"] = out
    rep.summary["constant_metrics"] = ctx.constant_metrics
    lvl = int(round(100 * ctx.level))
    n_min = S.min_trials_for_quantile_ci(0.95, ctx.level)
    body = (f"<p>Statistics over the <b>{esc(ctx.metrics_on)}</b> with a finite value, "
            f"computed as <code>uamc check</code> computes them. Brackets: {lvl} % "
            f"distribution-free confidence intervals of the percentiles from order "
            f"statistics (exact binomial ranks: coverage ≥ {lvl} % for any continuous "
            f"distribution); an end that needs more trials than there are says \"n too "
            f"small\" (a two-sided {lvl} % interval of p95 needs {n_min} trials). No interval "
            f"for CVaR95 (no distribution-free one exists for a tail mean); CVaR95 is the "
            f"exact mean of the worst 5 % of the trials.</p>")
    if any(d["n_censored"] for d in out.values()):
        body += censoring_note(out)
    body += table(["metric", "unit", "n", "censored", "mean", "sd", "min", "p5", "median",
                   "p95", "p99", "max", "CVaR95"], rows)
    if ctx.constant_metrics:
        body += ("<p class=\"note\">Constant over these trials (not drawn): " +
                 ", ".join(f"<code>{esc(m)}</code> = {fmt(v)} "
                           f"{esc(pretty_unit(ctx.unit(m)))}".rstrip()
                           for m, v in ctx.constant_metrics.items()) + ".</p>")
    body += "".join(figs)
    rep.section("metrics", "Metrics", body)


def censoring_note(out) -> str:
    """The censoring paragraph: per censored metric, k of n trials censored and what that
    leaves known."""
    parts = []
    for m, d in out.items():
        k = d.get("n_censored") or 0
        if not k:
            continue
        what = CENSORED_MISSING.get(m, "hold a bound, not a value")
        known = ("every statistic of it is only a lower bound" if k == d["n"] else
                 "a statistic that depends on them is shown as a lower bound (≥), a CI end "
                 "that does as \"censored\"")
        parts.append(f"<code>{esc(m)}</code>: <b>censored in {k} of {d['n']} trials</b>, "
                     f"which {esc(what)} (their value is the time reached, ≥ "
                     f"{fmt(d.get('censor_bound_min'))} {esc(pretty_unit(d.get('unit', '')))}"
                     f"); {known}")
    return ("<p class=\"note\"><b>Censoring.</b> " + "; ".join(parts) +
            ". <code>uamc check</code> passes a requirement on such a statistic only if it "
            "holds for every value it may have.</p>")


def metric_figure(ctx, m, x, cens, d) -> str:
    ok = np.isfinite(x)
    xu = x[ok & ~cens]
    n_c = int(np.count_nonzero(cens & ok))
    if xu.size == 0 and n_c == 0:
        return ""
    unit = ctx.unit(m)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9.0, 3.0))
    logx = wants_log(xu)
    if xu.size == 0 or np.ptp(xu) == 0:
        bins = 10
    elif logx:
        bins = np.geomspace(xu.min(), xu.max(), 50)
    else:
        bins = min(60, max(10, int(np.sqrt(xu.size))))
    if xu.size:
        ax1.hist(xu, bins=bins, color="#7a9cc6", edgecolor="white", linewidth=0.3)
    ax1.set_ylabel("trials")
    n_all = int(np.count_nonzero(ok))
    xs = np.sort(xu)
    F = np.arange(1, xs.size + 1) / max(1, n_all)  # censored trials keep the ECDF below 1
    ax2.step(xs, F, where="post", color="k")
    ax2.set_ylabel("ECDF")
    ax2.set_ylim(0, 1.02)
    if n_c:
        bound = d.get("censor_bound_min")
        for ax in (ax1, ax2):
            ax.axvline(bound, color="0.4", ls="--", lw=1,
                       label=f"{n_c} censored (never settled: ≥ {fmt(bound)} "
                             f"{pretty_unit(unit)})")
    for ax in (ax1, ax2):
        ax.set_xlabel(axis_label(m, unit))
        if logx:
            ps.logscale(ax, "x")
        if d.get("median") is not None and "median" not in d.get("bounds", {}):
            ax.axvline(d["median"], color="#2ca02c", lw=1, label="median")
        if d.get("p95") is not None and "p95" not in d.get("bounds", {}):
            ax.axvline(d["p95"], color=FAIL_COLOR, lw=1, label="p95")
            lo, hi = d["ci"]["p95"]
            if lo is not None and hi is not None:
                ax.axvspan(lo, hi, color=FAIL_COLOR, alpha=0.15, lw=0,
                           label=f"p95 {int(round(100 * ctx.level))} % CI")
    ps.legend_above(ax2, ncol=2)
    ax1.set_title(f"{m}", loc="left")
    return ctx.rep.figure(fig, f"metric_{m}", f"{m} over the {ctx.metrics_on}: histogram and "
                          f"empirical CDF (n = {n_all}{f', {n_c} censored' if n_c else ''}"
                          f"{', log scale' if logx else ''}).")


def convergence_section(ctx):
    """Failure rate, mean and p95 of the key metrics against the number of trials, in the
    campaign's trial order, with their confidence bands."""
    tt, rep = ctx.tt, ctx.rep
    order = np.argsort(tt.index, kind="stable")
    fr = S.running_failure_rate(tt.failed[order], ctx.level)
    keys = [m for m in ctx.a.key_metrics if m in tt.metrics and m not in ctx.constant_metrics
            and not censored_rows(tt, m).any()][:3]
    res = {"failure_rate": fr, "metrics": {}}
    fig, axes = plt.subplots(1 + len(keys), 1, sharex=False, figsize=(8.5, 2.3 * (1 + len(keys))
                                                                       + 0.5), squeeze=False)
    ax = axes[0, 0]
    ax.fill_between(fr["n"], fr["lo"], fr["hi"], color=FAIL_COLOR, alpha=0.2, lw=0,
                    label=f"{int(round(100 * ctx.level))} % Clopper-Pearson CI")
    ax.plot(fr["n"], fr["estimate"], color=FAIL_COLOR, label="failure rate")
    ax.set_ylabel("failure rate (1)")
    ax.set_xscale("log")
    ax.set_xlabel("trials (in trial order)")
    ps.legend_above(ax, ncol=2)
    mask = ctx.mask[order]
    for a, m in zip(axes[1:, 0], keys):
        x = tt.metrics[m][order][mask]
        r = S.running_estimates(x, ctx.level)
        res["metrics"][m] = r
        if r["n"].size == 0:
            continue
        a.fill_between(r["n"], r["mean_lo"], r["mean_hi"], color="#1f77b4", alpha=0.2, lw=0)
        a.plot(r["n"], r["mean"], color="#1f77b4", label="mean (t CI)")
        a.fill_between(r["n"], r["q_lo"], r["q_hi"], color="#ff7f0e", alpha=0.2, lw=0)
        a.plot(r["n"], r["q"], color="#ff7f0e", label="p95 (order-statistic CI)")
        a.set_ylabel(axis_label(m, ctx.unit(m)))
        a.set_xscale("log")
        a.set_xlabel(f"{'trials' if ctx.a.all_trials else 'successful trials'} "
                     f"(in trial order)")
        ps.legend_above(a, ncol=2)
    rep.summary["convergence"] = res
    lvl = int(round(100 * ctx.level))
    n_min = S.min_trials_for_quantile_ci(0.95, ctx.level)
    res["p95_ci_min_trials"] = n_min
    body = (f"<p>Each estimate recomputed from the first n trials in the campaign's trial "
            f"order (a fixed sequence, so these are the estimates a shorter run would have "
            f"reported). Bands: {lvl} % Clopper-Pearson CI of the failure rate, Student t CI of the "
            f"mean (approximate: exact for normal data, it covers less than {lvl} % on heavy tails), "
            f"and the distribution-free order-statistic CI of p95 (absent until "
            f"n is large enough for one: {n_min} trials at {lvl} %). A band still narrowing at the "
            f"right end means more trials would still change the estimate.</p>")
    body += rep.figure(fig, "convergence", "Convergence of the failure rate and of the mean "
                       "and p95 of the key metrics with the number of trials.")
    rep.section("convergence", "Convergence with the number of trials", body)
