"""Statistics of analysis/stats.py against known answers."""
import numpy as np
import pytest
from scipy import stats as sps
from scipy.stats import qmc

from uamc_analysis import stats as S


# ----------------------------------------------------------------------------------------
# Failure probability

def wilson_closed_form(k, n, level=0.95):
    z = sps.norm.ppf(0.5 + level / 2)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return centre - half, centre + half


def clopper_pearson_closed_form(k, n, level=0.95):
    a = 1 - level
    lo = 0.0 if k == 0 else sps.beta.ppf(a / 2, k, n - k + 1)
    hi = 1.0 if k == n else sps.beta.ppf(1 - a / 2, k + 1, n - k)
    return lo, hi


@pytest.mark.parametrize("k,n", [(0, 10), (3, 100), (17, 200), (50, 100), (10, 10)])
def test_failure_ci_matches_wilson_and_clopper_pearson_closed_forms(k, n):
    fp = S.failure_probability(k, n)
    assert fp["estimate"] == pytest.approx(k / n)
    assert fp["wilson"] == pytest.approx(list(wilson_closed_form(k, n)), abs=1e-12)
    assert fp["clopper_pearson"] == pytest.approx(list(clopper_pearson_closed_form(k, n)),
                                                  abs=1e-9)


def test_clopper_pearson_zero_failures_is_the_textbook_rule_of_three():
    # k = 0: the exact one-sided upper bound is 1 - (alpha/2)^(1/n); ~ 3.69/n for 95 %
    lo, hi = S.proportion_ci(0, 100, 0.95, "clopper-pearson")
    assert lo == 0.0
    assert hi == pytest.approx(1 - 0.025 ** (1 / 100), rel=1e-9)
    assert hi == pytest.approx(0.03621669, abs=1e-7)


def test_failure_ci_covers_the_true_probability_in_about_95_percent_of_samples():
    rng = np.random.default_rng(42)
    p, n, reps = 0.05, 200, 400
    ks = rng.binomial(n, p, reps)
    cov = {"wilson": 0, "clopper_pearson": 0}
    for k in ks:
        fp = S.failure_probability(int(k), n)
        for m in cov:
            lo, hi = fp[m]
            cov[m] += lo <= p <= hi
    # binomial tolerance: 3 sd of a coverage estimate from 400 repetitions
    tol = 3 * np.sqrt(0.95 * 0.05 / reps)
    assert cov["wilson"] / reps >= 0.95 - tol, cov
    assert cov["clopper_pearson"] / reps >= 0.95 - tol, cov
    assert cov["clopper_pearson"] >= cov["wilson"] - 5  # exact is the conservative one
    assert cov["wilson"] / reps <= 0.995


def test_failure_ci_of_an_empty_sample_is_nan():
    fp = S.failure_probability(0, 0)
    assert np.isnan(fp["estimate"]) and all(np.isnan(fp["wilson"]))


# ----------------------------------------------------------------------------------------
# Quantiles, bootstrap, ECDF, CVaR

def test_normal_p95_is_within_its_order_statistic_ci_which_covers_the_true_quantile():
    sigma = 2.0
    x = np.random.default_rng(7).normal(0.0, sigma, 5000)
    d = S.describe(x)
    true95 = sps.norm.ppf(0.95) * sigma  # 1.645 sigma
    lo, hi = d["ci"]["p95"]
    assert lo <= d["p95"] <= hi
    assert lo <= true95 <= hi
    assert hi - lo < 0.3  # ~ 4 standard errors of the p95 at n = 5000
    # the interval's ends are sample values at the binomial ranks
    l, u = S.quantile_ranks(5000, 0.95)
    srt = np.sort(x)
    assert (lo, hi) == (srt[l - 1], srt[u - 1])
    assert d["p95"] == pytest.approx(np.quantile(x, 0.95))
    assert d["median"] == pytest.approx(np.median(x))
    assert d["sd"] == pytest.approx(np.std(x, ddof=1))
    assert d["mean"] == pytest.approx(x.mean())
    assert d["ci"]["mean"][0] < 0 < d["ci"]["mean"][1]
    assert d["ci"]["cvar95"] == [None, None]   # no distribution-free interval of a tail mean


def test_quantile_ci_coverage_is_at_least_nominal_for_skewed_and_small_samples():
    # Distribution-free: the lognormal at n = 50 is covered as the normal at n = 400. 2000
    # repetitions: s.e. of a coverage near 0.95 is 0.005; the exact coverage of these ranks
    # is >= 0.95 (binomial sum), so >= 0.94 leaves two standard errors.
    rng = np.random.default_rng(11)
    for n, draw, true95 in ((400, lambda: rng.normal(size=400), sps.norm.ppf(0.95)),
                            (100, lambda: rng.lognormal(size=100), np.exp(sps.norm.ppf(0.95)))):
        hits, reps = 0, 2000
        for _ in range(reps):
            _, (lo, hi) = S.quantile_ci(draw(), 0.95)
            hits += (lo is None or lo <= true95) and (hi is None or true95 <= hi)
        assert hits / reps >= 0.94, (n, hits / reps)


def test_too_few_trials_give_an_unbounded_end_not_a_fake_interval():
    x = np.random.default_rng(2).normal(size=24)
    d = S.describe(x)
    assert d["ci"]["p95"][1] is None and d["ci"]["p99"][1] is None   # n < 72: no upper end
    assert d["ci"]["p95"][0] is not None
    assert S.min_trials_for_quantile_ci(0.95) == 72
    assert S.quantile_ranks(71, 0.95)[1] == 72 and S.quantile_ranks(72, 0.95)[1] == 72


def test_describe_is_deterministic():
    x = np.random.default_rng(1).exponential(size=300)
    assert S.describe(x) == S.describe(x)


def test_describe_skips_non_finite_values():
    x = np.array([1.0, 2.0, np.nan, 3.0, np.inf, 4.0])
    d = S.describe(x, n_boot=100)
    assert d["n"] == 4 and d["n_nonfinite"] == 2
    assert d["mean"] == pytest.approx(2.5) and d["max"] == 4.0


def test_ecdf_steps_through_sorted_values():
    x, F = S.ecdf([3.0, 1.0, 2.0, np.nan])
    assert x.tolist() == [1.0, 2.0, 3.0]
    assert F.tolist() == pytest.approx([1 / 3, 2 / 3, 1.0])


def test_cvar_of_exponential_and_normal_match_closed_forms():
    rng = np.random.default_rng(3)
    lam, alpha = 2.0, 0.95
    x = rng.exponential(1 / lam, 400_000)
    # exponential: CVaR_a = (1 - ln(1 - a)) / lambda
    assert S.cvar(x, alpha) == pytest.approx((1 - np.log(1 - alpha)) / lam, rel=0.01)
    y = rng.normal(1.0, 0.5, 400_000)
    # normal: mu + sigma phi(z_a) / (1 - a)
    expect = 1.0 + 0.5 * sps.norm.pdf(sps.norm.ppf(alpha)) / (1 - alpha)
    assert S.cvar(y, alpha) == pytest.approx(expect, rel=0.01)


def test_cvar_of_a_discrete_sample_is_the_mean_of_the_worst_tail():
    x = np.arange(1.0, 101.0)  # 1..100
    # (1 - 0.9) 100 = 10 trials: the mean of 91..100, exactly (no interpolated VaR)
    assert S.cvar(x, 0.9) == pytest.approx(95.5)
    # a fractional atom: n = 10, alpha = 0.75, tail mass 2.5 = X(10) + X(9) + 0.5 X(8)
    assert S.cvar(np.arange(1.0, 11.0), 0.75) == pytest.approx((10 + 9 + 0.5 * 8) / 2.5)
    # few trials: never above the maximum (an interpolated VaR gave 1.12815 > 1.11601)
    six = [0.8702, 1.0114, 0.9531, 1.11601, 0.9978, 1.0802]
    assert S.cvar(six, 0.95) == max(six)


def test_cvar_is_the_rockafellar_uryasev_minimum():
    rng = np.random.default_rng(5)
    for n in (3, 7, 20, 57):
        for alpha in (0.5, 0.9, 0.95):
            x = rng.lognormal(size=n)
            ru = [c + np.maximum(x - c, 0).sum() / ((1 - alpha) * n) for c in x]
            c = S.cvar(x, alpha)
            assert c == pytest.approx(min(ru), rel=1e-12)
            assert x.min() <= c <= x.max()


# ----------------------------------------------------------------------------------------
# Spearman and PRCC

def test_metric_depending_on_one_parameter_shows_in_spearman_and_prcc_not_the_other():
    rng = np.random.default_rng(5)
    n = 1000
    X = rng.uniform(size=(n, 2))
    y = np.exp(2 * X[:, 0]) + 0.3 * rng.normal(size=n)  # monotone in x0, independent of x1
    rho, p = S.spearman(X, y)
    r, pr = S.prcc(X, y)
    assert rho[0] > 0.8 and p[0] < 1e-100
    assert r[0] > 0.8 and pr[0] < 1e-100
    assert abs(rho[1]) < 0.1 and p[1] > 0.01
    assert abs(r[1]) < 0.1 and pr[1] > 0.01
    # scipy is the reference for Spearman
    ref = sps.spearmanr(X[:, 0], y)
    assert rho[0] == pytest.approx(ref.correlation) and p[0] == pytest.approx(ref.pvalue)


def test_prcc_removes_a_confounded_correlation_that_spearman_reports():
    rng = np.random.default_rng(9)
    n = 2000
    x1 = rng.uniform(size=n)
    x2 = x1 + 0.2 * rng.uniform(size=n)      # designed: x2 follows x1 ...
    y = x1 + 0.05 * rng.normal(size=n)       # ... but y depends on x1 only
    X = np.column_stack([x1, x2])
    rho, p = S.spearman(X, y)
    r, pr = S.prcc(X, y)
    assert rho[1] > 0.8 and p[1] < 1e-100   # Spearman alone blames x2 as well
    assert abs(r[1]) < 0.1 and pr[1] > 0.01  # PRCC, controlling for x1, does not
    assert r[0] > 0.6 and pr[0] < 1e-100


def test_prcc_equals_the_partial_correlation_from_the_inverse_rank_correlation_matrix():
    rng = np.random.default_rng(2)
    n, k = 500, 4
    X = rng.uniform(size=(n, k))
    X[:, 1] += 0.5 * X[:, 0]
    y = X[:, 0] + 2 * X[:, 1] ** 2 - X[:, 3] + 0.2 * rng.normal(size=n)
    r, p = S.prcc(X, y)
    R = sps.rankdata(np.column_stack([X, y]), axis=0)
    Pm = np.linalg.inv(np.corrcoef(R, rowvar=False))
    expect = -Pm[:k, k] / np.sqrt(np.diag(Pm)[:k] * Pm[k, k])
    assert r == pytest.approx(expect, abs=1e-10)
    df = n - 2 - (k - 1)
    t = expect * np.sqrt(df / (1 - expect ** 2))
    assert p == pytest.approx(2 * sps.t.sf(np.abs(t), df), rel=1e-8)


def test_constant_parameter_gives_nan_not_an_error():
    rng = np.random.default_rng(0)
    X = np.column_stack([rng.uniform(size=50), np.ones(50)])
    y = X[:, 0] + 0.1 * rng.normal(size=50)
    rho, _ = S.spearman(X, y)
    r, _ = S.prcc(X, y)
    assert np.isfinite(rho[0]) and np.isnan(rho[1])
    assert np.isfinite(r[0]) and np.isnan(r[1])


# ----------------------------------------------------------------------------------------
# Sobol indices

def ishigami_design(N, layout, seed=1):
    d = 3
    U = qmc.Sobol(2 * d, scramble=True, seed=seed).random(N)
    U = -np.pi + 2 * np.pi * U
    return S.saltelli_design(U[:, :d], U[:, d:], layout)


@pytest.mark.parametrize("layout", ["blocks", "interleaved"])
def test_sobol_indices_of_ishigami_match_the_analytic_values(layout):
    N, d = 4096, 3
    P = ishigami_design(N, layout)
    y = S.ishigami(P)
    lay, rows = S.saltelli_rows(np.arange(P.shape[0]), P, P.shape[0])
    assert lay == layout
    fAB = np.column_stack([y[rows[2 + i]] for i in range(d)])
    res = S.sobol_indices(y[rows[0]], y[rows[1]], fAB, n_boot=300, seed=4)
    exact = S.ishigami_indices()
    assert exact["S1"] == pytest.approx([0.3139, 0.4424, 0.0], abs=1e-4)
    assert exact["ST"] == pytest.approx([0.5576, 0.4424, 0.2437], abs=1e-4)
    assert res["S1"] == pytest.approx(exact["S1"], abs=0.04)
    assert res["ST"] == pytest.approx(exact["ST"], abs=0.04)
    for key in ("S1", "ST"):
        for j in range(d):
            lo, hi = res[f"{key}_ci"][j]
            assert lo - 0.02 <= exact[key][j] <= hi + 0.02, (key, j, lo, hi)


def test_saltelli_layout_is_found_whatever_the_column_order_and_with_missing_trials():
    N, d = 64, 3
    P = ishigami_design(N, "blocks")
    perm = [2, 0, 1]                      # the file stores the columns in another order
    Pp = P[:, perm]
    keep = np.ones(P.shape[0], bool)
    keep[[5, N + 7, 3 * N + 1]] = False   # three trials not run
    idx = np.nonzero(keep)[0]
    lay, rows = S.saltelli_rows(idx, Pp[keep], P.shape[0])
    assert lay == "blocks"
    assert (rows == -1).sum() == 3
    # row 2 + j is the AB block of stored column j: it differs from A in column j only
    full = np.all(rows >= 0, axis=0)
    A = Pp[keep][rows[0, full]]
    for j in range(d):
        AB = Pp[keep][rows[2 + j, full]]
        diff = np.any(AB != A, axis=0)
        assert diff.tolist() == [c == j for c in range(d)]


def test_declared_saltelli_rows_follow_uamcs_sample_major_layout():
    N, k = 5, 3
    idx = np.arange(N * (k + 2))
    rows = S.saltelli_rows_declared(idx, N, k, "interleaved")
    s = np.arange(N)
    assert rows[0].tolist() == (s * (k + 2)).tolist()              # A_s
    assert rows[1].tolist() == (s * (k + 2) + k + 1).tolist()      # B_s
    for j in range(k):
        assert rows[2 + j].tolist() == (s * (k + 2) + 1 + j).tolist()  # AB_j,s
    part = S.saltelli_rows_declared(idx[idx != 7], N, k, "interleaved")
    assert (part == -1).sum() == 1 and part[2 + 1, 1] == -1        # trial 7 = AB_1 of s = 1
    # the same indices as the layout of saltelli_design()
    A = np.arange(N * k, dtype=float).reshape(N, k)
    P = S.saltelli_design(A, A + 100, "interleaved")
    assert np.array_equal(P[rows[1]], A + 100) and np.array_equal(P[rows[0]], A)


def test_saltelli_layout_not_recognised_for_a_plain_monte_carlo_table():
    P = np.random.default_rng(0).uniform(size=(50, 3))
    lay, reason = S.saltelli_rows(np.arange(50), P, 50)
    assert lay is None and "layout" in reason


# ----------------------------------------------------------------------------------------
# Paired comparison

def test_paired_comparison_detects_a_known_shift():
    rng = np.random.default_rng(21)
    a = rng.lognormal(-2.0, 0.4, 800)
    b = a * 0.9 + 0.002 * rng.normal(size=800)   # 10 % better, paired
    c = S.paired_comparison(a, b, n_boot=1000, seed=1)
    true = np.mean(b - a)
    assert c["mean_diff"] == pytest.approx(true)
    for key in ("mean_diff_ci_t", "mean_diff_ci_boot"):
        lo, hi = c[key]
        assert lo <= true <= hi and hi < 0
    assert c["significant"] and c["p_ttest"] < 1e-10 and c["p_wilcoxon"] < 1e-10
    assert c["q_diff"] == pytest.approx(np.quantile(b, .95) - np.quantile(a, .95))
    assert c["q_diff_ci_boot"][1] < 0


def test_paired_comparison_does_not_detect_a_null_shift():
    rng = np.random.default_rng(22)
    a = rng.normal(1.0, 0.2, 600)
    b = a + 0.05 * rng.normal(size=600)   # same on average
    c = S.paired_comparison(a, b, n_boot=1000, seed=1)
    assert not c["significant"]
    assert c["mean_diff_ci_t"][0] < 0 < c["mean_diff_ci_t"][1]
    assert c["mean_diff_ci_boot"][0] < 0 < c["mean_diff_ci_boot"][1]
    assert c["q_diff_ci_boot"][0] < 0 < c["q_diff_ci_boot"][1]
    assert c["p_ttest"] > 0.05


def test_paired_comparison_t_interval_equals_scipy_ttest_rel():
    rng = np.random.default_rng(23)
    a, b = rng.normal(size=50), rng.normal(size=50)
    c = S.paired_comparison(a, b, n_boot=200)
    ci = sps.ttest_rel(b, a).confidence_interval(0.95)
    assert c["mean_diff_ci_t"] == pytest.approx([ci.low, ci.high])


def test_mcnemar_counts_discordant_pairs():
    fa = np.array([1, 1, 0, 0, 1, 0, 0, 0], bool)
    fb = np.array([0, 1, 0, 1, 0, 0, 0, 0], bool)
    m = S.mcnemar(fa, fb)
    assert (m["only_a"], m["only_b"], m["failed_a"], m["failed_b"]) == (2, 1, 3, 2)
    assert m["p_exact"] == pytest.approx(sps.binomtest(1, 3).pvalue)


def test_running_best_ignores_infeasible_evaluations():
    best = S.running_best([5.0, 3.0, 4.0, 1.0, 2.0], [False, True, True, False, True])
    assert np.isnan(best[0])
    assert best[1:].tolist() == [3.0, 3.0, 3.0, 2.0]
