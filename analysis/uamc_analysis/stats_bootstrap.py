"""The statistics' defaults and the percentile bootstrap (re-exported by stats.py)."""
from __future__ import annotations

import warnings
from typing import Sequence

import numpy as np
from scipy import stats as sps

DEFAULT_LEVEL = 0.95
DEFAULT_N_BOOT = 2000
_BOOT_ELEMS = 4_000_000  # elements per bootstrap batch (memory bound, ~32 MB of float64)


def _nan_pair():
    return (float("nan"), float("nan"))


# ----------------------------------------------------------------------------------------
# Bootstrap helper

def bootstrap_ci(data: Sequence[np.ndarray], statistic, n_boot: int = DEFAULT_N_BOOT,
                 level: float = DEFAULT_LEVEL, seed: int = 0, paired: bool = False):
    """Percentile bootstrap CI of a vectorised ``statistic(*samples, axis=-1)``.

    Thin wrapper over ``scipy.stats.bootstrap`` that picks a memory-bounded batch size
    and returns ``(low, high)`` as numpy arrays (NaN when a sample has < 2 elements)."""
    data = tuple(np.asarray(d, dtype=float) for d in data)
    n = data[0].shape[0]
    if n < 2:
        shape = ()
        if n == 1:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                shape = np.shape(statistic(*[np.moveaxis(d, 0, -1) for d in data], axis=-1))
        nan = np.full(shape, np.nan)
        return nan, nan.copy()
    width = int(np.prod([max(1, int(np.prod(d.shape[1:]))) for d in data]))
    batch = int(max(1, min(n_boot, _BOOT_ELEMS // max(1, n * width))))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # degenerate (all-equal) samples: CI = the value
        res = sps.bootstrap(data, statistic, n_resamples=n_boot, batch=batch,
                            vectorized=True, paired=paired, axis=0, confidence_level=level,
                            method="percentile", random_state=np.random.default_rng(seed))
    return np.asarray(res.confidence_interval.low), np.asarray(res.confidence_interval.high)
