"""Readers for the uamc HDF5 files (trace, campaign, tuning), as laid out in docs/FORMAT.md.

Opening a file, its format and checksum checks are in uamc_file.py (re-exported here). The
readers are tolerant: optional groups and attributes may be absent and come back as
``None`` or empty dictionaries. Units, metric names and the scenario's derived facts are
read from the file (the metric table uamc writes, ``/derived``), never re-derived here.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

import numpy as np
import h5py

from .uamc_file import (DEFAULT_OUTCOME_NAMES, FORMATS, ROOT_ATTRS, DamagedFileError,  # noqa: F401
                        UamcFileError, _meta, _names_attr, _read_text, _to_py, attrs_dict,
                        damaged_records, file_kind, open_uamc, verify_checksums)

# ----------------------------------------------------------------------------------------
# Trace

@dataclass
class Derived:
    """The facts of the resolved scenario uamc writes into the group ``/derived``
    (docs/FORMAT.md, "Derived facts"); ``None`` where the file has none (files written
    before the group existed: the plots then leave out what needs them)."""
    scenario_name: Optional[str] = None
    a_true: Optional[float] = None                   # 1/kg, true a = 1/m of model (4)
    a_true_payload_attached: Optional[float] = None  # 1/kg, while the payload is held
    metric_window_start: Optional[float] = None      # s
    metric_window_end: Optional[float] = None        # s (the run's end when open)

    @property
    def model_mass(self) -> Optional[float]:
        """m = 1 / a_true (kg): the mass model (4) uses, without the payload."""
        return 1.0 / self.a_true if self.a_true else None


def read_derived(f, group: str = "derived") -> Derived:
    """The ``/derived`` group (or another path) of an open file; empty when absent."""
    if group not in f or not isinstance(f[group], h5py.Group):
        return Derived()
    a = attrs_dict(f[group])

    def num(k):
        try:
            return float(a[k]) if k in a else None
        except (TypeError, ValueError):
            return None
    name = a.get("scenario_name")
    return Derived(scenario_name=str(name) if name is not None else None,
                   a_true=num("a_true"), a_true_payload_attached=num("a_true_payload_attached"),
                   metric_window_start=num("metric_window_start"),
                   metric_window_end=num("metric_window_end"))


@dataclass
class Trace:
    path: str
    attrs: Dict[str, Any]
    scenario: str
    scenario_source: str
    metrics: Dict[str, float]
    outcome: int
    outcome_name: str
    failure_reason: str
    failure_time: float
    signals: Dict[str, np.ndarray]
    signal_meta: Dict[str, Dict[str, str]]
    metric_units: Dict[str, str] = field(default_factory=dict)  # from /metrics units
    derived: Derived = field(default_factory=Derived)

    def has(self, *names: str) -> bool:
        return all(n in self.signals for n in names)

    @property
    def succeeded(self) -> bool:
        return self.outcome == 0


def load_trace(path: str) -> Trace:
    """Load a ``uamc-trace`` file; ``/timeseries`` and single signals are optional."""
    f, _ = open_uamc(path, "uamc-trace")
    with f:
        attrs = attrs_dict(f)
        metrics: Dict[str, float] = {}
        metric_units: Dict[str, str] = {}
        outcome, outcome_name, reason, ftime = 0, "success", "", float("nan")
        if "metrics" in f:
            m = attrs_dict(f["metrics"])
            outcome = int(m.pop("outcome", 0))
            outcome_name = str(m.pop("outcome_name", DEFAULT_OUTCOME_NAMES[outcome]
                                     if 0 <= outcome < len(DEFAULT_OUTCOME_NAMES) else
                                     str(outcome)))
            reason = str(m.pop("failure_reason", ""))
            ftime = float(m.pop("failure_time", float("nan")))
            names = _names_attr(m.pop("names", []))
            units = _names_attr(m.pop("units", []))
            m.pop("descriptions", None)
            metric_units = dict(zip(names, units)) if len(names) == len(units) else {}
            for k in names:  # the metric table's order first (attribute names)
                if k in m:
                    m[k] = m.pop(k)
            for k, v in m.items():
                try:
                    metrics[k] = float(v)
                except (TypeError, ValueError):
                    pass
        signals, meta = {}, {}
        if "timeseries" in f and isinstance(f["timeseries"], h5py.Group):
            for name, ds in f["timeseries"].items():
                if isinstance(ds, h5py.Dataset) and ds.dtype.kind in "fiub":
                    signals[name] = np.asarray(ds[()], dtype=float)
                    meta[name] = _meta(ds)
        return Trace(path=path, attrs=attrs, scenario=_read_text(f, "scenario") or "",
                     scenario_source=_read_text(f, "scenario_source") or "",
                     metrics=metrics, outcome=outcome, outcome_name=outcome_name,
                     failure_reason=reason, failure_time=ftime, signals=signals,
                     signal_meta=meta, metric_units=metric_units, derived=read_derived(f))


# ----------------------------------------------------------------------------------------
# Trial tables (campaign /trials and tuning /heldout/*/trials)

@dataclass
class TrialTable:
    """Rows of a trial table; with ``only_done`` just the rows with status == 1."""
    index: np.ndarray                   # int64 trial index per row
    outcome: np.ndarray                 # int32 outcome code per row
    failure_time: np.ndarray            # float64
    params: Dict[str, np.ndarray]       # scenario path -> values (ordered as in the file)
    metrics: Dict[str, np.ndarray]      # metric name -> values
    outcome_names: List[str]
    param_meta: Dict[str, Dict[str, str]] = field(default_factory=dict)
    metric_meta: Dict[str, Dict[str, str]] = field(default_factory=dict)
    n_rows_total: int = 0               # rows in the file (done or not)
    n_done: int = 0
    attrs: Dict[str, Any] = field(default_factory=dict)  # attributes of the trials group

    def __len__(self) -> int:
        return int(self.index.size)

    @property
    def failed(self) -> np.ndarray:
        return self.outcome != 0

    def outcome_name(self, code: int) -> str:
        code = int(code)
        if 0 <= code < len(self.outcome_names):
            return self.outcome_names[code]
        return f"code_{code}"

    def param_matrix(self, names: Optional[List[str]] = None) -> np.ndarray:
        names = list(self.params) if names is None else names
        if not names:
            return np.zeros((len(self), 0))
        return np.column_stack([self.params[n] for n in names])

    def metric_unit(self, name: str) -> str:
        """The unit the file gives the metric's dataset ("" when it gives none)."""
        return self.metric_meta.get(name, {}).get("unit", "")

    def param_unit(self, name: str) -> str:
        return self.param_meta.get(name, {}).get("unit", "")

    def rows_for(self, trial_indices) -> np.ndarray:
        """Row positions of the given trial indices (-1 where absent)."""
        pos = {int(t): i for i, t in enumerate(self.index)}
        return np.array([pos.get(int(t), -1) for t in np.atleast_1d(trial_indices)], int)


def load_trial_table(group, only_done: bool = True) -> TrialTable:
    """Read a ``trials`` group (``index``, ``status``, ``outcome``, ``params/``, ``metrics/``)."""
    def ds(name, dtype, default=None):
        if name in group:
            return np.asarray(group[name][()], dtype=dtype)
        return default

    outcome = ds("outcome", np.int64)
    n = None
    for cand in ("index", "status", "outcome", "failure_time"):
        if cand in group:
            n = int(group[cand].shape[0])
            break
    if n is None:
        # fall back to the length of the first param or metric
        for sub in ("metrics", "params"):
            if sub in group and len(group[sub]) > 0:
                n = int(next(iter(group[sub].values())).shape[0])
                break
    if n is None:
        n = 0
    index = ds("index", np.int64, np.arange(n, dtype=np.int64))
    status = ds("status", np.int64, np.ones(n, dtype=np.int64))
    if outcome is None:
        outcome = np.zeros(n, dtype=np.int64)
    ftime = ds("failure_time", float, np.full(n, np.nan))
    names = DEFAULT_OUTCOME_NAMES
    if "outcome" in group and "outcome_names" in group["outcome"].attrs:
        names = _names_attr(group["outcome"].attrs["outcome_names"])

    mask = (status == 1) if only_done else np.ones(n, dtype=bool)
    params, pmeta, metrics, mmeta = {}, {}, {}, {}
    for sub, out, meta in (("params", params, pmeta), ("metrics", metrics, mmeta)):
        if sub in group and isinstance(group[sub], h5py.Group):
            # params may be nested (h5py treats '/' in a name as a group separator)
            def visit(name, obj, out=out, meta=meta):
                if isinstance(obj, h5py.Dataset) and obj.shape and obj.shape[0] == n:
                    out[name] = np.asarray(obj[()], dtype=float)[mask]
                    meta[name] = _meta(obj)
            group[sub].visititems(visit)
            # visititems walks in alphabetical order; the metrics follow the metric table's
            # order when the file states it (attribute names of the metrics group).
            if sub == "metrics" and "names" in group[sub].attrs:
                order = _names_attr(group[sub].attrs["names"])
                ordered = {k: out[k] for k in order if k in out}
                ordered.update((k, v) for k, v in out.items() if k not in ordered)
                out.clear()
                out.update(ordered)
    return TrialTable(index=index[mask], outcome=outcome[mask].astype(np.int64),
                      failure_time=ftime[mask], params=params, metrics=metrics,
                      outcome_names=list(names), param_meta=pmeta, metric_meta=mmeta,
                      n_rows_total=n, n_done=int(np.count_nonzero(status == 1)),
                      attrs=attrs_dict(group))


# ----------------------------------------------------------------------------------------
# Campaign

@dataclass
class CampaignTimeseries:
    trial_index: np.ndarray
    t: np.ndarray
    signals: Dict[str, np.ndarray]          # (K, S) or (K, S, k)
    selection: str = ""
    signal_meta: Dict[str, Dict[str, str]] = field(default_factory=dict)
    #: per row: True for the unbiased subset (every n-th trial; the first rows uamc
    #: writes), False for a worst-k row (replayed after the run because it was bad)
    unbiased: Optional[np.ndarray] = None
    every_nth: int = 0
    worst_k: int = 0
    worst_metric: str = ""


def parse_selection(text: str) -> Dict[str, Any]:
    """The /timeseries attribute ``selection`` ("every_nth=10; worst_k=5 by rms_pos_err")
    as {every_nth, worst_k, worst_metric} (0 / "" where absent)."""
    out: Dict[str, Any] = {"every_nth": 0, "worst_k": 0, "worst_metric": ""}
    for part in (text or "").split(";"):
        part = part.strip()
        m = re.match(r"^every_nth\s*=\s*(\d+)$", part)
        if m:
            out["every_nth"] = int(m.group(1))
        m = re.match(r"^worst_k\s*=\s*(\d+)(?:\s+by\s+(\S+))?$", part)
        if m:
            out["worst_k"] = int(m.group(1))
            out["worst_metric"] = m.group(2) or ""
    return out


@dataclass
class Campaign:
    path: str
    attrs: Dict[str, Any]
    campaign_source: str
    campaign_resolved: str
    base_scenario: str
    trials: TrialTable
    timeseries: Optional[CampaignTimeseries]
    texts: Dict[str, str] = field(default_factory=dict)  # campaign_file, scenario_source, ...
    derived: Derived = field(default_factory=Derived)     # of the base scenario

    @property
    def design(self) -> str:
        return str(self.attrs.get("design", ""))

    @property
    def design_dims(self) -> List[str]:
        """Names of the design's u-dimensions (/trials attribute design_dims), if stored."""
        d = self.trials.attrs.get("design_dims")
        if d is None:
            return []
        return _names_attr(d) if not isinstance(d, list) else [str(x) for x in d]


def _load_campaign_timeseries(g) -> Optional[CampaignTimeseries]:
    if "t" not in g:
        return None
    t = np.asarray(g["t"][()], dtype=float)
    if "trial_index" in g:
        ti = np.asarray(g["trial_index"][()], dtype=np.int64)
    else:
        ti = None
    signals, meta = {}, {}
    for name, ds in g.items():
        if name in ("t", "trial_index", "row_crc") or not isinstance(ds, h5py.Dataset):
            continue
        if ds.ndim >= 2 and ds.shape[1] == t.size:
            signals[name] = np.asarray(ds[()], dtype=float)
            meta[name] = _meta(ds)
    if ti is None:
        k = next(iter(signals.values())).shape[0] if signals else 0
        ti = np.arange(k, dtype=np.int64)
    sel = str(_to_py(g.attrs.get("selection", "")))
    how = parse_selection(sel)
    # uamc writes the every-n-th rows first (trial r * n in row r), then the worst-k rows
    unbiased = np.zeros(ti.size, bool)
    if how["every_nth"] > 0:
        unbiased[:] = True
        if how["worst_k"] > 0:
            unbiased[max(0, ti.size - how["worst_k"]):] = False
    elif how["worst_k"] == 0:
        unbiased[:] = True  # no selection stated: every stored row counts
    keep = ti >= 0  # uamc writes -1 for rows whose trial is not known yet
    if not np.all(keep):
        ti = ti[keep]
        unbiased = unbiased[keep]
        signals = {k: v[keep] for k, v in signals.items()}
    return CampaignTimeseries(trial_index=ti, t=t, signals=signals, selection=sel,
                              signal_meta=meta, unbiased=unbiased, **how)


def load_campaign(path: str, only_done: bool = True) -> Campaign:
    """Load a ``uamc-campaign`` file; by default only the rows with status == 1."""
    f, _ = open_uamc(path, "uamc-campaign")
    with f:
        if "trials" not in f:
            raise UamcFileError(f"{path}: campaign file without a /trials group")
        ts = None
        if "timeseries" in f and isinstance(f["timeseries"], h5py.Group):
            ts = _load_campaign_timeseries(f["timeseries"])
        return Campaign(path=path, attrs=attrs_dict(f),
                        campaign_source=_read_text(f, "campaign_source") or "",
                        campaign_resolved=_read_text(f, "campaign_resolved") or "",
                        base_scenario=_read_text(f, "base_scenario") or "",
                        trials=load_trial_table(f["trials"], only_done), timeseries=ts,
                        texts={k: _read_text(f, k) for k in ("campaign_file", "scenario_source",
                                                            "scenario_file") if k in f},
                        derived=read_derived(f))
