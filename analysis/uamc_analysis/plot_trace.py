"""Paper-style figures of one uamc trace (adaptive-backstepping-uam.md, Figs. 4/5 (a)-(f)).

Usage:
    /usr/bin/python3 -m uamc_analysis plot TRACE.h5 -o DIR [--t-max 20] [--dpi 110]

Writes into DIR (each only when the file has the signals it needs):
    a_pose.png            (a) p against p_d per axis, ψ against ψ_d
    b_position_error.png  (b) p - p_d per axis and ‖p - p_d‖ (log scale)
    c_df_a.png            (c) d̂_f per axis and â, with the true a = 1/m dashed
    d_dtau.png            (d) d̂_τ per axis
    e_Jv.png              (e) Ĵ_v: diagonal and off-diagonal components
    f_inputs.png          (f) thrust u (applied and commanded) and torque τ per axis
    lyapunov.png          V (log scale)
    arm.png               joint angles α against α_d, joint torques
    xy.png                plan view of p and p_d

Exit codes: 0 done, 2 missing/unreadable file, wrong format, or a trace without signals.
"""
from __future__ import annotations

import argparse
import os
import sys

import numpy as np


from . import plotstyle as ps
from .plotstyle import plt
from .uamc_io import DamagedFileError, UamcFileError, load_trace

AX = ("x", "y", "z")


def pretty_unit(u: str) -> str:
    return (u or "").replace("^2", "²").replace("^3", "³").replace("rad/s", "rad/s")


def robust_ylim(ax, *ys):
    """Keep a short spike (e.g. the torque saturating at t = 0) from flattening the rest:
    when the full range is > 4x the 0.5-99.5 % range, zoom to the latter and say so."""
    y = np.concatenate([np.ravel(v) for v in ys if v is not None])
    y = y[np.isfinite(y)]
    if y.size < 50:
        return
    lo, hi = np.percentile(y, [0.5, 99.5])
    mn, mx = y.min(), y.max()
    if hi <= lo or (mx - mn) <= 4 * (hi - lo):
        return
    pad = 0.25 * (hi - lo)
    ax.set_ylim(lo - pad, hi + pad)
    ax.text(0.01, 0.97, f"zoomed; full range [{mn:.3g}, {mx:.3g}]", transform=ax.transAxes,
            va="top", ha="left", fontsize=7, color="0.35",
            bbox=dict(facecolor="white", edgecolor="none", alpha=0.7, pad=1))


class TracePlotter:
    def __init__(self, trace, outdir: str, t_max=None, dpi=None):
        self.tr = trace
        self.out = outdir
        self.dpi = dpi
        self.facts = trace.derived  # the scenario facts uamc wrote (/derived)
        t = trace.signals.get("t")
        if t is None:
            # no time axis: fall back to the sample number so something is plotted
            n = max((v.shape[0] for v in trace.signals.values()), default=0)
            t = np.arange(n, dtype=float)
            self.t_label = "sample"
        else:
            self.t_label = "time t [s]"
        self.t = t
        self.sel = np.ones(t.size, bool) if t_max is None else (t <= t_max)
        self.files = []

    # -- helpers ------------------------------------------------------------------------
    def sig(self, name, ncols=None):
        v = self.tr.signals.get(name)
        if v is None or v.shape[0] != self.t.size:
            return None
        if ncols is not None:
            if ncols == 1:
                v = v.reshape(v.shape[0], -1)[:, 0] if v.ndim > 1 else v
            elif v.ndim != 2 or v.shape[1] < ncols:
                return None
        return v[self.sel]

    def unit(self, name, default=""):
        return pretty_unit(self.tr.signal_meta.get(name, {}).get("unit", default))

    @property
    def tt(self):
        return self.t[self.sel]

    def title(self, what: str) -> str:
        name = self.facts.scenario_name or os.path.splitext(os.path.basename(self.tr.path))[0]
        if self.tr.succeeded:
            outcome = "success"
        else:
            outcome = f"FAILED: {self.tr.outcome_name}"
            if np.isfinite(self.tr.failure_time):
                outcome += f" at t = {self.tr.failure_time:.2f} s"
        return f"{what}\nscenario {name} — {outcome}"

    def finish(self, fig, axes, fname, what):
        axes = np.atleast_1d(axes).ravel()
        for ax in axes:
            if not self.tr.succeeded and np.isfinite(self.tr.failure_time):
                ax.axvline(self.tr.failure_time, **ps.FAIL_STYLE)
        axes[-1].set_xlabel(self.t_label)
        if self.tt.size:
            axes[-1].set_xlim(self.tt[0], self.tt[-1])
        fig.suptitle(self.title(what), fontsize=10)
        path = os.path.join(self.out, fname)
        ps.save(fig, path, dpi=self.dpi)
        self.files.append(path)

    def components(self, names, ylabels, fname, what, refs=None, figsize=None,
                   legend=("actual", "reference"), robust=False):
        """One subplot per component; optional reference signal dashed."""
        n = len(names)
        fig, axes = plt.subplots(n, 1, sharex=True, figsize=figsize or (7.5, 1.7 * n + 0.9))
        axes = np.atleast_1d(axes)
        for i, ax in enumerate(axes):
            y = names[i]
            ax.plot(self.tt, y, color=ps.AXIS_COLORS[i % 6], label=legend[0])
            if refs is not None and refs[i] is not None:
                ax.plot(self.tt, refs[i], label=legend[1], **ps.REF_STYLE)
            ax.set_ylabel(ylabels[i])
            if robust:
                robust_ylim(ax, y)
        if refs is not None:
            ps.legend_above(axes[0])
        self.finish(fig, axes, fname, what)

    # -- figures ------------------------------------------------------------------------
    def fig_a(self):
        p, pd = self.sig("p", 3), self.sig("p_d", 3)
        if p is None:
            return
        u = self.unit("p", "m")
        data = [p[:, i] for i in range(3)]
        refs = [pd[:, i] if pd is not None else None for i in range(3)]
        labels = [f"{a} [{u}]" for a in AX]
        labels[2] = f"z (down) [{u}]"
        psi, psid = self.sig("psi", 1), self.sig("psi_d", 1)
        if psi is None and self.sig("rpy", 3) is not None:
            psi = self.sig("rpy", 3)[:, 2]
        if psi is not None:
            data.append(psi)
            refs.append(psid)
            labels.append(f"yaw ψ [{self.unit('psi', 'rad')}]")
        self.components(data, labels, "a_pose.png", "(a) Trajectories for p and ψ", refs)

    def fig_b(self):
        p, pd = self.sig("p", 3), self.sig("p_d", 3)
        if p is not None and pd is not None:
            e = p - pd
        elif self.sig("z1", 3) is not None:
            e = self.sig("z1", 3)
        else:
            return
        en = self.sig("pos_err", 1)
        if en is None:
            en = np.linalg.norm(e, axis=1)
        u = self.unit("p", "m")
        fig, axes = plt.subplots(4, 1, sharex=True, figsize=(7.5, 7.5),
                                 gridspec_kw=dict(height_ratios=[1, 1, 1, 1.3]))
        for i in range(3):
            axes[i].plot(self.tt, e[:, i], color=ps.AXIS_COLORS[i])
            axes[i].axhline(0, color="0.5", lw=0.7)
            axes[i].set_ylabel(f"p̃_{AX[i]} [{u}]")
        pos = en[en > 0]
        axes[3].semilogy(self.tt, np.where(en > 0, en, np.nan), color="k")
        if pos.size:
            axes[3].set_ylim(max(pos.min() * 0.5, pos.max() * 1e-6), pos.max() * 2)
        axes[3].set_ylabel(f"‖p − p_d‖ [{u}] (log)")
        self.finish(fig, axes, "b_position_error.png", "(b) Position error p̃ = p − p_d")

    def fig_c(self):
        df, a = self.sig("d_f_hat", 3), self.sig("a_hat", 1)
        if df is None and a is None:
            return
        rows = (3 if df is not None else 0) + (1 if a is not None else 0)
        fig, axes = plt.subplots(rows, 1, sharex=True, figsize=(7.5, 1.7 * rows + 0.9))
        axes = np.atleast_1d(axes)
        k = 0
        if df is not None:
            u = self.unit("d_f_hat", "m/s²")
            for i in range(3):
                axes[k].plot(self.tt, df[:, i], color=ps.AXIS_COLORS[i])
                axes[k].set_ylabel(f"d̂_f,{AX[i]} [{u}]")
                k += 1
        if a is not None:
            ax = axes[k]
            ax.plot(self.tt, a, color=ps.AXIS_COLORS[3], label="â")
            a_true = self.true_a()
            if a_true is not None:
                m = self.facts.model_mass
                ax.plot(self.tt, a_true, label=f"true a = 1/m (m = {m:.3g} kg)",
                        **ps.REF_STYLE)
                ps.legend_above(ax)
            ax.set_ylabel(f"â [{self.unit('a_hat', '1/kg')}]")
        self.finish(fig, axes, "c_df_a.png", "(c) Estimates d̂_f and â")

    def true_a(self):
        """True a = 1/m of model (4) over time, as uamc wrote it (/derived: a_true, and
        a_true_payload_attached while payload_attached is 1); None for a file without it."""
        a = self.facts.a_true
        if a is None:
            return None
        out = np.full(self.tt.size, a)
        held = self.sig("payload_attached", 1)
        a_held = self.facts.a_true_payload_attached
        if held is not None and a_held is not None:
            out = np.where(held > 0.5, a_held, out)
        return out

    def fig_d(self):
        dt = self.sig("d_tau_hat", 3)
        if dt is None:
            return
        u = self.unit("d_tau_hat", "N m")
        self.components([dt[:, i] for i in range(3)], [f"d̂_τ,{a} [{u}]" for a in AX],
                        "d_dtau.png", "(d) Estimate d̂_τ (body frame)", robust=True)

    def fig_e(self):
        J = self.sig("J_v_hat", 6)
        if J is None:
            return
        u = self.unit("J_v_hat", "kg m²")
        comps = self.tr.signal_meta.get("J_v_hat", {}).get("components",
                                                             "Jxx,Jyy,Jzz,Jxy,Jyz,Jzx")
        names = [c.strip() for c in comps.split(",")]
        if len(names) != 6:
            names = ["Jxx", "Jyy", "Jzz", "Jxy", "Jyz", "Jzx"]
        fig, axes = plt.subplots(2, 1, sharex=True, figsize=(7.5, 5.2))
        for i in range(3):
            axes[0].plot(self.tt, J[:, i], color=ps.AXIS_COLORS[i], label=f"Ĵ_{names[i][1:]}")
            axes[1].plot(self.tt, J[:, 3 + i], color=ps.AXIS_COLORS[3 + i],
                         label=f"Ĵ_{names[3 + i][1:]}")
        axes[0].set_ylabel(f"diagonal [{u}]")
        axes[1].set_ylabel(f"off-diagonal [{u}]")
        for ax in axes:
            ps.legend_above(ax, ncol=3)
        self.finish(fig, axes, "e_Jv.png", "(e) Inertia estimate Ĵ_v (body frame)")

    def fig_f(self):
        u, uc, tau = self.sig("u", 1), self.sig("u_cmd", 1), self.sig("tau", 3)
        if u is None and tau is None:
            return
        rows = (1 if u is not None else 0) + (3 if tau is not None else 0)
        fig, axes = plt.subplots(rows, 1, sharex=True, figsize=(7.5, 1.7 * rows + 0.9))
        axes = np.atleast_1d(axes)
        k = 0
        if u is not None:
            axes[0].plot(self.tt, u, color="k", label="u applied")
            if uc is not None and not np.allclose(uc, u, equal_nan=True):
                axes[0].plot(self.tt, uc, color="#ff7f0e", lw=0.9, alpha=0.8,
                             label="u commanded")
            ps.legend_above(axes[0])
            axes[0].set_ylabel(f"thrust u [{self.unit('u', 'N')}]")
            robust_ylim(axes[0], u, uc)
            k = 1
        if tau is not None:
            un = self.unit("tau", "N m")
            for i in range(3):
                axes[k + i].plot(self.tt, tau[:, i], color=ps.AXIS_COLORS[i])
                axes[k + i].set_ylabel(f"τ_{AX[i]} [{un}]")
                robust_ylim(axes[k + i], tau[:, i])
        self.finish(fig, axes, "f_inputs.png", "(f) Inputs u and τ")

    def fig_V(self):
        V = self.sig("V", 1)
        if V is None:
            return
        fig, ax = plt.subplots(1, 1, figsize=(7.5, 3.4))
        ax.semilogy(self.tt, np.where(V > 0, V, np.nan), color="k")
        unit = self.unit("V", "")
        ax.set_ylabel("V₄,ψ" + (f" [{unit}]" if unit and unit != "1" else "") + " (log)")
        self.finish(fig, ax, "lyapunov.png", "Lyapunov function V₄,ψ (nominal parameters)")

    def fig_arm(self):
        al, ald, jt = self.sig("alpha", 2), self.sig("alpha_d", 2), self.sig("joint_torque", 2)
        if al is None and jt is None:
            return
        rows = (2 if al is not None else 0) + (1 if al is not None and ald is not None else 0) \
            + (1 if jt is not None else 0)
        fig, axes = plt.subplots(rows, 1, sharex=True, figsize=(7.5, 1.8 * rows + 0.9))
        axes = np.atleast_1d(axes)
        k = 0
        ua = self.unit("alpha", "rad")
        if al is not None:
            for i in range(2):
                axes[i].plot(self.tt, al[:, i], color=ps.AXIS_COLORS[i], label=f"α_{i + 1}")
                if ald is not None:
                    axes[i].plot(self.tt, ald[:, i], label=f"α_d,{i + 1}", **ps.REF_STYLE)
                axes[i].set_ylabel(f"joint {i + 1} [{ua}]")
                ps.legend_above(axes[i])
            k = 2
            if ald is not None:
                for i in range(2):
                    axes[k].plot(self.tt, al[:, i] - ald[:, i], color=ps.AXIS_COLORS[i],
                                 label=f"joint {i + 1}")
                axes[k].set_ylabel(f"α − α_d [{ua}]")
                ps.legend_above(axes[k])
                k += 1
        if jt is not None:
            for i in range(2):
                axes[k].plot(self.tt, jt[:, i], color=ps.AXIS_COLORS[i], label=f"joint {i + 1}")
            ps.legend_above(axes[k])
            axes[k].set_ylabel(f"joint torque [{self.unit('joint_torque', 'N m')}]")
            robust_ylim(axes[k], jt)
        self.finish(fig, axes, "arm.png", "Arm joint angles, tracking errors and torques")

    def fig_xy(self):
        p, pd = self.sig("p", 3), self.sig("p_d", 3)
        if p is None:
            return
        fig, ax = plt.subplots(1, 1, figsize=(6.0, 5.4))
        # NED plan view: east (y) to the right, north (x) up
        ax.plot(p[:, 1], p[:, 0], color=ps.AXIS_COLORS[0], label="p")
        if pd is not None:
            ax.plot(pd[:, 1], pd[:, 0], label="p_d", **ps.REF_STYLE)
        ax.plot(p[0, 1], p[0, 0], "o", color="g", label="start")
        ax.plot(p[-1, 1], p[-1, 0], "s", color="r", label="end")
        ax.set_aspect("equal", adjustable="datalim")
        u = self.unit("p", "m")
        ax.set_xlabel(f"y (east) [{u}]")
        ax.set_ylabel(f"x (north) [{u}]")
        ax.legend(loc="best", framealpha=0.8)
        fig.suptitle(self.title("Plan view of the position"), fontsize=10)
        path = os.path.join(self.out, "xy.png")
        ps.save(fig, path, dpi=self.dpi)
        self.files.append(path)

    def all(self):
        for fn in (self.fig_a, self.fig_b, self.fig_c, self.fig_d, self.fig_e, self.fig_f,
                   self.fig_V, self.fig_arm, self.fig_xy):
            fn()
        return self.files


def plot_trace(path: str, outdir: str, t_max=None, dpi=None):
    """Load a trace and write its figures into outdir; returns the PNG paths."""
    tr = load_trace(path)
    if not tr.signals:
        raise UamcFileError(f"{path}: the trace has no /timeseries signals to plot "
                            f"(was it written with logging disabled?)")
    os.makedirs(outdir, exist_ok=True)
    return TracePlotter(tr, outdir, t_max, dpi).all()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="python3 -m uamc_analysis plot",
        description="Paper-style figures (Figs. 4/5 (a)-(f), V, arm) of a uamc trace file.")
    ap.add_argument("trace", help="uamc-trace HDF5 file (uamc sim / uamc replay)")
    ap.add_argument("-o", "--out", default=".", help="output directory (created)")
    ap.add_argument("--t-max", type=float, default=None,
                    help="plot only t <= T_MAX seconds (the paper shows 0-20 s)")
    ap.add_argument("--dpi", type=float, default=None, help="PNG resolution")
    args = ap.parse_args(argv)
    try:
        files = plot_trace(args.trace, args.out, args.t_max, args.dpi)
    except UamcFileError as exc:
        print(f"uamc_analysis plot: error: {exc}", file=sys.stderr)
        return 1 if isinstance(exc, DamagedFileError) else 2
    for f in files:
        print(f)
    return 0

