"""The 3D view of one tab: the car of the tab's run and, with a pin, the pinned design's beside
it (:class:`Cars`), drawn by the animator (:mod:`app.dashboard.scene.animator`) from one clock;
:class:`CarRun` is what a car shows, as :func:`app.dashboard.spine.plan.plan` plans it.
"""

from __future__ import annotations

import threading
from collections.abc import Hashable
from dataclasses import dataclass

import viser

from app.dashboard.compute.pipeline import ControllerRun
from app.dashboard.scene.geometry import frame_at
from app.dashboard.scene.quarter_car import QuarterCarScene, add_lights

__all__ = ["CarRun", "Cars", "PINNED_OFFSET_M"]

PINNED_OFFSET_M = 1.0
"""Lateral place of the pinned reference's car, beside the current one [m]."""


@dataclass(frozen=True)
class CarRun:
    """What a car in the 3D view shows: a run on its road at its speed."""

    run: ControllerRun
    speed_m_s: float
    road_key: Hashable


class Cars:
    """The 3D view of one tab: the tab's car and, with a pin, the pinned design's.

    :attr:`version` counts the changes of what they show (run, exaggeration): the animator
    redraws a paused frame when it moves.
    """

    def __init__(self, client: viser.ClientHandle) -> None:
        self._client = client
        self._lock = threading.Lock()
        add_lights(client.scene)
        self._main = QuarterCarScene(client.scene)
        self._pinned: QuarterCarScene | None = None
        self._runs: tuple[CarRun | None, CarRun | None] = (None, None)
        self._exaggeration = 1.0
        self.version = 0

    def show(self, car: CarRun, exaggeration: float) -> None:
        """The tab's car shows ``car``."""
        with self._lock:
            self._main.set_run(car.run, car.speed_m_s, exaggeration, car.road_key)
            self._runs = (car, self._runs[1])
            self._exaggeration = exaggeration
            self.version += 1

    def show_pinned(self, car: CarRun | None, exaggeration: float) -> None:
        """The pinned car shows ``car``; None removes it."""
        with self._lock:
            if car is None:
                if self._pinned is not None:
                    self._pinned.remove()
                self._pinned = None
            else:
                if self._pinned is None:
                    self._pinned = QuarterCarScene(
                        self._client.scene, "/pinned", PINNED_OFFSET_M, 0.35, "pinned design",
                        detailed=False,
                    )  # fmt: skip
                self._pinned.set_run(car.run, car.speed_m_s, exaggeration, car.road_key)
            self._runs = (self._runs[0], car)
            self.version += 1

    def set_exaggeration(self, value: float) -> None:
        """Draw every displacement of both cars ``value`` times larger."""
        with self._lock:
            self._exaggeration = value
            for scene in (self._main, self._pinned):
                if scene is not None:
                    scene.set_exaggeration(value)
            self.version += 1

    @property
    def exaggeration(self) -> float:
        """The exaggeration the cars are drawn with."""
        return self._exaggeration

    def close(self) -> None:
        """Draw nothing more (the tab is gone)."""
        with self._lock:
            self._runs = (None, None)

    def draw(self, time_s: float, readout: bool) -> float | None:
        """Both cars at ``time_s`` [s] wrapped into the run (one ``client.atomic()`` batch);
        returns the time drawn, or None before the first run (or once closed)."""
        with self._lock:
            car, pinned = self._runs
            if car is None:
                return None
            duration = float(car.run.series.time_s[-1])
            t = time_s % duration if duration > 0 else 0.0
            with self._client.atomic():
                self._main.show(frame_at(car.run, car.speed_m_s, t), readout=readout)
                if pinned is not None and self._pinned is not None:
                    frame = frame_at(pinned.run, pinned.speed_m_s, t)
                    self._pinned.show(frame, readout=readout)
            return t
