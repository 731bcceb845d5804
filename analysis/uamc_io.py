"""Readers for the uamc HDF5 files (trace, campaign, tuning), as laid out in docs/FORMAT.md.

The readers are tolerant: optional groups (``/timeseries``, ``/heldout``, single signals,
metrics or attributes) may be absent and come back as ``None`` or empty dictionaries; a
file that is missing, not HDF5, or of another ``format`` raises :class:`UamcFileError`
with a message a user can act on (the command-line scripts turn it into exit code 2).
Every file is checked against its checksums when opened (docs/FORMAT.md: trial rows, time
series rows, stored texts; the same checks as ``uamc check``): a damaged one raises
:class:`DamagedFileError` naming what is damaged (exit code 1 in the scripts).

Only h5py and numpy are used.
"""
from __future__ import annotations

import os
import re
import zlib
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

import numpy as np

try:  # h5py is a hard requirement, but give a clear message if it is missing
    import h5py
except ImportError as exc:  # pragma: no cover
    raise SystemExit("uamc analysis needs python3-h5py (run with /usr/bin/python3)") from exc

FORMATS = ("uamc-trace", "uamc-campaign", "uamc-tune")

#: Outcome names in code order (docs/FORMAT.md); used when a file lacks ``outcome_names``.
DEFAULT_OUTCOME_NAMES = [
    "success", "non_finite_state", "tilt_limit", "position_error_limit",
    "singular_attitude", "singular_thrust", "a_hat_at_bound", "controller_non_finite",
    "not_run", "step_size_underflow",
]

#: Per-trial metric names and units (docs/FORMAT.md), in the documented order.
METRIC_UNITS = {
    "rms_pos_err": "m", "max_pos_err": "m", "final_pos_err": "m",
    "rms_yaw_err": "rad", "max_yaw_err": "rad", "settling_time": "s",
    "effort_thrust": "N² s", "effort_torque": "N² m² s", "max_tilt": "rad",
    "thrust_limit_fraction": "1", "a_hat_bound_fraction": "1", "max_joint_err": "rad",
    "sim_time": "s",
}

ROOT_ATTRS = ("format", "format_version", "uamc_version", "git_revision", "created_utc",
              "command_line")


class UamcFileError(Exception):
    """A file that cannot be read as the expected uamc format (missing, not HDF5, wrong kind)."""


class DamagedFileError(UamcFileError):
    """A uamc file whose stored checksums do not match its records (changed after uamc wrote it)."""


# ----------------------------------------------------------------------------------------
# Low-level helpers

def _to_py(value: Any) -> Any:
    """HDF5 attribute/dataset value -> plain Python (str, int, float, list)."""
    if isinstance(value, bytes):
        return value.decode("utf-8", errors="replace")
    if isinstance(value, np.ndarray):
        if value.dtype.kind in ("O", "S", "U"):
            return [_to_py(v) for v in value.tolist()]
        if value.ndim == 0:
            return value.item()
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value


def attrs_dict(obj) -> Dict[str, Any]:
    """All attributes of an HDF5 object as plain Python values."""
    return {k: _to_py(obj.attrs[k]) for k in obj.attrs.keys()}


def _read_text(f, name: str) -> Optional[str]:
    if name not in f:
        return None
    obj = f[name]
    if not isinstance(obj, h5py.Dataset):
        return None
    v = obj[()]
    v = _to_py(v)
    if isinstance(v, list):
        v = "\n".join(str(x) for x in v)
    return str(v)


def _meta(ds) -> Dict[str, str]:
    out = {}
    # censored_by: a censored metric's bound metric (docs/FORMAT.md, "Censored metrics")
    for k in ("unit", "description", "frame", "components", "censored_by"):
        if k in ds.attrs:
            out[k] = str(_to_py(ds.attrs[k]))
    return out


def _names_attr(value) -> List[str]:
    """An attribute listing names: an array of strings or one comma/space separated string."""
    v = _to_py(value)
    if isinstance(v, list):
        return [str(x).strip() for x in v]
    return [s.strip() for s in re.split(r"[,;\s]+", str(v)) if s.strip()]


def open_uamc(path: str, expected: Optional[str | tuple] = None, verify: bool = True):
    """Open ``path`` read-only and check its ``format`` root attribute.

    Returns ``(h5py.File, kind)``. Raises :class:`UamcFileError` for a missing file, a
    file that is not HDF5, a file without a uamc ``format`` attribute, or (with
    ``expected``) a file of another kind, and (with ``verify``, the default)
    :class:`DamagedFileError` for a file whose checksums do not match (damaged_records).
    """
    if not os.path.exists(path):
        raise UamcFileError(f"{path}: no such file")
    if os.path.isdir(path):
        raise UamcFileError(f"{path}: is a directory, expected an HDF5 file")
    try:
        f = h5py.File(path, "r")
    except OSError as exc:
        raise UamcFileError(f"{path}: not a readable HDF5 file ({exc})") from None
    kind = _to_py(f.attrs.get("format", None))
    if kind not in FORMATS:
        f.close()
        raise UamcFileError(
            f"{path}: root attribute 'format' is {kind!r}; expected one of "
            f"{', '.join(FORMATS)} (is this a uamc output file?)")
    if expected is not None:
        exp = (expected,) if isinstance(expected, str) else tuple(expected)
        if kind not in exp:
            f.close()
            raise UamcFileError(f"{path}: is a {kind} file; expected {' or '.join(exp)}")
    if verify:
        try:
            verify_checksums(f, path)
        except Exception:
            f.close()
            raise
    return f, kind


# ----------------------------------------------------------------------------------------
# Checksums (docs/FORMAT.md): the same checks as uamc's own readers (verify_result_file), so
# that an analysis run directly on a file never plots a record whose bytes changed.

def _creation_order(group) -> List[str]:
    """Names of a group's links in creation order (what uamc's checksums follow)."""
    names: List[str] = []
    gid = group.id
    try:
        gid.links.iterate(lambda n: names.append(n.decode("utf-8")), idx_type=h5py.h5.INDEX_CRT_ORDER)
    except Exception:  # creation order not tracked: uamc writes none of those
        names = list(group.keys())
    return names


def _list_of(values) -> str:
    v = [int(x) for x in values]
    out = ", ".join(str(x) for x in v[:20])
    return out + (f", ... ({len(v)} in all)" if len(v) > 20 else "")


def _damaged_trial_rows(group) -> List[int]:
    """Done rows of a trial table whose CRC-32 (``crc``: index int64, outcome int32,
    failure_time, params, metrics, little-endian) does not match; status other than 0/1."""
    status = np.asarray(group["status"][()], dtype=np.int64)
    bad = [int(i) for i in np.nonzero((status != 0) & (status != 1))[0]]
    if "crc" not in group:
        return bad
    n = status.shape[0]
    cols = [("index", "<i8", group["index"][()]), ("outcome", "<i4", group["outcome"][()]),
            ("failure_time", "<f8", group["failure_time"][()])]
    for sub in ("params", "metrics"):
        if sub in group:
            for k, name in enumerate(_creation_order(group[sub])):
                cols.append((f"{sub}{k}", "<f8", group[sub][name][()]))
    rec = np.empty(n, dtype=np.dtype([(name, dt) for name, dt, _ in cols]))  # packed
    for name, _, values in cols:
        rec[name] = values
    raw = memoryview(rec.tobytes())
    size = rec.dtype.itemsize
    crc = np.asarray(group["crc"][()], dtype=np.int64)
    index = rec["index"]
    for i in np.nonzero(status == 1)[0]:
        i = int(i)
        if index[i] != i or zlib.crc32(raw[i * size:(i + 1) * size]) != crc[i]:
            bad.append(i)
    return sorted(bad)


def _damaged_series_trials(f, g) -> List[int]:
    """Trials whose stored time-series row does not match its ``row_crc`` (rows of done
    trials only, as uamc writes them with the trial)."""
    parent = g.name.rsplit("/", 1)[0]
    tg = (parent or "") + "/trials"
    if tg not in f or "status" not in f[tg] or "trial_index" not in g:
        return []
    status = np.asarray(f[tg]["status"][()], dtype=np.int64)
    ti = np.asarray(g["trial_index"][()], dtype=np.int64)
    arrays = [np.asarray(g[n][()], dtype="<f8") for n in _creation_order(g) if n not in ("t", "trial_index", "row_crc")]
    crc = np.asarray(g["row_crc"][()], dtype=float).reshape(-1)
    bad = []
    for r, t in enumerate(ti):
        if t < 0 or t >= status.shape[0] or status[t] != 1:
            continue
        c = 0
        for a in arrays:
            c = zlib.crc32(np.ascontiguousarray(a[r]).tobytes(), c)
        if crc[r] != float(c):
            bad.append(int(t))
    return bad


def _damaged_series_axes(g) -> List[str]:
    """The series index and time grid against their ``crc32`` attributes (CRC-32 of their
    little-endian bytes; absent in files written before them)."""
    out = []
    for name, dtype, what in (("trial_index", "<i8", "the series index"), ("t", "<f8", "the time grid")):
        if name in g and "crc32" in g[name].attrs:
            raw = np.ascontiguousarray(np.asarray(g[name][()], dtype=dtype)).tobytes()
            if zlib.crc32(raw) != int(g[name].attrs["crc32"]):
                out.append(f"{what} {g.name}/{name}")
    return out


def _damaged_append_rows(g) -> List[int]:
    """Committed rows of an append table (a tuning's ``/evaluations``) whose ``crc`` (CRC-32
    of each column's 8 little-endian bytes, in the order of the column names) does not match."""
    rows = int(g.attrs["rows"])
    cols = {}

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and name != "crc":
            cols[name] = obj
    g.visititems(visit)
    names = sorted(cols)
    parts = [np.asarray(cols[n][:rows], dtype="<i8" if cols[n].dtype.kind in "iu" else "<f8") for n in names]
    crc = np.asarray(g["crc"][:rows], dtype=np.int64)
    bad = []
    for r in range(rows):
        c = 0
        for a in parts:
            c = zlib.crc32(a[r:r + 1].tobytes(), c)
        if c != crc[r]:
            bad.append(r)
    return bad


def _text_damaged(ds) -> bool:
    v = ds[()]
    if isinstance(v, str):
        v = v.encode("utf-8")
    if not isinstance(v, bytes):
        return False
    return zlib.crc32(v) != int(ds.attrs["crc32"])


#: The root attributes sealed by ``attrs_crc32`` (storage/file_header.cpp, docs/FORMAT.md),
#: in order, with their kind: i = integer, s = string, l = list of strings.
SEALED_ROOT_ATTRS = (
    ("format", "s"), ("format_version", "i"), ("seed", "i"), ("n_trials", "i"),
    ("trials_setting", "i"), ("design", "s"), ("sampling_algorithm_version", "i"),
    ("shard_index", "i"), ("shard_count", "i"), ("saltelli_n_base", "i"), ("saltelli_k", "i"),
    ("controllers", "l"), ("merged_shards", "i"), ("complete", "i"), ("until", "l"),
    ("until_check_every", "i"), ("until_min_trials", "i"), ("until_max_trials", "i"),
    ("until_stopped_at", "i"), ("until_met", "i"), ("until_values", "l"), ("algorithm", "s"),
    ("n_free", "i"), ("evaluation_trials", "i"), ("evaluation_seed", "i"),
    ("heldout_trials", "i"), ("heldout_seed", "i"), ("n_evaluations", "i"),
    ("best_evaluation", "i"), ("stop_reason", "s"), ("best_gain_names", "l"),
)


def _root_attributes_intact(f) -> bool:
    if "attrs_crc32" not in f.attrs:
        return True  # written before the root attributes were sealed
    text = ""
    for name, kind in SEALED_ROOT_ATTRS:
        if name not in f.attrs:
            continue
        v = _to_py(f.attrs[name])
        if kind == "i":
            v = str(int(v))
        elif kind == "l":
            v = "\x1f".join(str(x) for x in (v if isinstance(v, list) else [v]))
        text += f"{name}={v}\n"
    return zlib.crc32(text.encode("utf-8")) == int(f.attrs["attrs_crc32"])


def damaged_records(f) -> List[str]:
    """What in an open uamc file fails its checksums: the sealed root attributes, trial rows,
    rows of append tables (a tuning's evaluations), time-series rows and stored texts, each named as ``uamc check`` names them; empty when
    intact. Files written
    before checksums existed (no ``crc`` column) have nothing to check."""
    damage: List[str] = []
    if not _root_attributes_intact(f):
        damage.append("the root attributes (attrs_crc32: seed, n_trials, complete, ...)")

    def walk(g):
        for name in _creation_order(g):
            obj = g[name]
            if isinstance(obj, h5py.Group):
                if "status" in obj and "index" in obj:
                    bad = _damaged_trial_rows(obj)
                    if bad:
                        damage.append(f"trial{'s' if len(bad) > 1 else ''} {_list_of(bad)} of {obj.name}")
                elif "rows" in obj.attrs and "crc" in obj:
                    bad = _damaged_append_rows(obj)
                    if bad:
                        damage.append(f"row{'s' if len(bad) > 1 else ''} {_list_of(bad)} of {obj.name}")
                elif "row_crc" in obj:
                    damage.extend(_damaged_series_axes(obj))
                    bad = _damaged_series_trials(f, obj)
                    if bad:
                        damage.append(f"the time series of trial{'s' if len(bad) > 1 else ''} {_list_of(bad)} in {obj.name}")
                else:
                    walk(obj)
            elif "crc32" in obj.attrs and _text_damaged(obj):
                damage.append(f"the stored text {obj.name}")

    walk(f)
    return damage


def verify_checksums(f, path: str) -> None:
    """Raise :class:`DamagedFileError` naming every damaged record of an open uamc file."""
    damage = damaged_records(f)
    if damage:
        raise DamagedFileError(f"{path}: damaged records (their checksums do not match: the file was changed "
                               f"after uamc wrote it): {'; '.join(damage)}")


def file_kind(path: str) -> str:
    """The ``format`` root attribute of a uamc file (raises UamcFileError)."""
    f, kind = open_uamc(path, verify=False)
    f.close()
    return kind


# ----------------------------------------------------------------------------------------
# Trace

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
        outcome, outcome_name, reason, ftime = 0, "success", "", float("nan")
        if "metrics" in f:
            m = attrs_dict(f["metrics"])
            outcome = int(m.pop("outcome", 0))
            outcome_name = str(m.pop("outcome_name", DEFAULT_OUTCOME_NAMES[outcome]
                                     if 0 <= outcome < len(DEFAULT_OUTCOME_NAMES) else
                                     str(outcome)))
            reason = str(m.pop("failure_reason", ""))
            ftime = float(m.pop("failure_time", float("nan")))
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
                     signal_meta=meta)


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
        return self.metric_meta.get(name, {}).get("unit", METRIC_UNITS.get(name, ""))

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
            # visititems walks in alphabetical order; keep the file's creation order when
            # it is tracked, else alphabetical (documented: order is not significant).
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
                                                            "scenario_file") if k in f})


# ----------------------------------------------------------------------------------------
# Tuning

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


# The scenario text (YAML) -> the few numbers the plots need: uamc_yaml.py, re-exported here.
from uamc_yaml import ScenarioFacts, load_yaml_text, parse_simple_yaml, scenario_facts  # noqa: E402,F401
