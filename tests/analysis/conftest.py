"""Shared fixtures of the analysis tests: synthetic uamc files (synthetic.py here)."""
import os
import struct
import zlib

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
ANALYSIS = os.path.join(ROOT, "analysis")
os.environ.setdefault("MPLBACKEND", "Agg")
# The commands the tests run (python3 -m uamc_analysis ...) import the package from the
# source tree, as the pythonpath of pytest.ini (at the root) does for the tests themselves.
os.environ["PYTHONPATH"] = os.pathsep.join(p for p in (ANALYSIS, os.environ.get("PYTHONPATH")) if p)

import synthetic  # noqa: E402

PYTHON = "/usr/bin/python3"


def png_size(path_or_bytes):
    """(width, height) of a PNG after checking its signature, IHDR and every chunk CRC and
    decoding it with matplotlib; raises AssertionError for an invalid image."""
    data = path_or_bytes if isinstance(path_or_bytes, bytes) else \
        open(path_or_bytes, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG signature"
    pos, chunks = 8, []
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        ctype = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        assert zlib.crc32(ctype + body) & 0xFFFFFFFF == crc, f"bad CRC in {ctype!r}"
        chunks.append(ctype)
        pos += 12 + length
    assert chunks[0] == b"IHDR" and chunks[-1] == b"IEND" and b"IDAT" in chunks
    import io
    import matplotlib.image as mpimg
    img = mpimg.imread(io.BytesIO(data), format="png")
    assert img.ndim == 3 and img.shape[0] > 50 and img.shape[1] > 50
    return img.shape[1], img.shape[0]


@pytest.fixture(scope="session")
def files(tmp_path_factory):
    """Synthetic trace, campaign (+ paired other), Saltelli campaign and tuning files."""
    d = tmp_path_factory.mktemp("uamc_files")
    out = {
        "trace": synthetic.write_trace(str(d / "trace.h5"), duration=20.0),
        "trace_failed": synthetic.write_trace(str(d / "trace_failed.h5"), outcome=2,
                                              failure_time=8.0, duration=20.0),
        "campaign": synthetic.write_campaign(str(d / "campaign.h5"), n_trials=400,
                                             n_params=6, n_not_run=15, n_timeseries=20,
                                             n_unknown_series=3, n_worst_rows=4),
        "campaign_other": synthetic.write_campaign(str(d / "campaign_other.h5"),
                                                   n_trials=400, n_params=6, n_not_run=15,
                                                   n_timeseries=20,
                                                   scale={"rms_pos_err": 0.8}),
        "campaign_nots": synthetic.write_campaign(str(d / "campaign_nots.h5"), n_trials=120,
                                                  n_params=4, with_timeseries=False),
        "saltelli": synthetic.write_campaign(str(d / "saltelli.h5"), n_trials=8 * 128,
                                             n_params=6, design="saltelli",
                                             layout="interleaved", n_timeseries=0),
        "saltelli_undeclared": synthetic.write_campaign(
            str(d / "saltelli_undeclared.h5"), n_trials=6 * 64, n_params=4, design="saltelli",
            layout="blocks", n_timeseries=0, declare_saltelli=False),
        "tune": synthetic.write_tune(str(d / "tune.h5"), n_eval=30, n_heldout=150),
        "tune_noheldout": synthetic.write_tune(str(d / "tune_noheldout.h5"), n_eval=12,
                                               with_heldout=False),
    }
    notuamc = d / "plain.h5"
    import h5py
    with h5py.File(notuamc, "w") as f:
        f["x"] = [1.0, 2.0]
    out["plain"] = str(notuamc)
    text = d / "not_hdf5.h5"
    text.write_text("this is not HDF5\n")
    out["not_hdf5"] = str(text)
    return out
