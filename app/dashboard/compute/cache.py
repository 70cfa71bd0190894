"""The per-tab cache of reduced runs and their convergence checks."""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Hashable
from typing import Generic, TypeVar

__all__ = ["TimeCache"]

R = TypeVar("R")


class TimeCache(Generic[R]):
    """A small LRU cache of runs (thread-safe), one per browser tab, keyed by their inputs.

    A slider that one strategy ignores (α for the PEMSS, …) re-simulates only the strategies
    it affects. Holds the shown laws' runs and the pinned design's, with room for the last
    state's (up to four laws and a pin each).
    """

    def __init__(self, max_runs: int = 12) -> None:
        self._runs: OrderedDict[Hashable, R] = OrderedDict()
        self._checks: OrderedDict[Hashable, dict[str, float]] = OrderedDict()
        self._max_runs = max_runs
        self._lock = threading.Lock()

    def run(self, key: Hashable) -> R | None:
        """The cached run for ``key``, or None."""
        with self._lock:
            run = self._runs.get(key)
            if run is not None:
                self._runs.move_to_end(key)
            return run

    def put_run(self, key: Hashable, run: R) -> None:
        """Store ``run`` under ``key``."""
        with self._lock:
            self._runs[key] = run
            self._runs.move_to_end(key)
            while len(self._runs) > self._max_runs:
                self._runs.popitem(last=False)

    def check(self, key: Hashable) -> dict[str, float] | None:
        """The cached convergence check of the run ``key``, or None."""
        with self._lock:
            return self._checks.get(key)

    def put_check(self, key: Hashable, check: dict[str, float]) -> None:
        """Store the convergence check of the run ``key``."""
        with self._lock:
            self._checks[key] = check
            while len(self._checks) > self._max_runs:
                self._checks.popitem(last=False)

    def clear(self) -> None:
        """Drop everything (on disconnect)."""
        with self._lock:
            self._runs.clear()
            self._checks.clear()
