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
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
from scipy import stats as sps

DEFAULT_LEVEL = 0.95
DEFAULT_N_BOOT = 2000
#: Percentiles reported for every metric, with their names.
PERCENTILES = (("p5", 0.05), ("median", 0.50), ("p95", 0.95), ("p99", 0.99))
_BOOT_ELEMS = 4_000_000  # elements per bootstrap batch (memory bound, ~32 MB of float64)

# The statistics shared with `uamc check`, defined in C++ and computed the same way (the same
# bits): stats_shared.py, re-exported here.
from stats_shared import (CI_METHODS, cvar, cvar_tail_mass, describe, describe_censored,  # noqa: E402,F401
                          ecdf, mean, min_trials_for_quantile_ci, percentile, quantile_ci,
                          quantile_ci_order, quantile_interval, quantile_ranks)


def _nan_pair():
    return (float("nan"), float("nan"))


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
# Bootstrap helper

def bootstrap_ci(data: Sequence[np.ndarray], statistic, n_boot: int = DEFAULT_N_BOOT,
                 level: float = DEFAULT_LEVEL, seed: int = 0, paired: bool = False):
    """Percentile bootstrap CI of a vectorised ``statistic(*samples, axis=-1)``.

    Thin wrapper over ``scipy.stats.bootstrap`` that picks a memory-bounded batch size
    and returns ``(low, high)`` as numpy arrays (NaN when a sample has < 2 elements)."""
    data = tuple(np.asarray(d, dtype=float) for d in data)
    n = data[0].shape[0]
    if n < 2:
        shape = ()
        if n == 1:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                shape = np.shape(statistic(*[np.moveaxis(d, 0, -1) for d in data], axis=-1))
        nan = np.full(shape, np.nan)
        return nan, nan.copy()
    width = int(np.prod([max(1, int(np.prod(d.shape[1:]))) for d in data]))
    batch = int(max(1, min(n_boot, _BOOT_ELEMS // max(1, n * width))))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # degenerate (all-equal) samples: CI = the value
        res = sps.bootstrap(data, statistic, n_resamples=n_boot, batch=batch,
                            vectorized=True, paired=paired, axis=0, confidence_level=level,
                            method="percentile", random_state=np.random.default_rng(seed))
    return np.asarray(res.confidence_interval.low), np.asarray(res.confidence_interval.high)


# ----------------------------------------------------------------------------------------
# Descriptive statistics

# ----------------------------------------------------------------------------------------
# Sensitivity: Spearman and PRCC

def _finite_rows(X, y):
    ok = np.isfinite(y) & np.all(np.isfinite(X), axis=1)
    return X[ok], y[ok]


def spearman(X, y) -> Tuple[np.ndarray, np.ndarray]:
    """Spearman rank correlation of each column of X with y and its two-sided p-value
    (scipy.stats.spearmanr). Constant columns give NaN."""
    X = np.atleast_2d(np.asarray(X, dtype=float))
    if X.shape[0] != np.size(y):
        X = X.T
    X, y = _finite_rows(X, np.asarray(y, dtype=float))
    k = X.shape[1]
    rho, p = np.full(k, np.nan), np.full(k, np.nan)
    if y.size < 3 or np.ptp(y) == 0:
        return rho, p
    for j in range(k):
        if np.ptp(X[:, j]) == 0:
            continue
        r = sps.spearmanr(X[:, j], y)
        rho[j], p[j] = r.correlation, r.pvalue
    return rho, p


def prcc(X, y) -> Tuple[np.ndarray, np.ndarray]:
    """Partial rank correlation coefficient of each column of X with y, controlling for
    the other (non-constant) columns, and its two-sided t-test p-value.

    Method: rank-transform X and y; for parameter i regress its ranks and y's ranks on
    the other parameters' ranks (with intercept) by least squares; PRCC_i is the Pearson
    correlation of the two residual vectors. Under H0, t = r sqrt(df / (1 - r²)) with
    df = n - 2 - q (q = number of controlled parameters) is Student-t distributed."""
    X = np.atleast_2d(np.asarray(X, dtype=float))
    if X.shape[0] != np.size(y):
        X = X.T
    X, y = _finite_rows(X, np.asarray(y, dtype=float))
    n, k = X.shape
    r_out, p_out = np.full(k, np.nan), np.full(k, np.nan)
    if n < 4:
        return r_out, p_out
    live = [j for j in range(k) if np.ptp(X[:, j]) > 0]
    if n < 4 or np.ptp(y) == 0 or not live:
        return r_out, p_out
    R = sps.rankdata(X[:, live], axis=0)
    ry = sps.rankdata(y)
    q = len(live) - 1
    df = n - 2 - q
    if df < 1:
        return r_out, p_out
    ones = np.ones((n, 1))
    for a, j in enumerate(live):
        Z = np.hstack([ones, np.delete(R, a, axis=1)])
        coef, *_ = np.linalg.lstsq(Z, np.column_stack([R[:, a], ry]), rcond=None)
        res = np.column_stack([R[:, a], ry]) - Z @ coef
        sx, sy = np.linalg.norm(res[:, 0]), np.linalg.norm(res[:, 1])
        if sx == 0 or sy == 0:
            continue
        r = float(np.clip(res[:, 0] @ res[:, 1] / (sx * sy), -1.0, 1.0))
        r_out[j] = r
        if abs(r) >= 1.0:
            p_out[j] = 0.0
        else:
            t = r * np.sqrt(df / (1.0 - r * r))
            p_out[j] = 2.0 * sps.t.sf(abs(t), df)
    return r_out, p_out


# ----------------------------------------------------------------------------------------
# Sobol indices from a Saltelli design

SALTELLI_LAYOUTS = ("blocks", "interleaved")
SALTELLI_DOC = """Saltelli design with N base samples and k inputs, N (k + 2) trials. A and
B are two independent N x k sample matrices; AB_i is A with input i taken from B.
When the file declares the design (root attributes saltelli_n_base, saltelli_k,
saltelli_layout, as uamc run writes them), that is used, with the inputs named by the
/trials attribute design_dims. Otherwise the layout is detected from the parameter values
(k = the number of parameter columns); two row layouts are recognised:
  interleaved (uamc, SALib): trial s (k+2) = A_s, s (k+2) + 1 + i = AB_i,s, s (k+2) + k + 1 = B_s
  blocks                   : trial s = A_s, N + s = B_s, (2 + i) N + s = AB_i,s
"""


def saltelli_design(A: np.ndarray, B: np.ndarray, layout: str = "blocks") -> np.ndarray:
    """Trial-ordered parameter matrix (N (d+2) x d) of a Saltelli design (SALTELLI_DOC)."""
    A, B = np.asarray(A, float), np.asarray(B, float)
    N, d = A.shape
    blocks = [A, B]
    for i in range(d):
        ab = A.copy()
        ab[:, i] = B[:, i]
        blocks.append(ab)
    if layout == "blocks":
        return np.vstack(blocks)
    if layout == "interleaved":
        order = [0] + list(range(2, d + 2)) + [1]
        return np.stack([blocks[b] for b in order], axis=1).reshape(N * (d + 2), d)
    raise ValueError(f"unknown Saltelli layout {layout!r}; expected {SALTELLI_LAYOUTS}")


def _layout_rows(layout: str, N: int, d: int) -> np.ndarray:
    """(d + 2, N) trial indices: row 0 = A, row 1 = B, row 2 + i = AB_i."""
    j = np.arange(N)
    if layout == "blocks":
        return np.arange(d + 2)[:, None] * N + j[None, :]
    rows = np.empty((d + 2, N), dtype=np.int64)
    rows[0] = j * (d + 2)
    rows[1] = j * (d + 2) + d + 1
    for i in range(d):
        rows[2 + i] = j * (d + 2) + 1 + i
    return rows


def saltelli_rows(trial_index: np.ndarray, P: np.ndarray, n_total: int,
                  layout: Optional[str] = None):
    """Detect the Saltelli layout of a campaign and map it onto table rows.

    ``trial_index``: trial index of each available (done) row; ``P``: their parameter
    matrix (rows x d); ``n_total``: number of trials in the design. Returns
    ``(layout, rows)`` with ``rows`` a (d + 2, N) array of table-row positions (-1 where
    that trial is not available): row 0 = A, row 1 = B, row 2 + j = AB for column j of P
    (whatever the block order in the design), or ``(None, reason)`` when no layout fits."""
    P = np.asarray(P, float)
    d = P.shape[1]
    if d == 0:
        return None, "no dispersed parameters"
    if n_total % (d + 2) != 0:
        return None, (f"{n_total} trials is not a multiple of d + 2 = {d + 2} "
                      f"(d = {d} parameters)")
    N = n_total // (d + 2)
    pos = np.full(n_total, -1, dtype=np.int64)
    ti = np.asarray(trial_index, dtype=np.int64)
    okt = (ti >= 0) & (ti < n_total)
    pos[ti[okt]] = np.nonzero(okt)[0]
    candidates = [layout] if layout else list(SALTELLI_LAYOUTS)
    for lay in candidates:
        rows = pos[_layout_rows(lay, N, d)]
        full = np.all(rows >= 0, axis=0)
        if not full.any():
            continue
        r = rows[:, full]
        A, B = P[r[0]], P[r[1]]
        if d > 1 and np.allclose(A, B):
            continue  # A and B must differ, or every layout 'fits' a constant design
        # Block 2 + b replaces one column of A by B's; which one is found from the values,
        # so the parameters may be stored in any column order (e.g. alphabetical).
        perm = np.full(d, -1, dtype=np.int64)   # perm[column] = block
        good = True
        for b in range(d):
            AB = P[r[2 + b]]
            same_a = np.all(np.isclose(AB, A, rtol=1e-12, atol=1e-14), axis=0)
            same_b = np.all(np.isclose(AB, B, rtol=1e-12, atol=1e-14), axis=0)
            cand = np.nonzero(same_b & ~same_a)[0] if d > 1 else np.array([0])
            if cand.size != 1 or not np.all(same_a[np.arange(d) != cand[0]]) or \
                    perm[cand[0]] >= 0:
                good = False
                break
            perm[cand[0]] = b
        if good and np.all(perm >= 0):
            out = np.empty_like(rows)
            out[:2] = rows[:2]
            out[2:] = rows[2 + perm]
            return lay, out
    return None, "parameter values match neither the 'blocks' nor the 'interleaved' layout"


def saltelli_rows_declared(trial_index: np.ndarray, n_base: int, k: int,
                           layout: str = "interleaved") -> np.ndarray:
    """Table rows of a Saltelli design whose size and layout the file declares (uamc writes
    root attributes saltelli_n_base, saltelli_k and saltelli_layout; its layout is
    sample-major = 'interleaved'). Returns (k + 2, N) row positions, -1 where a trial is
    not available; row 2 + j is AB_j of design dimension j."""
    n_total = int(n_base) * (int(k) + 2)
    pos = np.full(n_total, -1, dtype=np.int64)
    ti = np.asarray(trial_index, dtype=np.int64)
    okt = (ti >= 0) & (ti < n_total)
    pos[ti[okt]] = np.nonzero(okt)[0]
    return pos[_layout_rows(layout, int(n_base), int(k))]


def _sobol_stat(fA, fB, fAB, axis=-1):
    """Saltelli 2010 first-order and Jansen total indices, vectorised along ``axis``.
    fA, fB: (..., N); fAB: (d, ..., N). Returns (2, d, ...)."""
    var = np.var(np.concatenate([fA, fB], axis=axis), axis=axis)
    with np.errstate(invalid="ignore", divide="ignore"):  # a resample may be constant
        s1 = np.mean(fB * (fAB - fA), axis=axis) / var
        st = 0.5 * np.mean((fA - fAB) ** 2, axis=axis) / var
    return np.stack([s1, st])


def sobol_indices(fA, fB, fAB, n_boot: int = 1000, level: float = DEFAULT_LEVEL,
                  seed: int = 0) -> Dict:
    """Sobol indices from model outputs on a Saltelli design.

    fA, fB: (N,), fAB: (N, d) (column i = outputs on AB_i). First order (Saltelli 2010):
    S_i = mean(f_B (f_ABi - f_A)) / V; total (Jansen 1999): ST_i = mean((f_A - f_ABi)²) / (2V);
    V = variance of [f_A, f_B]. Percentile bootstrap CIs resample the N base rows
    jointly (``paired=True``)."""
    fA, fB = np.asarray(fA, float), np.asarray(fB, float)
    fAB = np.asarray(fAB, float)
    if fAB.ndim == 1:
        fAB = fAB[:, None]
    N, d = fAB.shape
    est = _sobol_stat(fA, fB, fAB.T)
    out = {"N": int(N), "S1": est[0].tolist(), "ST": est[1].tolist(), "level": level}
    if N >= 2 and np.var(np.concatenate([fA, fB])) > 0:
        def stat(a, b, ab, axis=-1):
            # scipy moves the resampled axis last: a, b (..., N), ab (d, ..., N)
            return _sobol_stat(a, b, ab, axis=axis)
        lo, hi = bootstrap_ci((fA, fB, fAB), stat, n_boot=n_boot, level=level, seed=seed,
                              paired=True)
        out["S1_ci"] = np.stack([lo[0], hi[0]], axis=-1).tolist()
        out["ST_ci"] = np.stack([lo[1], hi[1]], axis=-1).tolist()
    else:
        out["S1_ci"] = [list(_nan_pair()) for _ in range(d)]
        out["ST_ci"] = [list(_nan_pair()) for _ in range(d)]
    return out


def ishigami(X, a: float = 7.0, b: float = 0.1):
    """Ishigami function on [-π, π]^3 (a standard Sobol test case)."""
    X = np.asarray(X, float)
    return np.sin(X[:, 0]) + a * np.sin(X[:, 1]) ** 2 + b * X[:, 2] ** 4 * np.sin(X[:, 0])


def ishigami_indices(a: float = 7.0, b: float = 0.1) -> Dict[str, List[float]]:
    """Analytic first-order and total Sobol indices of the Ishigami function."""
    v1 = 0.5 * (1 + b * np.pi ** 4 / 5) ** 2
    v2 = a ** 2 / 8
    v13 = b ** 2 * np.pi ** 8 * (1 / 18 - 1 / 50)
    V = v1 + v2 + v13
    return {"S1": [v1 / V, v2 / V, 0.0], "ST": [(v1 + v13) / V, v2 / V, v13 / V]}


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
