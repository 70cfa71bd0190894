"""What one browser tab shows, and the one place it is sent: plots, readout, the 3D cars.

:class:`Display` holds the results on screen (frequency domain, time domain, the convergence
check, a pinned reference) and sends a view only when its content key changes
(:class:`ShownKeys`). The session hands it results; the animator draws through
:meth:`Display.draw_frame`. With a pin, every plot gets the pinned design's curves as grey
ghosts, the readout the signed differences, and the 3D view a second, translucent car beside
the first that rides the same road from the same clock.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Hashable
from dataclasses import dataclass

import viser

from app.dashboard.about import about_markdown
from app.dashboard.bode import bode_figure
from app.dashboard.controls import DashboardControls, set_value
from app.dashboard.energy import energy_figure
from app.dashboard.geometry import frame_at
from app.dashboard.layout import DashboardViews
from app.dashboard.pipeline import FrequencyOutputs, TimeOutputs
from app.dashboard.psd import psd_figure
from app.dashboard.readout import metrics_markdown
from app.dashboard.scene import QuarterCarScene, add_lights
from app.dashboard.voltage import voltage_figure
from model.facts import ModelFacts
from model.scenario import Scenario

__all__ = ["ShownKeys", "Pin", "Display", "PINNED_OFFSET_M"]

PINNED_OFFSET_M = 1.0
"""Lateral place of the pinned reference's car, beside the current one [m]."""


class ShownKeys:
    """Content keys of what one tab shows, by element name."""

    def __init__(self) -> None:
        self._keys: dict[str, Hashable] = {}

    def changed(self, name: str, key: Hashable) -> bool:
        """Record ``key`` for ``name``; True if it differs from the one shown before."""
        if name in self._keys and self._keys[name] == key:
            return False
        self._keys[name] = key
        return True


@dataclass(frozen=True)
class Pin:
    """A pinned reference: its design and its results on the road now shown.

    Attributes
    ----------
    scenario : Scenario
        The design when it was pinned (parameters, strategy, road, seed).
    freq : FrequencyOutputs
    time : TimeOutputs
        Its results, on the current road (re-simulated there when the road changed).
    number : int
        Counts the pins of the tab (part of every content key).
    """

    scenario: Scenario
    freq: FrequencyOutputs
    time: TimeOutputs
    number: int

    @property
    def key(self) -> Hashable:
        """Content key of the pinned results."""
        return (self.number, self.time.key, self.freq.bode_key)


class Display:
    """Everything one tab shows, sent from here only (see the module docstring).

    Parameters
    ----------
    client : viser.ClientHandle
    controls : DashboardControls
        The time slider and the exaggeration are read and moved here.
    views : DashboardViews
    facts : callable
        The model's numbers the text quotes, or None while they are computed.
    """

    def __init__(
        self,
        client: viser.ClientHandle,
        controls: DashboardControls,
        views: DashboardViews,
        facts: Callable[[], ModelFacts | None],
    ) -> None:
        self._client = client
        self._controls = controls
        self._views = views
        self._facts = facts
        self.lock = threading.RLock()
        self._shown = ShownKeys()
        add_lights(client.scene)
        self.scene = QuarterCarScene(client.scene)
        self._pinned_scene: QuarterCarScene | None = None
        self.freq: FrequencyOutputs | None = None
        self.time: TimeOutputs | None = None
        self.pin: Pin | None = None
        self._checks: tuple[TimeOutputs, dict[str, dict[str, float]]] | None = None
        self._time_gen = 0

    # ------------------------------------------------------------------ results in
    def show_frequency(self, gen: int, freq: FrequencyOutputs) -> None:
        """A new frequency-domain result: send the Bode and PSD plots if they changed."""
        with self.lock:
            self.freq = freq
            self._send(gen, time_domain=False)

    def show_time(self, gen: int, time: TimeOutputs, pin: Pin | None) -> None:
        """A new time-domain result (and the pin on its road): send what changed, E(t) first."""
        with self.lock:
            self.time = time
            if self.pin is not None and pin is not None and pin.number == self.pin.number:
                self.pin = pin
            self._send(gen, time_domain=True)

    def show_checks(self, gen: int, time: TimeOutputs, checks: dict[str, dict[str, float]]) -> None:
        """The convergence check of ``time`` (dropped if another result landed meanwhile)."""
        with self.lock:
            if self.time is time:
                self._checks = (time, checks)
                self._send(gen, time_domain=True)

    def set_pin(self, pin: Pin | None) -> None:
        """Pin a reference (shown with the next result), or clear it (None)."""
        with self.lock:
            self.pin = pin
            if pin is None and self._pinned_scene is not None:
                self._pinned_scene.remove()
                self._pinned_scene = None

    def set_exaggeration(self, value: float) -> None:
        """Change the motion exaggeration of both cars."""
        with self.lock:
            for scene in self._scenes():
                scene.set_exaggeration(value)

    def clear(self) -> None:
        """Drop the results (on disconnect)."""
        with self.lock:
            self.time = self.freq = self.pin = None
            self._checks = None

    # ------------------------------------------------------------------ views out
    def _scenes(self) -> list[QuarterCarScene]:
        return [self.scene] + ([self._pinned_scene] if self._pinned_scene is not None else [])

    def _send(self, gen: int, time_domain: bool) -> None:
        """Send every view whose content key changed (lock held)."""
        freq, time, pin, v = self.freq, self.time, self.pin, self._views
        pin_key = pin.key if pin is not None else None
        if time_domain and time is not None:
            self._send_scene(gen, time, pin)
        psd_key = (freq.psd_key if freq else None, time.key if time else None, pin_key)
        if self._shown.changed("psd", psd_key):
            v.psd.figure = psd_figure(freq, time, gen, pinned=pin.time if pin else None)
        estimate_key = time.run_keys[time.selected] if time is not None else None
        if freq is not None and self._shown.changed("bode", (freq.bode_key, estimate_key, pin_key)):
            v.bode.figure = bode_figure(freq, time, gen, pinned=pin.freq if pin else None)
        if not time_domain or time is None:
            return
        if self._shown.changed("energy", (time.key, pin_key)):
            v.energy.figure = energy_figure(time, gen, pinned=pin.time if pin else None)
        facts = self._facts()
        checks = self._checks[1] if self._checks is not None and self._checks[0] is time else None
        markdown = metrics_markdown(freq, time, facts, pinned=pin.time if pin else None,
                                    checks=checks)  # fmt: skip
        if self._shown.changed("metrics", markdown):
            v.metrics.content = markdown
        if facts is not None and self._shown.changed("about", True):
            v.about.content = about_markdown(facts)

    def _send_scene(self, gen: int, time: TimeOutputs, pin: Pin | None) -> None:
        exaggeration = float(self._controls.exaggeration.value)
        if self._shown.changed("run", time.key):
            self._time_gen = gen
            self.scene.set_run(time.run, time.speed_m_s, exaggeration, time.road_key)
            if abs(self._controls.time.max - time.duration_s) > 1e-9:
                self._controls.time.max = time.duration_s
        if self._shown.changed("pinned car", pin.key if pin else None) and pin is not None:
            if self._pinned_scene is None:
                self._pinned_scene = QuarterCarScene(
                    self._client.scene, "/pinned", PINNED_OFFSET_M, 0.35, "pinned design"
                )
            run = pin.time
            self._pinned_scene.set_run(run.run, run.speed_m_s, exaggeration, run.road_key)
        self._send_voltage(self._cursor(time))

    def _cursor(self, time: TimeOutputs) -> float:
        return min(float(self._controls.time.value), time.duration_s)

    def _send_voltage(self, cursor_s: float) -> None:
        time, pin = self.time, self.pin
        if time is None:
            return
        key = (time.key, pin.key if pin else None, round(cursor_s, 2))
        if self._shown.changed("voltage", key):
            self._views.voltage.figure = voltage_figure(
                time, cursor_s, self._time_gen, pinned=pin.time if pin else None
            )

    def draw_frame(self, time_s: float, readout: bool, follow: bool) -> float | None:
        """Draw the animation at ``time_s`` [s] (wrapped into the run); returns the time used.

        The animator's callback. Both cars from the same clock; ``follow`` also moves the time
        slider and the E(t) cursor.
        """
        with self.lock:
            time = self.time
            if time is None:
                return None
            t = time_s % time.duration_s if time.duration_s > 0 else 0.0
            with self._client.atomic():
                self.scene.show(frame_at(time.run, time.speed_m_s, t), readout=readout)
                if self._pinned_scene is not None and self.pin is not None:
                    pinned = self.pin.time
                    frame = frame_at(pinned.run, pinned.speed_m_s, t)
                    self._pinned_scene.show(frame, readout=readout)
            if follow:
                set_value(self._controls.time, round(t, 2))
                self._send_voltage(t)
            return t
