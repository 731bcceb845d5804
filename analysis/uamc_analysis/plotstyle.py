"""Shared matplotlib setup for the uamc analysis scripts (Agg backend, no display)."""
from __future__ import annotations

import io
import os

import matplotlib

matplotlib.use("Agg")  # before pyplot: the scripts never open a window
import matplotlib.pyplot as plt

AXIS_COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")
REF_STYLE = dict(color="k", linestyle="--", linewidth=1.0)
FAIL_STYLE = dict(color="#d62728", linestyle=":", linewidth=1.2)

plt.rcParams.update({
    "figure.dpi": 100,
    "savefig.dpi": 110,
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "lines.linewidth": 1.2,
    "figure.constrained_layout.use": True,
    "path.simplify": True,
    "agg.path.chunksize": 20000,
})


def save(fig, path: str, dpi=None) -> str:
    """Save a figure as PNG and close it; returns the path."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, format="png", dpi=dpi)
    plt.close(fig)
    return path


def png_bytes(fig, dpi=None) -> bytes:
    """Render a figure to PNG bytes and close it."""
    buf = io.BytesIO()
    # zlib level 1: ~2x faster than the default 6 for ~30 % larger files
    fig.savefig(buf, format="png", dpi=dpi, pil_kwargs={"compress_level": 1})
    plt.close(fig)
    return buf.getvalue()


def unit_label(name: str, unit: str) -> str:
    unit = (unit or "").strip()
    if not unit or unit == "1":
        return name
    return f"{name} [{unit}]"


def legend_above(ax, ncol=4, **kw):
    """Legend in a strip above the axes' top right corner (never over the data)."""
    return ax.legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=ncol,
                     frameon=False, borderaxespad=0.1, handlelength=1.8, **kw)


def logscale(ax, which: str = "x"):
    """Log scale labelled 1-2-5 (plain numbers) over up to four decades, decades beyond;
    no minor labels (matplotlib's overlap on narrow axes). Call after plotting."""
    import math

    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
    axis = ax.xaxis if which == "x" else ax.yaxis
    (ax.set_xscale if which == "x" else ax.set_yscale)("log")
    lo, hi = ax.get_xlim() if which == "x" else ax.get_ylim()
    decades = math.log10(hi / lo) if lo > 0 and hi > lo else 10
    subs = (1.0, 2.0, 5.0) if decades <= 2.5 else (1.0, 3.0) if decades <= 4 else (1.0,)
    axis.set_major_locator(LogLocator(base=10, subs=subs))
    if decades <= 4:
        axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(NullFormatter())
