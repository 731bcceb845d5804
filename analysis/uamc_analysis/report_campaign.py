"""Campaign report (uamc-campaign files): the orchestration of its sections.

A section is a function of this CampaignReport (its file, trial table, options and the
trials the metric statistics use) that adds HTML and summary.json entries to the Report.
They run in the order of ``SECTIONS``; the summary is built last and placed at the top.

To add a section (e.g. a controller comparison): write ``section(ctx)`` in its own module
(ctx is this object: ``ctx.tt``, ``ctx.mask`` = the rows metric statistics use,
``ctx.metrics_on`` = how to say so, ``ctx.rep.figure``/``ctx.rep.section``,
``ctx.rep.summary``), add a method calling it here and its name to ``SECTIONS``.
"""
from __future__ import annotations

import os
import time
from typing import Dict

import numpy as np

from . import report_margins
from . import report_metrics
from . import report_outcomes
from . import report_sensitivity
from . import report_timeseries
from . import report_verify
from .report_checks import run_checks
from .report_compare import cdf_overlay_figure, compare_tables, comparison_html
from .report_metrics import show_ci
from .report_page import Report, esc, fmt, pretty_unit, run_table, table
from .uamc_io import load_campaign


class CampaignReport:
    def __init__(self, args, rep: Report):
        self.a = args
        self.rep = rep
        self.camp = load_campaign(args.file)
        self._checks = None
        self.tt = self.camp.trials
        self.level = args.level
        self.metrics = list(self.tt.metrics)  # the file's metric table order
        self.params = list(self.tt.params.keys())
        self.name = os.path.basename(args.file)
        # The trials metric statistics use: the successful ones, as `uamc check` and the
        # tuner do, unless --all-trials.
        n_ok = int(np.count_nonzero(~self.tt.failed))
        if args.all_trials:
            self.mask = np.ones(len(self.tt), bool)
            self.metrics_on = (f"all {len(self.tt)} completed trials, the "
                               f"{len(self.tt) - n_ok} failed ones included (their metrics "
                               f"stop at the failure time)")
        else:
            self.mask = ~self.tt.failed
            self.metrics_on = (f"{n_ok} successful trials ({len(self.tt) - n_ok} failed "
                               f"trials left out, as uamc check does)")
        self.constant_metrics = report_metrics.constant_metrics(self.tt, self.mask,
                                                                self.metrics)
        ts = self.camp.timeseries
        self.worst_ranking_metric = (ts.worst_metric if ts is not None and ts.worst_metric
                                     else args.worst_metric)
        self.worst_ranking = (f"{self.worst_ranking_metric} over the metric window, failed "
                              f"trials first (earliest failure first)")

    def unit(self, m):
        return self.tt.metric_unit(m)

    def run_section(self):
        at, tt = self.camp.attrs, self.tt
        info = {k: at.get(k) for k in ("format", "format_version", "uamc_version",
                                        "git_revision", "created_utc", "command_line", "seed",
                                        "n_trials", "design", "complete", "wall_time_s",
                                        "threads", "ranks", "shard_index", "shard_count",
                                        "saltelli_n_base", "saltelli_k", "saltelli_layout")
                if k in at}
        info["file"] = self.a.file
        for k in ("campaign_file", "scenario_file"):
            if k in self.camp.texts:
                info[k] = self.camp.texts[k]
        info["n_rows"] = tt.n_rows_total
        info["n_done"] = tt.n_done
        info["n_not_run"] = tt.n_rows_total - tt.n_done
        info["n_parameters"] = len(self.params)
        info["n_metrics"] = len(self.metrics)
        info["campaign_source"] = self.camp.campaign_source
        info["metrics_on"] = self.metrics_on
        self.rep.summary["run"] = info
        keys = ["file", "campaign_file", "scenario_file", "uamc_version", "git_revision",
                "created_utc", "command_line", "seed", "n_trials", "n_done", "n_not_run",
                "design", "saltelli_n_base", "saltelli_k", "saltelli_layout", "complete",
                "wall_time_s", "threads", "ranks", "shard_index", "shard_count",
                "n_parameters", "n_metrics", "metrics_on"]
        body = run_table(info, keys)
        if info["n_not_run"]:
            body += (f'<p class="warn">{info["n_not_run"]} of {info["n_rows"]} trials have '
                     f'not been run (status 0); everything below uses the {tt.n_done} '
                     f'completed trials.</p>')
        body += "<details open><summary>Campaign file as given</summary><pre>" + \
            esc(self.camp.campaign_source or "(not stored)") + "</pre></details>"
        if self.camp.campaign_resolved:
            body += "<details><summary>Resolved campaign</summary><pre>" + \
                esc(self.camp.campaign_resolved) + "</pre></details>"
        if self.camp.base_scenario:
            body += "<details><summary>Base scenario</summary><pre>" + \
                esc(self.camp.base_scenario) + "</pre></details>"
        self.rep.section("run", "What was run", body)

    def worst_section(self):
        tt = self.tt
        m = self.a.worst_metric
        if m not in tt.metrics:
            self.rep.summary["worst"] = {"metric": m, "available": False, "trials": []}
            self.rep.section("worst", "Worst trials", f"<p class=\"warn\">No metric "
                             f"<code>{esc(m)}</code> in the file (available: "
                             f"{esc(', '.join(self.metrics))}).</p>")
            return
        y = tt.metrics[m]
        ok = np.nonzero(np.isfinite(y) & self.mask)[0]
        order = ok[np.argsort(-y[ok], kind="stable")][:self.a.n_worst]
        trials = []
        for r in order:
            i = int(tt.index[r])
            trials.append({"index": i, "value": float(y[r]),
                           "outcome": tt.outcome_name(tt.outcome[r]),
                           "failure_time": float(tt.failure_time[r]),
                           "params": {p: float(tt.params[p][r]) for p in self.params},
                           "replay": f"uamc replay {self.a.file} --trial {i} -o trial_{i}.h5"})
        self.rep.summary["worst"] = {"metric": m, "unit": self.unit(m), "available": True,
                                     "trials": trials}
        hdr = ["trial", f"{esc(m)} [{esc(pretty_unit(self.unit(m)))}]", "outcome",
               "failure time [s]", "replay command"] + [esc(p) for p in self.params]
        rows = [[str(t["index"]), fmt(t["value"]), esc(t["outcome"]), fmt(t["failure_time"]),
                 f"<code>{esc(t['replay'])}</code>"] + [fmt(t["params"][p]) for p in self.params]
                for t in trials]
        body = (f"<p>The {len(trials)} trials with the largest <code>{esc(m)}</code> "
                f"among the {esc(self.metrics_on)} (failed trials: see Outcomes) "
                f"(change with <code>--worst-metric</code>). Plot a replayed trace with "
                f"<code>python3 -m uamc_analysis plot trial_N.h5 -o DIR</code>.</p>")
        body += '<div class="scroll" style="max-width:100%; overflow-x:auto">' + \
            table(hdr, rows) + "</div>"
        self.rep.section("worst", f"Worst trials by {m}", body)

    def compare_section(self):
        other = load_campaign(self.a.compare)
        name_a = os.path.basename(self.a.file)
        name_b = os.path.basename(self.a.compare)
        if name_a == name_b:
            name_a, name_b = "A: " + name_a, "B: " + name_b
        cmp = compare_tables(self.tt, other.trials, self.metrics, self.level, self.a.n_boot,
                             self.a.seed, not self.a.all_trials)
        cmp["file_a"], cmp["file_b"] = self.a.file, self.a.compare
        cmp["name_a"], cmp["name_b"] = name_a, name_b
        cmp["seed_a"], cmp["seed_b"] = self.camp.attrs.get("seed"), other.attrs.get("seed")
        self.rep.summary["comparison"] = cmp
        body = comparison_html(cmp, name_a, name_b, self.unit)
        body += cdf_overlay_figure(self.tt, other.trials, self.metrics, name_a, name_b,
                                   self.rep, "compare_cdf", "Empirical CDFs of every metric, "
                                   "both campaigns (" + ("all completed trials" if
                                   self.a.all_trials else "successful trials") + " of each).",
                                   only_success=not self.a.all_trials)
        self.rep.section("comparison", f"Comparison with {name_b}", body)

    def checks(self) -> Dict:
        """The requirements and signal gates evaluated by uamc check (once)."""
        if self._checks is None:
            self._checks = run_checks(self.a.uamc, self.a.file, self.a.require,
                                      getattr(self.a, "signal", []))
        return self._checks

    def summary_section(self):
        """Key numbers, requirements (evaluated by uamc check) and the trial counts, shown
        at the top of the page."""
        s, tt = self.rep.summary, self.tt
        fs = s["outcomes"]
        checks = self.checks()
        lvl = int(round(100 * self.level))
        keys = [m for m in self.a.key_metrics if m in s.get("metrics", {})]
        key_numbers = {m: {k: s["metrics"][m].get(k) for k in
                           ("n", "median", "p95", "cvar95", "n_censored", "bounds")} |
                       {"p95_ci": s["metrics"][m]["ci"]["p95"], "unit": self.unit(m),
                        "p95_ci_text": show_ci(s["metrics"][m], "p95")}
                       for m in keys}
        s["summary"] = {"n_trials": self.tt.n_rows_total, "n_done": tt.n_done,
                        "n_failed": fs["n_failed"], "failure": fs["statement"],
                        "failure_upper_bound": fs["upper_bound"], "wilson": fs["wilson"],
                        "clopper_pearson": fs["clopper_pearson"],
                        "metrics_on": self.metrics_on, "key_metrics": key_numbers,
                        "checks": checks}
        parts = []
        if checks["requirements"]:
            if checks["evaluated"]:
                verdict = ("<span class=\"pass\">all requirements met</span>"
                           if checks["all_passed"] else
                           "<span class=\"fail\">requirements missed</span>")
                rows = [[f"<code>{esc(r['requirement'])}</code>",
                         f"<span class=\"{'pass' if r['passed'] else 'fail'}\">"
                         f"{'PASS' if r['passed'] else 'FAIL'}</span>",
                         fmt(r.get("value")), f"<code>{esc(r['line'])}</code>"]
                        for r in checks["results"]]
                parts.append(f"<p><b>Requirements</b> (evaluated by <code>uamc check</code>, "
                             f"the same expressions as a CI gate): {verdict}.</p>" +
                             table(["requirement", "result", "value", "uamc check says"],
                                   rows))
            else:
                parts.append(f"<p class=\"warn\"><b>Requirements</b> "
                             f"{esc(', '.join(checks['requirements']))}: "
                             f"{esc(checks['error'])}</p>")
        else:
            parts.append("<p class=\"note\">No requirements given (add <code>--require "
                         "'p95(rms_pos_err) &lt; 0.05'</code> to <code>uamc report</code>; "
                         "they are evaluated by <code>uamc check</code>; <code>--signal</code> gates the "
                         "stored time series and draws the bound).</p>")
        not_run = self.tt.n_rows_total - tt.n_done
        rows = [["trials", f"{tt.n_done} done of {self.tt.n_rows_total}" +
                 (f" (<span class=\"warn\">{not_run} not run</span>)" if not_run else "")],
                ["failures", f"{fs['n_failed']}" + (" (" + ", ".join(
                    f"{esc(k)}: {v['count']}" for k, v in fs.get("reasons", {}).items()) + ")"
                    if fs["n_failed"] else "")],
                ["failure probability", esc(fs["statement"])]]
        for m, k in key_numbers.items():
            u = pretty_unit(k["unit"])
            u = "" if u in ("", "1") else " " + u
            b = k.get("bounds") or {}
            ge = lambda key: "≥ " if b.get(key) == "lower" else ""  # noqa: E731
            rows.append([f"<code>{esc(m)}</code>",
                         f"median {ge('median')}{fmt(k['median'])}{esc(u)}, p95 "
                         f"{ge('p95')}{fmt(k['p95'])}{esc(u)} ({lvl} % CI "
                         f"{k['p95_ci_text']}), CVaR95 {ge('cvar95')}"
                         f"{fmt(k['cvar95'])}{esc(u)}; n = {k['n']}" +
                         (f", {k['n_censored']} censored" if k.get("n_censored") else "")])
        parts.append(table(["", "value"], rows, cls="keynums"))
        parts.append(f"<p class=\"note\">Metric statistics are over the "
                     f"{esc(self.metrics_on)}.</p>")
        self.rep.section("summary", "Summary", "".join(parts), first=True)

    #: the sections, in page order (the summary goes on top)
    SECTIONS = ("run_section", "outcome_section", "metrics_section", "verify_section", "convergence_section",
                "timeseries_section", "sensitivity_section", "margins_section", "worst_section")

    def outcome_section(self):
        report_outcomes.section(self)

    def metrics_section(self):
        report_metrics.section(self)

    def verify_section(self):
        report_verify.section(self)

    def convergence_section(self):
        report_metrics.convergence_section(self)

    def timeseries_section(self):
        report_timeseries.section(self)

    def sensitivity_section(self):
        report_sensitivity.section(self)

    def margins_section(self):
        report_margins.section(self)

    def build(self):
        t0, c0 = time.perf_counter(), time.process_time()
        self.rep.summary["kind"] = "campaign"
        self.rep.summary["settings"] = {
            "level": self.level, "n_boot": self.a.n_boot, "sobol_boot": self.a.sobol_boot,
            "seed": self.a.seed, "worst_metric": self.a.worst_metric,
            "n_worst": self.a.n_worst, "all_trials": self.a.all_trials,
            "max_scatter": self.a.max_scatter, "require": self.a.require}
        for name in self.SECTIONS:
            getattr(self, name)()
        if self.a.compare:
            self.compare_section()
        self.summary_section()
        self.rep.summary["build_time_s"] = time.perf_counter() - t0
        self.rep.summary["build_cpu_s"] = time.process_time() - c0
