"""uamc_analysis plot (plot_trace.py): the paper-style figures of one trace."""
import os
import subprocess

import pytest

from uamc_analysis import plot_trace
import synthetic
from conftest import PYTHON, png_size

ALL = ["a_pose.png", "b_position_error.png", "c_df_a.png", "d_dtau.png", "e_Jv.png",
       "f_inputs.png", "lyapunov.png", "arm.png", "xy.png"]


def test_plot_trace_writes_every_paper_figure_as_a_valid_png(files, tmp_path):
    out = tmp_path / "fig"
    assert plot_trace.main([files["trace"], "-o", str(out), "--t-max", "15"]) == 0
    assert sorted(os.listdir(out)) == sorted(ALL)
    for name in ALL:
        w, h = png_size(str(out / name))
        assert w >= 500 and h >= 300, name


def test_plot_trace_of_a_failed_run(files, tmp_path):
    files_written = plot_trace.plot_trace(files["trace_failed"], str(tmp_path))
    assert sorted(os.path.basename(f) for f in files_written) == sorted(ALL)


def test_plot_trace_draws_only_what_the_trace_has(tmp_path):
    p = synthetic.write_trace(str(tmp_path / "partial.h5"), signals=["p", "p_d", "a_hat"],
                              with_scenario=False)
    written = plot_trace.plot_trace(p, str(tmp_path / "out"))
    assert sorted(os.path.basename(f) for f in written) == \
        ["a_pose.png", "b_position_error.png", "c_df_a.png", "xy.png"]


def test_true_a_follows_the_scenario_masses_and_the_payload(tmp_path):
    p = synthetic.write_trace(str(tmp_path / "pp.h5"), mass=1.8, link_masses=(0.1, 0.1, 0.1),
                              payload_period=(5.0, 10.0), duration=15.0)
    tp = plot_trace.TracePlotter(plot_trace.load_trace(p), str(tmp_path))
    a = tp.true_a()
    t = tp.tt
    assert a[t < 5].max() == pytest.approx(1 / 2.1)
    assert a[(t >= 5) & (t < 10)].min() == pytest.approx(1 / 2.2)


def run_cli(*args):
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([PYTHON, "-m", "uamc_analysis", "plot", *args],
                          capture_output=True, text=True, env=env, timeout=300)


def test_plot_trace_cli_exit_2_on_missing_file(tmp_path):
    r = run_cli(str(tmp_path / "missing.h5"), "-o", str(tmp_path))
    assert r.returncode == 2 and "no such file" in r.stderr


def test_plot_trace_cli_exit_2_on_wrong_format(files, tmp_path):
    r = run_cli(files["campaign"], "-o", str(tmp_path))
    assert r.returncode == 2 and "expected uamc-trace" in r.stderr
    r = run_cli(files["not_hdf5"], "-o", str(tmp_path))
    assert r.returncode == 2 and "not a readable HDF5" in r.stderr


def test_plot_trace_cli_exit_2_on_a_trace_without_signals(tmp_path):
    p = synthetic.write_trace(str(tmp_path / "nots.h5"), with_timeseries=False)
    r = run_cli(p, "-o", str(tmp_path / "o"))
    assert r.returncode == 2 and "no /timeseries" in r.stderr


def test_plot_trace_cli_runs_as_a_program(files, tmp_path):
    r = run_cli(files["trace"], "-o", str(tmp_path / "cli"))
    assert r.returncode == 0, r.stderr
    assert len(r.stdout.split()) == len(ALL)
