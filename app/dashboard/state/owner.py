"""The one owner of a tab's state: it alone replaces the :class:`~app.dashboard.state.tab.TabState`.

Callbacks hand it intents (:meth:`TabOwner.dispatch`, cheap: a pure rule under a lock); the
tab's worker hands it results (:meth:`TabOwner.land`), which land only while their request is
the newest. Everyone else reads :attr:`TabOwner.state`, an immutable snapshot. A new model
request is passed to ``on_request`` under the same lock, so the worker receives requests in the
order of their generations.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

from app.dashboard.state.tab import Intent, Outcome, TabState, reduce

__all__ = ["TabOwner"]


class TabOwner:
    """Holds one tab's state and replaces it (see the module docstring).

    Parameters
    ----------
    on_request : callable
        ``on_request(gen)``: a new model request ``gen`` waits for the worker.
    clock : callable, optional
        Monotonic time [s] (tests pass their own).
    """

    def __init__(
        self,
        on_request: Callable[[int], None] = lambda gen: None,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self._lock = threading.Lock()
        self._state = TabState()
        self._on_request = on_request
        self._clock = clock

    @property
    def state(self) -> TabState:
        """The current state (a snapshot: never changes)."""
        return self._state

    def dispatch(self, intent: Intent) -> Outcome:
        """Apply a user's intent; a model request goes to the worker."""
        with self._lock:
            outcome = reduce(self._state, intent, self._clock())
            self._state = outcome.state
            if outcome.compute:
                self._on_request(outcome.state.gen)
        return outcome

    def land(self, change: Callable[[TabState, float], TabState | None]) -> bool:
        """Replace the state by ``change(state, now)`` unless it returns None (a stale result);
        True if it landed."""
        with self._lock:
            new = change(self._state, self._clock())
            if new is None:
                return False
            self._state = new
            return True
