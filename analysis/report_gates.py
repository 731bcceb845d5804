"""Signal gates drawn on the stored trials (``report.py --signal``).

`uamc check --signal` evaluates each gate (report_checks.py); this module only draws it: one
panel per gate with the gated series of every stored successful trial (the trials the gate
is checked on), the worst one `uamc check` names highlighted, and the bound: a level over
the window for max, min, maxabs and final, the piecewise-linear envelope, or (overshoot) the
level y_f + X |y_f - y_0| of the worst trial. The parsed gate comes from `uamc check
--gate-geometry`, so there is one grammar, in src/stats/signal_gate.h.
"""
from __future__ import annotations

from typing import Dict, List, Optional, Tuple

import numpy as np

from plotstyle import plt
from report_page import FAIL_COLOR, esc, pretty_unit

STORED_COLOR, WORST_COLOR = "#7a9cc6", "#d62728"


def gate_series(ts, geo: Dict) -> Optional[np.ndarray]:
    """(K, S) samples of the gate's signal per stored row, as `uamc check` takes them: a
    component of a vector signal, or tilt = acos(cos roll cos pitch) from rpy (the max_tilt
    metric's angle); None when the file does not store it."""
    name, comp = geo["signal"], int(geo.get("component", -1))
    if name == "tilt":
        if "rpy" not in ts.signals:
            return None
        r = ts.signals["rpy"]
        return np.arccos(np.clip(np.cos(r[..., 0]) * np.cos(r[..., 1]), -1.0, 1.0))
    if name not in ts.signals:
        return None
    Y = ts.signals[name]
    if Y.ndim == 3:
        return Y[..., comp] if 0 <= comp < Y.shape[2] else None
    return Y if comp < 0 else None


def bound_line(geo: Dict, t: np.ndarray, y_worst: Optional[np.ndarray]):
    """(t, b) of the bound to draw, or None with a reason."""
    t_end = float(t[-1])
    func = geo["func"]
    if func == "envelope":
        pts = [(t_end if p[0] is None else float(p[0]), float(p[1])) for p in geo["envelope"]]
        return np.array([p[0] for p in pts]), np.array([p[1] for p in pts]), None
    t0 = float(geo["t0"]) if geo.get("t0") is not None else float(t[0])
    t1 = float(geo["t1"]) if geo.get("t1") is not None else t_end
    b = float(geo["bound"])
    if func == "overshoot":
        if y_worst is None:
            return None, None, "the overshoot bound is a fraction of the worst trial's step"
        w = (t >= t0) & (t <= t1) & np.isfinite(y_worst)
        if not w.any():
            return None, None, "no sample in the window"
        y0, yf = y_worst[w][0], y_worst[w][-1]
        if yf == y0:
            return None, None, "no step in the window"
        lvl = yf + np.sign(yf - y0) * b * abs(yf - y0)
        return np.array([t0, t1]), np.array([lvl, lvl]), None
    return np.array([t0, t1]), np.array([b, b]), None


def figure(ctx, ts, failed, checks: Dict) -> Tuple[str, List[Dict]]:
    """The gate panels and what they drew (empty when no --signal gate was evaluated).
    ``failed``: per stored row, whether its trial failed."""
    res = [r for r in checks.get("results", []) if r.get("gate")]
    if not res:
        return "", []
    t = ts.t
    panels, notes, info = [], [], []
    for r in res:
        geo = r["geometry"]
        if geo.get("controller"):
            notes.append(f"{esc(geo['text'])}: not drawn (a gate on one controller of a "
                         f"paired file)")
            continue
        Y = gate_series(ts, geo)
        if Y is None:
            notes.append(f"{esc(geo['text'])}: not drawn (the series is not stored)")
            continue
        panels.append((r, geo, Y))
    if not panels:
        return ("<p class=\"note\">" + "; ".join(notes) + ".</p>" if notes else ""), []
    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(9.0, 2.6 * len(panels) + 0.6),
                             squeeze=False)
    ok_rows = np.nonzero(~failed)[0]
    for ax, (r, geo, Y) in zip(axes[:, 0], panels):
        absval = geo["func"] == "maxabs" or geo.get("abs")
        Z = np.abs(Y) if absval else Y
        for k in ok_rows:
            ax.plot(t, Z[k], color=STORED_COLOR, lw=0.7, alpha=0.55)
        worst_row = None
        if r.get("worst_trial") is not None:
            hit = np.nonzero(ts.trial_index == int(r["worst_trial"]))[0]
            worst_row = int(hit[0]) if hit.size else None
        if worst_row is not None:
            ax.plot(t, Z[worst_row], color=WORST_COLOR, lw=1.3,
                    label=f"worst: trial {int(r['worst_trial'])}")
        tb, bb, why = bound_line(geo, t, Y[worst_row] if worst_row is not None else None)
        if tb is not None:
            ax.plot(tb, bb, color=FAIL_COLOR, lw=2.0, ls="--", label=f"bound ({geo['op']})",
                    zorder=6)
            if geo["func"] != "envelope" and geo.get("t0") is not None:
                ax.axvspan(tb[0], tb[-1], color="0.5", alpha=0.10, lw=0, zorder=0)
        else:
            notes.append(f"{esc(geo['text'])}: bound not drawn ({esc(why)})")
        verdict = "PASS" if r["passed"] else "FAIL"
        ax.set_title(f"{verdict}  {geo['text']}", loc="left", fontsize=9,
                     color="#2a7a2a" if r["passed"] else FAIL_COLOR)
        sig = geo["signal"] + (f"[{geo['component']}]" if geo.get("component", -1) >= 0 else "")
        unit = pretty_unit(ts.signal_meta.get(geo["signal"], {}).get(
            "unit", "rad" if geo["signal"] == "tilt" else ""))
        lab = f"|{sig}|" if absval else sig
        ax.set_ylabel(lab + (f" [{unit}]" if unit and unit != "1" else ""))
        ax.legend(loc="best", fontsize=7, frameon=False)
        info.append({"gate": geo["text"], "passed": r["passed"], "drawn_trials": int(ok_rows.size),
                     "worst_trial": r.get("worst_trial"),
                     "bound_t": None if tb is None else np.asarray(tb).tolist(),
                     "bound": None if bb is None else np.asarray(bb).tolist()})
    axes[-1, 0].set_xlabel("time t [s]")
    axes[-1, 0].set_xlim(t[0], t[-1])
    html = ctx.rep.figure(fig, "signal_gates", "Signal gates (uamc check --signal) on the "
                          f"{int(ok_rows.size)} stored successful trials (blue), the worst "
                          "trial uamc check names (red) and the bound (dashed); grey: the "
                          "gate's window.")
    if notes:
        html += "<p class=\"note\">" + "; ".join(notes) + ".</p>"
    return html, info
