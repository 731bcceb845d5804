"""Opening a uamc HDF5 file and checking it: its ``format``, its checksums (docs/FORMAT.md).

The readers of its contents are in uamc_io.py. The readers are tolerant: optional groups (``/timeseries``, ``/heldout``, single signals,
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
