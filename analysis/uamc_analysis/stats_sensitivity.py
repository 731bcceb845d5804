"""Sensitivity statistics of a campaign: Spearman and PRCC of the metrics on the dispersed
parameters, and Sobol indices from a Saltelli design (re-exported by stats.py)."""
from __future__ import annotations

from typing import Dict, List, Optional, Tuple

import numpy as np
from scipy import stats as sps

from .stats_bootstrap import DEFAULT_LEVEL, _nan_pair, bootstrap_ci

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


