"""Requirements and signal gates of a campaign report, evaluated by `uamc check` itself.

The report does not re-implement the requirement or gate grammar: it runs
``UAMC check FILE --require R ... --signal G ... --gate-geometry`` and shows each line it
prints ("PASS p95(rms_pos_err) = 0.031 < 0.05"), so the report and a CI gate can never
disagree. For a gate, the parsed gate (signal, window, bound or envelope) comes from the
``GATE {json}`` lines of ``--gate-geometry``, and report_gates.py draws that bound.
"""
from __future__ import annotations

import json
import re
import subprocess
from typing import Dict, List, Optional

# "PASS p95(rms_pos_err) = 0.031 < 0.05", optionally followed by a note in parentheses, e.g.
# "(censored: 3 of 40 trials did not settle ...)" (src/stats/stat_expr.h)
_LINE = re.compile(r"^(PASS|FAIL)\s+(.+?)\s+=\s+(\S+)\s+(<=|>=|==|!=|<|>)\s+(\S+)(?:\s+\((.*)\))?\s*$")
# A gate's line: "PASS G: value V at t = T s ..." or "... worst margin y - bound = V at t = T s"
_GATE_VALUE = re.compile(r":\s+(?:value|worst margin y - bound =)\s+(\S+)(?:\s+at t = (\S+) s)?")
_GATE_TRIAL = re.compile(r"trials?: trial (\d+)\)\s*$")


def run_checks(uamc: Optional[str], path: str, requirements: List[str],
               gates: List[str] = ()) -> Dict:
    """{requirements, gates, evaluated, all_passed, results [{requirement, expression,
    passed, value, op, bound, line} and for a gate {gate: True, geometry, value, t,
    worst_trial}], error, command}. ``error`` explains why nothing was evaluated (no
    binary, or `uamc check` refused the file, a requirement or a gate: exit 2)."""
    gates = list(gates)
    out: Dict = {"requirements": list(requirements) + gates, "gates": gates,
                 "evaluated": False, "all_passed": None,
                 "results": [], "error": None, "command": None}
    if not requirements and not gates:
        return out
    if not uamc:
        out["error"] = ("not evaluated: the report needs the uamc binary to run `uamc check` "
                        "(pass --uamc PATH, or run `uamc report ... -- --require ...`)")
        return out
    cmd = [uamc, "check", path]
    for r in requirements:
        cmd += ["--require", r]
    for g in gates:
        cmd += ["--signal", g]
    if gates:
        cmd.append("--gate-geometry")
    out["command"] = cmd
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    except (OSError, subprocess.TimeoutExpired) as exc:
        out["error"] = f"`uamc check` could not run: {exc}"
        return out
    # one PASS/FAIL line per requirement, then a verdict line
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith(("PASS ", "FAIL "))]
    geometry = [json.loads(ln[5:]) for ln in proc.stdout.splitlines() if ln.startswith("GATE ")]
    if proc.returncode not in (0, 1) or len(lines) != len(out["requirements"]) or \
            len(geometry) != len(gates):
        msg = (proc.stderr.strip() or proc.stdout.strip() or f"exit code {proc.returncode}")
        out["error"] = f"`uamc check` exited {proc.returncode}: {msg}"
        return out
    for k, (req, ln) in enumerate(zip(out["requirements"], lines)):
        res = {"requirement": req, "line": ln.strip(), "passed": ln.startswith("PASS")}
        if k < len(requirements):
            m = _LINE.match(ln.strip())
            if m:
                res.update(expression=m.group(2), value=_num(m.group(3)), op=m.group(4),
                           bound=_num(m.group(5)), note=m.group(6))
        else:
            res.update(gate=True, geometry=geometry[k - len(requirements)])
            m = _GATE_VALUE.search(ln)
            res["value"] = _num(m.group(1)) if m else None
            res["t"] = _num(m.group(2)) if m and m.group(2) else None
            m = _GATE_TRIAL.search(ln.strip())
            res["worst_trial"] = int(m.group(1)) if m else None
        out["results"].append(res)
    out["evaluated"] = True
    out["all_passed"] = proc.returncode == 0 and all(r["passed"] for r in out["results"])
    return out


def _num(text: str):
    try:
        return float(text)
    except ValueError:
        return text
