"""Timing helper shared by the benchmarks: median wall time of repeated calls."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

__all__ = ["median_time"]


def median_time(fn: Callable[[], object], repeats: int, warmup: int) -> float:
    """Median wall time [s] of ``fn()`` over ``repeats`` calls after ``warmup`` calls.

    The machines are noisy: the median, not the mean, is the number to quote.
    """
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)
