"""Robustness margin of a one-factor sweep campaign: where the failure rate crosses a level.

A margin campaign (campaigns/margin_*.yaml) disperses one scenario value x (a delay, a noise
level, a turbulence intensity, a motor time constant) and nothing else. This command fits the
failure probability as a logistic function of x by maximum likelihood,

    P(fail | x) = 1 / (1 + exp(-(b0 + b1 x))),

and reports the crossing x* = (logit(level) - b0) / b1 of the chosen level (default 5 %),
with a percentile-bootstrap confidence interval (trials resampled with replacement; a
resample whose fit has b1 <= 0 or crosses outside the swept range counts as "no crossing"
and the interval is reported as open on that side). It also writes a plot of the binned
failure rate with its Clopper-Pearson intervals, the fitted curve and the margin.

    /usr/bin/python3 -m uamc_analysis margin results.h5 --factor sensors.delay -o DIR [--level 0.05]

Writes DIR/margin.json and DIR/margin.png; exit code 2 on a bad file or factor.
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np


from . import stats as S
from .uamc_io import DamagedFileError, UamcFileError, load_campaign


def fit_logistic(x: np.ndarray, y: np.ndarray, iters: int = 100):
    """Maximum-likelihood (b0, b1) by Newton's method (IRLS) with a tiny ridge so that a
    separable sample gives a finite, steep fit instead of diverging. Returns None when y is
    constant."""
    if y.min() == y.max():
        return None
    X = np.column_stack([np.ones_like(x), x])
    b = np.zeros(2)
    ridge = 1e-8 * np.eye(2)
    for _ in range(iters):
        eta = np.clip(X @ b, -30, 30)
        p = 1 / (1 + np.exp(-eta))
        w = p * (1 - p)
        H = X.T @ (X * w[:, None]) + ridge
        g = X.T @ (y - p) - ridge @ b
        step = np.linalg.solve(H, g)
        b = b + step
        if np.max(np.abs(step)) < 1e-10 * (1 + np.max(np.abs(b))):
            break
    return b


def crossing(b, level: float):
    if b is None or not b[1] > 0:
        return None
    return (np.log(level / (1 - level)) - b[0]) / b[1]


def margin(x: np.ndarray, failed: np.ndarray, level: float = 0.05, n_boot: int = 2000,
           ci: float = 0.95, seed: int = 1):
    """The crossing of `level` and its bootstrap interval over the swept range [min x, max x]."""
    x = np.asarray(x, float)
    y = np.asarray(failed, float)
    lo_x, hi_x = float(x.min()), float(x.max())
    b = fit_logistic(x, y)
    est = crossing(b, level)
    rng = np.random.default_rng(seed)
    boots = []
    n = x.size
    for _ in range(n_boot):
        idx = rng.integers(0, n, n)
        c = crossing(fit_logistic(x[idx], y[idx]), level)
        boots.append(np.nan if c is None else c)
    boots = np.array(boots)
    ok = np.isfinite(boots) & (boots >= lo_x) & (boots <= hi_x)
    a = (1 - ci) / 2
    # Resamples without a crossing inside the range sit beyond one end: below when the whole
    # range already fails more than `level`, above when it never reaches it.
    below = np.sum(np.isfinite(boots) & (boots < lo_x))
    above = n_boot - ok.sum() - below
    ordered = np.concatenate([np.full(below, -np.inf), np.sort(boots[ok]), np.full(above, np.inf)])
    ci_lo = float(ordered[int(np.floor(a * (n_boot - 1)))])
    ci_hi = float(ordered[int(np.ceil((1 - a) * (n_boot - 1)))])
    inside = est is not None and lo_x <= est <= hi_x
    return {
        "level": level, "n_trials": int(n), "n_failed": int(y.sum()),
        "swept_range": [lo_x, hi_x],
        "b0": None if b is None else float(b[0]), "b1": None if b is None else float(b[1]),
        "crossing": float(est) if inside else None,
        "crossing_ci": [ci_lo if np.isfinite(ci_lo) else None, ci_hi if np.isfinite(ci_hi) else None],
        "ci_level": ci, "n_bootstrap": n_boot,
        "note": "" if inside else "the fitted failure rate does not cross the level inside the swept range",
    }


def binned_ci(k: int, n: int, level: float = 0.95):
    """Clopper-Pearson (exact) interval of a bin's failure rate (stats.proportion_ci)."""
    if n == 0:
        return (0.0, 1.0)
    return S.proportion_ci(k, n, level, "clopper-pearson")


def draw(ax, x, failed, result, factor, unit, bins=10):
    """The binned failure rate with Clopper-Pearson intervals, the logistic fit and the margin with its
    interval, on `ax` (margin.png, and the campaign report's margins section)."""
    edges = np.linspace(x.min(), x.max(), bins + 1)
    for i in range(bins):
        m = (x >= edges[i]) & ((x < edges[i + 1]) | (i == bins - 1))
        if not m.any():
            continue
        k, n = int(failed[m].sum()), int(m.sum())
        lo, hi = binned_ci(k, n)
        c = 0.5 * (edges[i] + edges[i + 1])
        ax.errorbar([c], [k / n], yerr=[[max(k / n - lo, 0.0)], [max(hi - k / n, 0.0)]], fmt="o", color="k", ms=4)
    if result["b1"] is not None:
        xs = np.linspace(x.min(), x.max(), 200)
        ax.plot(xs, 1 / (1 + np.exp(-(result["b0"] + result["b1"] * xs))), "C0", label="logistic fit")
    ax.axhline(result["level"], color="C3", ls=":", label=f"{100 * result['level']:g} %")
    if result["crossing"] is not None:
        ax.axvline(result["crossing"], color="C3", label=f"margin {result['crossing']:.4g} {unit}")
        lo, hi = result["crossing_ci"]
        ax.axvspan(lo if lo is not None else x.min(), hi if hi is not None else x.max(),
                   color="C3", alpha=0.15, label=f"{100 * result['ci_level']:g} % CI")
    ax.set_xlabel(f"{factor} ({unit})" if unit else factor)
    ax.set_ylabel("failure rate")
    ax.set_ylim(-0.02, 1.02)
    ax.legend(fontsize=8)


def plot(x, failed, result, factor, unit, path, bins=10):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    draw(ax, x, failed, result, factor, unit, bins)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m uamc_analysis margin", description=__doc__.split("\n\n")[0])
    ap.add_argument("results", help="campaign result file (uamc run)")
    ap.add_argument("--factor", required=True, help="the dispersed scenario path, e.g. sensors.delay")
    ap.add_argument("-o", "--output", required=True, help="output directory")
    ap.add_argument("--level", type=float, default=0.05, help="failure-rate level (default 0.05)")
    ap.add_argument("--bootstrap", type=int, default=2000, help="bootstrap resamples (default 2000)")
    a = ap.parse_args(argv)
    try:
        c = load_campaign(a.results)
    except UamcFileError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1 if isinstance(e, DamagedFileError) else 2
    t = c.trials
    if a.factor not in t.params:
        print(f"error: {a.results}: no parameter column '{a.factor}'; the file has: "
              f"{', '.join(t.params) or '(none)'}", file=sys.stderr)
        return 2
    if not 0 < a.level < 1:
        print(f"error: --level {a.level}: expected a probability in (0, 1)", file=sys.stderr)
        return 2
    x = np.asarray(t.params[a.factor], float)
    failed = t.failed.astype(float)
    res = margin(x, failed, a.level, a.bootstrap)
    res["factor"] = a.factor
    res["unit"] = t.param_unit(a.factor)
    os.makedirs(a.output, exist_ok=True)
    with open(os.path.join(a.output, "margin.json"), "w") as f:
        json.dump(res, f, indent=2)
    plot(x, failed, res, a.factor, res["unit"], os.path.join(a.output, "margin.png"))
    where = "none in the swept range" if res["crossing"] is None else f"{res['crossing']:.6g} {res['unit']}"
    print(f"{a.factor}: {100 * a.level:g} % failure crossing {where}, "
          f"{100 * res['ci_level']:g} % CI {res['crossing_ci']} ({res['n_failed']}/{res['n_trials']} failed)")
    return 0

