"""The statistics a campaign report shares with `uamc check`: one definition, in C++
(src/stats/statistics.h, intervals.h, stat_expr.h for censoring), computed here with the
same operations in the same order, so that both give the same bits
(tests/analysis/test_stats_cpp.py compares them with tests/stats/stats_tool.cpp).
stats.py re-exports every name.
"""
from __future__ import annotations

from typing import Dict, List, Tuple

import numpy as np
from scipy import stats as sps

DEFAULT_LEVEL = 0.95
DEFAULT_N_BOOT = 2000   # accepted by describe() for old callers; nothing here resamples


def _f(x) -> float:
    return float(x)


def mean(x) -> float:
    """Mean summed left to right in the given order (as std::accumulate in statistics.cpp)."""
    x = [float(v) for v in np.asarray(x, dtype=float).ravel()]
    if not x:
        return float("nan")
    s = 0.0
    for v in x:
        s += v
    return s / len(x)


def percentile(x, q_percent: float) -> float:
    """Percentile q (in percent, 0..100) with numpy's "linear" definition, computed as
    statistics.cpp's percentile_of: sorted, pos = q/100 (n - 1),
    x[lo] + (x[hi] - x[lo]) frac (an exact order statistic when frac = 0 or they tie)."""
    x = np.sort(np.asarray(x, dtype=float).ravel())
    n = x.size
    if n == 0:
        return float("nan")
    pos = q_percent / 100.0 * (n - 1)
    lo = int(np.floor(pos))
    hi = min(lo + 1, n - 1)
    frac = pos - lo
    a, b = float(x[lo]), float(x[hi])
    if frac == 0 or a == b:
        return a
    return a + (b - a) * frac


def cvar_tail_mass(alpha: float, n: int) -> float:
    """(1 - alpha) n, snapped to the nearest integer within 1e-9 relative (statistics.cpp)."""
    tail = (1.0 - alpha) * n
    r = float(round(tail))
    if abs(tail - r) <= 1e-9 * max(1.0, tail):
        tail = r
    return tail


def cvar(x, alpha: float = 0.95) -> float:
    """Conditional value at risk of the upper tail, exact on the sample's empirical
    distribution (Rockafellar and Uryasev 2002, Thm. 10): the minimum over c of
    c + sum (x_i - c)_+ / ((1 - alpha) n), attained at VaR = X_(m), m = ceil(alpha n):
    CVaR = X_(m) + sum_{i > m} (X_(i) - X_(m)) / ((1 - alpha) n), the mean of the worst
    (1 - alpha) n trials with the fractional atom weighted exactly; never above the maximum.
    The same operations in the same order as statistics.cpp's cvar_of (the same bits)."""
    x = np.sort(np.asarray(x, dtype=float).ravel())
    n = x.size
    if n == 0 or not 0 < alpha < 1:
        return float("nan")
    tail = cvar_tail_mass(alpha, n)
    m = n - min(n - 1, int(np.floor(tail)))
    var = float(x[m - 1])
    if np.isinf(var):
        return var
    excess = 0.0
    for v in x[m:].tolist():
        excess += v - var
    return min(var + excess / tail, float(x[-1]))


def ecdf(x) -> Tuple[np.ndarray, np.ndarray]:
    """Empirical CDF: sorted finite values and F(x_(i)) = i / n."""
    x = np.sort(np.asarray(x, dtype=float)[np.isfinite(x)])
    return x, np.arange(1, x.size + 1) / max(1, x.size)


def quantile_ranks(n: int, q: float, level: float = DEFAULT_LEVEL,
                   two_sided: bool = True) -> Tuple[int, int]:
    """1-based ranks (l, u) of the distribution-free order-statistic interval
    [X_(l), X_(u)] of the q quantile (intervals.cpp's quantile_ranks): with a = (1 - level)/2
    (two-sided) or 1 - level (one-sided) and F the Binomial(n, q) CDF,
    l = max {j : F(j - 1) <= a} (0: unbounded below), u = min {j : F(j - 1) >= 1 - a}
    (n + 1: unbounded above). P(X_(l) <= xi_q <= X_(u)) = F(u - 1) - F(l - 1) >= level for
    any continuous distribution (e.g. Hahn and Meeker, Statistical Intervals, sec. 5.2)."""
    if n <= 0:
        return 0, 1
    a = (1.0 - level) / 2.0 if two_sided else 1.0 - level
    F = sps.binom.cdf(np.arange(n), n, q)  # F(j - 1) for j = 1..n
    lo = int(np.count_nonzero(F <= a))
    hit = np.nonzero(F >= 1.0 - a)[0]
    return lo, int(hit[0]) + 1 if hit.size else n + 1


def _at_rank(sorted_x, r: int):
    """X_(r) of a sorted sample, None where the rank is outside 1..n (an unbounded end)."""
    return float(sorted_x[r - 1]) if 1 <= r <= len(sorted_x) else None


def quantile_interval(x, q: float, level: float = DEFAULT_LEVEL, upper_x=None) -> List:
    """[lo, hi] of the order-statistic interval of the q quantile; an end is None where n is
    too small for it. ``upper_x``: another version of the same sample for the upper end
    (censored values at +inf), as intervals.cpp's interval_at_ranks."""
    xs = np.sort(np.asarray(x, dtype=float))
    us = xs if upper_x is None else np.sort(np.asarray(upper_x, dtype=float))
    lo, hi = quantile_ranks(xs.size, q, level)
    vlo, vhi = _at_rank(xs, lo), _at_rank(us, hi)
    return [vlo, vhi if vhi is None or np.isfinite(vhi) else None]


def min_trials_for_quantile_ci(q: float, level: float = DEFAULT_LEVEL) -> int:
    """The smallest n with a two-sided order-statistic interval bounded at both ends."""
    n = 1
    while True:
        lo, hi = quantile_ranks(n, q, level)
        if lo >= 1 and hi <= n:
            return n
        n += 1


def _sd(x) -> float:
    return _f(np.std(x, ddof=1)) if len(x) > 1 else float("nan")


#: the statistic of each key of describe(), as statistics.cpp names them
_QUANTILE_PCT = {"p5": 5.0, "median": 50.0, "p95": 95.0, "p99": 99.0}
CI_METHODS = {"mean": "Student t (approximate: exact for normal data; covers less for "
                      "skewed data, e.g. 0.87 at n = 20 for a lognormal)",
              "quantiles": "distribution-free order-statistic interval (exact binomial ranks)",
              "cvar95": "none (no distribution-free interval of a tail mean exists)"}


def _stats_of(x) -> Dict:
    out = {"mean": mean(x), "min": _f(np.min(x)), "max": _f(np.max(x)),
           "cvar95": cvar(x, 0.95)}
    for k, q in _QUANTILE_PCT.items():
        out[k] = percentile(x, q)
    return out


def _mean_ci(x, level):
    n = len(x)
    if n < 2:
        return [None, None]
    m = mean(x)
    half = sps.t.ppf(0.5 + level / 2, n - 1) * _sd(x) / np.sqrt(n)
    return [m - half, m + half]


def describe(x, level: float = DEFAULT_LEVEL, n_boot: int = DEFAULT_N_BOOT,
             seed: int = 0) -> Dict:
    """n, mean (with a Student t CI), sd, min, p5, median, p95, p99, max, CVaR95 of the
    finite values of x, computed as `uamc check` computes them; distribution-free
    order-statistic CIs of p5, median, p95 and p99 (an end is None where n is too small
    for it: e.g. a two-sided 95 % interval of p95 needs 72 values); no CI of CVaR95.
    ``n_boot`` and ``seed`` are accepted for old callers and unused: nothing is random."""
    del n_boot, seed
    x = np.asarray(x, dtype=float)
    n_all = int(x.size)
    x = x[np.isfinite(x)]
    n = int(x.size)
    out = {"n": n, "n_nonfinite": n_all - n, "level": level, "ci_method": dict(CI_METHODS)}
    keys = list(_QUANTILE_PCT) + ["cvar95"]
    if n == 0:
        for k in ["mean", "sd", "min", "max"] + keys:
            out[k] = float("nan")
        out["ci"] = {k: [None, None] for k in ["mean"] + keys}
        return out
    out.update(_stats_of(x))
    out["sd"] = _sd(x)
    ci = {"mean": _mean_ci(x, level), "cvar95": [None, None]}
    for k, q in _QUANTILE_PCT.items():
        ci[k] = quantile_interval(x, q / 100.0, level)
    out["ci"] = ci
    return out


def quantile_ci(x, q: float, level: float = DEFAULT_LEVEL, n_boot: int = DEFAULT_N_BOOT,
                seed: int = 0) -> Tuple[float, Tuple]:
    """Point estimate (percent 100 q) and the order-statistic CI of the q quantile of the
    finite values of x (an end None where n is too small)."""
    del n_boot, seed
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    lo, hi = quantile_interval(x, q, level)
    return percentile(x, 100.0 * q), (lo, hi)


def describe_censored(x, censored, level: float = DEFAULT_LEVEL,
                      n_boot: int = DEFAULT_N_BOOT, seed: int = 0) -> Dict:
    """``describe`` of right-censored data: a censored value is only known to be at least
    the value recorded (e.g. a trial that never settles: settling time >= the run length).

    As `uamc check` does (src/stats/stat_expr.h): every statistic is computed with each
    censored value at its recorded bound and at +infinity. Where both agree the value is
    exact (e.g. a percentile below every censored bound); otherwise the first is a lower
    bound and ``bounds[key]`` is ``"lower"``. A quantile CI takes its lower end from the
    first version and its upper end from the second (None, unbounded, when that is a
    censored value), so it stays a valid interval. sd, the mean's CI and CVaR's are None
    when anything is censored."""
    del n_boot, seed
    x = np.asarray(x, dtype=float)
    c = np.asarray(censored, dtype=bool) & np.isfinite(x)
    lo = describe(x, level)
    n_c = int(np.count_nonzero(c))
    lo["n_censored"] = n_c
    lo["bounds"] = {}
    if n_c == 0:
        return lo
    fin = np.isfinite(x)
    xl, xu = x[fin], np.where(c, np.inf, x)[fin]
    hi = _stats_of(xu)
    for k, v in hi.items():
        if not lo[k] == v:
            lo["bounds"][k] = "lower"
    for k, q in _QUANTILE_PCT.items():
        lo["ci"][k] = quantile_interval(xl, q / 100.0, level, upper_x=xu)
    lo["sd"] = None
    lo["ci"]["mean"] = [None, None]
    lo["censor_bound_min"] = float(np.min(x[c]))
    return lo


def quantile_ci_order(n: int, q: float, level: float = DEFAULT_LEVEL) -> Tuple[int, int]:
    """0-based ranks (l, u) of the two-sided order-statistic CI of the q quantile
    (:func:`quantile_ranks`), or (-1, -1) when n is too small for both ends."""
    lo, hi = quantile_ranks(n, q, level)
    if lo < 1 or hi > n:
        return -1, -1
    return lo - 1, hi - 1
