"""``python3 -m uamc_analysis COMMAND [options]``: the analysis commands.

    report   HTML report and summary.json of a campaign or tuning file (report.py)
    plot     the paper-style figures of one trace (plot_trace.py)
    margin   the failure-rate margin of a one-factor sweep (margin.py)
    compare  metric disagreement of two campaigns run on the same trials (compare_runs.py)
    bench    time the campaign report of given files (bench_report.py)

``python3 -m uamc_analysis COMMAND --help`` lists a command's options. Exit codes: 0 done,
1 a damaged file (or a failed comparison or budget), 2 bad input or arguments.
"""
from __future__ import annotations

import importlib
import sys

#: command -> module of this package whose main(argv) runs it
COMMANDS = {"report": "report", "plot": "plot_trace", "margin": "margin",
            "compare": "compare_runs", "bench": "bench_report"}


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if argv else 2
    command = argv[0]
    if command not in COMMANDS:
        print(f"uamc_analysis: error: unknown command '{command}' (expected one of "
              f"{', '.join(COMMANDS)})", file=sys.stderr)
        return 2
    # Imported on demand: `plot` needs no scipy, `compare` no matplotlib.
    module = importlib.import_module(f".{COMMANDS[command]}", __package__)
    return module.main(argv[1:])


if __name__ == "__main__":
    sys.exit(main())
