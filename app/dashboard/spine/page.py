"""The one place a tab's page is written: :class:`PageWriter` sends what :func:`plan` says.

:meth:`PageWriter.refresh` reads the owner's newest state, asks
:func:`app.dashboard.spine.plan.plan` what differs from what the page shows, and sends exactly
that, in up to three batches: the plots, then the text and controls, then the 3D cars. The
browser draws a batch's plots only after it has rendered every element the batch changed (a
markdown table is a React render of its own), and a batch that touches the 3D scene waits for
the next animation frame, while a batch of GUI messages only is applied at once. The tab's
worker refreshes everything; other threads (callbacks, the animator) refresh the cheap elements
only (:data:`app.dashboard.spine.plan.CHEAP`), the Strategies tab's thread its table
(:data:`app.dashboard.spine.plan.STRATEGIES`) as a snapshot lands. :class:`Cars` holds the 3D
view: the car of the tab's run and, with a pin, the pinned design's beside it, drawn by the
animator from one clock.
"""

from __future__ import annotations

import threading
from collections import deque
from collections.abc import Hashable
from dataclasses import dataclass

import viser
from viser import Icon

from app.dashboard.panels.specs import set_value
from app.dashboard.scene.cars import Cars
from app.dashboard.sidetabs.strategies import StrategiesHandles, show_table
from app.dashboard.spine.plan import CHEAP, Update, content_of, plan, shown_after
from app.dashboard.state.owner import TabOwner

__all__ = ["PageHandles", "PageWriter"]

_SCENE = frozenset({"cars", "pinned car", "exaggeration"})
_FIGURES = frozenset({"bode", "psd", "voltage", "energy"})
_HISTORY = 400


@dataclass(frozen=True)
class PageHandles:
    """The output elements of one tab (built by their components and the layout)."""

    status: viser.GuiMarkdownHandle
    bode: viser.GuiPlotlyHandle
    psd: viser.GuiPlotlyHandle
    voltage: viser.GuiPlotlyHandle
    cursor: viser.GuiHtmlHandle
    energy: viser.GuiPlotlyHandle
    metrics: viser.GuiMarkdownHandle
    about: viser.GuiMarkdownHandle
    time: viser.GuiSliderHandle[float]
    play: viser.GuiButtonHandle
    clear_pin: viser.GuiButtonHandle
    pin_info: viser.GuiMarkdownHandle
    strategies: StrategiesHandles


class PageWriter:
    """Sends a tab's page updates (see the module docstring).

    Parameters
    ----------
    client : viser.ClientHandle
    owner : TabOwner
        Whose state the page shows.
    handles : PageHandles
    cars : Cars
    shown : dict
        What the page shows when built (:func:`app.dashboard.spine.plan.initial_shown`).
    """

    def __init__(
        self,
        client: viser.ClientHandle,
        owner: TabOwner,
        handles: PageHandles,
        cars: Cars,
        shown: dict[str, Hashable],
    ) -> None:
        self._client = client
        self._owner = owner
        self._h = handles
        self._cars = cars
        self._shown = dict(shown)
        self._lock = threading.Lock()
        self._closed = False
        self.history: deque[tuple[int, int, tuple[str, ...]]] = deque(maxlen=_HISTORY)
        """(request, stage, elements sent) of the last refreshes that sent something."""

    def refresh(self, cheap_only: bool = False, only: frozenset[str] | None = None) -> list[Update]:
        """Send what the newest state changes; ``cheap_only``: the cheap elements only;
        ``only``: those elements only."""
        with self._lock:
            if self._closed:
                return []
            state = self._owner.state
            updates = plan(self._shown, state, CHEAP if cheap_only else only)
            figures = [u for u in updates if u.element in _FIGURES]
            scene = [u for u in updates if u.element in _SCENE]
            others = [u for u in updates if u.element not in _FIGURES | _SCENE]
            for batch in (figures, others):
                for update in batch:
                    self._send(update)
                if batch:
                    self._client.flush()  # a batch of its own, sent now
            for update in scene:
                self._send_scene(update, state.animation.exaggeration)
            if scene:
                self._client.flush()
            self._shown = shown_after(self._shown, updates)
            if updates:
                self.history.append((state.gen, state.stage, tuple(u.element for u in updates)))
            return updates

    def close(self) -> None:
        """Send nothing more (the tab is gone; a computation may still be finishing)."""
        with self._lock:
            self._closed = True
        self._cars.close()

    def _send(self, update: Update) -> None:
        h, name, value = self._h, update.element, content_of(update)
        if name in ("bode", "psd", "voltage", "energy"):
            getattr(h, name).figure = value
        elif name in ("status", "metrics", "about", "pin info"):
            handle = {"status": h.status, "metrics": h.metrics, "about": h.about,
                      "pin info": h.pin_info}[name]  # fmt: skip
            handle.content = value
        elif name == "cursor":
            h.cursor.content = value
        elif name == "time slider":
            set_value(h.time, value)  # fires no intent: the change is not a user's
        elif name == "time range":
            if abs(h.time.max - value) > 1e-9:
                h.time.max = value
        elif name == "play":
            h.play.label = "Pause" if value else "Play"
            h.play.icon = Icon.PLAYER_PAUSE if value else Icon.PLAYER_PLAY
        elif name == "clear pin":
            h.clear_pin.disabled = bool(value)
        elif name == "strategies":
            show_table(h.strategies, value)
        else:
            raise KeyError(f"no element {name!r} on the page")

    def _send_scene(self, update: Update, exaggeration: float) -> None:
        value = content_of(update)
        if update.element == "cars":
            self._cars.show(value, exaggeration)
        elif update.element == "pinned car":
            self._cars.show_pinned(value, exaggeration)
        else:
            self._cars.set_exaggeration(float(value))
