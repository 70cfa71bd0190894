"""The coalescing recompute worker: one thread per tab that computes the newest request only.

Slider callbacks never compute: their intent makes the tab's owner count a new request in its
state (:attr:`app.dashboard.state.tab.TabState.gen`, the one request counter) and hand that
generation to :meth:`RecomputeWorker.submit`, which never blocks. The worker always takes the
*newest* generation, so a burst of events is coalesced into one computation, and its
``is_current()`` turns False as soon as a newer request arrives, so a stale result never lands
after a newer one.
"""

from __future__ import annotations

import functools
import logging
import threading
import time
from collections.abc import Callable

__all__ = ["RecomputeWorker"]

log = logging.getLogger("emd_lab.dashboard")


class RecomputeWorker:
    """One thread that runs ``compute(gen, is_current)`` for the newest request.

    Parameters
    ----------
    compute : callable
        ``compute(gen, is_current)``; ``is_current()`` turns False as soon as a newer request
        arrives, so long work can stop early and must not land its result.
    name : str
        Thread name.
    """

    def __init__(self, compute: Callable[[int, Callable[[], bool]], None], name: str) -> None:
        self._compute = compute
        self._cond = threading.Condition()
        self._newest = 0
        self._done = 0
        self._stopped = False
        self._thread = threading.Thread(target=self._loop, name=name, daemon=True)

    def start(self) -> None:
        """Start the thread."""
        self._thread.start()

    def submit(self, gen: int) -> None:
        """Ask for request ``gen``, a generation of the tab's state (an older one than the
        newest submitted is ignored). Never blocks."""
        with self._cond:
            if gen > self._newest:
                self._newest = gen
                self._cond.notify_all()  # the loop, or a computation waiting for a newer one

    @property
    def newest(self) -> int:
        """Generation of the newest request."""
        return self._newest

    def is_current(self, gen: int) -> bool:
        """True while no request newer than ``gen`` is waiting."""
        return gen == self._newest

    def newer_arrives_within(self, gen: int, timeout_s: float) -> bool:
        """Wait up to ``timeout_s`` [s] for a request newer than ``gen``.

        Returns
        -------
        bool
            True as soon as a newer request arrives (or the worker stops) — ``gen``'s work is
            then stale; False if ``gen`` is still the newest request after ``timeout_s``.
        """
        deadline = time.monotonic() + timeout_s
        with self._cond:
            while gen == self._newest and not self._stopped:
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._cond.wait(left)
            return True

    def idle(self) -> bool:
        """True when every request has been processed."""
        with self._cond:
            return self._done == self._newest

    def _loop(self) -> None:
        while True:
            with self._cond:
                while not self._stopped and self._done == self._newest:
                    self._cond.wait()
                if self._stopped:
                    return
                gen = self._newest
            try:
                self._compute(gen, functools.partial(self.is_current, gen))
            except Exception:  # a bug, not bad input: keep serving, make it visible in the log
                log.exception("recompute failed")
            finally:
                with self._cond:
                    self._done = max(self._done, gen)

    def stop(self, timeout: float = 5.0) -> None:
        """Stop the thread (waits up to ``timeout`` s for a computation in progress)."""
        with self._cond:
            self._stopped = True
            self._cond.notify_all()
        if self._thread.is_alive() and threading.current_thread() is not self._thread:
            self._thread.join(timeout)

    @property
    def alive(self) -> bool:
        """True while the thread runs."""
        return self._thread.is_alive()
