"""End to end: a small real campaign run by the uamc binary, then its report and a
comparison, and a real trace through plot_trace.py. ctest sets UAMC_BINARY_DIR; run by
hand with UAMC_BINARY_DIR=build/release."""
import json
import os
import subprocess
import sys

import h5py
import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
UAMC = os.path.join(os.environ.get("UAMC_BINARY_DIR", os.path.join(ROOT, "build", "release")), "uamc")
PY = "/usr/bin/python3"


def run(*args):
    r = subprocess.run(list(args), capture_output=True, text=True)
    assert r.returncode == 0, f"{args} exited {r.returncode}:\n{r.stdout}\n{r.stderr}"
    return r


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    assert os.access(UAMC, os.X_OK), f"the uamc binary is needed at {UAMC} (set UAMC_BINARY_DIR)"
    d = tmp_path_factory.mktemp("e2e")
    camp = d / "small.yaml"
    camp.write_text(
        f"scenario: {os.path.join(ROOT, 'campaigns', 'scenarios', 'nominal_figure8.yaml')}\n"
        "trials: 24\nseed: 5\ndesign: latin_hypercube\n"
        "set: {run.duration: 4, physics.dt: 0.001, controller.dt: 0.001}\n"
        "dispersions:\n"
        "  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}\n"
        "  - {path: disturbance.force_w, distribution: uniform, lo: -0.5, hi: 0.5}\n"
        "timeseries: {every_nth: 4, worst_k: 2, period: 0.05}\n")
    a, b = d / "a.h5", d / "b.h5"
    run(UAMC, "run", str(camp), "-o", str(a), "-q")
    # The same trials with another gain: a second file for the comparison.
    camp_b = d / "small_k4.yaml"
    camp_b.write_text(camp.read_text().replace("controller.dt: 0.001}", "controller.dt: 0.001, controller.k4: 12}"))
    run(UAMC, "run", str(camp_b), "-o", str(b), "-q")
    return d, a, b


def test_report_of_a_real_campaign_holds_the_numbers_of_the_file(campaign):
    d, a, _ = campaign
    out = d / "report"
    run(PY, os.path.join(ROOT, "analysis", "report.py"), str(a), "-o", str(out))
    summary = json.loads((out / "summary.json").read_text())
    assert (out / "index.html").stat().st_size > 10000
    with h5py.File(a) as f:
        ok = f["trials/status"][:] == 1
        rms = f["trials/metrics/rms_pos_err"][:][ok]
        n = int(ok.sum())
    assert n == 24
    assert summary["kind"] == "campaign"
    text = json.dumps(summary)
    # The mean RMS error of the file's successful trials is the summary's.
    with h5py.File(a) as f:
        okk = ok & (f["trials/outcome"][:] == 0)
        rms = f["trials/metrics/rms_pos_err"][:][okk]
        for name, ds in f["trials/params"].items():
            assert ds.attrs["unit"] not in ("", b""), name   # the schema's unit
        assert f["trials/params/vehicle.mass"].attrs["unit"] == "kg"
    m = summary["metrics"]["rms_pos_err"]
    assert m["n"] == rms.size and np.isclose(m["mean"], rms.mean(), rtol=1e-9), (m, rms.mean())
    assert "rms_pos_err" in text


def test_uamc_report_command_and_comparison_of_two_real_files(campaign):
    d, a, b = campaign
    out = d / "compare"
    run(UAMC, "report", str(a), "-o", str(out), "--compare", str(b),
        "--require", "p95(rms_pos_err) < 10", "--require", "failure_rate <= 0.5")
    summary = json.loads((out / "summary.json").read_text())
    assert summary.get("comparison"), "the comparison section is missing"
    # The summary's requirements are uamc check's own verdicts, and its p95 is the report's.
    checks = summary["summary"]["checks"]
    assert checks["evaluated"] and checks["all_passed"], checks
    got = run(UAMC, "check", str(a), "--require", "p95(rms_pos_err) < 10").stdout
    assert checks["results"][0]["line"] == got.splitlines()[0]
    p95 = summary["metrics"]["rms_pos_err"]["p95"]
    assert np.isclose(checks["results"][0]["value"], p95, rtol=1e-5), (checks, p95)
    # The nominal trial was simulated by the same binary for the time-series figures.
    assert summary["timeseries"]["nominal"].startswith("simulated by uamc sim")
    with h5py.File(a) as fa, h5py.File(b) as fb:
        da = fa["trials/metrics/rms_pos_err"][:]
        db = fb["trials/metrics/rms_pos_err"][:]
    assert not np.array_equal(da, db)  # k4 changed the results, on the same trials


def test_plot_trace_on_a_real_replayed_trial(campaign):
    d, a, _ = campaign
    trace = d / "t3.h5"
    run(UAMC, "replay", str(a), "--trial", "3", "-o", str(trace))
    out = d / "plots"
    run(PY, os.path.join(ROOT, "analysis", "plot_trace.py"), str(trace), "-o", str(out))
    pngs = sorted(p.name for p in out.glob("*.png"))
    assert "b_position_error.png" in pngs and "c_df_a.png" in pngs
    for p in out.glob("*.png"):
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_tune_report_draws_the_stored_pareto_front_and_the_race(campaign):
    """A real tuning with a Pareto sweep and a raced grid: the report's front is the file's,
    the front it recomputes from the stored candidates is the same, and the race's trial
    count is the file's and below the full grid's."""
    d, _, _ = campaign
    common = ("campaign: small.yaml\nfree:\n  - {path: controller.k1, lo: 0.1, hi: 5, log: true}\n"
              "objective:\n  terms: [{metric: rms_pos_err, statistic: p95}]\nheldout: {trials: 0}\n")
    (d / "tp.yaml").write_text(common + "trials: 4\nalgorithm: {name: bobyqa, max_evaluations: 4}\n"
                               "pareto: {weights: [0, 0.1], max_evaluations: 4}\n")
    (d / "tr.yaml").write_text(common + "trials: 8\nalgorithm: {name: grid, grid_points: 4}\n"
                               "racing: {first_trials: 2, eta: 2}\n")
    for name in ("tp", "tr"):
        run(UAMC, "tune", str(d / f"{name}.yaml"), "-o", str(d / f"{name}.h5"), "-q")
        run(PY, os.path.join(ROOT, "analysis", "report.py"), str(d / f"{name}.h5"), "-o",
            str(d / f"{name}_report"))
    sp = json.loads((d / "tp_report" / "summary.json").read_text())["pareto"]
    with h5py.File(d / "tp.h5") as f:
        err, eff = f["pareto/front/error"][:], f["pareto/front/effort"][:]
    assert sp["n_front"] == err.size >= 1
    assert sp["front"]["error"] == err.tolist() and sp["front"]["effort"] == eff.tolist()
    assert sp["front_matches_candidates"]
    html = (d / "tp_report" / "index.html").read_text()
    assert 'id="fig_pareto"' in html
    sr = json.loads((d / "tr_report" / "summary.json").read_text())["racing"]
    with h5py.File(d / "tr.h5") as f:
        sims = int(f["racing"].attrs["trial_simulations"])
        full = int(f["racing"].attrs["full_trial_simulations"])
    assert sr["trial_simulations"] == sims < full == sr["full_trial_simulations"]
    assert 'id="fig_racing"' in (d / "tr_report" / "index.html").read_text()


def test_report_draws_each_signal_gate_bound_as_uamc_check_parsed_it(campaign):
    """report --signal: the verdicts are uamc check's, the drawn bound is the parsed gate's
    (envelope points, window level), the highlighted trial is the one check names."""
    d, a, _ = campaign
    gates = ["pos_err <= envelope(0: 3.5, 2: 1.5, end: 1.2)", "max(p[2], 1, 3) < 0.05",
             "maxabs(yaw_err, 1, end) < 1"]
    args = [UAMC, "report", str(a), "-o", str(d / "gates_report")]
    for g in gates:
        args += ["--signal", g]
    run(*args)
    s = json.loads((d / "gates_report" / "summary.json").read_text())
    chk = subprocess.run([UAMC, "check", str(a)] + sum((["--signal", g] for g in gates), []),
                         capture_output=True, text=True)
    verdicts = [ln.startswith("PASS") for ln in chk.stdout.splitlines()
                if ln.startswith(("PASS", "FAIL"))]
    res = [r for r in s["summary"]["checks"]["results"] if r.get("gate")]
    assert [r["passed"] for r in res] == verdicts and len(res) == 3
    drawn = s["timeseries"]["signal_gates"]
    assert [g["gate"] for g in drawn] == gates
    t_end = s["timeseries"]["t"][-1]
    assert drawn[0]["bound_t"] == [0.0, 2.0, t_end] and drawn[0]["bound"] == [3.5, 1.5, 1.2]
    assert drawn[1]["bound_t"] == [1.0, 3.0] and drawn[1]["bound"] == [0.05, 0.05]
    assert drawn[2]["bound_t"] == [1.0, t_end]
    stored = set(s["timeseries"]["trial_index"])
    for g, r in zip(drawn, res):
        assert g["worst_trial"] == r["worst_trial"] and g["worst_trial"] in stored
    assert 'id="fig_signal_gates"' in (d / "gates_report" / "index.html").read_text()


def test_overshoot_bound_is_the_level_where_the_overshoot_equals_the_bound():
    sys.path.insert(0, os.path.join(ROOT, "analysis"))
    import report_gates
    t = np.linspace(0, 10, 1001)
    y = 1 - np.exp(-0.3 * t) * np.cos(2 * t)        # a step 0 -> 1 with overshoot
    geo = {"func": "overshoot", "t0": None, "t1": None, "bound": 0.25}
    tb, bb, why = report_gates.bound_line(geo, t, y)
    assert why is None and tb.tolist() == [0.0, 10.0]
    y0, yf = y[0], y[-1]
    # the drawn level: the value of y whose overshoot is exactly the bound
    assert (bb[0] - yf) / abs(yf - y0) == pytest.approx(0.25)


def test_python_readers_refuse_a_file_changed_after_uamc_wrote_it(campaign, tmp_path):
    """The readers check the checksums as uamc does, so a script run directly on a damaged
    file (not through `uamc report`, which checks first) refuses it, naming what changed."""
    import shutil
    sys.path.insert(0, os.path.join(ROOT, "analysis"))
    import uamc_io

    _, a, _ = campaign
    assert uamc_io.damaged_records(h5py.File(a, "r")) == []  # intact: nothing named
    uamc_io.load_campaign(str(a))

    def damaged(edit):
        p = tmp_path / f"d{len(list(tmp_path.iterdir()))}.h5"
        shutil.copy(a, p)
        with h5py.File(p, "r+") as f:
            edit(f)
        with pytest.raises(uamc_io.DamagedFileError) as e:
            uamc_io.load_campaign(str(p))
        return str(e.value), p

    def metric(f):
        d = f["trials/metrics/rms_pos_err"]
        v = d[()]
        v[3] += 1e-9
        d[...] = v
    msg, _ = damaged(metric)
    assert "trial 3 of /trials" in msg

    def outcome(f):
        d = f["trials/outcome"]
        v = d[()]
        v[7] = 1 - v[7] if v[7] in (0, 1) else 0
        d[...] = v
    msg, _ = damaged(outcome)
    assert "trial 7 of /trials" in msg

    def series(f):
        ti = f["timeseries/trial_index"][()]
        d = f["timeseries/pos_err"]
        v = d[()]
        v[0, 1] += 1.0
        d[...] = v
        series.trial = int(ti[0])
    msg, p = damaged(series)
    assert f"the time series of trial {series.trial} in /timeseries" in msg

    def text(f):
        d = f["campaign_source"]
        d[()] = d[()].replace(b"trials: 24", b"trials: 25")
    msg, p = damaged(text)
    assert "the stored text /campaign_source" in msg

    def seed(f):
        f.attrs["seed"] = np.int64(int(f.attrs["seed"]) + 1)
    msg, _ = damaged(seed)
    assert "the root attributes" in msg
    # The scripts exit 1 for a damaged file, as uamc does (2 stays for bad input).
    r = subprocess.run([PY, os.path.join(ROOT, "analysis", "margin.py"), str(p), "--factor", "vehicle.mass", "-o",
                        str(tmp_path / "m")], capture_output=True, text=True)
    assert r.returncode == 1 and "damaged records" in r.stderr


def test_a_tuning_file_with_a_changed_evaluation_is_refused_by_python_check_and_resume(tmp_path):
    """The evaluations of a tuning file carry a CRC-32 per row (an AppendTable's crc column):
    a changed objective is named by the Python readers and by uamc check, and a resume of the
    damaged .part refuses it (exit 1) instead of continuing the search from a wrong value."""
    import shutil
    sys.path.insert(0, os.path.join(ROOT, "analysis"))
    import uamc_io

    tuning = os.path.join(ROOT, "tests", "cluster", "data", "mpi_tune.yaml")
    good = tmp_path / "t.h5"
    run(UAMC, "tune", tuning, "-o", str(good), "-q")
    assert uamc_io.damaged_records(h5py.File(good, "r")) == []
    uamc_io.load_tune(str(good))
    part = tmp_path / "r.h5.part"
    shutil.copy(good, part)
    with h5py.File(part, "r+") as f:
        d = f["evaluations/objective"]
        v = d[()]
        v[2] += 1e-9
        d[...] = v
    with pytest.raises(uamc_io.DamagedFileError) as e:
        uamc_io.load_tune(str(part))
    assert "row 2 of /evaluations" in str(e.value)
    r = subprocess.run([UAMC, "check", str(part), "--require", "trials == 4"], capture_output=True, text=True)
    assert r.returncode == 1 and "row 2 of /evaluations" in r.stderr
    r = subprocess.run([UAMC, "tune", tuning, "-o", str(tmp_path / "r.h5"), "--resume", "-q"], capture_output=True, text=True)
    assert r.returncode == 1 and "damaged records" in r.stderr and "row 2 of /evaluations" in r.stderr


def test_report_shows_the_verification_uamc_stored_and_check_gates_the_same_number(campaign, tmp_path):
    d, _, _ = campaign
    v = tmp_path / "v.h5"
    run(UAMC, "run", str(d / "small.yaml"), "-o", str(v), "-q", "--verify", "2")
    out = tmp_path / "report"
    run(PY, os.path.join(ROOT, "analysis", "report.py"), str(v), "-o", str(out))
    summary = json.loads((out / "summary.json").read_text())
    ver = summary["verification"]
    with h5py.File(v) as f:
        g = f["verify"]
        assert ver["trials"] == g["trial_index"][()].tolist()
        largest = float(np.nanmax(g["disagreement/rms_pos_err"][()]))
    assert len(ver["trials"]) == 4 and ver["metrics"]["rms_pos_err"]["max"] == largest
    assert "Verification of the integration" in (out / "index.html").read_text()
    r = run(UAMC, "check", str(v), "--require", f"verify_error(rms_pos_err) <= {largest!r}")
    assert "PASS" in r.stdout


def test_compare_runs_finds_no_disagreement_of_a_file_with_itself_and_some_with_another_integration(campaign, tmp_path):
    d, a, _ = campaign
    r = run(PY, os.path.join(ROOT, "analysis", "compare_runs.py"), str(a), str(a))
    assert "24 trials in both, outcome differs in 0" in r.stdout
    assert all(float(line.split()[1]) == 0.0 for line in r.stdout.splitlines()[1:])
    rk = tmp_path / "rk4.h5"
    camp = tmp_path / "rk4.yaml"
    camp.write_text((d / "small.yaml").read_text().replace("controller.dt: 0.001}", "controller.dt: 0.001, physics.integrator: rk4, physics.substeps: 4}"))
    run(UAMC, "run", str(camp), "-o", str(rk), "-q")
    r = run(PY, os.path.join(ROOT, "analysis", "compare_runs.py"), str(a), str(rk))
    largest = max(float(line.split()[1]) for line in r.stdout.splitlines()[1:])
    assert 0 < largest < 0.05  # two integrations of the same trials: close, not equal
