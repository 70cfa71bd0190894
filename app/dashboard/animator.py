"""The animation thread of one tab: plays a run at a fixed frame rate, holds during recomputes.

The :class:`Animator` ticks at :data:`Animator.FPS` and calls its ``draw`` callback, which
moves a handful of scene nodes in one ``client.atomic()`` batch; it draws nothing while paused.
From the moment a control event arrives until the recomputed plots have been sent (plus
:data:`Animator.HOLD_GRACE_S`) it is *held*: it draws no frames. viser's client renders
continuously for 250 ms after every scene update, and with software WebGL each 3D frame blocks
the browser's main thread for ~40–60 ms (its compositor commit waits for SwiftShader); holding
lets that run out while the plots are drawn, and keeps the 3D view still during a drag so the
plots follow the slider.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

__all__ = ["Animator", "DrawFrame"]


DrawFrame = Callable[[float, bool, bool], "float | None"]
"""``draw(time_s, readout, follow)``: show the animation at ``time_s`` [s]; returns the time
actually shown (wrapped into the run), or None when there is nothing to show."""


class Animator:
    """Plays a run in one tab's 3D scene by calling ``draw`` at :data:`FPS`.

    Parameters
    ----------
    draw : DrawFrame
        Shows one frame; ``readout`` asks it to rewrite the current/power label too, ``follow``
        to move the time slider and the E(t) cursor.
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
    """A hold never lasts longer than this without a new control event [s]."""

    def __init__(self, draw: DrawFrame, name: str) -> None:
        self._draw = draw
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self.playing = True
        self.rate = 0.25
        self.time_s = 0.0
        self._dirty = True
        self._hold_until = 0.0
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

    def seek(self, time_s: float) -> None:
        """Jump to ``time_s`` [s] and pause."""
        with self._lock:
            self.time_s = max(float(time_s), 0.0)
            self.playing = False
            self._dirty = True

    def set_playing(self, playing: bool) -> None:
        """Play or pause."""
        with self._lock:
            self.playing = bool(playing)
            self._dirty = True

    def set_rate(self, rate: float) -> None:
        """Playback rate relative to real time."""
        with self._lock:
            self.rate = float(rate)

    def hold(self) -> None:
        """Send no frames until :meth:`release` (or :data:`MAX_HOLD_S`); time stands still."""
        with self._lock:
            self._hold_until = time.monotonic() + self.MAX_HOLD_S

    def release(self, grace_s: float | None = None) -> None:
        """End a hold after ``grace_s`` [s] (default :data:`HOLD_GRACE_S`)."""
        grace = self.HOLD_GRACE_S if grace_s is None else float(grace_s)
        with self._lock:
            self._hold_until = min(self._hold_until, time.monotonic() + grace)

    @property
    def held(self) -> bool:
        """True while frames are held back."""
        with self._lock:
            return time.monotonic() < self._hold_until

    def redraw(self) -> None:
        """Draw the current frame again (new run, exaggeration, … while paused)."""
        with self._lock:
            self._dirty = True

    def _loop(self) -> None:
        period = 1.0 / self.FPS
        last = time.monotonic()
        next_tick = last
        last_slow = last_readout = 0.0
        while not self._stop.is_set():
            now = time.monotonic()
            with self._lock:
                dt, last = now - last, now
                held = now < self._hold_until
                playing, dirty = self.playing, self._dirty
                if not held:
                    self._dirty = False
                    if playing:
                        self.time_s += dt * self.rate
                t = self.time_s
            if held:
                self.frames_held += int(playing)
            elif playing or dirty:
                slow = now - last_slow >= self.SLOW_PERIOD_S or dirty
                readout = now - last_readout >= self.READOUT_PERIOD_S or dirty
                shown = self._draw(t, readout, slow)
                if shown is not None:
                    with self._lock:
                        self.time_s = shown
                    self.frames_sent += 1
                    if slow:
                        last_slow = now
                    if readout:
                        last_readout = now
            next_tick += period
            delay = next_tick - time.monotonic()
            if delay < -period:  # fell behind (busy machine): do not try to catch up
                next_tick = time.monotonic()
                delay = 0.0
            self._stop.wait(max(delay, 0.0))
