"""Synthetic uamc HDF5 files in the layouts of docs/FORMAT.md: the analysis tests' fixtures.

Long (about 680 lines) because it mirrors every layout of docs/FORMAT.md in one place (trace,
campaign with series, Saltelli and paired designs, tuning with held-out, Pareto and racing
tables), with the made-up physics that gives each its known answers.

The numbers are made up (plausible shapes, known dependences) but every group, dataset,
dtype and attribute follows docs/FORMAT.md, so the readers and reports exercised on these
files work unchanged on the C++ writers' output.

    write_trace(path, ...)      uamc-trace    (/scenario, /metrics, /timeseries/*)
    write_campaign(path, ...)   uamc-campaign (/trials/*, optional /timeseries)
    write_tune(path, ...)       uamc-tune     (/evaluations/*, /heldout/*)
"""
from __future__ import annotations

from typing import Dict, Optional, Sequence

import h5py
import numpy as np

from uamc_analysis import stats as S
from uamc_analysis.uamc_io import DEFAULT_OUTCOME_NAMES

#: The metrics these files hold, with the units uamc's metric table gives them
#: (src/sim/metrics.h; test_end_to_end.py checks them against a file uamc wrote). A fixture:
#: the analysis itself reads names and units from the file.
METRIC_UNITS = {
    "rms_pos_err": "m", "max_pos_err": "m", "final_pos_err": "m",
    "rms_yaw_err": "rad", "max_yaw_err": "rad", "settling_time": "s",
    "effort_thrust": "N^2 s", "effort_torque": "N^2 m^2 s", "max_tilt": "rad",
    "thrust_limit_fraction": "1", "a_hat_bound_fraction": "1", "max_joint_err": "rad",
    "sim_time": "s",
}


PAYLOAD_MASS = 0.1  # kg, as SCENARIO_YAML's payload.mass


def _derived(f, group: str, name: str, mass: float, link_masses, payload_mass: float,
             window_end: float) -> None:
    """The /derived group uamc writes (docs/FORMAT.md, "Derived facts")."""
    g = f.create_group(group)
    m = mass + sum(link_masses)
    g.attrs["scenario_name"] = name
    g.attrs["a_true"] = np.float64(1.0 / m)
    g.attrs["a_true_payload_attached"] = np.float64(1.0 / (m + payload_mass))
    g.attrs["metric_window_start"] = np.float64(0.0)
    g.attrs["metric_window_end"] = np.float64(window_end)

STR = h5py.string_dtype("utf-8")

SCENARIO_YAML = """\
# uamc scenario, fully resolved (synthetic, in the layout of uamc's emit_scenario)
name: "{name}"  # scenario name, recorded in every output
vehicle:
  mass: {mass}  # kg; UAV mass without the arm
  inertia: [[0.03, 0, 0], [0, 0.03, 0], [0, 0, 0.05]]  # kg m²
  thrust_min: 0  # N
  thrust_max: 60  # N
  torque_max: 5  # N m
  arm:
    present: true  # simulate the 2-DoF arm
    mount_b: [0, 0, 0]  # m
    link1:
      mass: {m1}  # kg
      length: 0.2  # m
      inertia: [0.0007508, 0.0007533, 0.00000417]  # kg m²
      com_fraction: 0.5
    link2:
      mass: {m2}  # kg
      length: 0.3  # m
      inertia: [0.0007508, 0.0007533, 0.00000417]  # kg m²
      com_fraction: 0.5
    link3:
      mass: {m3}  # kg
      length: 0.1  # m
      inertia: [0.0001667, 0.0001667, 0.0001667]  # kg m²
      com_fraction: 0.5
payload:
  mass: 0.1  # kg
  size: 0.1  # m
disturbance:
  force_w: [0.3, 0.3, 0.3]  # N
  torque_b: [0, 0, 0]  # N m
physics:
  plant: bullet
  integrator: rk4
  dt: 0.0005  # s
  nominal:
    lump_arm_mass: true
controller:
  k1: 0.4
  k2: 0.5
  k3: 0.5
  k4: 7
reference:
  kind: figure8
arm_motion:
  kind: sinusoid
run:
  duration: {duration}  # s
  log_period: {dt}  # s
"""

CAMPAIGN_YAML = """\
# synthetic campaign for the analysis tests
name: {name}
base: scenarios/figure8_moving_arm.yaml
trials: {n}
seed: {seed}
design: {design}
dispersions:
  vehicle.mass: {{uniform: [1.12, 2.08]}}
  disturbance.force_w: {{uniform: [-0.5, 0.5]}}
  disturbance.torque_b: {{uniform: [-0.5, 0.5]}}
"""


def _root_attrs(f, fmt: str, command: str):
    f.attrs["format"] = fmt
    f.attrs["format_version"] = np.int64(1)
    f.attrs["uamc_version"] = "0.1.0-synthetic"
    f.attrs["git_revision"] = "synthetic-0000000"
    f.attrs["created_utc"] = "2024-01-01T00:00:00Z"
    f.attrs["command_line"] = command


def _text(f, name: str, text: str):
    f.create_dataset(name, data=text, dtype=STR)


def _ds(g, name, data, unit="1", description="", frame=None, components=None,
        compress=False, dtype=None):
    data = np.asarray(data, dtype=dtype)
    kw = {}
    if compress and data.ndim >= 1 and data.size > 0:
        kw = dict(chunks=True, compression="gzip", compression_opts=4)
    d = g.create_dataset(name, data=data, **kw)
    d.attrs["unit"] = unit
    d.attrs["description"] = description
    if frame is not None:
        d.attrs["frame"] = frame
    if components is not None:
        d.attrs["components"] = components
    return d


# ----------------------------------------------------------------------------------------
# Trace

def trace_signals(duration: float = 20.0, dt: float = 0.01, moving_arm: bool = True,
                  mass: float = 1.6, link_masses=(0.1, 0.1, 0.1), seed: int = 0,
                  payload_period: Optional[Sequence[float]] = None) -> Dict[str, np.ndarray]:
    """Plausible closed-loop signals of the figure-8 scenario (not a simulation)."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration + 0.5 * dt, dt)
    n = t.size
    m = mass + sum(link_masses)
    w = 2 * np.pi / 10.0
    p_d = np.column_stack([1.5 * np.sin(w * t), np.sin(2 * w * t), -np.ones(n)])
    v_d = np.column_stack([1.5 * w * np.cos(w * t), 2 * w * np.cos(2 * w * t), np.zeros(n)])
    e0 = np.array([-2.0, 2.0, 1.0])
    decay = np.exp(-0.6 * t)[:, None]
    ripple = 0.02 * np.column_stack([np.sin(3 * t), np.cos(2.5 * t), 0.5 * np.sin(4 * t)])
    p = p_d + e0 * decay * np.cos(0.8 * t)[:, None] + ripple
    v = np.gradient(p, t, axis=0)
    psi_d = 0.75 * np.pi * np.cos(w * t)
    psi = psi_d - 0.75 * np.pi * np.exp(-1.2 * t)
    rpy = np.column_stack([0.1 * np.sin(w * t) * (1 + decay[:, 0]),
                           0.1 * np.cos(2 * w * t) * (1 + decay[:, 0]), psi])
    cy, sy = np.cos(rpy[:, 2] / 2), np.sin(rpy[:, 2] / 2)
    quat = np.column_stack([cy, np.zeros(n), np.zeros(n), sy])
    if moving_arm:
        alpha_d = np.column_stack([np.pi / 3 * np.sin(np.pi * t), 1.5 * np.pi * t])
    else:
        alpha_d = np.zeros((n, 2))
    alpha = alpha_d - 0.02 * np.column_stack([np.cos(np.pi * t), np.ones(n)]) \
        * np.exp(-2 * t)[:, None]
    alpha_dot = np.gradient(alpha, t, axis=0)
    a_true = 1.0 / m
    a_hat = a_true + (1.0 / (0.7 * m) - a_true) * np.exp(-0.4 * t) + 0.01 * np.sin(w * t)
    d_f_true = np.array([0.3, 0.3, 0.3]) / m
    d_f_hat = d_f_true * (1 - np.exp(-0.8 * t))[:, None] + \
        0.05 * np.column_stack([np.sin(w * t), np.cos(w * t), np.sin(2 * w * t)])
    J = np.array([0.03, 0.03, 0.05, 0.0, 0.0, 0.0])
    J_v_hat = J * (1 - 0.4 * np.exp(-0.3 * t))[:, None] + \
        0.002 * np.sin(np.outer(t, np.arange(1, 7)) * 0.7)
    d_tau_hat = 0.05 * np.column_stack([np.sin(w * t), np.cos(w * t), np.sin(3 * w * t)]) \
        * (1 - np.exp(-t))[:, None]
    u_cmd = m * 9.81 * (1 + 0.3 * decay[:, 0] * np.cos(2 * t)) + 0.2 * np.sin(w * t)
    u = np.clip(u_cmd, 0.0, 60.0)
    tau = 0.05 * np.column_stack([np.sin(2 * t), np.cos(2 * t), np.sin(t)]) * \
        (1 + 3 * decay[:, 0])[:, None]
    joint_torque = 0.2 * np.column_stack([np.sin(np.pi * t), 0.5 * np.cos(np.pi * t)])
    z1 = p - p_d
    z2 = v - v_d
    z3 = np.gradient(z2, t, axis=0)
    z4 = 0.1 * decay * np.ones((n, 3))
    z_psi = np.angle(np.exp(1j * (psi - psi_d)))
    w_B = np.gradient(rpy, t, axis=0)
    w_d = w_B - z4
    V = 0.5 * np.sum(z1 ** 2, axis=1) + 0.5 * np.sum(z2 ** 2, axis=1) + 0.5 * z_psi ** 2 \
        + 1e-4 * (1 + 0.5 * np.sin(w * t))
    force_ext = np.tile([0.3, 0.3, 0.3], (n, 1))
    torque_ext = np.zeros((n, 3))
    pos_err = np.linalg.norm(z1, axis=1)
    payload = np.zeros(n)
    if payload_period is not None:
        payload[(t >= payload_period[0]) & (t < payload_period[1])] = 1.0
    noise = 1e-4 * rng.standard_normal((n, 3))
    p = p + noise
    return dict(t=t, p=p, v=v, rpy=rpy, quat=quat, w=w_B, alpha=alpha, alpha_dot=alpha_dot,
                alpha_d=alpha_d, p_d=p_d, v_d=v_d, psi=psi, psi_d=psi_d, u=u, u_cmd=u_cmd,
                tau=tau, joint_torque=joint_torque, a_hat=a_hat, d_f_hat=d_f_hat,
                J_v_hat=J_v_hat, d_tau_hat=d_tau_hat, z1=z1, z2=z2, z3=z3, z4=z4,
                z_psi=z_psi, w_d=w_d, V=V, force_ext=force_ext, torque_ext=torque_ext,
                pos_err=pos_err, yaw_err=z_psi, payload_attached=payload)


SIGNAL_META = {
    "t": ("s", "time", None, None),
    "p": ("m", "UAV CoM position", "W", "x,y,z"),
    "v": ("m/s", "UAV CoM velocity", "W", "x,y,z"),
    "rpy": ("rad", "roll, pitch, yaw (3-2-1)", None, "roll,pitch,yaw"),
    "quat": ("1", "R_WB as a unit quaternion", None, "w,x,y,z"),
    "w": ("rad/s", "angular velocity", "B", "x,y,z"),
    "alpha": ("rad", "arm joint angles", None, "1,2"),
    "alpha_dot": ("rad/s", "arm joint rates", None, "1,2"),
    "alpha_d": ("rad", "arm joint references", None, "1,2"),
    "p_d": ("m", "position reference", "W", "x,y,z"),
    "v_d": ("m/s", "velocity reference", "W", "x,y,z"),
    "psi": ("rad", "yaw", None, None),
    "psi_d": ("rad", "yaw reference", None, None),
    "u": ("N", "thrust applied (after the limit)", None, None),
    "u_cmd": ("N", "thrust commanded", None, None),
    "tau": ("N m", "body torque applied", "B", "x,y,z"),
    "joint_torque": ("N m", "arm joint torques", None, "1,2"),
    "a_hat": ("1/kg", "estimate of a = 1/m", None, None),
    "d_f_hat": ("m/s^2", "force-disturbance estimate", "W", "x,y,z"),
    "J_v_hat": ("kg m^2", "inertia estimate", "B", "Jxx,Jyy,Jzz,Jxy,Jyz,Jzx"),
    "d_tau_hat": ("N m", "torque-disturbance estimate", "B", "x,y,z"),
    "z1": ("m", "backstepping error z1", "W", "x,y,z"),
    "z2": ("m/s", "backstepping error z2", "W", "x,y,z"),
    "z3": ("m/s^2", "backstepping error z3", "W", "x,y,z"),
    "z4": ("rad/s", "omega - omega_d", "B", "x,y,z"),
    "z_psi": ("rad", "wrap(psi - psi_d)", None, None),
    "w_d": ("rad/s", "virtual control omega_d", "B", "x,y,z"),
    "V": ("1", "Lyapunov function V4,psi", None, None),
    "force_ext": ("N", "external force applied", "W", "x,y,z"),
    "torque_ext": ("N m", "external torque applied", "B", "x,y,z"),
    "pos_err": ("m", "|p - p_d|", None, None),
    "yaw_err": ("rad", "wrap(psi - psi_d)", None, None),
    "payload_attached": ("1", "1 while the payload is held", None, None),
}


def trace_metrics(sig: Dict[str, np.ndarray], duration: float) -> Dict[str, float]:
    t = sig["t"]
    e = sig["pos_err"]
    return {
        "rms_pos_err": float(np.sqrt(np.mean(e ** 2))), "max_pos_err": float(e.max()),
        "final_pos_err": float(e[-1]),
        "rms_yaw_err": float(np.sqrt(np.mean(sig["yaw_err"] ** 2))),
        "max_yaw_err": float(np.abs(sig["yaw_err"]).max()),
        "settling_time": float(min(duration, 6.5)),
        "effort_thrust": float(np.trapz(sig["u"] ** 2, t)),
        "effort_torque": float(np.trapz(np.sum(sig["tau"] ** 2, axis=1), t)),
        "max_tilt": float(np.max(np.hypot(sig["rpy"][:, 0], sig["rpy"][:, 1]))),
        "thrust_limit_fraction": 0.0, "a_hat_bound_fraction": 0.0,
        "max_joint_err": float(np.abs(sig["alpha"] - sig["alpha_d"]).max()),
        "sim_time": float(t[-1]),
    }


def write_trace(path: str, name: str = "figure8_moving_arm", duration: float = 20.0,
                dt: float = 0.01, outcome: int = 0, failure_time: Optional[float] = None,
                failure_reason: str = "", signals: Optional[Sequence[str]] = None,
                with_timeseries: bool = True, with_scenario: bool = True,
                moving_arm: bool = True, mass: float = 1.6,
                link_masses=(0.1, 0.1, 0.1), payload_period=None, seed: int = 0) -> str:
    """Write a synthetic ``uamc-trace``; ``signals`` restricts the /timeseries datasets;
    a failed run (``outcome`` != 0) is truncated at ``failure_time``."""
    sig = trace_signals(duration, dt, moving_arm, mass, link_masses, seed, payload_period)
    if outcome != 0:
        ft = failure_time if failure_time is not None else 0.6 * duration
        keep = sig["t"] <= ft
        sig = {k: v[keep] for k, v in sig.items()}
    else:
        ft = float(sig["t"][-1])
    with h5py.File(path, "w") as f:
        _root_attrs(f, "uamc-trace", f"uamc sim scenarios/{name}.yaml -o {path}")
        if with_scenario:
            _text(f, "scenario", SCENARIO_YAML.format(
                name=name, mass=mass, m1=link_masses[0], m2=link_masses[1],
                m3=link_masses[2], duration=duration, dt=dt))
            _text(f, "scenario_source", f"name: {name}\nbase: defaults\n")
        g = f.create_group("metrics")
        tm = trace_metrics(sig, duration)
        for k, v in tm.items():
            g.attrs[k] = np.float64(v)
        g.attrs["names"] = np.array(list(tm), dtype=object)
        g.attrs["units"] = np.array([METRIC_UNITS[k] for k in tm], dtype=object)
        g.attrs["descriptions"] = np.array([f"per-trial metric {k}" for k in tm], dtype=object)
        if with_scenario:
            _derived(f, "derived", name, mass, link_masses, PAYLOAD_MASS, duration)
        g.attrs["outcome"] = np.int32(outcome)
        g.attrs["outcome_name"] = DEFAULT_OUTCOME_NAMES[outcome]
        g.attrs["failure_reason"] = failure_reason or \
            ("" if outcome == 0 else f"{DEFAULT_OUTCOME_NAMES[outcome]} at t = {ft:.2f} s")
        g.attrs["failure_time"] = np.float64(ft)
        if with_timeseries:
            ts = f.create_group("timeseries")
            for k, v in sig.items():
                if signals is not None and k not in signals and k != "t":
                    continue
                unit, desc, frame, comp = SIGNAL_META[k]
                _ds(ts, k, v, unit, desc, frame, comp, compress=True)
    return path


# ----------------------------------------------------------------------------------------
# Campaign

PARAMS = [  # (scenario path, unit, low, high)
    ("vehicle.mass", "kg", 1.12, 2.08),
    ("vehicle.inertia[0][0]", "kg m^2", 0.018, 0.042),
    ("vehicle.inertia[1][1]", "kg m^2", 0.018, 0.042),
    ("vehicle.inertia[2][2]", "kg m^2", 0.03, 0.07),
    ("disturbance.force_w[0]", "N", -0.5, 0.5),
    ("disturbance.force_w[1]", "N", -0.5, 0.5),
    ("disturbance.force_w[2]", "N", -0.5, 0.5),
    ("disturbance.torque_b[0]", "N m", -0.5, 0.5),
    ("disturbance.torque_b[1]", "N m", -0.5, 0.5),
    ("disturbance.torque_b[2]", "N m", -0.5, 0.5),
    ("vehicle.arm.link1.mass", "kg", 0.07, 0.13),
    ("vehicle.arm.link2.mass", "kg", 0.07, 0.13),
    ("vehicle.arm.link1.length", "m", 0.17, 0.23),
    ("vehicle.arm.link2.length", "m", 0.255, 0.345),
    ("initial.p_w[0]", "m", -2.5, -1.5),
]


def campaign_metrics(P: np.ndarray, names: Sequence[str], rng, duration: float = 20.0,
                     scale: Optional[Dict[str, float]] = None, noise: float = 1.0):
    """Metric table with known monotone dependences: rms_pos_err grows with force_w[0],
    force_w[1] and the mass, rms_yaw_err with torque_b[2] and Jzz; a trial fails when
    |torque_b[0..1]| is large (tilt_limit) or mass and force_w[0] are both large
    (singular_thrust)."""
    n = P.shape[0]
    col = {nm: P[:, i] for i, nm in enumerate(names)}

    def c(name, default):
        return col.get(name, np.full(n, default))

    mass = c("vehicle.mass", 1.6)
    fx, fy, fz = (c(f"disturbance.force_w[{i}]", 0.0) for i in range(3))
    tx, ty, tz = (c(f"disturbance.torque_b[{i}]", 0.0) for i in range(3))
    jzz = c("vehicle.inertia[2][2]", 0.05)
    lf = lambda s: np.exp(s * rng.standard_normal(n))  # noqa: E731 (multiplicative noise)
    rms = (0.05 + 0.10 * (fx + 0.5) + 0.05 * (fy + 0.5) + 0.01 * (fz + 0.5)
           + 0.10 * (mass - 1.12)) * lf(0.1 * noise)
    rms_yaw = (0.02 + 0.06 * (tz + 0.5) + 0.5 * (jzz - 0.03)) * lf(0.1 * noise)
    risk = np.maximum(np.hypot(tx, ty) / 0.62, np.minimum((mass - 1.12) / 0.88, 1.0)
                      * (fx + 0.5) / 0.8) + 0.03 * noise * rng.standard_normal(n)
    failed = risk > 1.0
    outcome = np.where(failed, np.where(np.hypot(tx, ty) > 0.6, 2, 5), 0).astype(np.int32)
    ftime = np.where(failed, rng.uniform(0.5, duration, n), duration)
    m = {
        "rms_pos_err": rms,
        "max_pos_err": 3.0 + 4.0 * rms * lf(0.05 * noise),
        "final_pos_err": 0.3 * rms * lf(0.3 * noise),
        "rms_yaw_err": rms_yaw,
        "max_yaw_err": 2.3 + 2 * rms_yaw * lf(0.05 * noise),
        # the worst ~8 % never settle within 20 s: censored at the run length, as uamc does
        "settling_time": np.minimum(duration, 4.0 + 65.0 * rms * lf(0.1 * noise)),
        "effort_thrust": (mass + 0.3) ** 2 * 9.81 ** 2 * duration * lf(0.01 * noise),
        "effort_torque": (0.01 + np.hypot(tx, ty) ** 2) * duration * lf(0.05 * noise),
        "max_tilt": 0.2 + 0.6 * np.hypot(fx, fy) + 0.5 * np.hypot(tx, ty) * lf(0.05 * noise),
        "thrust_limit_fraction": np.clip(0.02 * (mass - 1.9), 0, 1),
        "a_hat_bound_fraction": np.where(rng.uniform(size=n) < 0.05,
                                         rng.uniform(0, 0.1, n), 0.0),
        "max_joint_err": 0.02 + 0.01 * lf(0.2 * noise),
        "sim_time": ftime.copy(),
    }
    for k in ("rms_pos_err", "max_pos_err", "rms_yaw_err", "max_tilt"):
        m[k] = np.where(failed, m[k] * 5.0, m[k])
    if scale:
        for k, s in scale.items():
            m[k] = m[k] * s
    return m, outcome, ftime


def write_trial_table(g, P, names, metrics, outcome, ftime, status, units=None):
    n = P.shape[0]
    _ds(g, "index", np.arange(n, dtype=np.int64), "1", "trial index", dtype=np.int64)
    _ds(g, "status", status.astype(np.int8), "1", "0 not run, 1 done", dtype=np.int8)
    o = _ds(g, "outcome", outcome.astype(np.int32), "1", "outcome code", dtype=np.int32)
    o.attrs["outcome_names"] = np.array(DEFAULT_OUTCOME_NAMES, dtype=object)
    _ds(g, "failure_time", ftime, "s", "simulated time of the failure")
    gp = g.create_group("params")
    for i, nm in enumerate(names):
        unit = (units or {}).get(nm, "1")
        _ds(gp, nm, P[:, i], unit, f"dispersed scenario parameter {nm}")
    gm = g.create_group("metrics")
    gm.attrs["names"] = np.array(list(metrics), dtype=object)
    for k, v in metrics.items():
        d = _ds(gm, k, v, METRIC_UNITS.get(k, "1"), f"per-trial metric {k}")
        if k == "settling_time":   # the censoring rule, as uamc run declares it
            d.attrs["censored_by"] = "sim_time"


def campaign_params(n_trials: int, n_params: int, seed: int, design: str = "monte_carlo",
                    layout: str = "blocks"):
    """Parameter matrix (n_trials x n_params), names and units of a synthetic campaign.
    For ``design='saltelli'`` n_trials must be a multiple of n_params + 2."""
    spec = PARAMS[:n_params]
    names = [s[0] for s in spec]
    lo = np.array([s[2] for s in spec])
    hi = np.array([s[3] for s in spec])
    rng = np.random.default_rng(seed)
    if design == "saltelli":
        d = n_params
        if n_trials % (d + 2):
            raise ValueError("saltelli: n_trials must be a multiple of n_params + 2")
        N = n_trials // (d + 2)
        U = rng.uniform(size=(N, 2 * d))
        P = S.saltelli_design(lo + (hi - lo) * U[:, :d], lo + (hi - lo) * U[:, d:], layout)
    else:
        P = lo + (hi - lo) * rng.uniform(size=(n_trials, n_params))
    return P, names, {s[0]: s[1] for s in spec}


def write_campaign(path: str, n_trials: int = 400, n_params: int = 6, seed: int = 1,
                   design: str = "monte_carlo", layout: str = "blocks",
                   n_timeseries: int = 20, n_samples: int = 401, duration: float = 20.0,
                   n_not_run: int = 0, scale: Optional[Dict[str, float]] = None,
                   noise: float = 1.0, metric_seed: Optional[int] = None,
                   with_timeseries: bool = True, name: str = "synthetic",
                   declare_saltelli: bool = True, n_unknown_series: int = 0,
                   n_worst_rows: int = 0, never_settle: bool = False) -> str:
    """Write a synthetic ``uamc-campaign``. Trials [n - n_not_run, n) are left not run.
    ``scale`` multiplies metrics (a paired 'other controller' with the same seed).
    A Saltelli design is declared by root attributes as uamc run does (saltelli_n_base,
    saltelli_k, saltelli_layout) unless ``declare_saltelli`` is False. ``n_unknown_series``
    extra /timeseries rows have trial_index -1 (not yet known), as in a running campaign.
    ``n_worst_rows`` rows after the every-n-th ones hold the worst trials by rms_pos_err
    (failed ones first), as uamc's worst_k replay writes them; the unknown rows then count
    as worst-k rows not filled yet. ``never_settle``: no trial settles (every settling_time
    censored at the time reached)."""
    P, names, units = campaign_params(n_trials, n_params, seed, design, layout)
    rng = np.random.default_rng(seed + 1000 if metric_seed is None else metric_seed)
    metrics, outcome, ftime = campaign_metrics(P, names, rng, duration, scale, noise)
    if never_settle:
        metrics["settling_time"] = metrics["sim_time"].copy()
    status = np.ones(n_trials, dtype=np.int8)
    if n_not_run:
        status[n_trials - n_not_run:] = 0
        outcome[n_trials - n_not_run:] = 8
        ftime[n_trials - n_not_run:] = np.nan
        for v in metrics.values():
            v[n_trials - n_not_run:] = np.nan
    with h5py.File(path, "w") as f:
        _root_attrs(f, "uamc-campaign", f"uamc run campaigns/{name}.yaml -o {path}")
        f.attrs["seed"] = np.int64(seed)
        f.attrs["n_trials"] = np.int64(n_trials)
        f.attrs["design"] = design
        f.attrs["complete"] = np.int8(1 if n_not_run == 0 else 0)
        f.attrs["wall_time_s"] = np.float64(12.5 + 0.01 * n_trials)
        f.attrs["threads"] = np.int64(2)
        f.attrs["ranks"] = np.int64(1)
        f.attrs["shard_index"] = np.int64(0)
        f.attrs["shard_count"] = np.int64(1)
        if design == "saltelli" and declare_saltelli:
            f.attrs["saltelli_n_base"] = np.int64(n_trials // (n_params + 2))
            f.attrs["saltelli_k"] = np.int64(n_params)
            f.attrs["saltelli_layout"] = (
                "sample-major: row s*(k+2) is A, s*(k+2)+1+j is AB_j, s*(k+2)+k+1 is B"
                if layout == "interleaved" else
                "blocks: row s is A, N+s is B, (2+j)N+s is AB_j")
        src = CAMPAIGN_YAML.format(name=name, n=n_trials, seed=seed, design=design)
        _text(f, "campaign_source", src)
        _text(f, "campaign_file", f"campaigns/{name}.yaml")
        _text(f, "scenario_file", "scenarios/figure8_moving_arm.yaml")
        _text(f, "scenario_source", "name: figure8_moving_arm\n")
        _text(f, "campaign_resolved", src + "resolved: true\n")
        _text(f, "base_scenario", SCENARIO_YAML.format(
            name="figure8_moving_arm", mass=1.6, m1=0.1, m2=0.1, m3=0.1,
            duration=duration, dt=0.01))
        _derived(f, "derived", "figure8_moving_arm", 1.6, (0.1, 0.1, 0.1), PAYLOAD_MASS, duration)
        g = f.create_group("trials")
        write_trial_table(g, P, names, metrics, outcome, ftime, status, units)
        g.attrs["design_dims"] = np.array(names, dtype=object)
        if with_timeseries and n_timeseries > 0:
            done = np.nonzero(status == 1)[0]
            step = max(1, done.size // n_timeseries)
            sel = done[::step][:n_timeseries]
            ts = f.create_group("timeseries")
            ts.attrs["selection"] = f"every_nth={step}"
            if n_worst_rows:
                bad = np.where(outcome[done] != 0, np.inf, metrics["rms_pos_err"][done])
                worst = done[np.argsort(-bad, kind="stable")[:n_worst_rows]]
                sel = np.r_[sel, worst]
                ts.attrs["selection"] = (f"every_nth={step}; worst_k="
                                         f"{n_worst_rows + n_unknown_series} by rms_pos_err")
            _ds(ts, "trial_index", np.r_[sel, -np.ones(n_unknown_series, int)].astype(np.int64),
                "1", "trial of each row (-1: not yet known)", dtype=np.int64)
            t = np.linspace(0.0, duration, n_samples)
            _ds(ts, "t", t, "s", "common time grid")
            K = sel.size
            r = rng.uniform(0.7, 1.3, (K, 1))
            rms = metrics["rms_pos_err"][sel][:, None]
            w = 2 * np.pi / 10
            pos = 3.0 * r * np.exp(-0.6 * t)[None, :] + rms * (1 + 0.5 * np.sin(
                3 * t[None, :] + rng.uniform(0, 6, (K, 1))))
            yaw = 2.3 * np.exp(-1.2 * t)[None, :] * r + metrics["rms_yaw_err"][sel][:, None] \
                * np.sin(2 * t[None, :])
            p_d = np.stack([1.5 * np.sin(w * t), np.sin(2 * w * t), -np.ones_like(t)], -1)
            p_d = np.broadcast_to(p_d, (K, t.size, 3)).copy()
            p = p_d + pos[:, :, None] / np.sqrt(3)
            psi_d = np.broadcast_to(0.75 * np.pi * np.cos(w * t), (K, t.size)).copy()
            psi = psi_d + yaw
            u = np.broadcast_to(1.9 * 9.81 + 0.5 * np.sin(2 * t), (K, t.size)).copy()
            tau = 0.05 * np.broadcast_to(np.stack([np.sin(t), np.cos(t), np.sin(2 * t)], -1),
                                         (K, t.size, 3)).copy()
            a_hat = 1 / 1.9 + (1 / (0.7 * 1.9) - 1 / 1.9) * np.exp(-0.4 * t)[None, :] * r
            series = dict(pos_err=(pos, "m", None), yaw_err=(yaw, "rad", None),
                          p=(p, "m", "W"), p_d=(p_d, "m", "W"), psi=(psi, "rad", None),
                          psi_d=(psi_d, "rad", None), u=(u, "N", None),
                          tau=(tau, "N m", "B"), a_hat=(a_hat, "1/kg", None))
            tf = ftime[sel]
            for k, (arr, unit, frame) in series.items():
                arr = np.array(arr, dtype=float)
                after = t[None, :] > tf[:, None]
                arr[after] = np.nan
                if n_unknown_series:
                    arr = np.concatenate([arr, np.full((n_unknown_series,) + arr.shape[1:],
                                                       np.nan)])
                _ds(ts, k, arr, unit, k, frame, "x,y,z" if arr.ndim == 3 else None,
                    compress=True)
    return path


# ----------------------------------------------------------------------------------------
# Tuning

GAINS = [("k1", 0.1, 2.0, 0.4), ("k2", 0.1, 2.0, 0.5), ("k3", 0.1, 2.0, 0.5),
         ("k4", 1.0, 30.0, 7.0), ("k_df", 0.1, 5.0, 1.0), ("lambda", 0.5, 10.0, 3.0),
         ("k_dtau", 0.5, 20.0, 5.0), ("k_psi", 0.1, 5.0, 1.0)]


def write_tune(path: str, n_eval: int = 40, seed: int = 3, n_heldout: int = 200,
               n_params: int = 6, with_heldout: bool = True) -> str:
    """Write a synthetic ``uamc-tune`` file (a noisy bowl in log-gain space)."""
    rng = np.random.default_rng(seed)
    names = [g[0] for g in GAINS]
    lo = np.array([g[1] for g in GAINS])
    hi = np.array([g[2] for g in GAINS])
    x0 = np.array([g[3] for g in GAINS])
    opt = np.sqrt(lo * hi) * np.array([1.5, 1.2, 1.1, 1.3, 1.0, 0.9, 1.1, 1.0])
    X = np.empty((n_eval, len(GAINS)))
    X[0] = x0
    cur = np.log(x0)
    for e in range(1, n_eval):  # a drifting search towards opt
        step = 0.3 * (np.log(opt) - cur) + 0.25 * rng.standard_normal(len(GAINS)) / \
            np.sqrt(1 + e / 5)
        cand = np.clip(cur + step, np.log(lo), np.log(hi))
        X[e] = np.exp(cand)
        cur = cand if rng.uniform() < 0.7 else cur
    dist = np.sum((np.log(X) - np.log(opt)) ** 2, axis=1)
    p95 = 0.08 + 0.05 * dist + 0.003 * rng.standard_normal(n_eval)
    failure_rate = np.clip(0.002 + 0.004 * dist + 0.002 * rng.standard_normal(n_eval),
                           0, 1)
    failure_rate[rng.uniform(size=n_eval) < 0.2] += 0.015  # some evaluations infeasible
    failure_rate[0] = 0.004
    tilt_p99 = 0.6 + 0.1 * dist
    objective = p95
    constraints = {"failure_rate_max": failure_rate - 0.01, "max_tilt_p99": tilt_p99 - 1.0}
    feasible = np.all(np.column_stack(list(constraints.values())) <= 0, axis=1)
    best = int(np.argmin(np.where(feasible, objective, np.inf))) if feasible.any() else \
        int(np.argmin(objective))
    with h5py.File(path, "w") as f:
        _root_attrs(f, "uamc-tune", f"uamc tune tune/p95.yaml -o {path}")
        f.attrs["algorithm"] = "LN_COBYLA"
        f.attrs["seed"] = np.int64(seed)
        f.attrs["n_evaluations"] = np.int64(n_eval)
        f.attrs["best_evaluation"] = np.int64(best)
        _text(f, "tune_source", "algorithm: LN_COBYLA\nobjective: p95(rms_pos_err)\n"
              "constraints:\n  - failure_rate <= 0.01\n  - p99(max_tilt) <= 1.0\n")
        _text(f, "campaign_source", CAMPAIGN_YAML.format(name="tune_inner", n=100, seed=seed,
                                                         design="monte_carlo"))
        _text(f, "base_scenario", SCENARIO_YAML.format(
            name="figure8_moving_arm", mass=1.6, m1=0.1, m2=0.1, m3=0.1, duration=20,
            dt=0.01))
        ev = f.create_group("evaluations")
        _ds(ev, "index", np.arange(n_eval, dtype=np.int64), "1", "evaluation", dtype=np.int64)
        gg = ev.create_group("gains")
        for i, (nm, l, h, s) in enumerate(GAINS):
            d = _ds(gg, nm, X[:, i], "1", f"controller gain {nm}")
            d.attrs["lower"] = np.float64(l)
            d.attrs["upper"] = np.float64(h)
            d.attrs["start"] = np.float64(s)
        _ds(ev, "objective", objective, "m", "p95 of rms_pos_err over the tuning trials")
        gc = ev.create_group("constraints")
        for k, v in constraints.items():
            _ds(gc, k, v, "1", f"constraint {k} (<= 0 satisfied)")
        gs = ev.create_group("stats")
        _ds(gs, "p95_rms_pos_err", p95, "m", "p95 of rms_pos_err")
        _ds(gs, "failure_rate", failure_rate, "1", "fraction of failed trials")
        _ds(gs, "p99_max_tilt", tilt_p99, "rad", "p99 of max_tilt")
        _ds(ev, "wall_time_s", rng.uniform(4, 6, n_eval), "s", "wall time per evaluation")
        if with_heldout:
            P, pn, units = campaign_params(n_heldout, n_params, seed + 7)
            ms, o_s, ft_s = campaign_metrics(P, pn, np.random.default_rng(seed + 8))
            mb, o_b, ft_b = campaign_metrics(P, pn, np.random.default_rng(seed + 8),
                                             scale={"rms_pos_err": 0.7, "max_pos_err": 0.8})
            st = np.ones(n_heldout, dtype=np.int8)
            for which, (m, o, ft) in (("start", (ms, o_s, ft_s)), ("best", (mb, o_b, ft_b))):
                g = f.create_group(f"heldout/{which}/trials")
                write_trial_table(g, P, pn, m, o, ft, st, units)
            c = f.create_group("heldout/comparison")
            for stat, fn in (("p95_rms_pos_err", lambda m: np.quantile(m["rms_pos_err"], .95)),
                             ("failure_rate", None)):
                if fn is None:
                    vs, vb = float(np.mean(o_s != 0)), float(np.mean(o_b != 0))
                else:
                    vs, vb = float(fn(ms)), float(fn(mb))
                c.attrs[f"{stat}.in_sample_start"] = np.float64(p95[0] if fn else
                                                                failure_rate[0])
                c.attrs[f"{stat}.in_sample_best"] = np.float64(p95[best] if fn else
                                                               failure_rate[best])
                c.attrs[f"{stat}.heldout_start"] = np.float64(vs)
                c.attrs[f"{stat}.heldout_best"] = np.float64(vb)
                c.attrs[f"{stat}.diff_ci"] = np.array([vb - vs - 0.01, vb - vs + 0.01])
    return path


def main(argv=None) -> int:
    """``python3 -m synthetic OUT.h5 [--paired OTHER.h5]``: the benchmark's campaign (10,000
    trials, 15 parameters, 100 series of 1001 samples; analysis/README.md, "Benchmark")."""
    import argparse
    ap = argparse.ArgumentParser(prog="python3 -m synthetic", description=main.__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--paired", help="also write a paired campaign (rms_pos_err x 0.9) here")
    ap.add_argument("--trials", type=int, default=10_000)
    ap.add_argument("--params", type=int, default=15)
    ap.add_argument("--series", type=int, default=100, help="trials with /timeseries")
    ap.add_argument("--samples", type=int, default=1001, help="time samples per series")
    a = ap.parse_args(argv)
    kw = dict(n_trials=a.trials, n_params=a.params, n_timeseries=a.series,
              n_samples=a.samples, duration=100.0)
    write_campaign(a.out, **kw)
    if a.paired:
        write_campaign(a.paired, scale={"rms_pos_err": 0.9}, **kw)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
