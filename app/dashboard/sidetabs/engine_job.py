"""A tab's background work on its own Dask cluster: the Explore tab's studies, the Strategies
tab's tables.

An :class:`EngineJob` runs at most one piece of work at a time in a daemon thread, starts the
tab's cluster (:class:`app.explore.engine.Engine`) the first time work needs it, cancels from
any thread, and closes the cluster when the tab closes — at once if nothing runs, else when
the running work ends — in a thread of its own that is not a daemon, so that an exiting server
waits for it instead of leaving worker processes behind.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import TypeVar

from app.explore.engine import Engine

__all__ = ["EngineJob"]

W = TypeVar("W")


class EngineJob:
    """One tab's background work and cluster.

    Parameters
    ----------
    name : str
        Names the work's thread (``name``) and the closing thread (``name-close``).
    workers : int
        Worker processes of the tab's cluster.
    """

    def __init__(self, name: str, workers: int) -> None:
        self._name, self._workers = name, workers
        self.lock = threading.Lock()
        self.engine: Engine | None = None
        self.cancelled = threading.Event()
        self.running = False  # work is running (set and read under the lock)
        self.closed = False
        self.closing: threading.Thread | None = None  # closing the cluster, after close()
        self.gen = 0

    def start(self, prepare: Callable[[], W | None], run: Callable[[W, int], None]) -> bool:
        """Run ``run(work, gen)`` in a daemon thread, ``work = prepare()`` (called under the
        lock: it may set the page's controls; None starts nothing); False where work already
        runs, the tab is closed or ``prepare`` gave None. ``gen`` counts the starts."""
        with self.lock:
            if self.closed or self.running:
                return False
            work = prepare()
            if work is None:
                return False
            self.cancelled.clear()
            self.gen += 1
            self.running = True
            thread = threading.Thread(
                target=self._body, args=(run, work, self.gen), name=self._name, daemon=True
            )
            thread.start()
        return True

    def _body(self, run: Callable[[W, int], None], work: W, gen: int) -> None:
        try:
            run(work, gen)
        finally:
            with self.lock:
                self.running = False
                closed = self.closed
            if closed:
                self._close_engine()

    def engine_started(self) -> Engine:
        """The tab's cluster, started (created the first time), its cancel flag reset."""
        with self.lock:
            if self.engine is None:
                self.engine = Engine(workers=self._workers)
            engine = self.engine
        engine.reset_cancel()
        engine.start()
        return engine

    def cancel(self) -> None:
        """Stop the running work: its cancel flag, and the cluster's outstanding tasks."""
        self.cancelled.set()
        engine = self.engine
        if engine is not None:
            engine.cancel()

    def _close_engine(self) -> None:
        with self.lock:
            engine, self.engine = self.engine, None
        if engine is not None:
            self.closing = threading.Thread(target=engine.close, name=f"{self._name}-close")
            self.closing.start()

    def close(self) -> None:
        """Cancel the work and close the cluster (on disconnect; does not block)."""
        with self.lock:
            self.closed = True
            running = self.running
        self.cancel()
        if not running:  # else the work's thread closes it on its way out
            self._close_engine()
