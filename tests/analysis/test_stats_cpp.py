"""analysis/stats.py against uamc's C++ statistics, bit for bit: the report's percentiles,
mean, CVaR and quantile intervals are `uamc check`'s (one definition, computed twice in the
same order). The C++ side is tests/stats/stats_tool.cpp (uamc_stats_tool)."""
import os
import subprocess

import numpy as np
import pytest

import stats as S

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def tool():
    build = os.environ.get("UAMC_BINARY_DIR")
    path = os.path.join(build or os.path.join(ROOT, "build", "ci"), "tests", "stats",
                        "uamc_stats_tool")
    if not os.path.exists(path):
        if build:   # under ctest the tool is built with everything else: its absence is a bug
            pytest.fail(f"{path} is missing")
        pytest.skip("uamc_stats_tool not built")
    return path


def run(lines):
    out = subprocess.run([tool()], input="\n".join(lines) + "\n", capture_output=True,
                         text=True, check=True, timeout=600).stdout.splitlines()
    assert len(out) == len(lines)
    return out


def test_quantile_ranks_are_the_same_integers():
    ns = list(range(1, 401)) + [500, 1000, 2000, 5000, 20000]
    grid = [(n, q, c, two) for n in ns for q in (0.05, 0.1, 0.5, 0.9, 0.95, 0.99)
            for c in (0.9, 0.95, 0.99) for two in (0, 1)]
    out = run([f"ranks {n} {q!r} {c!r} {two}" for n, q, c, two in grid])
    bad = [(g, o) for g, o in zip(grid, out)
           if tuple(map(int, o.split())) != S.quantile_ranks(g[0], g[1], g[2], bool(g[3]))]
    assert not bad, bad[:5]


def samples():
    rng = np.random.default_rng(2024)
    out = [[0.8702, 1.0114, 0.9531, 1.11601, 0.9978, 1.0802],   # few trials, CVaR case
           [3.0], [1.0, 2.0], [2.0, 2.0, 2.0, 5.0], list(np.repeat([1.0, 2.0, 3.0], 7))]
    for n in (5, 19, 20, 21, 50, 73, 200, 1001):
        out.append(rng.lognormal(-3, 0.4, n).tolist())
        out.append(rng.normal(0, 1, n).tolist())
        out.append(np.round(rng.uniform(0, 10, n), 1).tolist())   # ties
    return out


NAMES = ["mean", "median", "p5", "p95", "p99", "p99.9", "cvar95", "cvar90", "cvar99",
         "cvar50", "min", "max"]


def python_stat(name, x):
    if name == "mean":
        return S.mean(x)
    if name == "median":
        return S.percentile(x, 50.0)
    if name in ("min", "max"):
        return float(getattr(np, name)(x))
    if name.startswith("cvar"):
        return S.cvar(x, float(name[4:]) / 100.0)
    return S.percentile(x, float(name[1:]))


def test_statistics_are_the_same_bits():
    cases = [(name, x) for x in samples() for name in NAMES]
    out = run([f"stat {name} " + " ".join(float(v).hex() for v in x) for name, x in cases])
    bad = [(name, len(x), o, python_stat(name, x).hex()) for (name, x), o in zip(cases, out)
           if float.fromhex(o) != python_stat(name, x)
           or float.fromhex(o).hex() != python_stat(name, x).hex()]
    assert not bad, bad[:5]


def test_the_reports_quantile_intervals_are_checks():
    cases = [(q, x) for x in samples() for q in (0.05, 0.5, 0.95, 0.99)]
    out = run([f"interval {q!r} 0.95 " + " ".join(float(v).hex() for v in x) for q, x in cases])
    for (q, x), o in zip(cases, out):
        lo, hi = (float.fromhex(v) for v in o.split())
        d = S.describe(x)
        key = {0.05: "p5", 0.5: "median", 0.95: "p95", 0.99: "p99"}[q]
        py = d["ci"][key]
        assert (lo if np.isfinite(lo) else None) == py[0], (q, len(x))
        assert (hi if np.isfinite(hi) else None) == py[1], (q, len(x))
        # and the point value the report prints is the one check prints
        assert d[key] == python_stat({0.05: "p5", 0.5: "median", 0.95: "p95",
                                      0.99: "p99"}[q], x)
