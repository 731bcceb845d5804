#!/usr/bin/python3
"""HTML + JSON report of a uamc campaign or tuning file.

Usage:
    /usr/bin/python3 analysis/report.py FILE.h5 -o DIR [--compare OTHER.h5]
        [--require 'p95(rms_pos_err) < 0.05' ...] [--uamc build/release/uamc]
        [--worst-metric rms_pos_err] [--n-worst 10] [--key-metrics a,b,c]
        [--n-boot 2000] [--level 0.95] [--seed 0] [--max-scatter 2000]
        [--all-trials] [--no-nominal] [--png]

Writes DIR/index.html (self-contained: every figure is an embedded base64 PNG) and
DIR/summary.json, which holds every number the HTML shows (README.md in this folder
describes its schema). The file kind is taken from the root attribute ``format``:
``uamc-campaign`` gives a campaign report (report_campaign.py; with ``--compare``: the
paired comparison of two campaigns on the same trials), ``uamc-tune`` a tuning report
(report_tune.py). ``--png`` also writes each figure as DIR/fig_<id>.png.

Exit codes: 0 done, 2 missing/unreadable file, wrong format, or bad arguments.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import controllers  # noqa: E402
from report_campaign import CampaignReport  # noqa: E402
from report_page import Report, clean, fmt, ordered_metrics  # noqa: E402,F401 (re-exported)
from report_tune import TuneReport  # noqa: E402
from uamc_io import DamagedFileError, UamcFileError, file_kind  # noqa: E402

DEFAULT_KEY_METRICS = ("rms_pos_err", "max_pos_err", "rms_yaw_err", "settling_time",
                       "max_tilt")


def build_report(args) -> Report:
    kind = file_kind(args.file)
    if args.compare:
        if kind != "uamc-campaign":
            raise UamcFileError(f"--compare needs campaign files; {args.file} is a {kind} file")
        k2 = file_kind(args.compare)
        if k2 != "uamc-campaign":
            raise UamcFileError(f"--compare: {args.compare} is a {k2} file; expected "
                                f"uamc-campaign")
    if args.reference is not None:  # checked before anything is written
        names = controllers.controller_names(args.file) if kind == "uamc-campaign" else []
        if not names:
            raise UamcFileError(f"--reference {args.reference}: {args.file} is not a paired campaign "
                                f"file (no controllers); expected a file of a campaign with controllers:")
        if args.reference not in names:
            raise UamcFileError(f"--reference {args.reference}: not a controller of this file; "
                                f"expected one of {', '.join(names)}")
    os.makedirs(args.out, exist_ok=True)
    title = ("Campaign report: " if kind == "uamc-campaign" else "Tuning report: ") + \
        os.path.basename(args.file)
    if args.compare:
        title += " vs " + os.path.basename(args.compare)
    rep = Report(args.out, title, write_png=args.png)
    rep.summary["file"] = args.file
    rep.summary["format"] = kind
    rep.summary["generated_utc"] = _dt.datetime.now(_dt.timezone.utc).strftime(
        "%Y-%m-%dT%H:%M:%SZ")
    if kind == "uamc-campaign" and controllers.is_paired(args.file):
        controllers.paired_report(args.file, rep, args.level, args.n_boot, args.seed,
                                  reference=args.reference)  # several controllers
    elif kind == "uamc-campaign":
        CampaignReport(args, rep).build()
    elif kind == "uamc-tune":
        TuneReport(args, rep).build()
    else:
        raise UamcFileError(f"{args.file}: a {kind} file has no report; use "
                            f"analysis/plot_trace.py for traces")
    rep.write()
    return rep


def parse_args(argv=None):
    ap = argparse.ArgumentParser(
        prog="report.py",
        description="HTML + JSON report of a uamc campaign or tuning file.")
    ap.add_argument("file", help="uamc-campaign or uamc-tune HDF5 file")
    ap.add_argument("-o", "--out", default="report", help="output directory (created)")
    ap.add_argument("--compare", metavar="OTHER.h5",
                    help="second campaign on the same trials: paired comparison")
    ap.add_argument("--worst-metric", default="rms_pos_err",
                    help="metric ranking the worst trials (default rms_pos_err)")
    ap.add_argument("--n-worst", type=int, default=10, help="worst trials listed")
    ap.add_argument("--key-metrics", default=",".join(DEFAULT_KEY_METRICS),
                    help="comma-separated metrics for scatter plots and Sobol figures")
    ap.add_argument("--reference", metavar="NAME",
                    help="paired campaign: the controller every other is compared with "
                         "(default: the campaign's first)")
    ap.add_argument("--n-boot", type=int, default=2000, help="bootstrap resamples")
    ap.add_argument("--sobol-boot", type=int, default=1000,
                    help="bootstrap resamples for Sobol indices")
    ap.add_argument("--level", type=float, default=0.95, help="confidence level")
    ap.add_argument("--seed", type=int, default=0, help="seed of the bootstraps")
    ap.add_argument("--max-scatter", type=int, default=2000,
                    help="most points drawn per scatter plot (random subsample)")
    ap.add_argument("--all-trials", action="store_true",
                    help="metric statistics over all trials, failed ones included (their "
                         "metrics stop at the failure time); default: successful trials only, "
                         "as uamc check and the tuner")
    ap.add_argument("--require", action="append", default=[], metavar="EXPR",
                    help="requirement shown in the summary, evaluated by `uamc check` "
                         "(repeatable; needs --uamc)")
    ap.add_argument("--signal", action="append", default=[], metavar="GATE",
                    help="gate on the stored time series, e.g. 'max(pos_err, 5, end) < 0.5', "
                         "evaluated by `uamc check --signal` and its bound drawn on the "
                         "stored trials (repeatable; needs --uamc)")
    ap.add_argument("--uamc", default=os.environ.get("UAMC"), metavar="PATH",
                    help="the uamc binary: evaluates --require (uamc check) and simulates "
                         "the nominal trial (uamc sim); default $UAMC")
    ap.add_argument("--no-nominal", action="store_true",
                    help="do not simulate the nominal trial for the time-series plots")
    ap.add_argument("--png", action="store_true", help="also write DIR/fig_<id>.png")
    args = ap.parse_args(argv)
    args.key_metrics = [m.strip() for m in args.key_metrics.split(",") if m.strip()]
    if not 0 < args.level < 1:
        ap.error("--level must be in (0, 1)")
    if args.uamc and not os.access(args.uamc, os.X_OK):
        ap.error(f"--uamc {args.uamc}: not an executable file")
    if args.n_boot < 10 or args.sobol_boot < 10:
        ap.error("--n-boot and --sobol-boot must be at least 10")
    return args


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        rep = build_report(args)
    except UamcFileError as exc:
        print(f"report.py: error: {exc}", file=sys.stderr)
        return 1 if isinstance(exc, DamagedFileError) else 2
    except OSError as exc:  # a full disk, a read-only folder: one line, exit 1 (docs/GUARANTEES.md)
        where = exc.filename or args.out
        print(f"report.py: error: {where}: cannot write the report: {exc.strerror or exc}", file=sys.stderr)
        return 1
    print(os.path.join(args.out, "index.html"))
    print(os.path.join(args.out, "summary.json"))
    print(f"built in {rep.summary.get('build_time_s', float('nan')):.1f} s "
          f"({rep.summary.get('build_cpu_s', float('nan')):.1f} s CPU)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())

