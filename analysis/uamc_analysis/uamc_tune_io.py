"""The reader of uamc tuning files (``uamc-tune``, docs/FORMAT.md): evaluations, held-out
comparison, Pareto front and racing tables."""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any, Dict, Optional

import numpy as np
import h5py

from .uamc_file import UamcFileError, _meta, _read_text, _to_py, attrs_dict, open_uamc
from .uamc_io import TrialTable, load_trial_table

@dataclass
class Tune:
    path: str
    attrs: Dict[str, Any]
    tune_source: str
    campaign_source: str
    base_scenario: str
    index: np.ndarray
    gains: Dict[str, np.ndarray]
    gain_meta: Dict[str, Dict[str, Any]]      # all attributes of each gain dataset
    objective: np.ndarray
    constraints: Dict[str, np.ndarray]
    stats: Dict[str, np.ndarray]
    wall_time_s: Optional[np.ndarray]
    heldout: Dict[str, TrialTable]            # 'start', 'best' when present
    heldout_comparison: Dict[str, Any]        # attributes of /heldout/comparison
    meta: Dict[str, Dict[str, str]] = field(default_factory=dict)  # unit, description of
    #                                          objective, constraints/<n>, stats/<n>
    # /pareto (docs/FORMAT.md): {"attrs", "runs": [{"weight" (or epsilon), "stats", "n_failed",
    # "feasible"}], "front": {column: array}, "front_gains": {gain: array}, "units"}; {} if none
    pareto: Dict[str, Any] = field(default_factory=dict)
    # /racing: {"attrs", column: array for candidate, rung, n_trials, kept, objective,
    # max_violation, candidate_x}; {} if none
    racing: Dict[str, Any] = field(default_factory=dict)

    @property
    def n_evaluations(self) -> int:
        return int(self.objective.size)

    def feasible(self) -> np.ndarray:
        """Evaluations whose every constraint is <= 0 (and objective finite)."""
        ok = np.isfinite(self.objective)
        for c in self.constraints.values():
            ok &= np.nan_to_num(c, nan=np.inf) <= 0.0
        return ok

    def best_evaluation(self) -> int:
        """Row of the best evaluation: the file's ``best_evaluation`` if valid, else the
        feasible evaluation of least objective (or the least objective overall)."""
        b = self.attrs.get("best_evaluation", None)
        if b is not None:
            rows = np.nonzero(self.index == int(b))[0]
            if rows.size:
                return int(rows[0])
        feas = self.feasible()
        obj = np.where(feas, self.objective, np.inf) if feas.any() else \
            np.nan_to_num(self.objective, nan=np.inf)
        return int(np.argmin(obj))

    def gain_bounds(self, name: str):
        """(lower, upper) of a gain from its dataset attributes, or None."""
        meta = self.gain_meta.get(name, {})
        lo = hi = None
        for k in ("lower", "lower_bound", "lb", "min"):
            if k in meta:
                lo = float(meta[k])
        for k in ("upper", "upper_bound", "ub", "max"):
            if k in meta:
                hi = float(meta[k])
        if (lo is None or hi is None) and "bounds" in meta:
            b = meta["bounds"]
            if isinstance(b, str):
                b = [float(x) for x in re.split(r"[,\s\[\]]+", b) if x]
            if len(b) >= 2:
                lo, hi = float(b[0]), float(b[1])
        if lo is None or hi is None or not hi > lo:
            return None
        return lo, hi

    def start_gains(self) -> Dict[str, float]:
        """Start gains: the ``start``/``initial`` attribute of each gain, else evaluation 0."""
        out = {}
        for name, vals in self.gains.items():
            meta = self.gain_meta.get(name, {})
            v = None
            for k in ("start", "initial", "x0"):
                if k in meta:
                    v = float(meta[k])
                    break
            out[name] = v if v is not None else float(vals[0])
        return out


def _group_arrays(g, rows: Optional[int] = None) -> Dict[str, np.ndarray]:
    out = {}
    if g is None:
        return out
    for name, ds in g.items():
        if isinstance(ds, h5py.Dataset):
            out[name] = np.asarray(ds[()], dtype=float)[:rows]
    return out


def _load_pareto(f) -> Dict[str, Any]:
    if "pareto" not in f:
        return {}
    g = f["pareto"]
    out: Dict[str, Any] = {"attrs": attrs_dict(g), "runs": [], "front": {}, "front_gains": {},
                           "units": {}}
    k = 0
    while f"run_{k}" in g:
        r = g[f"run_{k}"]
        rows = int(r.attrs["rows"]) if "rows" in r.attrs else None
        out["runs"].append({
            "weight": float(_to_py(r.attrs.get("weight", r.attrs.get("epsilon", float("nan"))))),
            "stats": _group_arrays(r.get("stats"), rows),
            "constraints": _group_arrays(r.get("constraints"), rows),
            "n_failed": np.asarray(r["n_failed"][()], dtype=np.int64)[:rows],
            "feasible": np.asarray(r["feasible"][()], dtype=np.int64)[:rows] != 0})
        k += 1
    if "front" in g:
        fr = g["front"]
        for name, ds in fr.items():
            if isinstance(ds, h5py.Dataset):
                out["front"][name] = np.asarray(ds[()])
                out["units"][name] = _meta(ds).get("unit", "")
        out["front_gains"] = _group_arrays(fr.get("gains"))
    return out


def _load_racing(f) -> Dict[str, Any]:
    if "racing" not in f:
        return {}
    g = f["racing"]
    out: Dict[str, Any] = {"attrs": attrs_dict(g)}
    for name, ds in g.items():
        if isinstance(ds, h5py.Dataset):
            out[name] = np.asarray(ds[()])
    return out


def load_tune(path: str) -> Tune:
    """Load a ``uamc-tune`` file; ``/heldout`` is optional."""
    f, _ = open_uamc(path, "uamc-tune")
    with f:
        if "evaluations" not in f:
            raise UamcFileError(f"{path}: tuning file without an /evaluations group")
        ev = f["evaluations"]
        # The committed row count (FORMAT.md): a row written but not committed before a
        # kill is not a row. Files without the attribute: every stored row.
        rows = int(ev.attrs["rows"]) if "rows" in ev.attrs else None
        obj = np.asarray(ev["objective"][()], dtype=float)[:rows] if "objective" in ev else \
            np.zeros(0)
        index = np.asarray(ev["index"][()], dtype=np.int64)[:rows] if "index" in ev else \
            np.arange(obj.size, dtype=np.int64)
        gains, gmeta = {}, {}
        if "gains" in ev:
            for name, ds in ev["gains"].items():
                gains[name] = np.asarray(ds[()], dtype=float)[:rows]
                gmeta[name] = attrs_dict(ds)
        meta = {}
        if "objective" in ev:
            meta["objective"] = _meta(ev["objective"])
        for sub in ("constraints", "stats"):
            if sub in ev:
                for name, ds in ev[sub].items():
                    if isinstance(ds, h5py.Dataset):
                        meta[f"{sub}/{name}"] = _meta(ds)
        heldout, comp = {}, {}
        if "heldout" in f:
            for which in ("start", "best"):
                key = f"heldout/{which}/trials"
                if key in f:
                    heldout[which] = load_trial_table(f[key])
            if "heldout/comparison" in f:
                comp = attrs_dict(f["heldout/comparison"])
        return Tune(path=path, attrs=attrs_dict(f),
                    tune_source=_read_text(f, "tune_source") or "",
                    campaign_source=_read_text(f, "campaign_source") or "",
                    base_scenario=_read_text(f, "base_scenario") or "",
                    index=index, gains=gains, gain_meta=gmeta, objective=obj,
                    constraints=_group_arrays(ev.get("constraints"), rows),
                    stats=_group_arrays(ev.get("stats"), rows),
                    wall_time_s=(np.asarray(ev["wall_time_s"][()], dtype=float)[:rows]
                                 if "wall_time_s" in ev else None),
                    heldout=heldout, heldout_comparison=comp, meta=meta,
                    pareto=_load_pareto(f), racing=_load_racing(f))


