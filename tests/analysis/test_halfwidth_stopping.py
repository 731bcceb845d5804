"""What a half-width stopping rule guarantees (docs/CHECKS.md, "Sequential stopping"): `uamc run
--until 'halfwidth95(p95(M)) < h'` stops at the first checkpoint where the fixed-n
order-statistic interval (the same ranks as C++: test_stats_cpp.py) is narrower than 2h, and
the interval printed there is that fixed-n interval. Its coverage is close to, but not
guaranteed at, 95 % (Chow and Robbins 1965: it tends to 95 % as h -> 0). This simulates the
rule with checkpoints every 100 trials up to 5000."""
import numpy as np
from scipy import stats as sps

import stats as S


def coverage_at_stop(draw, true, h, reps, rng):
    looks = range(100, 5001, 100)
    ranks = {n: S.quantile_ranks(n, 0.95, 0.95) for n in looks}
    hits, stops = 0, []
    for _ in range(reps):
        x = draw(rng, 5000)
        for n in looks:
            lo_r, hi_r = ranks[n]
            if hi_r > n:
                continue
            s = np.sort(x[:n])
            lo, hi = s[lo_r - 1], s[hi_r - 1]
            if (hi - lo) / 2 < h or n == 5000:
                hits += lo <= true <= hi
                stops.append(n)
                break
    return hits / reps, float(np.mean(stops))


def test_halfwidth_stopping_covers_close_to_nominal_but_not_more():
    rng = np.random.default_rng(1)
    reps = 1000   # s.e. of a coverage near 0.94: 0.0075
    for name, draw, true, h in (
            ("normal", lambda g, n: g.normal(size=n), sps.norm.ppf(0.95), 0.15),
            ("lognormal", lambda g, n: g.lognormal(size=n), np.exp(sps.norm.ppf(0.95)), 0.5)):
        cov, mean_stop = coverage_at_stop(draw, true, h, reps, rng)
        print(f"halfwidth95(p95) < {h} on {name}: coverage {cov:.3f}, mean stop {mean_stop:.0f}")
        # Approximate, as documented: within 3 s.e. below 95 % - 1 % (measured 0.936-0.941
        # with 2000 runs), and the rule does stop early (it is not the 5000-trial run).
        assert cov >= 0.94 - 3 * 0.0075, (name, cov)
        assert mean_stop < 5000
