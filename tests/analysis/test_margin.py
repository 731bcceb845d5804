"""analysis/margin.py: the 5 %-failure crossing of a one-factor sweep and its interval."""
import json
import os
import subprocess

import numpy as np

from uamc_analysis import margin as M
import synthetic
from conftest import PYTHON, ROOT


def draw(n, b0, b1, seed, lo=0.0, hi=0.05):
    rng = np.random.default_rng(seed)
    x = rng.uniform(lo, hi, n)
    p = 1 / (1 + np.exp(-(b0 + b1 * x)))
    return x, (rng.uniform(size=n) < p).astype(float)


def test_logistic_fit_recovers_known_coefficients():
    x, y = draw(20000, -6.0, 200.0, seed=3)
    b = M.fit_logistic(x, y)
    assert abs(b[0] + 6.0) < 0.3
    assert abs(b[1] - 200.0) / 200.0 < 0.05


def test_margin_interval_covers_the_true_crossing_and_shrinks_with_more_trials():
    b0, b1 = -6.0, 200.0  # 5 % crossing at (logit(0.05) + 6) / 200 = 0.01528
    true = (np.log(0.05 / 0.95) - b0) / b1
    widths = []
    covered = 0
    for seed, n in [(1, 400), (2, 400), (3, 400), (4, 1600)]:
        x, y = draw(n, b0, b1, seed)
        r = M.margin(x, y, 0.05, n_boot=400, seed=seed)
        lo, hi = r["crossing_ci"]
        assert lo is not None and hi is not None
        covered += lo <= true <= hi
        widths.append(hi - lo)
    assert covered >= 3  # 95 % intervals: at most one miss in four is plausible
    assert widths[3] < np.mean(widths[:3])  # four times the trials: about half the width


def test_no_crossing_in_the_range_is_reported_as_such():
    x = np.linspace(0, 1, 200)
    r = M.margin(x, np.zeros_like(x), 0.05, n_boot=50)
    assert r["crossing"] is None
    assert r["note"]


def test_cli_writes_json_and_plot_and_refuses_an_unknown_factor(tmp_path):
    path = str(tmp_path / "c.h5")
    synthetic.write_campaign(path, n_trials=200, with_timeseries=False)
    factor = synthetic.PARAMS[0][0]
    out = tmp_path / "m"
    r = subprocess.run([PYTHON, "-m", "uamc_analysis", "margin", path, "--factor", factor,
                        "-o", str(out), "--bootstrap", "100"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    res = json.load(open(out / "margin.json"))
    assert res["factor"] == factor and res["n_trials"] == 200
    assert (out / "margin.png").stat().st_size > 1000
    r = subprocess.run([PYTHON, "-m", "uamc_analysis", "margin", path, "--factor", "no.such",
                        "-o", str(out)], capture_output=True, text=True)
    assert r.returncode == 2 and "no parameter column 'no.such'" in r.stderr
