"""The paired comparison of controllers (analysis/controllers.py): known answers on
synthetic tables, and end to end on a real paired campaign run by the uamc binary (ctest
sets UAMC_BINARY_DIR)."""
import json
import os
import subprocess

import h5py
import numpy as np
import pytest

from uamc_analysis import controllers as C
from uamc_analysis.uamc_io import TrialTable

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
UAMC = os.path.join(os.environ.get("UAMC_BINARY_DIR", os.path.join(ROOT, "build", "release")), "uamc")
PY = "/usr/bin/python3"


def table(metric, failed=None, params=None):
    metric = np.asarray(metric, float)
    n = metric.size
    failed = np.zeros(n, bool) if failed is None else np.asarray(failed, bool)
    return TrialTable(index=np.arange(n), outcome=failed.astype(np.int64) * 2,
                      failure_time=np.full(n, 1.0), params=params or {"x": np.arange(n, dtype=float)},
                      metrics={"rms_pos_err": metric}, outcome_names=["success", "x", "tilt_limit"])


def test_win_rate_counts_lower_values_and_survivals_as_wins():
    a = table([1, 2, 3, 4, 5], failed=[0, 0, 0, 0, 1])
    b = table([0.5, 3, 3, 9, 9], failed=[0, 0, 0, 1, 1])
    w = C.win_rate(a, b, "rms_pos_err")
    # trial 0: b lower; 1: a lower; 2: equal (tie); 3: b failed (a wins); 4: both failed (tie)
    assert (w["wins_b"], w["wins_a"], w["ties"], w["n"]) == (1, 2, 2, 5)
    assert w["rate_b"] == pytest.approx(0.2)
    assert w["rate_b_decided"] == pytest.approx(1 / 3)
    lo, hi = w["rate_b_ci"]
    assert lo < 0.2 < hi


def test_paired_difference_of_a_constant_shift_is_that_shift_with_a_zero_width_interval():
    rng = np.random.default_rng(1)
    a = rng.lognormal(size=300)
    d = C.paired_differences(table(a), table(a + 0.25), "rms_pos_err", n_boot=500)
    assert d["n"] == 300
    assert d["mean_diff"] == pytest.approx(0.25)
    assert d["q_diff"] == pytest.approx(0.25)
    assert d["mean_diff_ci_boot"] == pytest.approx([0.25, 0.25])
    assert d["q_diff_ci_boot"] == pytest.approx([0.25, 0.25])


def test_paired_bootstrap_interval_covers_the_true_shift_and_pairing_narrows_it():
    rng = np.random.default_rng(2)
    a = rng.lognormal(mean=0.0, sigma=1.0, size=400)     # large trial-to-trial spread
    b = a + 0.5 + rng.normal(0, 0.05, size=400)         # small paired noise
    d = C.paired_differences(table(a), table(b), "rms_pos_err", n_boot=1000, seed=3)
    lo, hi = d["mean_diff_ci_boot"]
    assert lo < 0.5 < hi
    assert hi - lo < 0.05  # unpaired, the spread of a (sd > 1) would give about 0.3
    qlo, qhi = d["q_diff_ci_boot"]
    assert qlo < 0.5 < qhi


def test_paired_differences_use_only_trials_both_controllers_completed():
    a = table([1, 2, 3, 4], failed=[0, 1, 0, 0])
    b = table([2, 3, 4, 100], failed=[0, 0, 0, 1])
    d = C.paired_differences(a, b, "rms_pos_err", n_boot=100)
    assert d["n"] == 2 and d["n_common"] == 4
    assert d["mean_diff"] == pytest.approx(1.0)


def test_failure_sensitivity_finds_the_parameter_that_makes_a_controller_fail():
    rng = np.random.default_rng(4)
    n = 400
    x, z = rng.uniform(size=n), rng.uniform(size=n)
    params = {"vehicle.mass": x, "noise": z, "other": rng.uniform(size=n)}
    ok = table(rng.uniform(size=n), params=params)
    bad = table(rng.uniform(size=n) + 2 * z, failed=x > 0.8, params=params)
    s = C.sensitivity(bad, "rms_pos_err")
    assert s["failure"]["vehicle.mass"] > 0.5
    assert abs(s["failure"]["noise"]) < 0.15
    assert s["metric"]["noise"] > 0.8          # the metric depends on z
    assert C.sensitivity(ok, "rms_pos_err")["failure"] == {}  # nothing failed
    assert C.scatter_axes({"ok": ok, "bad": bad})[0] == "vehicle.mass"


def test_same_trials_detects_tables_of_different_draws():
    a = table([1, 2, 3], params={"x": np.array([1.0, 2, 3])})
    b = table([1, 2, 3], params={"x": np.array([1.0, 2, 3])})
    c = table([1, 2, 3], params={"x": np.array([1.0, 2, 4])})
    assert C.same_trials({"a": a, "b": b})
    assert not C.same_trials({"a": a, "c": c})


@pytest.fixture(scope="module")
def paired_file(tmp_path_factory):
    assert os.access(UAMC, os.X_OK), f"the uamc binary is needed at {UAMC} (set UAMC_BINARY_DIR)"
    d = tmp_path_factory.mktemp("paired")
    camp = d / "paired.yaml"
    camp.write_text(
        f"scenario: {os.path.join(ROOT, 'campaigns', 'scenarios', 'nominal_figure8.yaml')}\n"
        "trials: 12\nseed: 9\ndesign: latin_hypercube\n"
        "set: {run.duration: 3, physics.dt: 0.001, controller.dt: 0.001}\n"
        "controllers:\n"
        "  - {name: table3}\n"
        "  - {name: soft, set: {controller.k4: 2}}\n"
        "  - {name: broken, set: {controller.u0: 0.001}}\n"
        "dispersions:\n"
        "  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}\n"
        "  - {path: disturbance.force_w, distribution: uniform, lo: -0.5, hi: 0.5}\n")
    out = d / "p.h5"
    r = subprocess.run([UAMC, "run", str(camp), "-o", str(out), "-q"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return d, out


def test_report_of_a_paired_campaign_holds_the_files_paired_numbers(paired_file):
    d, path = paired_file
    out = d / "report"
    r = subprocess.run([PY, "-m", "uamc_analysis", "report", str(path), "-o", str(out),
                        "--n-boot", "300"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())["controllers"]
    assert s["names"] == ["table3", "soft", "broken"] and s["same_trials"]
    with h5py.File(path) as f:
        a = f["controllers/table3/trials/metrics/rms_pos_err"][:]
        b = f["controllers/soft/trials/metrics/rms_pos_err"][:]
        assert np.all(f["controllers/broken/trials/outcome"][:] != 0)
    soft = s["pairs"][0]
    assert soft["b"] == "soft"
    diff = soft["metrics"]["rms_pos_err"]["difference"]
    assert diff["mean_diff"] == pytest.approx(np.mean(b - a), rel=1e-12)
    assert diff["q_diff"] == pytest.approx(np.quantile(b, 0.95) - np.quantile(a, 0.95), rel=1e-12)
    wins = soft["metrics"]["rms_pos_err"]["wins"]
    assert wins["wins_b"] == int(np.sum(b < a)) and wins["wins_a"] == int(np.sum(a < b))
    broken = s["pairs"][1]
    assert broken["failure"]["b"]["n_failed"] == 12
    assert broken["metrics"]["rms_pos_err"]["wins"]["wins_a"] == 12  # survives every trial
    html = (out / "index.html").read_text()
    for text in ("Paired differences and win rates", "Where each controller fails", "soft − table3"):
        assert text in html
    ids = [f["id"] for f in json.loads((out / "summary.json").read_text())["figures"]]
    assert "controller_failures" in ids and "controller_ecdf" in ids


def test_report_reference_names_the_controller_every_other_is_compared_with(paired_file):
    d, path = paired_file
    out = d / "report_ref"
    r = subprocess.run([PY, "-m", "uamc_analysis", "report", str(path), "-o", str(out),
                        "--n-boot", "300", "--reference", "soft"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())["controllers"]
    assert s["reference"] == "soft"
    assert [(p["a"], p["b"]) for p in s["pairs"]] == [("soft", "table3"), ("soft", "broken")]
    with h5py.File(path) as f:
        a = f["controllers/soft/trials/metrics/rms_pos_err"][:]
        b = f["controllers/table3/trials/metrics/rms_pos_err"][:]
    diff = s["pairs"][0]["metrics"]["rms_pos_err"]["difference"]
    assert diff["mean_diff"] == pytest.approx(np.mean(b - a), rel=1e-12)  # table3 − soft
    assert "table3 − soft" in (out / "index.html").read_text()
    bad = d / "report_bad"
    r = subprocess.run([PY, "-m", "uamc_analysis", "report", str(path), "-o", str(bad),
                        "--reference", "sfot"], capture_output=True, text=True)
    assert r.returncode == 2
    assert "--reference sfot: not a controller of this file" in r.stderr and "soft" in r.stderr
    assert not bad.exists()
