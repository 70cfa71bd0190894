"""The server's simulation budget: at most one simulation per core at once, across every tab.

A :class:`SimulationBudget` is a fair FIFO gate of ``slots`` slots. A tab's worker asks for a
slot before its first simulation of a stage (:meth:`SimulationBudget.lease`) and gives it back
when the stage's simulations are done; the requests queue in their order of arrival and a
free slot always goes to the head of the queue, so twelve tabs moving sliders make a queue,
not a pile-up of twelve simulations on two cores. The wait is cancellable: a waiter whose
request is superseded (its ``is_current()`` turns False — the tab's coalescing worker then
wants the newest request instead) leaves the queue without simulating, and whoever was behind
it moves up. While it waits, the waiter is told its place (``on_wait(ahead)``, the number of
requests queued before it) whenever that changes: the tab's status line says so.

:func:`server_budget` is the budget every tab of a server process shares: one slot per core
this process may run on (``os.sched_getaffinity``), or ``EMD_LAB_SIMULATION_SLOTS`` if set.
"""

from __future__ import annotations

import itertools
import os
import threading
from collections import deque
from collections.abc import Callable

__all__ = ["SimulationBudget", "Lease", "server_budget", "default_slots", "waiting_message"]

SLOTS_ENV = "EMD_LAB_SIMULATION_SLOTS"
"""Environment variable overriding the number of slots of :func:`server_budget`."""


def default_slots() -> int:
    """One slot per core this process may run on (``EMD_LAB_SIMULATION_SLOTS`` overrides)."""
    configured = os.environ.get(SLOTS_ENV, "").strip()
    if configured:
        try:
            return max(int(configured), 1)
        except ValueError:
            pass
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except (AttributeError, OSError):  # not Linux
        return max(os.cpu_count() or 1, 1)


def waiting_message(ahead: int) -> str:
    """What a waiting tab's status line says, e.g. ``"waiting for a simulation slot: 3 tabs
    ahead"``."""
    if ahead <= 0:
        return "waiting for a simulation slot: next in line"
    return f"waiting for a simulation slot: {ahead} tab{'s' if ahead != 1 else ''} ahead"


class SimulationBudget:
    """A fair FIFO gate of ``slots`` slots (see the module docstring).

    Parameters
    ----------
    slots : int
        Simulations allowed at once.
    poll_s : float
        How often a waiter asks its ``is_current()`` [s]: a superseded request leaves the queue
        within this time (or at once after :meth:`wake`).
    """

    def __init__(self, slots: int, poll_s: float = 0.02) -> None:
        if slots < 1:
            raise ValueError(f"slots = {slots} must be ≥ 1")
        self.slots = int(slots)
        self._poll_s = poll_s
        self._cond = threading.Condition()
        self._queue: deque[int] = deque()  # tickets waiting, in order of arrival
        self._running = 0
        self._tickets = itertools.count(1)
        self.peak_running = 0
        """The most slots held at once so far (tests read it)."""

    @property
    def running(self) -> int:
        """Slots held now."""
        return self._running

    @property
    def waiting(self) -> int:
        """Requests queued now."""
        with self._cond:
            return len(self._queue)

    def acquire(
        self,
        is_current: Callable[[], bool] = lambda: True,
        on_wait: Callable[[int], None] | None = None,
    ) -> bool:
        """Wait for a slot in FIFO order; True once held (give it back with :meth:`release`).

        Parameters
        ----------
        is_current : callable
            Returns False once the request is superseded: it then leaves the queue and
            ``acquire`` returns False (no slot held).
        on_wait : callable, optional
            ``on_wait(ahead)``: the request waits with ``ahead`` requests queued before it;
            called when it starts to wait and whenever ``ahead`` changes (not under the
            budget's lock), never when a slot is free at once.
        """
        with self._cond:
            if not self._queue and self._running < self.slots:
                self._take()
                return True
            ticket = next(self._tickets)
            self._queue.append(ticket)
        told: int | None = None
        try:
            while True:
                if not is_current():
                    return False
                with self._cond:
                    if self._queue[0] == ticket and self._running < self.slots:
                        self._queue.popleft()
                        self._take()
                        self._cond.notify_all()  # the next one may take another free slot
                        ticket = 0
                        return True
                    ahead = self._queue.index(ticket)
                if on_wait is not None and ahead != told:
                    told = ahead
                    on_wait(ahead)
                with self._cond:
                    moved = self._queue.index(ticket) != ahead
                    free = ahead == 0 and self._running < self.slots
                    if not (moved or free):
                        self._cond.wait(self._poll_s)
        finally:
            if ticket:  # left without a slot (superseded, or on_wait raised)
                with self._cond:
                    self._queue.remove(ticket)
                    self._cond.notify_all()

    def _take(self) -> None:
        self._running += 1
        self.peak_running = max(self.peak_running, self._running)

    def release(self) -> None:
        """Give a slot back (the head of the queue takes it)."""
        with self._cond:
            if self._running <= 0:
                raise RuntimeError("release() without a slot held")
            self._running -= 1
            self._cond.notify_all()

    def wake(self) -> None:
        """Make every waiter ask its ``is_current()`` now (e.g. a newer request arrived)."""
        with self._cond:
            self._cond.notify_all()

    def lease(
        self,
        is_current: Callable[[], bool],
        on_wait: Callable[[int], None] | None = None,
        on_granted: Callable[[], None] | None = None,
    ) -> Lease:
        """A slot taken on first need and held until :meth:`Lease.release` (see :class:`Lease`)."""
        return Lease(self, is_current, on_wait, on_granted)


class Lease:
    """One stage's hold on a slot of a :class:`SimulationBudget`, taken lazily.

    Calling the lease is an ``is_current()`` for the pipeline
    (:func:`app.dashboard.compute.pipeline.compute_time` asks it right before each simulation,
    and only then): the first call waits for a slot; it returns False — and the pipeline stops
    without simulating — once the request is superseded. A stage whose runs are all cached
    never asks, so it never waits. Use it as a context manager (or call :meth:`release`) to
    give the slot back. ``on_wait(ahead)`` is :meth:`SimulationBudget.acquire`'s;
    ``on_granted()`` is called once the slot is held.
    """

    def __init__(
        self,
        budget: SimulationBudget,
        is_current: Callable[[], bool],
        on_wait: Callable[[int], None] | None = None,
        on_granted: Callable[[], None] | None = None,
    ) -> None:
        self._budget = budget
        self._is_current = is_current
        self._on_wait = on_wait
        self._on_granted = on_granted
        self.held = False
        self.waited = False
        """True if the lease had to queue for its slot."""

    def __call__(self) -> bool:
        if not self._is_current():
            return False
        if not self.held:
            on_wait = self._on_wait

            def told(ahead: int) -> None:
                self.waited = True
                if on_wait is not None:
                    on_wait(ahead)

            self.held = self._budget.acquire(self._is_current, told)
            if self.held and self._on_granted is not None:
                self._on_granted()
        return self.held and self._is_current()

    def release(self) -> None:
        """Give the slot back, if held."""
        if self.held:
            self.held = False
            self._budget.release()

    def __enter__(self) -> Lease:
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()


_SERVER_BUDGET: SimulationBudget | None = None
_SERVER_LOCK = threading.Lock()


def server_budget() -> SimulationBudget:
    """The budget shared by every tab of this process (made on first use)."""
    global _SERVER_BUDGET
    with _SERVER_LOCK:
        if _SERVER_BUDGET is None:
            _SERVER_BUDGET = SimulationBudget(default_slots())
        return _SERVER_BUDGET
