"""analysis/report.py end to end on synthetic campaign and tuning files.

Every check recomputes a number of summary.json from the HDF5 file with numpy/scipy or
analysis/stats.py and compares; every embedded figure must decode as a PNG.
"""
import base64
import json
import os
import re
import subprocess

import numpy as np
import pytest
from scipy import stats as sps

from uamc_analysis import report
from uamc_analysis import stats as S
from uamc_analysis import uamc_io as io
from uamc_analysis import uamc_tune_io
from conftest import PYTHON, png_size

N_BOOT = 300


def build(tmp_path_factory, *args):
    out = tmp_path_factory.mktemp("report")
    rc = report.main([*args, "-o", str(out), "--n-boot", str(N_BOOT), "--sobol-boot", "200"])
    assert rc == 0
    with open(out / "summary.json") as fh:
        # strict JSON: NaN/Infinity are written as null
        summary = json.load(fh, parse_constant=lambda c: pytest.fail(f"non-JSON {c}"))
    html = (out / "index.html").read_text(encoding="utf-8")
    return out, summary, html


def check_figures(summary, html, out=None):
    imgs = re.findall(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', html)
    assert len(imgs) == len(summary["figures"]) > 0
    for b64 in imgs:
        png_size(base64.b64decode(b64))
    for fig in summary["figures"]:
        assert f'id="fig_{fig["id"]}"' in html
    assert 'src="' not in html.replace('src="data:image/png;base64,', "")  # self-contained


@pytest.fixture(scope="module")
def campaign_report(files, tmp_path_factory):
    return build(tmp_path_factory, files["campaign"], "--compare", files["campaign_other"],
                 "--png")


def test_campaign_report_writes_html_json_and_valid_pngs(campaign_report):
    out, summary, html = campaign_report
    assert summary["kind"] == "campaign" and summary["format"] == "uamc-campaign"
    check_figures(summary, html)
    for fig in summary["figures"]:  # --png writes the same figures as files
        png_size(str(out / f"fig_{fig['id']}.png"))
    for sec in ("summary", "run", "outcomes", "metrics", "convergence", "timeseries",
                "sensitivity", "worst", "comparison"):
        assert f'id="{sec}"' in html
    assert html.index('id="summary"') < html.index('id="run"')  # the summary comes first


def test_campaign_run_section_reports_what_was_run(files, campaign_report):
    _, s, html = campaign_report
    c = io.load_campaign(files["campaign"])
    r = s["run"]
    assert (r["n_trials"], r["n_done"], r["n_not_run"], r["seed"]) == (400, 385, 15, 1)
    assert r["git_revision"] == c.attrs["git_revision"]
    assert r["wall_time_s"] == c.attrs["wall_time_s"]
    assert r["campaign_source"] == c.campaign_source
    assert "dispersions:" in html and "15 of 400 trials have not been run" in html


def test_campaign_outcomes_and_failure_ci_equal_recomputed(files, campaign_report):
    _, s, html = campaign_report
    t = io.load_campaign(files["campaign"]).trials
    o = s["outcomes"]
    k = int(np.count_nonzero(t.outcome != 0))
    assert o["n"] == 385 and o["n_failed"] == k and k > 0
    assert o["counts"]["success"] == int(np.count_nonzero(t.outcome == 0))
    ci = sps.binomtest(k, 385).proportion_ci(0.95, "wilson")
    assert o["wilson"] == pytest.approx([ci.low, ci.high])
    ci = sps.binomtest(k, 385).proportion_ci(0.95, "exact")
    assert o["clopper_pearson"] == pytest.approx([ci.low, ci.high])
    assert [f["index"] for f in o["failed_trials"]] == t.index[t.outcome != 0].tolist()
    first = o["failed_trials"][0]
    row = t.rows_for([first["index"]])[0]
    assert first["params"]["vehicle.mass"] == t.params["vehicle.mass"][row]
    assert sum(v["count"] for v in o["reasons"].values()) == k
    assert report.fmt(o["estimate"]) in html


def test_campaign_metric_statistics_are_over_the_successful_trials(files, campaign_report):
    _, s, html = campaign_report
    t = io.load_campaign(files["campaign"]).trials
    ok = ~t.failed
    assert 0 < np.count_nonzero(t.failed) and "successful trials" in s["run"]["metrics_on"]
    names = list(t.metrics)
    constant = {m for m in names if np.ptp(t.metrics[m][ok]) == 0}
    assert set(s["constant_metrics"]) == constant and "sim_time" in constant
    assert list(s["metrics"]) == [m for m in names if m not in constant]
    for i, m in enumerate(names):
        if m in constant:
            assert f"fig_metric_{m}" not in html   # a constant metric is not drawn
            continue
        x = t.metrics[m][ok]
        d = s["metrics"][m]
        assert d["n"] == x.size
        assert d["max"] == pytest.approx(np.max(x))
        if d["n_censored"]:
            continue   # test_censored_settling_time_is_a_bound_not_a_value
        assert d["mean"] == pytest.approx(np.mean(x))
        assert d["sd"] == pytest.approx(np.std(x, ddof=1))
        for key, q in (("p5", .05), ("median", .5), ("p95", .95), ("p99", .99)):
            assert d[key] == pytest.approx(np.quantile(x, q)), (m, key)
        assert d["cvar95"] == pytest.approx(S.cvar(x, 0.95))
        again = S.describe(x, n_boot=N_BOOT, seed=0 + i)   # the report's seed per metric
        assert d["ci"]["p95"] == pytest.approx(again["ci"]["p95"])
        assert d["ci"]["p95"][0] <= d["p95"] <= d["ci"]["p95"][1]
    assert report.fmt(s["metrics"]["rms_pos_err"]["mean"]) in html


def test_censored_settling_time_is_a_bound_not_a_value(files, campaign_report):
    _, s, html = campaign_report
    t = io.load_campaign(files["campaign"]).trials
    ok = ~t.failed
    x, end = t.metrics["settling_time"][ok], t.metrics["sim_time"][ok]
    never = x >= end
    d = s["metrics"]["settling_time"]
    assert 0 < never.sum() == d["n_censored"]
    # below every censored value the percentiles are exact; above they are lower bounds
    for key, q in (("p5", .05), ("median", .5), ("p95", .95), ("p99", .99)):
        exact = np.quantile(np.where(never, 1e30, x), q)
        if exact < x[never].min():
            assert d[key] == pytest.approx(exact) and key not in d["bounds"]
        else:
            assert d["bounds"][key] == "lower" and d[key] == pytest.approx(np.quantile(x, q))
    assert d["bounds"]["mean"] == "lower" and d["sd"] is None
    assert "censored" in html and "≥" in html


def test_all_trials_option_includes_failures_and_says_so(tmp_path, tmp_path_factory):
    import synthetic
    p = synthetic.write_campaign(str(tmp_path / "c.h5"), n_trials=100, n_params=6,
                                 n_timeseries=0)
    _, s, html = build(tmp_path_factory, p, "--all-trials")
    t = io.load_campaign(p).trials
    assert t.failed.any() and s["metrics"]["rms_pos_err"]["n"] == len(t) == 100
    assert s["metrics"]["rms_pos_err"]["mean"] == pytest.approx(
        np.mean(t.metrics["rms_pos_err"]))
    assert "failed ones included" in s["run"]["metrics_on"] and "failed ones included" in html


def test_envelopes_come_from_the_unbiased_rows_and_the_worst_are_drawn_apart(
        files, campaign_report):
    _, s, html = campaign_report
    c = io.load_campaign(files["campaign"])
    ts, t = c.timeseries, c.trials
    e = s["timeseries"]
    assert e["n_trials"] == 24 and e["selection"] == ts.selection   # 20 every-n-th + 4 worst
    assert ts.unbiased.tolist() == [True] * 20 + [False] * 4
    failed = t.failed[t.rows_for(ts.trial_index)]
    band = ts.unbiased & ~failed
    assert e["band_trials"] == ts.trial_index[band].tolist()
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        med = np.nanpercentile(ts.signals["pos_err"][band], 50, axis=0)
    got = np.array([np.nan if v is None else v for v in e["signals"]["pos_err"]["median"]])
    assert np.allclose(got, med, equal_nan=True)
    assert e["signals"]["pos_err"]["n_alive"] == \
        np.count_nonzero(np.isfinite(ts.signals["pos_err"][band]), 0).tolist()
    # the worst rows: failed first (earliest failure first), then by rms_pos_err
    def key(i):
        r = t.rows_for([i])[0]
        return (0, t.failure_time[r]) if t.failed[r] else (1, -t.metrics["rms_pos_err"][r])
    assert e["worst_trials"] == sorted(ts.trial_index[~ts.unbiased].tolist(), key=key)
    assert "rms_pos_err over the metric window" in e["worst_ranking"]
    assert "fig_envelopes" in html and "fig_worst_signals" in html


def test_campaign_margins_separate_low_and_high_failure_rates(files, campaign_report):
    """The margins section: for each parameter that matters for failure, the 5 % crossing of
    the logistic fit over that parameter, and trials beyond it fail more often than below."""
    _, s, html = campaign_report
    t = io.load_campaign(files["campaign"]).trials
    mg = s["margins"]
    assert mg is not None and mg["level"] == 0.05 and mg["factors"]
    assert any(res["crossing"] is not None for res in mg["factors"].values())
    pr = s["sensitivity"]["prcc"]["failed"]
    for name, res in mg["factors"].items():
        assert pr["p_holm"][name] < 0.05
        if res["crossing"] is None:
            continue
        b0, b1, x0 = res["b0"], res["b1"], res["crossing"]
        assert 1 / (1 + np.exp(-(b0 + b1 * x0))) == pytest.approx(0.05)
        lo, hi = res["crossing_ci"]
        assert (lo is None or lo <= x0) and (hi is None or x0 <= hi)
        x = np.asarray(t.params[name], float)
        assert t.failed[x < x0].mean() < t.failed[x >= x0].mean()
    assert "fig_margins" in html


def test_campaign_sensitivity_finds_the_parameters_the_metric_depends_on(files,
                                                                        campaign_report):
    _, s, html = campaign_report
    t = io.load_campaign(files["campaign"]).trials
    sens = s["sensitivity"]
    ok = ~t.failed
    assert sens["parameters"] == list(t.params) and sens["n"] == ok.sum() < 385
    P = t.param_matrix()[ok]
    y = t.metrics["rms_pos_err"][ok]
    r, p = S.prcc(P, y)
    for j, name in enumerate(t.params):
        ref = sps.spearmanr(t.params[name][ok], y)
        assert sens["spearman"]["rms_pos_err"]["rho"][name] == pytest.approx(ref.correlation)
        assert sens["spearman"]["rms_pos_err"]["p"][name] == pytest.approx(ref.pvalue)
        assert sens["prcc"]["rms_pos_err"]["r"][name] == pytest.approx(r[j])
        assert sens["prcc"]["rms_pos_err"]["p"][name] == pytest.approx(p[j])
    top = sens["top3_by_abs_prcc"]["rms_pos_err"]
    assert {"disturbance.force_w[0]", "vehicle.mass"} <= set(top)
    assert sens["prcc"]["rms_pos_err"]["p"]["vehicle.inertia[1][1]"] > 1e-3
    assert "failed" in sens["metrics"] and sens["n_per_metric"]["failed"] == 385
    rf, _ = S.prcc(t.param_matrix(), t.failed.astype(float))
    assert sens["prcc"]["failed"]["r"]["vehicle.mass"] == pytest.approx(
        rf[list(t.params).index("vehicle.mass")])
    # time to failure: the successes tie after the last failure, so Spearman on it is
    # Spearman on the failure times censored at the end of the run
    assert "time_to_failure" in sens["metrics"] and sens["n_per_metric"]["time_to_failure"] == 385
    end = np.where(t.failed, t.failure_time, np.nanmax(t.failure_time[t.failed]) + 1)
    ref = sps.spearmanr(t.params["vehicle.mass"], end)
    assert sens["spearman"]["time_to_failure"]["rho"]["vehicle.mass"] == pytest.approx(
        ref.correlation)
    # Fisher-z CI around each PRCC, Holm-adjusted p-values never below the raw ones
    pr = sens["prcc"]["rms_pos_err"]
    for name in t.params:
        lo, hi = pr["ci"][name]
        assert lo < pr["r"][name] < hi
        assert pr["p_holm"][name] >= pr["p"][name]
    mt = sens["multiple_testing"]
    assert mt["n_tests"] == len(sens["metrics"]) * len(t.params)
    assert mt["n_significant_holm"] <= mt["n_significant_uncorrected"]
    assert "Multiple testing" in html and "fig_tornado" in html
    assert 'class="heat"' in html


def test_campaign_worst_trials_and_replay_commands(files, campaign_report):
    _, s, html = campaign_report
    t = io.load_campaign(files["campaign"]).trials
    w = s["worst"]
    assert w["metric"] == "rms_pos_err" and len(w["trials"]) == 10
    ok = np.nonzero(~t.failed)[0]
    order = ok[np.argsort(-t.metrics["rms_pos_err"][ok], kind="stable")[:10]]
    assert [x["index"] for x in w["trials"]] == t.index[order].tolist()
    v = [x["value"] for x in w["trials"]]
    assert v == sorted(v, reverse=True) and v[0] == t.metrics["rms_pos_err"][ok].max()
    i = w["trials"][0]["index"]
    cmd = f"uamc replay {files['campaign']} --trial {i} -o trial_{i}.h5"
    assert w["trials"][0]["replay"] == cmd and cmd in html


def test_campaign_comparison_detects_the_known_improvement(files, campaign_report):
    _, s, html = campaign_report
    a = io.load_campaign(files["campaign"]).trials
    b = io.load_campaign(files["campaign_other"]).trials
    c = s["comparison"]
    assert c["n_common"] == 385 and c["same_trials"]
    ok = ~a.failed & ~b.failed      # paired statistics over the trials both completed
    d = b.metrics["rms_pos_err"][ok] - a.metrics["rms_pos_err"][ok]
    m = c["metrics"]["rms_pos_err"]
    assert m["n"] == ok.sum() and m["mean_diff"] == pytest.approx(d.mean())
    ci = sps.ttest_rel(b.metrics["rms_pos_err"][ok], a.metrics["rms_pos_err"][ok]) \
        .confidence_interval(0.95)
    assert m["mean_diff_ci_t"] == pytest.approx([ci.low, ci.high])
    assert m["significant"] and m["mean_diff_ci_boot"][1] < 0 and m["q_diff_ci_boot"][1] < 0
    same = c["metrics"]["max_joint_err"]   # unchanged metric: exactly no difference
    assert same["mean_diff"] == 0 and not same["significant"]
    assert c["failure"]["mcnemar"]["only_a"] == c["failure"]["mcnemar"]["only_b"] == 0
    assert "fig_compare_cdf" in html


def test_campaign_report_without_timeseries(files, tmp_path_factory):
    _, s, html = build(tmp_path_factory, files["campaign_nots"], "--worst-metric",
                       "max_tilt", "--n-worst", "3")
    assert s["timeseries"] is None and "no /timeseries group" in html
    assert len(s["worst"]["trials"]) == 3 and s["worst"]["metric"] == "max_tilt"
    check_figures(s, html)


def test_saltelli_campaign_report_has_sobol_indices(files, tmp_path_factory):
    _, s, html = build(tmp_path_factory, files["saltelli"])
    so = s["sobol"]
    assert so["available"] and so["layout"] == "interleaved" and so["N_design"] == 128
    c = io.load_campaign(files["saltelli"])
    t = c.trials
    assert so["source"].startswith("declared") and so["parameters"] == c.design_dims
    si = so["metrics"]["rms_pos_err"]
    # recompute from the declared sample-major rows, over the base samples whose every
    # trial succeeded (metric statistics leave failed trials out)
    rows = S.saltelli_rows_declared(t.index, 128, 6, "interleaved")
    good = ~np.any(t.failed[rows], axis=0)
    assert 0 < good.sum() < 128
    assert len(si["S1"]) == len(si["ST"]) == 6 and si["N"] == good.sum()
    rows = rows[:, good]
    y = t.metrics["rms_pos_err"]
    ref = S.sobol_indices(y[rows[0]], y[rows[1]], y[rows[2:]].T, n_boot=200,
                          seed=0 + 31 * list(t.metrics).index("rms_pos_err"))
    assert si["S1"] == pytest.approx(ref["S1"])
    assert np.ravel(si["ST_ci"]) == pytest.approx(np.ravel(ref["ST_ci"]))
    # Spearman/PRCC on the A and B rows only (the successful ones for the metrics)
    ab = S.saltelli_rows_declared(t.index, 128, 6, "interleaved")[:2].ravel()
    assert s["sensitivity"]["n"] == np.count_nonzero(~t.failed[ab]) < 2 * 128
    assert s["sensitivity"]["n_per_metric"].get("failed", 2 * 128) == 2 * 128
    assert "Sobol indices" in html and "fig_sobol" in html
    check_figures(s, html)


def test_saltelli_layout_is_detected_from_values_when_the_file_does_not_declare_it(
        files, tmp_path_factory):
    _, s, _ = build(tmp_path_factory, files["saltelli_undeclared"])
    so = s["sobol"]
    assert so["available"] and so["layout"] == "blocks" and so["N_design"] == 64
    assert so["source"] == "detected from the parameter values"


def test_declared_saltelli_with_more_parameter_columns_than_inputs(files, tmp_path_factory,
                                                                   tmp_path):
    # uamc's inertia dispersion: 6 design dimensions drive 6 inertia entries, so the stored
    # parameter columns are not the inputs; the declared attributes must be used.
    import shutil
    import h5py
    p = str(tmp_path / "salt_extra.h5")
    shutil.copy(files["saltelli"], p)
    with h5py.File(p, "a") as f:
        a = f["trials/params/vehicle.mass"][()]
        b = f["trials/params/disturbance.force_w[0]"][()]
        d = f.create_dataset("trials/params/vehicle.inertia[0][1]", data=0.01 * a * b)
        d.attrs["unit"] = "kg m^2"
    _, s, _ = build(tmp_path_factory, p)
    so = s["sobol"]
    assert so["available"] and so["k"] == 6 and so["layout"] == "interleaved"
    assert "vehicle.inertia[0][1]" not in so["parameters"]
    assert so["inconsistent_inputs"] == []
    assert len(s["sensitivity"]["parameters"]) == 7


def test_tune_report_end_to_end(files, tmp_path_factory):
    out, s, html = build(tmp_path_factory, files["tune"])
    assert s["kind"] == "tune"
    check_figures(s, html)
    tu = uamc_tune_io.load_tune(files["tune"])
    feas = tu.feasible()
    ev = s["evaluations"]
    assert ev["feasible"] == feas.tolist()
    assert ev["best_so_far"] == pytest.approx(S.running_best(tu.objective, feas).tolist(),
                                              nan_ok=True)
    best = tu.best_evaluation()
    assert s["best"]["evaluation"] == tu.attrs["best_evaluation"] == int(tu.index[best])
    assert s["best"]["objective"] == pytest.approx(np.min(tu.objective[feas]))
    g = s["gains"]["per_gain"]
    for name, vals in tu.gains.items():
        assert g[name]["best"] == vals[best]
        assert g[name]["start"] == tu.gain_meta[name]["start"]
    assert s["gains"]["log_scale"]
    h = s["heldout"]
    assert "p95_rms_pos_err.heldout_best" in h["file_comparison"]
    rc = h["recomputed"]["metrics"]["rms_pos_err"]
    a, b = tu.heldout["start"], tu.heldout["best"]
    ok = ~a.failed & ~b.failed      # the trials where both gains succeeded
    assert rc["n"] == ok.sum()
    assert rc["mean_diff"] == pytest.approx(np.mean(b.metrics["rms_pos_err"][ok] -
                                                    a.metrics["rms_pos_err"][ok]))
    assert rc["significant"] and rc["mean_diff"] < 0
    for sec in ("convergence", "gains", "heldout"):
        assert f'id="{sec}"' in html


def test_tune_report_without_heldout(files, tmp_path_factory):
    _, s, html = build(tmp_path_factory, files["tune_noheldout"])
    assert s["heldout"]["recomputed"] is None and "no /heldout group" in html


def test_report_exit_code_2_on_bad_input(files, tmp_path, capsys):
    assert report.main([str(tmp_path / "missing.h5"), "-o", str(tmp_path)]) == 2
    assert "no such file" in capsys.readouterr().err
    assert report.main([files["trace"], "-o", str(tmp_path)]) == 2
    assert "uamc_analysis plot" in capsys.readouterr().err
    assert report.main([files["plain"], "-o", str(tmp_path)]) == 2
    assert "root attribute 'format'" in capsys.readouterr().err
    assert report.main([files["campaign"], "--compare", files["tune"], "-o",
                        str(tmp_path)]) == 2
    assert "expected uamc-campaign" in capsys.readouterr().err
    assert report.main([files["tune"], "--compare", files["campaign"], "-o",
                        str(tmp_path)]) == 2


def test_report_cli_runs_as_a_program_and_exits_2_on_a_non_hdf5_file(files, tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    cmd = [PYTHON, "-m", "uamc_analysis", "report"]
    r = subprocess.run(cmd + [files["not_hdf5"], "-o", str(tmp_path)], capture_output=True,
                       text=True, env=env, timeout=300)
    assert r.returncode == 2 and "not a readable HDF5" in r.stderr
    r = subprocess.run(cmd + [files["campaign_nots"], "-o", str(tmp_path / "r"), "--n-boot",
                              "100"], capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "r" / "index.html").exists() and (tmp_path / "r" / "summary.json").exists()


@pytest.mark.parametrize("n_not_run", [50, 49, 0])
def test_report_of_a_campaign_with_none_one_or_few_completed_trials(n_not_run, tmp_path,
                                                                      tmp_path_factory):
    import synthetic
    n = 50 if n_not_run else 8
    p = synthetic.write_campaign(str(tmp_path / "c.h5"), n_trials=n, n_params=3,
                                 n_not_run=n_not_run, n_timeseries=0)
    _, s, html = build(tmp_path_factory, p)
    assert s["run"]["n_done"] == n - n_not_run
    assert s["outcomes"]["n"] == n - n_not_run
    if n_not_run == 50:
        assert s["outcomes"]["estimate"] is None and s["metrics"]["rms_pos_err"]["n"] == 0
        assert s["worst"]["trials"] == []
    assert "What was run" in html


def test_zero_failures_are_reported_as_an_upper_bound_never_as_zero(tmp_path,
                                                                    tmp_path_factory):
    import h5py
    import synthetic
    p = synthetic.write_campaign(str(tmp_path / "ok.h5"), n_trials=60, n_params=3,
                                 n_timeseries=0)
    with h5py.File(p, "a") as f:   # every trial a success
        f["trials/outcome"][...] = 0
    _, s, html = build(tmp_path_factory, p)
    x = 1 - 0.05 ** (1 / 60)
    assert s["outcomes"]["n_failed"] == 0
    assert s["outcomes"]["upper_bound"] == pytest.approx(x)
    assert s["summary"]["failure"] == f"p_fail < {x:.3g} at 95 % (0 failures in 60 trials)"
    assert f"p_fail &lt; {x:.3g} at 95 %" in html
    assert "p_fail = 0" not in html



def test_the_report_counts_trials_outside_the_assumptions_and_their_failures():
    from uamc_analysis import report_outcomes as RO
    rng = np.random.default_rng(3)
    n = 200
    outside = rng.random(n) < 0.3
    outcome = np.where(rng.random(n) < np.where(outside, 0.5, 0.1), 2, 0).astype(np.int32)
    tt = io.TrialTable(index=np.arange(n), outcome=outcome, failure_time=np.full(n, np.nan), params={},
                       metrics={"a_outside_bounds": outside.astype(float)},
                       outcome_names=list(io.DEFAULT_OUTCOME_NAMES))
    a = RO.failure_summary(tt, 0.95)["assumptions"]
    assert a["n"] == n and a["outside"] == int(outside.sum())
    assert a["outside_failed"] == int(np.sum(outside & (outcome != 0)))
    assert a["inside_failed"] == int(np.sum(~outside & (outcome != 0)))
    tt.metrics.clear()
    assert RO.failure_summary(tt, 0.95)["assumptions"] is None


def test_a_metric_no_trial_observed_is_censored_not_constant(tmp_path_factory):
    """No successful trial settles: settling_time holds the run length in every trial. The
    report says it is censored (not "constant settling_time = 20 s"), every statistic of it
    is a lower bound, and `uamc check` fails the gates the censoring leaves open."""
    d = tmp_path_factory.mktemp("never_settle")
    path = str(d / "never.h5")
    synthetic_mod = __import__("synthetic")
    synthetic_mod.write_campaign(path, n_trials=60, n_params=4, with_timeseries=False,
                                 never_settle=True, duration=20.0)
    uamc = os.path.join(os.environ.get("UAMC_BINARY_DIR", ""), "uamc")
    extra = ["--uamc", uamc, "--require", "max(settling_time) < 20.5",
             "--require", "p95(settling_time) < 21"] if os.access(uamc, os.X_OK) else []
    _, s, html = build(tmp_path_factory, path, *extra)
    assert "settling_time" not in s["constant_metrics"]
    m = s["metrics"]["settling_time"]
    assert m["n_censored"] == m["n"] > 0
    assert {"mean", "median", "p95", "max", "cvar95"} <= set(m["bounds"])
    assert m["ci"]["p95"][1] is None                      # unbounded: censored
    assert f"censored in {m['n']} of {m['n']} trials" in html
    assert "constant over these trials (not drawn): <code>settling_time</code>" not in html.lower()
    if extra:
        res = s["summary"]["checks"]["results"]
        assert [r["passed"] for r in res] == [False, False]
        assert all("censored" in (r.get("note") or "") for r in res)
