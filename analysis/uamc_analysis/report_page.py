"""The HTML page of a report and the formatting shared by its sections.

``Report`` collects sections (id, title, HTML) and figures (embedded base64 PNGs, with
``--png`` also DIR/fig_<id>.png) and writes DIR/index.html and DIR/summary.json. The helpers
format numbers (4 significant digits), confidence intervals, p-values, tables and units the
same way in every section.
"""
from __future__ import annotations

import base64
import html
import json
import math
import os
from typing import Dict, List, Optional

import numpy as np

from . import plotstyle as ps

REPORT_VERSION = 2
SUCCESS_COLOR, FAIL_COLOR = "#1f77b4", "#d62728"


def clean(obj):
    """numpy -> JSON-safe Python; NaN and infinities -> None."""
    if isinstance(obj, dict):
        return {str(k): clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return clean(obj.tolist())
    if isinstance(obj, (np.bool_, bool)):
        return bool(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        return v if math.isfinite(v) else None
    return obj


def fmt(x, digits: int = 4) -> str:
    """A number as the report shows it (4 significant digits)."""
    if x is None:
        return "–"
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    try:
        v = float(x)
    except (TypeError, ValueError):
        return html.escape(str(x))
    if not math.isfinite(v):
        return "–"
    if v == 0:
        return "0"
    if abs(v) >= 1e5 or abs(v) < 1e-3:
        return f"{v:.{digits - 1}e}"
    return f"{v:.{digits}g}"


def fmt_ci(ci) -> str:
    if ci is None or len(ci) != 2:
        return "–"
    return f"[{fmt(ci[0])}, {fmt(ci[1])}]"


def fmt_p(p) -> str:
    if p is None or not math.isfinite(float(p)):
        return "–"
    p = float(p)
    return "<1e-300" if p == 0 else f"{p:.2g}"


def stars(p) -> str:
    if p is None or not math.isfinite(float(p)):
        return ""
    return "***" if p < 1e-3 else "**" if p < 1e-2 else "*" if p < 0.05 else ""


def esc(s) -> str:
    return html.escape(str(s))


def table(header: List[str], rows: List[List[str]], cls: str = "", raw: bool = True) -> str:
    """HTML table; cells are HTML already when ``raw`` (numbers via fmt())."""
    h = "".join(f"<th>{c if raw else esc(c)}</th>" for c in header)
    body = "".join("<tr>" + "".join(f"<td>{c if raw else esc(c)}</td>" for c in r) + "</tr>"
                   for r in rows)
    return f'<table class="{cls}"><thead><tr>{h}</tr></thead><tbody>{body}</tbody></table>'


def heat_cell(v, p=None) -> str:
    if v is None or not math.isfinite(float(v)):
        return '<td class="na">–</td>'
    v = float(v)
    a = min(1.0, abs(v))
    rgb = "214,39,40" if v > 0 else "31,119,180"
    tip = f"{v:.4f}" + (f", p = {fmt_p(p)}" if p is not None else "")
    return (f'<td style="background: rgba({rgb},{0.85 * a:.3f}); color: '
            f'{"#fff" if a > 0.65 else "#000"}" title="{tip}">{v:+.2f}{stars(p)}</td>')


CSS = """
body { font-family: -apple-system, 'Segoe UI', Helvetica, Arial, sans-serif; margin: 1.5em auto;
       max-width: 1200px; color: #222; line-height: 1.4; padding: 0 1em; }
h1 { font-size: 1.6em; } h2 { border-bottom: 2px solid #ddd; padding-bottom: .2em; margin-top: 2em; }
table { border-collapse: collapse; margin: .6em 0; font-size: .85em; }
th, td { border: 1px solid #ccc; padding: .2em .5em; text-align: right; }
th { background: #f3f3f3; } td:first-child, th:first-child { text-align: left; }
td.na { color: #aaa; text-align: center; }
table.heat td { text-align: center; min-width: 3.5em; }
pre { background: #f7f7f7; border: 1px solid #ddd; padding: .6em; overflow-x: auto; font-size: .8em; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: .85em; color: #555; }
.note { color: #666; font-size: .85em; } .warn { color: #b00; }
.pass { color: #060; font-weight: bold; } .fail { color: #b00; font-weight: bold; }
.keynums td:first-child { font-weight: bold; }
nav ul { columns: 3; font-size: .9em; } code { font-size: .9em; }
details { margin: .5em 0; } .scroll { max-height: 28em; overflow-y: auto; display: inline-block; }
"""


class Report:
    """Collects sections, figures and the summary of one report."""

    def __init__(self, outdir: str, title: str, write_png: bool = False):
        self.outdir = outdir
        self.title = title
        self.sections: List[tuple] = []
        self.figures: List[Dict] = []
        self.write_png = write_png
        self.summary: Dict = {"report_version": REPORT_VERSION, "figures": []}

    def figure(self, fig, fid: str, caption: str, width: Optional[int] = None) -> str:
        png = ps.png_bytes(fig)
        if self.write_png:
            with open(os.path.join(self.outdir, f"fig_{fid}.png"), "wb") as fh:
                fh.write(png)
        self.summary["figures"].append({"id": fid, "caption": caption})
        b64 = base64.b64encode(png).decode("ascii")
        w = f' style="max-width:{width}px"' if width else ""
        return (f'<figure id="fig_{esc(fid)}"><img alt="{esc(caption)}"{w} '
                f'src="data:image/png;base64,{b64}"><figcaption>{esc(caption)}</figcaption>'
                f'</figure>')

    def section(self, sid: str, title: str, body: str, first: bool = False):
        """Adds a section at the end of the page (at the top with ``first``)."""
        if first:
            self.sections.insert(0, (sid, title, body))
        else:
            self.sections.append((sid, title, body))

    def write(self):
        os.makedirs(self.outdir, exist_ok=True)
        nav = "".join(f'<li><a href="#{sid}">{esc(t)}</a></li>' for sid, t, _ in self.sections)
        body = "".join(f'<h2 id="{sid}">{esc(t)}</h2>\n{b}\n' for sid, t, b in self.sections)
        gen = self.summary.get("generated_utc", "")
        doc = (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
               f"<link rel=\"icon\" href=\"data:,\"><title>{esc(self.title)}</title><style>{CSS}</style></head><body>"
               f"<h1>{esc(self.title)}</h1><p class=\"note\">Generated {esc(gen)} by "
               f"uamc_analysis report; every number here is also in <code>summary.json</code>."
               f"</p><nav><ul>{nav}</ul></nav>{body}</body></html>\n")
        with open(os.path.join(self.outdir, "index.html"), "w", encoding="utf-8") as fh:
            fh.write(doc)
        with open(os.path.join(self.outdir, "summary.json"), "w", encoding="utf-8") as fh:
            json.dump(clean(self.summary), fh, indent=1, allow_nan=False)
            fh.write("\n")


# ----------------------------------------------------------------------------------------
# Shared pieces

def pretty_unit(u: str) -> str:
    return (u or "").replace("^2", "²").replace("^3", "³")


def axis_label(name: str, unit: str) -> str:
    return ps.unit_label(name, pretty_unit(unit))


def wants_log(x) -> bool:
    """Log axis for positive data spanning decades or with a long upper tail."""
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    if x.size < 10 or np.any(x <= 0):
        return False
    lo, med, hi = np.quantile(x, [0.01, 0.5, 0.99])
    return hi / lo > 100 or x.max() / med > 5


def run_table(attrs: Dict, keys) -> str:
    rows = []
    for k in keys:
        if k in attrs:
            v = attrs[k]
            rows.append([esc(k), fmt(v) if isinstance(v, (int, float)) else esc(v)])
    return table(["attribute", "value"], rows)


