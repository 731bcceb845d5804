"""Tuning report (uamc-tune files): convergence of the search, the gains tried, the Pareto
front of a weighted sweep (``pareto:``), the race of a grid (``racing:``), and the held-out
comparison of the start and the best gains."""
from __future__ import annotations

import time
from typing import Dict

import numpy as np

from . import plotstyle as ps
from .plotstyle import plt
from . import stats as S
from .report_compare import cdf_overlay_figure, compare_tables, comparison_html
from .report_page import (FAIL_COLOR, SUCCESS_COLOR, Report, esc, fmt, fmt_ci,
                         pretty_unit, run_table, table)
from .uamc_tune_io import load_tune


def non_dominated_pairs(err: np.ndarray, eff: np.ndarray):
    """The sorted distinct (error, effort) pairs that no other pair dominates (both
    minimised: <= in both and < in one)."""
    pts = sorted(set(zip(err.tolist(), eff.tolist())))
    return [p for p in pts
            if not any(q[0] <= p[0] and q[1] <= p[1] and q != p for q in pts)]


class TuneReport:
    def __init__(self, args, rep: Report):
        self.a = args
        self.rep = rep
        self.tu = load_tune(args.file)
        self.level = args.level

    def run_section(self):
        at = self.tu.attrs
        info = {k: at.get(k) for k in ("format", "format_version", "uamc_version",
                                        "git_revision", "created_utc", "command_line",
                                        "algorithm", "seed", "n_evaluations",
                                        "best_evaluation")}
        info["file"] = self.a.file
        info["n_evaluations_stored"] = self.tu.n_evaluations
        info["gains"] = list(self.tu.gains)
        info["constraints"] = list(self.tu.constraints)
        if self.tu.wall_time_s is not None:
            info["wall_time_s_total"] = float(np.nansum(self.tu.wall_time_s))
        info["tune_source"] = self.tu.tune_source
        info["campaign_source"] = self.tu.campaign_source
        self.rep.summary["run"] = info
        body = run_table(info, ["file", "uamc_version", "git_revision", "created_utc",
                                "command_line", "algorithm", "seed", "n_evaluations",
                                "n_evaluations_stored", "best_evaluation",
                                "wall_time_s_total"])
        for key, label in (("tune_source", "Tuning file as given"),
                           ("campaign_source", "Campaign of the tuning trials"),
                           ("base_scenario", "Base scenario")):
            text = getattr(self.tu, key)
            if text:
                body += f"<details{' open' if key == 'tune_source' else ''}><summary>{label}" \
                        f"</summary><pre>{esc(text)}</pre></details>"
        self.rep.section("run", "What was run", body)

    def convergence_section(self):
        tu = self.tu
        feas = tu.feasible()
        best_so_far = S.running_best(tu.objective, feas)
        bi = tu.best_evaluation()
        ev = {"index": tu.index, "objective": tu.objective, "feasible": feas,
              "best_so_far": best_so_far, "constraints": tu.constraints, "stats": tu.stats,
              "wall_time_s": tu.wall_time_s}
        unit = pretty_unit(tu.meta.get("objective", {}).get("unit", ""))
        ev["objective_unit"] = tu.meta.get("objective", {}).get("unit", "")
        ev["objective_description"] = tu.meta.get("objective", {}).get("description", "")
        self.rep.summary["evaluations"] = ev
        self.rep.summary["best"] = {"row": bi, "evaluation": int(tu.index[bi]),
                                    "objective": float(tu.objective[bi]),
                                    "feasible": bool(feas[bi]),
                                    "n_feasible": int(feas.sum())}
        nc = len(tu.constraints)
        fig, axes = plt.subplots(1 + nc, 1, sharex=True, figsize=(8.5, 3.2 + 1.8 * nc),
                                 squeeze=False, gridspec_kw=dict(height_ratios=[2] + [1] * nc))
        ax = axes[0, 0]
        e = tu.index
        ax.plot(e[feas], tu.objective[feas], "o", ms=4, color=SUCCESS_COLOR, label="feasible")
        if (~feas).any():
            ax.plot(e[~feas], tu.objective[~feas], "x", ms=5, color=FAIL_COLOR,
                    label="infeasible")
        ax.step(e, best_so_far, where="post", color="k", lw=1.4, label="best feasible so far")
        ax.plot(e[bi], tu.objective[bi], "*", ms=13, color="#ff7f0e", label="best")
        ax.set_ylabel("objective" + (f" [{unit}]" if unit and unit != "1" else ""))
        if ev["objective_description"]:
            ax.set_title(ev["objective_description"][:70], loc="left", fontsize=9)
        obj = tu.objective[np.isfinite(tu.objective)]
        if obj.size and np.all(obj > 0) and obj.max() / obj.min() > 30:
            ps.logscale(ax, "y")
        ps.legend_above(ax, ncol=4)
        for k, (name, c) in enumerate(tu.constraints.items()):
            a2 = axes[1 + k, 0]
            a2.plot(e, c, ".-", ms=3, lw=0.8, color="#555")
            a2.axhline(0, **ps.FAIL_STYLE)
            top = a2.get_ylim()[1]
            if top > 0:
                a2.axhspan(0, top, color=FAIL_COLOR, alpha=0.06, lw=0)
                a2.set_ylim(top=top)
            cu = pretty_unit(tu.meta.get("constraints/" + name, {}).get("unit", ""))
            a2.set_ylabel(f"{name}" + (f" [{cu}]" if cu and cu != "1" else "") + "\n(≤ 0 ok)")
        axes[-1, 0].set_xlabel("evaluation")
        body = (f"<p>Objective: {esc(ev['objective_description'] or 'objective')}"
                f"{' [' + esc(unit) + ']' if unit and unit != '1' else ''}. "
                f"{tu.n_evaluations} evaluations, {int(feas.sum())} feasible (every "
                f"constraint ≤ 0). Best: evaluation {int(tu.index[bi])}, objective "
                f"{fmt(tu.objective[bi])}.</p>")
        body += self.rep.figure(fig, "convergence", "Objective per evaluation with the best "
                                "feasible value so far, and each constraint (≤ 0 satisfied).")
        hdr = ["evaluation", "objective", "best so far", "feasible"] + \
            [esc(c) for c in tu.constraints] + [esc(s) for s in tu.stats] + \
            (["wall time [s]"] if tu.wall_time_s is not None else [])
        rows = []
        for r in range(tu.n_evaluations):
            row = [str(int(tu.index[r])) + (" ★" if r == bi else ""), fmt(tu.objective[r]),
                   fmt(best_so_far[r]), "yes" if feas[r] else "<b>no</b>"]
            row += [fmt(c[r]) for c in tu.constraints.values()]
            row += [fmt(s[r]) for s in tu.stats.values()]
            if tu.wall_time_s is not None:
                row.append(fmt(tu.wall_time_s[r]))
            rows.append(row)
        body += "<details><summary>Every evaluation</summary><div class=\"scroll\">" + \
            table(hdr, rows) + "</div></details>"
        self.rep.section("convergence", "Convergence", body)

    def gains_section(self):
        tu = self.tu
        names = list(tu.gains)
        if not names:
            self.rep.summary["gains"] = None
            self.rep.section("gains", "Gains", "<p>No gains stored.</p>")
            return
        bi = tu.best_evaluation()
        start = tu.start_gains()
        G = np.column_stack([tu.gains[n] for n in names])
        bounds = [tu.gain_bounds(n) for n in names]
        use_log = np.all(G[np.isfinite(G)] > 0) and all(
            b is None or b[0] > 0 for b in bounds)
        info = {}
        Z = np.empty_like(G)
        how = []
        for j, n in enumerate(names):
            b = bounds[j]
            col = G[:, j]
            if b is not None:
                lo, hi = b
                src = "bounds"
            else:
                lo, hi = np.nanmin(col), np.nanmax(col)
                src = "range tried"
            f = (np.log if use_log and lo > 0 else (lambda v: v))
            span = f(hi) - f(lo) if hi > lo else 1.0
            Z[:, j] = (f(col) - f(lo)) / span
            how.append(src)
            info[n] = {"lower": b[0] if b else None, "upper": b[1] if b else None,
                       "start": start[n], "best": float(G[bi, j]),
                       "ratio_best_start": float(G[bi, j] / start[n]) if start[n] else None,
                       "min_tried": float(np.nanmin(col)), "max_tried": float(np.nanmax(col)),
                       "normalised_by": src}
        self.rep.summary["gains"] = {"names": names, "log_scale": bool(use_log),
                                     "best_row": bi, "per_gain": info}
        fig, ax = plt.subplots(figsize=(max(7.0, 1.1 * len(names) + 2), 4.2))
        x = np.arange(len(names))
        obj = tu.objective
        finite = np.isfinite(obj)
        vmin, vmax = (np.nanmin(obj[finite]), np.nanmax(obj[finite])) if finite.any() else (0, 1)
        cmap = plt.get_cmap("viridis_r")
        norm = plt.Normalize(vmin, vmax)
        order = np.argsort(-np.nan_to_num(obj, nan=np.inf))  # worst first, best drawn last
        for r in order:
            col = cmap(norm(obj[r])) if np.isfinite(obj[r]) else "0.7"
            ax.plot(x, Z[r], color=col, lw=0.8, alpha=0.6)
        zs = np.array([(np.log(start[n]) if use_log and start[n] > 0 else start[n])
                       for n in names])
        lo_f = np.array([(np.log(bounds[j][0]) if use_log else bounds[j][0]) if bounds[j]
                         else (np.log(np.nanmin(G[:, j])) if use_log else np.nanmin(G[:, j]))
                         for j in range(len(names))])
        hi_f = np.array([(np.log(bounds[j][1]) if use_log else bounds[j][1]) if bounds[j]
                         else (np.log(np.nanmax(G[:, j])) if use_log else np.nanmax(G[:, j]))
                         for j in range(len(names))])
        span = np.where(hi_f > lo_f, hi_f - lo_f, 1.0)
        ax.plot(x, (zs - lo_f) / span, "k--", lw=2, marker="s", ms=5, label="start")
        ax.plot(x, Z[bi], color="#ff7f0e", lw=2.5, marker="o", ms=6, label="best")
        sm = plt.cm.ScalarMappable(cmap=cmap, norm=norm)
        fig.colorbar(sm, ax=ax, label="objective", pad=0.01)
        ax.set_xticks(x)
        ax.set_xticklabels(names)
        for j in x:
            ax.axvline(j, color="0.75", lw=0.6, zorder=0)
        ax.set_ylim(-0.05, 1.05)
        ax.set_ylabel(("log-scaled, " if use_log else "") + "normalised gain\n"
                      "(0 = lower, 1 = upper bound)")
        ps.legend_above(ax, ncol=2)
        body = self.rep.figure(fig, "gains", "Parallel coordinates of the gains tried, coloured "
                               "by objective; best (orange) and start (black dashed). "
                               "Normalised by " + ", ".join(sorted(set(how))) +
                               (" on a log scale." if use_log else "."))
        for n in names:
            info[n]["unit"] = str(tu.gain_meta.get(n, {}).get("unit", ""))
        rows = [[esc(n), esc(pretty_unit(info[n]["unit"])), fmt(info[n]["lower"]),
                 fmt(info[n]["upper"]), fmt(info[n]["start"]),
                 fmt(info[n]["best"]), fmt(info[n]["ratio_best_start"]),
                 fmt(info[n]["min_tried"]), fmt(info[n]["max_tried"])] for n in names]
        body += table(["gain", "unit", "lower bound", "upper bound", "start", "best",
                       "best / start", "min tried", "max tried"], rows)
        self.rep.section("gains", "Gains: best against start", body)

    def heldout_section(self):
        tu = self.tu
        out = {"file_comparison": tu.heldout_comparison, "recomputed": None}
        body = ""
        if tu.heldout_comparison:
            groups: Dict[str, Dict] = {}
            for k, v in tu.heldout_comparison.items():
                stat, _, field = k.partition(".")
                if not field:
                    stat, field = k, "value"
                groups.setdefault(stat, {})[field] = v
            fields = []
            for g in groups.values():
                fields += [f for f in g if f not in fields]
            rows = []
            for stat, g in groups.items():
                row = [esc(stat)]
                for f in fields:
                    v = g.get(f)
                    if isinstance(v, list) and len(v) == 2:
                        row.append(fmt_ci(v))
                    elif isinstance(v, list):
                        row.append(", ".join(fmt(x) for x in v))
                    elif isinstance(v, (int, float)):
                        row.append(fmt(v))
                    else:
                        row.append(esc(v) if v is not None else "–")
                rows.append(row)
            body += "<h3>As written by uamc tune (/heldout/comparison)</h3>" + \
                table(["statistic"] + [esc(f) for f in fields], rows)
        if "start" in tu.heldout and "best" in tu.heldout:
            a, b = tu.heldout["start"], tu.heldout["best"]
            metrics = [m for m in a.metrics if m in b.metrics]
            cmp = compare_tables(a, b, metrics, self.level, self.a.n_boot, self.a.seed,
                                 not self.a.all_trials)
            cmp["name_a"], cmp["name_b"] = "start", "best"
            out["recomputed"] = cmp
            body += "<h3>Held-out trials, recomputed from /heldout/{start,best}/trials</h3>"
            body += comparison_html(cmp, "start", "best", a.metric_unit)
            body += cdf_overlay_figure(a, b, [m for m in self.a.key_metrics if m in metrics]
                                       or metrics[:4], "start gains", "best gains", self.rep,
                                       "heldout_cdf", "Held-out trials: empirical CDFs with "
                                       "the start and the best gains.",
                                       only_success=not self.a.all_trials)
        if not body:
            body = "<p class=\"note\">The file has no /heldout group.</p>"
        self.rep.summary["heldout"] = out
        self.rep.section("heldout", "Held-out comparison", body)

    def pareto_section(self):
        """The front of /pareto/front over every candidate of the sweep's runs (all on the
        evaluation trials), the start and the best of the main search when their
        statistics are recorded."""
        pa = self.tu.pareto
        if not pa or not pa.get("front"):
            self.rep.summary["pareto"] = None
            return
        at = pa["attrs"]
        en, fn = str(at.get("error", "error")), str(at.get("effort", "effort"))
        fr = pa["front"]
        par = "epsilon" if "epsilon" in fr else "weight"
        err, eff = np.asarray(fr["error"], float), np.asarray(fr["effort"], float)
        eu, fu = pretty_unit(pa["units"].get("error", "")), pretty_unit(pa["units"].get("effort", ""))
        fig, ax = plt.subplots(figsize=(7.5, 4.6))
        for k, run in enumerate(pa["runs"]):
            e, w = run["stats"].get(en), run["stats"].get(fn)
            if e is None or w is None:
                continue
            ok = self._front_ok(run)
            ax.plot(w[ok], e[ok], ".", ms=5, alpha=0.55,
                    label=f"run {k}: {par} {fmt(run['weight'])}")
            if (~ok).any():
                ax.plot(w[~ok], e[~ok], "x", ms=4, color="0.6")
        # Independent check: the non-dominated set of the candidates, recomputed here.
        ce, cf = [], []
        for run in pa["runs"]:
            e, w = run["stats"].get(en), run["stats"].get(fn)
            if e is not None and w is not None:
                ok = self._front_ok(run)
                ce += list(e[ok])
                cf += list(w[ok])
        tu0 = self.tu
        if en in tu0.stats and fn in tu0.stats and "failure_rate" in tu0.stats:
            ok = tu0.feasible() & (tu0.stats["failure_rate"] == 0)
            ce += list(tu0.stats[en][ok])
            cf += list(tu0.stats[fn][ok])
        recomputed = non_dominated_pairs(np.asarray(ce, float), np.asarray(cf, float))
        matches = recomputed == sorted(set(zip(err.tolist(), eff.tolist())))
        order = np.argsort(eff, kind="stable")
        ax.step(eff[order], err[order], where="post", color="k", lw=1.0, alpha=0.6)
        ax.plot(eff, err, "o", mfc="none", mec="k", ms=9, mew=1.4, label="Pareto front")
        tu = self.tu
        if en in tu.stats and fn in tu.stats and tu.n_evaluations:
            bi = tu.best_evaluation()
            ok = tu.feasible()
            ax.plot(tu.stats[fn][ok], tu.stats[en][ok], ".", ms=5, color="0.35", alpha=0.6,
                    label="main search")
            ax.plot(tu.stats[fn][0], tu.stats[en][0], "ks", ms=7, label="start")
            ax.plot(tu.stats[fn][bi], tu.stats[en][bi], "*", color="#ff7f0e", ms=13,
                    label="best of the main objective")
        ax.set_xlabel(fn + (f" [{fu}]" if fu and fu != "1" else ""))
        ax.set_ylabel(en + (f" [{eu}]" if eu and eu != "1" else ""))
        ps.legend_above(ax, ncol=3)
        gains = pa.get("front_gains", {})
        rows = []
        for i in order:
            run = int(fr["run"][i])
            rows.append(["main search" if run < 0 else str(run), fmt(fr[par][i]), str(int(fr["evaluation"][i])),
                         fmt(err[i]), fmt(eff[i])] + [fmt(gains[g][i]) for g in gains])
        self.rep.summary["pareto"] = {
            "error": en, "effort": fn, "method": at.get("method"),
            "weights": at.get("weights"), "epsilons": at.get("epsilons"),
            "n_front": int(err.size), "n_candidates": len(ce),
            "front_matches_candidates": bool(matches),
            "front": {"error": err.tolist(), "effort": eff.tolist(),
                      "gains": {g: np.asarray(v).tolist() for g, v in gains.items()}}}
        how = (f"one NLopt run per effort bound ε, minimising {esc(en)} + failure penalty · "
               f"failure rate subject to {esc(fn)} ≤ ε" if par == "epsilon" else
               f"one NLopt run per effort weight w, minimising {esc(en)} + w · {esc(fn)} + "
               f"failure penalty · failure rate")
        body = (f"<p>A sweep: {how}, every candidate on the same evaluation trials. The front (circles) is the non-dominated set over all "
                f"{len(ce)} feasible candidates without a failed trial of the runs and of the main "
                f"search ({int(err.size)} points); crosses: infeasible or with failures.</p>")
        body += ("<p>Recomputed here from the stored candidates, the non-dominated set is the "
                 "stored front.</p>" if matches else
                 "<p class=\"warn\">The non-dominated set recomputed from the stored candidates "
                 "differs from the stored front (/pareto/front).</p>")
        body += self.rep.figure(fig, "pareto", f"{esc(en)} against {esc(fn)} of every candidate "
                                "of the sweep, the Pareto front, the start and the best gains.")
        body += table(["run", par, "evaluation", f"{esc(en)} [{esc(eu)}]",
                       f"{esc(fn)} [{esc(fu)}]"] + [esc(g) for g in gains], rows)
        self.rep.section("pareto", "Pareto front: error against effort", body)

    def _front_ok(self, run) -> np.ndarray:
        """A run's candidates eligible for the front: the tuning's own constraints met (an
        epsilon run's effort bound is not one of them) and no failed trial."""
        ok = run["n_failed"] == 0
        for name in self.tu.constraints:
            c = run["constraints"].get(name)
            if c is not None:
                ok = ok & (np.nan_to_num(c, nan=np.inf) <= 0.0)
        return ok

    def racing_section(self):
        """The race of algorithm grid: each candidate's objective on the trials of each rung."""
        ra = self.tu.racing
        if not ra or "candidate" not in ra:
            self.rep.summary["racing"] = None
            return
        at = ra["attrs"]
        cand, ntr = np.asarray(ra["candidate"]), np.asarray(ra["n_trials"])
        obj, kept = np.asarray(ra["objective"], float), np.asarray(ra["kept"])
        sims, full = int(at.get("trial_simulations", 0)), int(at.get("full_trial_simulations", 0))
        racing = bool(at.get("racing", 0))
        fig, ax = plt.subplots(figsize=(7.5, 4.2))
        for c in np.unique(cand):
            m = cand == c
            last_kept = bool(kept[m][-1])
            ax.plot(ntr[m], obj[m], "-" if last_kept else ":", marker="o" if last_kept else "x",
                    ms=4, lw=0.9, color="#ff7f0e" if last_kept and ntr[m][-1] == ntr.max() else "0.55")
        ps.logscale(ax, "x")
        fin = obj[np.isfinite(obj)]
        if fin.size and np.all(fin > 0) and fin.max() / fin.min() > 30:
            ps.logscale(ax, "y")
        ax.set_xlabel("evaluation trials run (prefix of the campaign's trials)")
        ax.set_ylabel("objective on those trials")
        saved = 100.0 * (1 - sims / full) if full else float("nan")
        self.rep.summary["racing"] = {"racing": racing, "candidates": int(at.get("candidates", 0)),
                                      "trial_simulations": sims, "full_trial_simulations": full,
                                      "saved_percent": saved}
        body = (f"<p>{int(at.get('candidates', 0))} candidates (the start and a grid of "
                f"{int(at.get('grid_points', 0))} points per gain)"
                + (f", successive halving from {int(at.get('first_trials', 0))} trials, keeping "
                   f"1/{int(at.get('eta', 2))} at each rung" if racing else
                   ", every candidate on every trial")
                + f". Trial simulations: {sims} of {full} ({fmt(saved)} % saved).</p>")
        body += self.rep.figure(fig, "racing", "Objective of each candidate on the trials of "
                                "each rung; dotted with a cross: dropped; orange: evaluated on "
                                "every trial.")
        self.rep.section("racing", "Racing: candidates dropped early", body)

    def build(self):
        t0, c0 = time.perf_counter(), time.process_time()
        self.rep.summary["kind"] = "tune"
        self.rep.summary["settings"] = {"level": self.level, "n_boot": self.a.n_boot,
                                        "seed": self.a.seed,
                                        "all_trials": self.a.all_trials}
        self.run_section()
        self.convergence_section()
        self.gains_section()
        self.pareto_section()
        self.racing_section()
        self.heldout_section()
        self.rep.summary["build_time_s"] = time.perf_counter() - t0
        self.rep.summary["build_cpu_s"] = time.process_time() - c0


# ----------------------------------------------------------------------------------------

