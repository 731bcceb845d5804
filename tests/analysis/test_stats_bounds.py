"""The report's newer statistics against cases with known answers: the zero-failure bound,
censored percentiles, order-statistic quantile intervals, running estimates, Fisher-z
intervals of (partial) correlations, and Holm's multiple-testing correction."""
import numpy as np
import pytest
from scipy import stats as sps

from uamc_analysis import stats as S


@pytest.mark.parametrize("n", [1, 16, 100, 3000])
def test_zero_failure_bound_is_the_p_at_which_no_failure_has_probability_5_percent(n):
    x = S.failure_upper_bound(0, n, 0.95)
    assert x == pytest.approx(1 - 0.05 ** (1 / n), rel=1e-12)
    assert (1 - x) ** n == pytest.approx(0.05, rel=1e-9)      # P(0 failures | p = x)
    if n >= 100:
        assert x == pytest.approx(3.0 / n, rel=0.1)            # the rule of three


@pytest.mark.parametrize("k,n", [(1, 20), (7, 50), (49, 50)])
def test_failure_upper_bound_leaves_exactly_5_percent_for_k_or_fewer_failures(k, n):
    x = S.failure_upper_bound(k, n, 0.95)
    assert sps.binom.cdf(k, n, x) == pytest.approx(0.05, rel=1e-8)
    assert S.failure_upper_bound(n, n) == 1.0


def test_failure_statement_never_says_zero():
    s = S.failure_statement(0, 16)
    assert s.startswith("p_fail < 0.171 at 95 %") and "= 0" not in s
    assert S.failure_statement(10, 16).startswith("p_fail = 0.625 (10 of 16 trials)")


def test_censored_percentiles_below_the_censoring_time_are_exact_and_above_are_bounds():
    rng = np.random.default_rng(3)
    true = rng.exponential(3.0, 2000)
    c = 6.0                                    # never settled within a 6-s run
    x, cens = np.minimum(true, c), true >= c
    d = S.describe_censored(x, cens, n_boot=200, seed=1)
    assert d["n_censored"] == cens.sum() > 0
    # P(X > 6) = e^-2 = 13.5 %: median and p5 are below every censored value, p95 is not
    assert d["median"] == pytest.approx(np.quantile(true, 0.5))
    assert d["p5"] == pytest.approx(np.quantile(true, 0.05))
    assert "median" not in d["bounds"] and "p5" not in d["bounds"]
    for k in ("p95", "p99", "mean", "cvar95", "max"):
        assert d["bounds"][k] == "lower"
    assert d["p95"] <= np.quantile(true, 0.95) and d["mean"] < true.mean()
    assert d["ci"]["p95"][1] is None and d["sd"] is None     # unknown above c
    lo, hi = d["ci"]["median"]
    assert lo < np.log(2) * 3.0 < hi                         # the true median, 2.08


def test_describe_censored_without_censoring_is_describe():
    x = np.random.default_rng(0).normal(size=300)
    a = S.describe_censored(x, np.zeros(300, bool), n_boot=100, seed=4)
    b = S.describe(x, n_boot=100, seed=4)
    assert a["n_censored"] == 0 and a["bounds"] == {}
    assert a["p95"] == b["p95"] and a["ci"] == b["ci"] and a["sd"] == b["sd"]


@pytest.mark.parametrize("n,q", [(100, 0.5), (200, 0.95), (72, 0.95), (1000, 0.99)])
def test_order_statistic_quantile_interval_covers_at_least_the_level(n, q):
    lo, hi = S.quantile_ci_order(n, q, 0.95)
    assert 0 <= lo < hi <= n - 1
    # X_(lo) <= xi_q <= X_(hi) (0-based) iff lo + 1 <= K <= hi, K ~ Binomial(n, q)
    cover = sps.binom.cdf(hi, n, q) - sps.binom.cdf(lo, n, q)
    assert cover >= 0.95
    # and by Monte Carlo on uniform samples (xi_q = q)
    rng = np.random.default_rng(n)
    srt = np.sort(rng.uniform(size=(4000, n)), axis=1)
    mc = np.mean((srt[:, lo] <= q) & (q <= srt[:, hi]))
    assert mc == pytest.approx(cover, abs=0.015)


def test_order_statistic_interval_of_p95_needs_72_trials_at_95_percent():
    assert S.quantile_ci_order(71, 0.95) == (-1, -1)
    assert S.quantile_ci_order(72, 0.95)[0] >= 0
    assert 0.95 ** 72 < 0.025 < 0.95 ** 71                    # the reason


def test_running_estimates_end_at_the_full_sample_statistics():
    rng = np.random.default_rng(7)
    x = rng.gamma(2.0, size=500)
    r = S.running_estimates(x)
    assert r["n"][-1] == 500 and np.all(np.diff(r["n"]) > 0)
    assert r["mean"][-1] == pytest.approx(x.mean())
    assert r["q"][-1] == pytest.approx(np.quantile(x, 0.95))
    ci = sps.t.interval(0.95, 499, loc=x.mean(), scale=sps.sem(x))
    assert [r["mean_lo"][-1], r["mean_hi"][-1]] == pytest.approx(list(ci))
    f = rng.uniform(size=300) < 0.1
    fr = S.running_failure_rate(f)
    assert fr["estimate"][-1] == pytest.approx(f.mean())
    w = S.proportion_ci(int(f.sum()), 300)
    assert [fr["lo"][-1], fr["hi"][-1]] == pytest.approx(list(w))


def test_fisher_interval_of_a_correlation_equals_scipys_pearson_interval():
    rng = np.random.default_rng(11)
    x = rng.normal(size=80)
    y = 0.6 * x + rng.normal(size=80)
    res = sps.pearsonr(x, y)
    ci = res.confidence_interval(0.95)
    lo, hi = S.correlation_ci(res.statistic, 80, 0, 0.95)
    assert [float(lo), float(hi)] == pytest.approx([ci.low, ci.high], rel=1e-10)


def test_prcc_interval_covers_the_true_partial_rank_correlation_95_percent_of_the_time():
    # y = x1 + x2 + noise, independent normals. The true PRCC of x1 (controlling for x2) is
    # taken from one sample of 200,000; intervals from 400 samples of 60 must cover it at
    # about the stated 95 % (binomial sd of the rate: 1.1 %).
    rng = np.random.default_rng(5)

    def draw(n):
        X = rng.normal(size=(n, 2))
        return X, X[:, 0] + X[:, 1] + rng.normal(size=n)
    true = S.prcc(*draw(200_000))[0][0]
    hits = 0
    for _ in range(400):
        r, _ = S.prcc(*draw(60))
        lo, hi = S.correlation_ci(r, 60, 1)
        hits += lo[0] <= true <= hi[0]
    assert 0.91 <= hits / 400 <= 0.985


def test_holm_adjustment_on_a_textbook_example():
    p = np.array([0.01, 0.04, 0.03, 0.005, np.nan])
    adj = S.holm_adjust(p)
    # sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1, then the running maximum
    assert adj[:4] == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert np.isnan(adj[4])
    # step-down rule: reject H_(i) while p_(i) <= alpha / (m - i + 1)
    assert set(np.nonzero(adj[:4] < 0.05)[0]) == {0, 3}
    assert np.all(S.holm_adjust(np.full(5, 0.3)) == 1.0)
