"""Timing helper shared by the benchmarks: median wall time of repeated calls."""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable, Sequence

__all__ = ["median_time", "bench_arguments"]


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


def bench_arguments(
    doc: str | None, quick_help: str, argv: Sequence[str] | None = None
) -> argparse.Namespace:
    """The options every benchmark has: ``--quick`` (what it shortens) and ``--json``."""
    parser = argparse.ArgumentParser(description=(doc or "").splitlines()[0])
    parser.add_argument("--quick", action="store_true", help=quick_help)
    parser.add_argument("--json", action="store_true", help="also print one JSON line of results")
    return parser.parse_args(argv)
