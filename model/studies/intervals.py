"""The intervals of a study's results: per design and metric, the mean over the N road seeds
with its two-sided 95 % Student-t interval, mean ± t(0.975, N − 1) · s / √N (s the sample
standard deviation). With one seed there is no interval: lo = hi = mean (:func:`interval_note`
says so).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy import stats

__all__ = ["INTERVAL_LEVEL", "t_interval", "interval_note"]

INTERVAL_LEVEL = 0.95


def t_interval(samples: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
    """Mean and 95 % t-interval over axis 0 of ``samples`` (rows = seeds).

    Returns
    -------
    mean, lo, hi : ndarray
        One entry per column; lo = hi = mean when there is one row.
    """
    x = np.asarray(samples, dtype=float)
    n = x.shape[0]
    mean = np.mean(x, axis=0)
    if n < 2:
        return mean, mean.copy(), mean.copy()
    half = stats.t.ppf(0.5 + INTERVAL_LEVEL / 2.0, n - 1) * np.std(x, axis=0, ddof=1) / math.sqrt(n)
    return mean, mean - half, mean + half


def interval_note(n_seeds: int) -> str:
    """What the ``_lo``/``_hi`` columns are, for ``n_seeds`` road seeds."""
    if n_seeds < 2:
        return "one road seed: no interval, lo = hi = mean"
    return f"{INTERVAL_LEVEL * 100:g} % Student-t interval of the mean over {n_seeds} road seeds"
