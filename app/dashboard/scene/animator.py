"""The animation thread of one tab: plays the run at a fixed frame rate, holds during recomputes.

The :class:`Animator` ticks at :data:`Animator.FPS` and draws both cars through
:meth:`app.dashboard.scene.cars.Cars.draw`, which moves a handful of scene nodes in one
``client.atomic()`` batch; it draws nothing while paused. It reads the tab's state snapshot for
what to play (playing, rate, a seek) and reports the time it shows a few times a second
(``report``: the time slider and the E(t) cursor follow). From the moment a model request is
made until its plots have been sent (plus :data:`Animator.HOLD_GRACE_S` while playing) it is
*held*: it draws no frames. viser's client renders continuously for 250 ms after every scene
update, and with software WebGL each 3D frame blocks the browser's main thread for ~40–60 ms;
holding lets that run out while the plots are drawn, and keeps the 3D view still during a drag
so the plots follow the slider.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

from app.dashboard.scene.cars import Cars
from app.dashboard.state.tab import TabState

__all__ = ["Animator", "is_held"]


def is_held(state: TabState, now: float, max_hold_s: float, grace_s: float) -> bool:
    """Whether frames wait at monotonic time ``now`` [s]: while a request's plots are pending
    (at most ``max_hold_s``), and while playing for ``grace_s`` after they were sent."""
    if state.busy_since is not None and now - state.busy_since < max_hold_s:
        return True
    return state.animation.playing and now - state.settled_at < grace_s


class Animator:
    """Plays a tab's run in its 3D scene (see the module docstring).

    Parameters
    ----------
    state : callable
        Returns the tab's state snapshot.
    cars : Cars
        Draws a frame.
    report : callable
        ``report(time_s)``: the animation shows ``time_s`` [s] now.
    name : str
        Thread name.
    """

    FPS = 40.0
    """Frames sent per second while playing."""
    SLOW_PERIOD_S = 0.25
    """How often the time slider and the E(t) cursor follow the animation [s]."""
    READOUT_PERIOD_S = 0.1
    """How often the current/power label is rewritten [s]."""
    HOLD_GRACE_S = 0.15
    """Frames stay held this long after the recomputed plots were sent (the browser draws
    them meanwhile) [s]."""
    MAX_HOLD_S = 2.0
    """A hold never lasts longer than this without a new request [s]."""

    def __init__(
        self,
        state: Callable[[], TabState],
        cars: Cars,
        report: Callable[[float], None],
        name: str,
    ) -> None:
        self._state = state
        self._cars = cars
        self._report = report
        self._stop = threading.Event()
        self.time_s = 0.0
        self._seek = 0
        self._version = -1
        self.frames_sent = 0
        self.frames_held = 0
        self._thread = threading.Thread(target=self._loop, name=name, daemon=True)

    def start(self) -> None:
        """Start the thread."""
        self._thread.start()

    def stop(self, timeout: float = 2.0) -> None:
        """Stop the thread."""
        self._stop.set()
        if self._thread.is_alive() and threading.current_thread() is not self._thread:
            self._thread.join(timeout)

    @property
    def alive(self) -> bool:
        """True while the thread runs."""
        return self._thread.is_alive()

    def _loop(self) -> None:
        period = 1.0 / self.FPS
        last = next_tick = time.monotonic()
        last_slow = last_readout = 0.0
        while not self._stop.is_set():
            now = time.monotonic()
            dt, last = now - last, now
            state = self._state()
            anim = state.animation
            if anim.seek != self._seek:  # the user moved the time slider
                self._seek, self.time_s = anim.seek, anim.time_s
                self._version = -1
            version = self._cars.version
            dirty = version != self._version
            if is_held(state, now, self.MAX_HOLD_S, self.HOLD_GRACE_S):
                self.frames_held += int(anim.playing)
            elif anim.playing or dirty:
                if anim.playing:
                    self.time_s += dt * anim.rate
                slow = now - last_slow >= self.SLOW_PERIOD_S or dirty
                readout = now - last_readout >= self.READOUT_PERIOD_S or dirty
                shown = self._cars.draw(self.time_s, readout)
                if shown is not None:
                    self.time_s, self._version = shown, version
                    self.frames_sent += 1
                    last_readout = now if readout else last_readout
                    if slow:
                        last_slow = now
                        if abs(shown - anim.time_s) >= 0.005:
                            self._report(shown)
            next_tick += period
            delay = next_tick - time.monotonic()
            if delay < -period:  # fell behind (busy machine): do not try to catch up
                next_tick = time.monotonic()
                delay = 0.0
            self._stop.wait(max(delay, 0.0))
