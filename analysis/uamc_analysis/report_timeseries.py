"""Time series of a campaign report: envelopes of the unbiased subset, the worst trials
drawn separately, the nominal trial and the reference.

The rows of /timeseries are of two kinds (docs/FORMAT.md): every n-th trial (an unbiased
sample of the campaign) and the worst k trials by a metric, replayed after the run because
they were bad. Percentile bands are computed from the unbiased rows only, over the trials
the metric statistics use (successful ones by default); the worst trials are drawn as
labelled lines. Every trial's error peaks at t = 0 (the reference starts away from the
vehicle), so "largest peak" does not rank anything: the worst trials are ranked by the
campaign's worst-k metric over its metric window (failed trials first), as `uamc run`
chose them.
"""
from __future__ import annotations

import os
import subprocess
import tempfile
import warnings
from typing import Dict, List

import numpy as np

from . import plotstyle as ps
from . import report_gates
from .plotstyle import plt
from .report_page import esc, fmt, pretty_unit
from .uamc_io import UamcFileError, load_trace

WORST_COLORS = ("#d62728", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#bcbd22",
                "#17becf", "#7f7f7f")
MAX_WORST_LINES = 8


def metric_window(derived, t_end: float):
    """(start, end) of the base scenario's metric window as the file states it
    (``/derived``), cut at t_end; None for a file without it (no shading then)."""
    start, end = derived.metric_window_start, derived.metric_window_end
    if start is None or end is None:
        return None
    return start, min(end, t_end)


def nominal_trace(ctx, period: float):
    """The nominal trial (the base scenario, no dispersion) simulated by ``uamc sim``, or
    (None, reason)."""
    if not ctx.a.uamc:
        return None, "not simulated (no uamc binary: pass --uamc PATH)"
    if ctx.a.no_nominal:
        return None, "not simulated (--no-nominal)"
    if not ctx.camp.base_scenario:
        return None, "not simulated (the file stores no base scenario)"
    with tempfile.TemporaryDirectory(prefix="uamc_report_") as d:
        scen = os.path.join(d, "nominal.yaml")
        with open(scen, "w", encoding="utf-8") as fh:
            fh.write(ctx.camp.base_scenario)
        out = os.path.join(d, "nominal.h5")
        cmd = [ctx.a.uamc, "sim", scen, "-o", out, "--log-period", repr(float(period))]
        try:
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        except (OSError, subprocess.TimeoutExpired) as exc:
            return None, f"uamc sim failed: {exc}"
        if r.returncode != 0:
            return None, f"uamc sim exited {r.returncode}: {r.stderr.strip()[:300]}"
        try:
            return load_trace(out), "simulated by uamc sim from the stored base scenario"
        except UamcFileError as exc:
            return None, str(exc)


def _norm(Y):
    return np.linalg.norm(Y, axis=-1) if Y.ndim == 3 else Y


def section(ctx):
    rep, tt = ctx.rep, ctx.tt
    ts = ctx.camp.timeseries
    title = "Time series"
    if ts is None or not ts.signals:
        rep.summary["timeseries"] = None
        rep.section("timeseries", title, "<p class=\"note\">The file has no /timeseries "
                    "group.</p>")
        return
    rows_tt = tt.rows_for(ts.trial_index)        # table row of each stored trial (-1: none)
    known = rows_tt >= 0
    failed = np.zeros(ts.trial_index.size, bool)
    failed[known] = tt.failed[rows_tt[known]]
    unbiased = ts.unbiased if ts.unbiased is not None else np.ones(ts.trial_index.size, bool)
    band_rows = unbiased & known & (np.ones_like(failed) if ctx.a.all_trials else ~failed)
    worst = worst_rows(ctx, ts, rows_tt, failed, unbiased)
    t = ts.t
    period = float(np.median(np.diff(t))) if t.size > 1 else 0.1
    nominal, nominal_note = nominal_trace(ctx, period)
    window = metric_window(ctx.camp.derived, float(t[-1]))
    out = {"selection": ts.selection, "n_trials": int(ts.trial_index.size),
           "trial_index": ts.trial_index.tolist(), "t": t,
           "band_trials": ts.trial_index[band_rows].tolist(),
           "band_from": ("every n-th trial (unbiased subset), " + ctx.metrics_on),
           "worst_trials": [w["index"] for w in worst], "worst_ranking": ctx.worst_ranking,
           "metric_window": list(window) if window else None,
           "nominal": nominal_note, "signals": {}}
    body = (f"<p>{ts.trial_index.size} trials stored (selection: "
            f"<code>{esc(ts.selection or 'not stated')}</code>). The bands are the median "
            f"and 5–95 % of the <b>{int(band_rows.sum())} unbiased rows</b> (every n-th "
            f"trial; {esc(ctx.metrics_on)}); a trial leaves the band at its failure time. "
            f"The worst trials are drawn on their own, ranked by {esc(ctx.worst_ranking)}. "
            f"Grey: the metric window. Nominal trial: {esc(nominal_note)}.</p>")
    if not band_rows.any():
        body += '<p class="warn">No unbiased row to draw a band from.</p>'
    body += envelope_figure(ctx, ts, band_rows, worst, nominal, window, out)
    body += worst_signals_figure(ctx, ts, worst, nominal, window)
    gates_html, out["signal_gates"] = report_gates.figure(ctx, ts, failed, ctx.checks())
    body += gates_html
    if worst:
        body += "<ul>" + "".join(f"<li>{esc(w['label'])}: <code>uamc replay "
                                 f"{esc(ctx.a.file)} --trial {w['index']} -o "
                                 f"trial_{w['index']}.h5</code></li>" for w in worst) + "</ul>"
    rep.summary["timeseries"] = out
    rep.section("timeseries", title, body)


def worst_rows(ctx, ts, rows_tt, failed, unbiased) -> List[Dict]:
    """The stored rows drawn as worst trials: the file's worst-k rows, or (when it has
    none) the stored trials worst by the ranking metric; failed trials first (earliest
    failure first), then by the metric, largest first. Each {row, index, label, failed}."""
    tt = ctx.tt
    m = ctx.worst_ranking_metric
    cand = np.nonzero(~unbiased)[0] if (~unbiased).any() else np.arange(unbiased.size)
    cand = cand[rows_tt[cand] >= 0]
    y = tt.metrics[m][rows_tt[cand]] if m in tt.metrics else np.full(cand.size, np.nan)
    ft = tt.failure_time[rows_tt[cand]]
    key = [(0 if failed[r] else 1, ft[i] if failed[r] else -np.nan_to_num(y[i], nan=-np.inf))
           for i, r in enumerate(cand)]
    order = sorted(range(cand.size), key=lambda i: key[i])
    seen, out = set(), []
    for i in order:
        r = int(cand[i])
        idx = int(ts.trial_index[r])
        if idx in seen:
            continue
        seen.add(idx)
        tr = rows_tt[r]
        if failed[r]:
            lab = (f"trial {idx}: failed ({tt.outcome_name(tt.outcome[tr])} at "
                   f"{fmt(tt.failure_time[tr])} s)")
        else:
            lab = f"trial {idx}: {m} = {fmt(y[i])} {pretty_unit(tt.metric_unit(m))}".rstrip()
        out.append({"row": r, "index": idx, "label": lab, "failed": bool(failed[r])})
        if len(out) >= MAX_WORST_LINES:
            break
    return out


def _shade(ax, window):
    if window and window[1] > window[0]:
        ax.axvspan(window[0], window[1], color="0.5", alpha=0.12, lw=0, zorder=0,
                   label="metric window")


def envelope_figure(ctx, ts, band_rows, worst, nominal, window, out) -> str:
    sigs = [s for s in ("pos_err", "yaw_err") if s in ts.signals]
    if not sigs:
        return ""
    t = ts.t
    fig, axes = plt.subplots(len(sigs), 1, sharex=True, figsize=(9.0, 3.2 * len(sigs)),
                             squeeze=False)
    for ax, s in zip(axes[:, 0], sigs):
        Y = _norm(ts.signals[s])
        if s == "yaw_err":
            Y = np.abs(Y)
        B = Y[band_rows]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            q = np.nanpercentile(B, [5, 50, 95], axis=0) if B.shape[0] else \
                np.full((3, t.size), np.nan)
        alive = np.count_nonzero(np.isfinite(B), axis=0)
        unit = ts.signal_meta.get(s, {}).get("unit", "m" if s == "pos_err" else "rad")
        out["signals"][s] = {"p5": q[0], "median": q[1], "p95": q[2], "n_alive": alive,
                             "unit": unit}
        _shade(ax, window)
        ax.fill_between(t, q[0], q[2], color="#7a9cc6", alpha=0.55, lw=0, zorder=2,
                        label=f"5–95 % of {B.shape[0]} unbiased trials")
        ax.plot(t, q[1], color="#1f4e8c", lw=1.6, zorder=3, label="median")
        for w, col in zip(worst, WORST_COLORS):
            ax.plot(t, Y[w["row"]], color=col, lw=0.9, zorder=4,
                    ls="--" if w["failed"] else "-", label=w["label"])
        if nominal is not None and s in nominal.signals and "t" in nominal.signals:
            yn = np.abs(nominal.signals[s]) if s == "yaw_err" else _norm(nominal.signals[s])
            ax.plot(nominal.signals["t"], yn, color="k", lw=1.0, ls=":", zorder=5,
                    label="nominal trial")
        lab = "‖p − p_d‖" if s == "pos_err" else "|wrap(ψ − ψ_d)|"
        ax.set_ylabel(f"{lab} [{pretty_unit(unit)}]")
        pos = q[2][np.isfinite(q[2]) & (q[2] > 0)]
        low = q[0][np.isfinite(q[0]) & (q[0] > 0)]
        if pos.size and low.size and pos.max() / low.min() > 50:
            ps.logscale(ax, "y")
    axes[0, 0].legend(loc="lower left", bbox_to_anchor=(0.0, 1.02), fontsize=7, ncol=3,
                      frameon=False)
    axes[-1, 0].set_xlabel("time t [s]")
    axes[-1, 0].set_xlim(t[0], t[-1])
    return ctx.rep.figure(fig, "envelopes", "Position and yaw errors: median and 5–95 % band "
                          "of the unbiased stored trials, the worst trials (dashed: failed), "
                          "the nominal trial (dotted) and the metric window (grey).")


def worst_signals_figure(ctx, ts, worst, nominal, window) -> str:
    """p against p_d (per axis), thrust u, ‖τ‖ and â of the worst trials, with the
    reference and the nominal trial."""
    panels = []
    if "p" in ts.signals:
        panels += [("p", i) for i in range(3)]
    for s in ("u", "tau", "a_hat"):
        if s in ts.signals:
            panels.append((s, None))
    if not panels or not worst:
        return ""
    t = ts.t
    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(9.0, 1.9 * len(panels) + 0.8),
                             squeeze=False)
    axis_name = "xyz"
    for ax, (s, comp) in zip(axes[:, 0], panels):
        _shade(ax, window)
        unit = pretty_unit(ts.signal_meta.get(s, {}).get("unit", ""))
        for w, col in zip(worst, WORST_COLORS):
            Y = ts.signals[s][w["row"]]
            y = Y[:, comp] if comp is not None else (np.linalg.norm(Y, axis=-1) if Y.ndim == 2
                                                    else Y)
            ax.plot(t, y, color=col, lw=0.9, ls="--" if w["failed"] else "-", label=w["label"])
        if comp is not None and "p_d" in ts.signals:
            ref = ts.signals["p_d"][worst[0]["row"]][:, comp]
            ax.plot(t, ref, color="k", lw=1.2, ls="-", alpha=0.5, label="reference p_d")
        if nominal is not None and s in nominal.signals and "t" in nominal.signals:
            Yn = nominal.signals[s]
            yn = Yn[:, comp] if comp is not None else (np.linalg.norm(Yn, axis=-1)
                                                       if Yn.ndim == 2 else Yn)
            ax.plot(nominal.signals["t"], yn, color="k", lw=1.0, ls=":", label="nominal trial")
        name = {"p": f"p_{axis_name[comp]}" if comp is not None else "p", "u": "thrust u",
                "tau": "‖τ‖", "a_hat": "â"}[s]
        ax.set_ylabel(f"{name} [{unit}]" if unit and unit != "1" else name)
    axes[0, 0].legend(loc="lower left", bbox_to_anchor=(0.0, 1.02), fontsize=7, ncol=3,
                      frameon=False)
    axes[-1, 0].set_xlabel("time t [s]")
    axes[-1, 0].set_xlim(t[0], t[-1])
    return ctx.rep.figure(fig, "worst_signals", "The worst trials' stored signals: position "
                          "per axis (W, NED) against the reference p_d, applied thrust, "
                          "torque norm and the estimate â of a = 1/m, with the nominal trial "
                          "(dotted).")
