"""The HDF5 readers of uamc_analysis (uamc_io, uamc_file, uamc_tune_io) on files in the docs/FORMAT.md layouts."""
import h5py
import numpy as np
import pytest

import synthetic
from uamc_analysis import uamc_io as io
from uamc_analysis import uamc_tune_io


def test_trace_reader_returns_every_signal_metric_and_outcome(files):
    tr = io.load_trace(files["trace"])
    assert tr.attrs["format"] == "uamc-trace" and tr.attrs["format_version"] == 1
    assert set(synthetic.SIGNAL_META) <= set(tr.signals)
    n = tr.signals["t"].size
    assert tr.signals["p"].shape == (n, 3) and tr.signals["J_v_hat"].shape == (n, 6)
    assert tr.signal_meta["p"]["unit"] == "m" and tr.signal_meta["p"]["frame"] == "W"
    assert list(tr.metrics) == list(synthetic.METRIC_UNITS)  # the file's order (names)
    assert tr.metric_units == synthetic.METRIC_UNITS       # the units the file states
    assert tr.outcome == 0 and tr.outcome_name == "success" and tr.succeeded
    assert 'name: "figure8_moving_arm"' in tr.scenario


def test_failed_trace_carries_reason_and_time(files):
    tr = io.load_trace(files["trace_failed"])
    assert tr.outcome == 2 and tr.outcome_name == "tilt_limit"
    assert tr.failure_time == pytest.approx(8.0)
    assert "tilt_limit" in tr.failure_reason
    assert tr.signals["t"][-1] <= 8.0


def test_trace_without_timeseries_or_metrics_is_tolerated(tmp_path):
    p = str(tmp_path / "bare.h5")
    with h5py.File(p, "w") as f:
        f.attrs["format"] = "uamc-trace"
    tr = io.load_trace(p)
    assert tr.signals == {} and tr.metrics == {} and tr.scenario == ""


def test_campaign_reader_keeps_only_completed_rows(files):
    c = io.load_campaign(files["campaign"])
    t = c.trials
    assert t.n_rows_total == 400 and t.n_done == 385 and len(t) == 385
    assert t.index.tolist() == list(range(385))
    assert len(t.params) == 6 and "vehicle.mass" in t.params
    assert list(t.metrics) == list(synthetic.METRIC_UNITS)  # the file's order, not sorted
    assert {m: t.metric_unit(m) for m in t.metrics} == synthetic.METRIC_UNITS
    assert all(np.all(np.isfinite(v)) for v in t.metrics.values())
    assert t.outcome_names[:3] == ["success", "non_finite_state", "tilt_limit"]
    assert t.metric_unit("rms_pos_err") == "m" and t.param_unit("vehicle.mass") == "kg"
    assert c.attrs["seed"] == 1 and c.design == "monte_carlo"
    # 20 every-n-th rows and 4 worst-k rows; the 3 worst-k rows with trial_index -1 (not
    # yet known) are dropped
    ts = c.timeseries
    assert ts is not None and ts.signals["pos_err"].shape[0] == 24
    assert np.all(ts.trial_index >= 0)
    assert (ts.every_nth, ts.worst_k, ts.worst_metric) == (19, 7, "rms_pos_err")
    assert ts.unbiased.tolist() == [True] * 20 + [False] * 4
    assert ts.trial_index[:20].tolist() == list(range(0, 20 * 19, 19))
    assert c.design_dims == list(t.params) or set(c.design_dims) == set(t.params)
    assert c.texts["campaign_file"] == "campaigns/synthetic.yaml"
    every = io.load_campaign(files["campaign"], only_done=False).trials
    assert len(every) == 400 and np.all(every.outcome[385:] == 8)


def test_timeseries_selection_attribute_is_parsed():
    assert io.parse_selection("every_nth=10; worst_k=5 by max_tilt") == \
        {"every_nth": 10, "worst_k": 5, "worst_metric": "max_tilt"}
    assert io.parse_selection("worst_k=2 by rms_pos_err") == \
        {"every_nth": 0, "worst_k": 2, "worst_metric": "rms_pos_err"}
    assert io.parse_selection("") == {"every_nth": 0, "worst_k": 0, "worst_metric": ""}


def test_campaign_without_timeseries_reads(files):
    c = io.load_campaign(files["campaign_nots"])
    assert c.timeseries is None and len(c.trials) == 120


def test_tune_reader(files):
    tu = uamc_tune_io.load_tune(files["tune"])
    assert tu.n_evaluations == 30 and len(tu.gains) == 8
    assert tu.gain_bounds("k4") == (1.0, 30.0)
    assert tu.start_gains()["k4"] == 7.0
    assert set(tu.constraints) == {"failure_rate_max", "max_tilt_p99"}
    assert set(tu.heldout) == {"start", "best"}
    assert "p95_rms_pos_err.heldout_best" in tu.heldout_comparison
    b = tu.best_evaluation()
    assert tu.feasible()[b]
    assert uamc_tune_io.load_tune(files["tune_noheldout"]).heldout == {}


@pytest.mark.parametrize("key,expected", [("trace", "uamc-trace"),
                                          ("campaign", "uamc-campaign"),
                                          ("tune", "uamc-tune")])
def test_file_kind_is_the_format_attribute(files, key, expected):
    assert io.file_kind(files[key]) == expected


def test_missing_plain_and_wrong_kind_files_raise_a_clear_error(files, tmp_path):
    with pytest.raises(io.UamcFileError, match="no such file"):
        io.load_trace(str(tmp_path / "missing.h5"))
    with pytest.raises(io.UamcFileError, match="not a readable HDF5"):
        io.load_campaign(files["not_hdf5"])
    with pytest.raises(io.UamcFileError, match="root attribute 'format'"):
        io.load_campaign(files["plain"])
    with pytest.raises(io.UamcFileError, match="is a uamc-campaign file; expected uamc-trace"):
        io.load_trace(files["campaign"])


def test_derived_facts_are_read_from_the_file_not_from_the_scenario_text(tmp_path):
    p = synthetic.write_trace(str(tmp_path / "t.h5"), duration=2.0)
    with h5py.File(p, "a") as f:  # facts that no scenario text would give
        f["derived"].attrs["a_true"] = 0.625
        f["derived"].attrs["a_true_payload_attached"] = 0.5
        f["derived"].attrs["metric_window_start"] = 0.5
    d = io.load_trace(p).derived
    assert d.a_true == 0.625 and d.model_mass == pytest.approx(1.6)
    assert d.a_true_payload_attached == 0.5
    assert d.metric_window_start == 0.5 and d.metric_window_end == 2.0
    assert d.scenario_name == "figure8_moving_arm"


def test_a_file_without_derived_facts_reads_with_none_for_them(tmp_path):
    p = synthetic.write_trace(str(tmp_path / "t.h5"), duration=2.0)
    with h5py.File(p, "a") as f:
        del f["derived"]
    d = io.load_trace(p).derived
    assert d.a_true is None and d.model_mass is None and d.metric_window_end is None
    assert d.scenario_name is None
