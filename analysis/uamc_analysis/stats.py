"""Statistics for uamc campaigns and tuning runs.

The statistics a campaign report shares with ``uamc check`` are defined once, in C++
(src/stats/statistics.h, intervals.h), and computed here in the same way and order, so
the two give the same bits (tests/analysis/test_stats_cpp.py runs both):
  * percentiles: numpy's "linear" definition, as ``percentile_of``;
  * CVaR: the exact empirical Rockafellar-Uryasev value (:func:`cvar`);
  * the mean, summed in the given order;
  * quantile confidence intervals: distribution-free, from order statistics, the ranks from
    the exact Binomial(n, q) CDF (:func:`quantile_ranks`); unbounded (None) where n is too
    small for a bound;
  * the failure probability's interval: Clopper-Pearson (exact binomial).

From scipy (1.10):
  * binomial confidence intervals: ``scipy.stats.binomtest(k, n).proportion_ci`` with
    ``method='exact'`` (Clopper-Pearson; the report's interval) and ``'wilson'`` (Wilson
    score, kept in summary.json; it covers less than 95 % at some p, e.g. 0.905 at n = 20,
    p = 0.005);
  * bootstrap confidence intervals: ``scipy.stats.bootstrap`` (percentile method,
    vectorised statistics, ``paired=True``), only for paired differences, Sobol indices
    and margins, where no exact interval exists; they are approximate;
  * Spearman rank correlation and its p-value: ``scipy.stats.spearmanr``;
  * ranks: ``scipy.stats.rankdata``; t and normal distributions: ``scipy.stats.t``;
  * paired t-test and its confidence interval: ``scipy.stats.ttest_rel``;
    Wilcoxon signed-rank test: ``scipy.stats.wilcoxon``; exact McNemar test as
    ``scipy.stats.binomtest`` on the discordant pairs.

By hand (scipy 1.10 has no function for them):
  * the empirical CDF (``scipy.stats.ecdf`` arrives in 1.11);
  * PRCC, partial rank correlation coefficients (rank-transform, regress the other
    parameters out of both ranks by least squares, correlate the residuals; t-test with
    n - 2 - (k - 1) degrees of freedom);
  * Sobol first-order and total indices from a Saltelli design (Saltelli 2010
    first-order estimator, Jansen total estimator; ``scipy.stats.sobol_indices`` arrives
    in 1.11) and the detection of the design's row layout (see :func:`saltelli_rows`).

Every bootstrap takes ``seed`` so that a report is reproducible bit for bit.
"""
from __future__ import annotations

import warnings
from typing import Dict, Tuple

import numpy as np
from scipy import stats as sps

# The defaults and the bootstrap helper, shared with stats_sensitivity.py: stats_bootstrap.py.
from .stats_bootstrap import DEFAULT_LEVEL, DEFAULT_N_BOOT, _nan_pair, bootstrap_ci  # noqa: F401
#: Percentiles reported for every metric, with their names.
PERCENTILES = (("p5", 0.05), ("median", 0.50), ("p95", 0.95), ("p99", 0.99))

# The statistics shared with `uamc check`, defined in C++ and computed the same way (the same
# bits): stats_shared.py, re-exported here.
from .stats_shared import (CI_METHODS, cvar, cvar_tail_mass, describe, describe_censored,  # noqa: F401
                          ecdf, mean, min_trials_for_quantile_ci, percentile, quantile_ci,
                          quantile_ci_order, quantile_interval, quantile_ranks)


def _f(x) -> float:
    return float(x)


# ----------------------------------------------------------------------------------------
# Failure probability

def proportion_ci(k: int, n: int, level: float = DEFAULT_LEVEL,
                  method: str = "clopper-pearson") -> Tuple[float, float]:
    """Confidence interval for a binomial proportion k/n (scipy.stats.binomtest).

    ``method``: ``'clopper-pearson'`` (exact, the default and the report's) or ``'wilson'``
    (score interval; below 95 % coverage at some p)."""
    if n <= 0:
        return _nan_pair()
    m = {"wilson": "wilson", "clopper-pearson": "exact", "exact": "exact",
         "wilsoncc": "wilsoncc"}[method]
    ci = sps.binomtest(int(k), int(n)).proportion_ci(confidence_level=level, method=m)
    return (_f(ci.low), _f(ci.high))


def failure_probability(n_failed: int, n: int, level: float = DEFAULT_LEVEL) -> Dict:
    """Estimate and Wilson / Clopper-Pearson intervals of a failure probability."""
    return {
        "n_failed": int(n_failed), "n": int(n), "level": level,
        "estimate": (n_failed / n) if n > 0 else float("nan"),
        "wilson": list(proportion_ci(n_failed, n, level, "wilson")),
        "clopper_pearson": list(proportion_ci(n_failed, n, level, "clopper-pearson")),
    }


# ----------------------------------------------------------------------------------------
# Descriptive statistics

# Sensitivity (Spearman, PRCC) and Sobol indices: stats_sensitivity.py, re-exported here.
from .stats_sensitivity import (_finite_rows, ishigami, ishigami_indices, prcc,  # noqa: E402,F401
                                saltelli_design, saltelli_rows, saltelli_rows_declared,
                                sobol_indices, spearman)


# ----------------------------------------------------------------------------------------
# Paired comparison of two campaigns on the same trials

def paired_comparison(a, b, level: float = DEFAULT_LEVEL, n_boot: int = DEFAULT_N_BOOT,
                      seed: int = 0, q: float = 0.95) -> Dict:
    """Compare paired samples (same trials): differences d = b - a.

    Returns n, means, the mean difference with a t-based CI (scipy.stats.ttest_rel) and a
    percentile bootstrap CI, the paired t-test and Wilcoxon signed-rank p-values, and the
    difference of the q quantiles (q95_b - q95_a) with a paired bootstrap CI."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    ok = np.isfinite(a) & np.isfinite(b)
    a, b = a[ok], b[ok]
    n = int(a.size)
    d = b - a
    out = {"n": n, "level": level, "q": q}
    nan2 = list(_nan_pair())
    if n == 0:
        out.update(mean_a=float("nan"), mean_b=float("nan"), mean_diff=float("nan"),
                   mean_diff_ci_t=nan2, mean_diff_ci_boot=nan2, p_ttest=float("nan"),
                   p_wilcoxon=float("nan"), q_a=float("nan"), q_b=float("nan"),
                   q_diff=float("nan"), q_diff_ci_boot=nan2, significant=False)
        return out
    out["mean_a"], out["mean_b"] = _f(a.mean()), _f(b.mean())
    out["mean_diff"] = _f(d.mean())
    out["sd_diff"] = _f(d.std(ddof=1)) if n > 1 else float("nan")
    if n > 1 and np.ptp(d) > 0:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            tt = sps.ttest_rel(b, a)
            ci = tt.confidence_interval(confidence_level=level)
        out["mean_diff_ci_t"] = [_f(ci.low), _f(ci.high)]
        out["p_ttest"] = _f(tt.pvalue)
        try:
            out["p_wilcoxon"] = _f(sps.wilcoxon(d).pvalue)
        except ValueError:
            out["p_wilcoxon"] = float("nan")
    else:
        c = out["mean_diff"]
        out["mean_diff_ci_t"] = [c, c] if n > 1 else nan2
        out["p_ttest"] = 1.0 if n > 1 and c == 0 else float("nan")
        out["p_wilcoxon"] = float("nan")
    out["q_a"], out["q_b"] = _f(np.quantile(a, q)), _f(np.quantile(b, q))
    out["q_diff"] = out["q_b"] - out["q_a"]

    def stat(x, y, axis=-1):  # one paired resampling for both statistics
        return np.stack([np.mean(x - y, axis=axis),
                         np.quantile(x, q, axis=axis) - np.quantile(y, q, axis=axis)])
    lo, hi = bootstrap_ci((b, a), stat, n_boot=n_boot, level=level, seed=seed, paired=True)
    out["mean_diff_ci_boot"] = [_f(lo[0]), _f(hi[0])]
    out["q_diff_ci_boot"] = [_f(lo[1]), _f(hi[1])]
    ct = out["mean_diff_ci_t"]
    out["significant"] = bool(np.isfinite(ct[0]) and (ct[0] > 0 or ct[1] < 0))
    return out


def mcnemar(fail_a, fail_b) -> Dict:
    """Exact McNemar test of paired binary outcomes (failed in a vs in b)."""
    fa, fb = np.asarray(fail_a, bool), np.asarray(fail_b, bool)
    n01 = int(np.count_nonzero(~fa & fb))   # failed only in b
    n10 = int(np.count_nonzero(fa & ~fb))   # failed only in a
    p = _f(sps.binomtest(n01, n01 + n10, 0.5).pvalue) if n01 + n10 > 0 else 1.0
    return {"n": int(fa.size), "failed_a": int(fa.sum()), "failed_b": int(fb.sum()),
            "only_a": n10, "only_b": n01, "p_exact": p}


def running_best(values, feasible=None) -> np.ndarray:
    """Best-so-far (minimum) of ``values`` over evaluations, only counting feasible ones
    (NaN until the first feasible evaluation)."""
    v = np.asarray(values, float).copy()
    if feasible is not None:
        v[~np.asarray(feasible, bool)] = np.nan
    v[~np.isfinite(v)] = np.inf
    best = np.minimum.accumulate(v) if v.size else v
    best[~np.isfinite(best)] = np.nan
    return best


# ----------------------------------------------------------------------------------------
# Zero failures, censoring, convergence, PRCC intervals, multiple testing

def failure_upper_bound(n_failed: int, n: int, level: float = DEFAULT_LEVEL) -> float:
    """One-sided exact (Clopper-Pearson) upper confidence bound of a failure probability:
    the p with P(K <= k | n, p) = 1 - level. For k = 0 it is 1 - (1 - level)^(1/n)
    (about 3/n at 95 %, the "rule of three")."""
    if n <= 0:
        return float("nan")
    if n_failed >= n:
        return 1.0
    return _f(sps.beta.ppf(level, n_failed + 1, n - n_failed))


def failure_statement(n_failed: int, n: int, level: float = DEFAULT_LEVEL) -> str:
    """How a report states a failure probability: "p_fail < x at 95 %" when no trial
    failed (never "0"), otherwise the estimate k/n with its Clopper-Pearson interval (the
    exact one, as `uamc run` and `check` use; coverage >= 95 % at every p)."""
    lvl = f"{100 * level:g} %"
    if n <= 0:
        return "no trials"
    if n_failed == 0:
        return f"p_fail < {failure_upper_bound(0, n, level):.3g} at {lvl} (0 failures in {n} trials)"
    lo, hi = proportion_ci(n_failed, n, level, "clopper-pearson")
    return (f"p_fail = {n_failed / n:.3g} ({n_failed} of {n} trials), {lvl} Clopper-Pearson "
            f"CI [{lo:.3g}, {hi:.3g}]")


def running_estimates(x, level: float = DEFAULT_LEVEL, q: float = 0.95,
                      n_points: int = 60) -> Dict:
    """Mean and q quantile of the first n values of x (in their given order, e.g. the
    campaign's trial order) at up to ``n_points`` values of n, with a Student t CI of the
    mean and the order-statistic CI of the quantile (NaN where n is too small)."""
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    N = x.size
    ns = np.unique(np.geomspace(2, N, min(n_points, max(N - 1, 1))).astype(int)) if N >= 2 \
        else np.array([], int)
    out = {k: np.full(ns.size, np.nan) for k in ("mean", "mean_lo", "mean_hi", "q", "q_lo",
                                                   "q_hi")}
    for i, n in enumerate(ns):
        s = x[:n]
        m, sd = s.mean(), s.std(ddof=1)
        h = sps.t.ppf(0.5 + level / 2, n - 1) * sd / np.sqrt(n)
        out["mean"][i], out["mean_lo"][i], out["mean_hi"][i] = m, m - h, m + h
        out["q"][i] = np.quantile(s, q)
        lo, hi = quantile_ci_order(n, q, level)
        if lo >= 0:
            srt = np.sort(s)
            out["q_lo"][i], out["q_hi"][i] = srt[lo], srt[hi]
    out["n"] = ns
    out["level"], out["quantile"] = level, q
    return out


def running_failure_rate(failed, level: float = DEFAULT_LEVEL, n_points: int = 60) -> Dict:
    """Failure rate of the first n trials with its Clopper-Pearson interval, at up to
    ``n_points`` values of n."""
    f = np.asarray(failed, dtype=bool)
    N = f.size
    ns = np.unique(np.geomspace(1, N, min(n_points, N)).astype(int)) if N else np.array([], int)
    k = np.cumsum(f)
    est, lo, hi = (np.full(ns.size, np.nan) for _ in range(3))
    for i, n in enumerate(ns):
        kk = int(k[n - 1])
        est[i] = kk / n
        lo[i], hi[i] = proportion_ci(kk, n, level, "clopper-pearson")
    return {"n": ns, "estimate": est, "lo": lo, "hi": hi, "level": level}


def correlation_ci(r, n: int, n_controlled: int = 0, level: float = DEFAULT_LEVEL):
    """Fisher-z CI of a (partial) correlation r from n samples controlling for
    ``n_controlled`` variables: tanh(atanh(r) ± z_{(1+level)/2} / sqrt(n - 3 - q))."""
    r = np.asarray(r, dtype=float)
    dof = n - 3 - n_controlled
    if dof < 1:
        nan = np.full(r.shape, np.nan)
        return nan, nan.copy()
    z = np.arctanh(np.clip(r, -1 + 1e-15, 1 - 1e-15))
    h = sps.norm.ppf(0.5 + level / 2) / np.sqrt(dof)
    return np.tanh(z - h), np.tanh(z + h)


def holm_adjust(p) -> np.ndarray:
    """Holm-Bonferroni adjusted p-values (family-wise error control over all finite p;
    NaN stays NaN): p_(i) -> max_{j <= i} min(1, (m - j + 1) p_(j))."""
    p = np.asarray(p, dtype=float)
    out = np.full(p.shape, np.nan)
    ok = np.isfinite(p)
    v = p[ok]
    m = v.size
    if m == 0:
        return out
    order = np.argsort(v, kind="stable")
    adj = np.minimum(1.0, (m - np.arange(m)) * v[order])
    adj = np.maximum.accumulate(adj)
    res = np.empty(m)
    res[order] = adj
    out[ok] = res
    return out
