"""What to send to a tab's page: a pure function from (what is shown, the new state) to the
page's updates.

:func:`plan` gives, for every element of the page whose content the new
:class:`~app.dashboard.state.tab.TabState` changes, one :class:`Update`: the element, the stage
that sends it, the content key and the content (a figure, markdown, a run for a car, …).
Elements whose key is unchanged are not resent. A stage's elements are planned only once the
state has reached that stage for its request (1: the analytic Bode/PSD curves; 2: the cars,
E(t), the readout; 3: the run's Welch PSDs, Ĥ and the energy flow; 4: the convergence checks
in the readout); the status, the animation's controls, the E(t) cursor and the pin's note
follow the state at once, the Strategies tab's table (:data:`STRATEGIES`) whenever it, the
ringed entry or its stale mark change.

The Bode and PSD figures hold an analytic part (the models' curves, the pinned design's) and
a simulated part (Ĥ, the Welch PSDs of the run and of the pinned design). One rule decides
both: before stage 3 a figure is resent only when its analytic part changed — then with the
simulated data only if they belong to the new inputs — and from stage 3 on when either part
differs from what is shown. Stale simulated data may stay on screen until then; they are never
sent anew.
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping
from dataclasses import dataclass
from typing import Any

from app.dashboard.compute.comparison import describe_design, road_of
from app.dashboard.compute.pipeline import TimeOutputs, time_key
from app.dashboard.figures.bode import bode_figure
from app.dashboard.figures.energy import energy_figure
from app.dashboard.figures.psd import psd_figure
from app.dashboard.figures.readout import metrics_markdown
from app.dashboard.figures.voltage import cursor_html, voltage_figure
from app.dashboard.scene.cars import CarRun
from app.dashboard.sidetabs.about import about_markdown
from app.dashboard.sidetabs.strategies_view import table_contents, table_view
from app.dashboard.state.tab import DEFAULT_EXAGGERATION, TabState

__all__ = [
    "Update",
    "ELEMENTS",
    "CHEAP",
    "STRATEGIES",
    "plan",
    "shown_after",
    "initial_shown",
    "content_of",
]


@dataclass(frozen=True)
class Update:
    """One element of the page to resend: its ``content`` has the content key ``key``."""

    element: str
    stage: int
    key: Hashable
    content: Any


Shown = Mapping[str, Hashable]


def _fresh(state: TabState) -> TimeOutputs | None:
    """The time-domain result if it belongs to the current inputs, else None."""
    time = state.time
    if time is None or state.inputs is None or time.key != time_key(state.inputs):
        return None
    return time


def _pinned(state: TabState, time: TimeOutputs | None) -> TimeOutputs | None:
    """The pin's run, if it rides the road of ``time``."""
    pin = state.pin
    if pin is None or time is None or state.time_scenario is None or time is not state.time:
        return None
    return pin.time if pin.road == road_of(state.time_scenario) else None


def _selected_key(time: TimeOutputs | None) -> Hashable:
    return None if time is None else (time.selected, time.run_keys[time.selected])


def _two_part(
    state: TabState, shown: Shown, name: str, analytic: Hashable, simulated: Hashable
) -> tuple[Hashable, int] | None:
    """The key to send of a figure with an analytic and a simulated part, and its stage; None
    to leave it (see the module docstring). ``simulated`` is that of the fresh result."""
    old = shown.get(name)
    if state.stage < 3 and isinstance(old, tuple) and old[0] == analytic:
        return None
    key = (analytic, simulated)
    if key == old:
        return None
    return key, 3 if state.stage >= 3 else 1


def _bode(state: TabState, shown: Shown) -> Update | None:
    freq = state.freq
    if freq is None or state.stage < 1:
        return None
    pin = state.pin
    pin_freq = pin.freq if pin is not None else None
    pin_key = None if pin is None or pin_freq is None else (pin.number, pin_freq.bode_key)
    analytic = (freq.bode_key, pin_key)
    fresh = _fresh(state)
    planned = _two_part(state, shown, "bode", analytic, _selected_key(fresh))
    if planned is None:
        return None
    key, stage = planned
    stage_name = "time" if stage == 3 else "frequency"
    figure = bode_figure(freq, fresh, state.gen, pinned=pin_freq, stage=stage_name)
    return Update("bode", stage, key, figure)


def _psd(state: TabState, shown: Shown) -> Update | None:
    freq = state.freq
    if freq is None or state.stage < 1:
        return None
    fresh = _fresh(state)
    pinned = _pinned(state, fresh)
    simulated = None if fresh is None else (_selected_key(fresh), _selected_key(pinned))
    planned = _two_part(state, shown, "psd", freq.psd_key, simulated)
    if planned is None:
        return None
    key, stage = planned
    stage_name = "time" if stage == 3 else "frequency"
    figure = psd_figure(freq, fresh, state.gen, pinned=pinned, stage=stage_name)
    return Update("psd", stage, key, figure)


def _voltage(state: TabState, time: TimeOutputs) -> Update:
    pinned = _pinned(state, time)
    key = (time.key, _selected_key(pinned))
    return Update("voltage", 2, key, lambda: voltage_figure(time, state.gen, pinned=pinned))


def _energy(state: TabState, time: TimeOutputs) -> Update:
    pinned = _pinned(state, time)
    key = (_selected_key(time), _selected_key(pinned))
    return Update("energy", 3, key, lambda: energy_figure(time, state.gen, pinned=pinned))


def _metrics(state: TabState, time: TimeOutputs) -> Update:
    checks = state.checks
    changes = checks.changes if checks is not None and checks.time_key == time.key else None
    pinned = _pinned(state, time)
    text = metrics_markdown(state.freq, time, state.facts, pinned=pinned, checks=changes)
    return Update("metrics", 4 if changes is not None else 2, text, text)


def _cars(state: TabState, time: TimeOutputs) -> list[Update]:
    car = CarRun(time.run, time.speed_m_s, time.road_key)
    pinned, pin = _pinned(state, time), state.pin
    pin_car = pin_key = None
    if pinned is not None and pin is not None:
        pin_car = CarRun(pinned.run, pinned.speed_m_s, pinned.road_key)
        pin_key = (pin.number, _selected_key(pinned), pinned.road_key)
    return [
        Update("cars", 2, (_selected_key(time), time.road_key), car),
        Update("pinned car", 2, pin_key, pin_car),
        Update("time range", 2, time.duration_s, time.duration_s),
    ]


def _simulated(state: TabState) -> list[Update]:
    """Stage 2 and 3 elements (the simulation landed for the current request)."""
    time = state.time
    if time is None or state.stage < 2:
        return []
    out = [*_cars(state, time), _voltage(state, time), _metrics(state, time)]
    facts = state.facts
    out.append(Update("about", 2, facts is not None, lambda: about_markdown(facts)))
    if state.stage >= 3:
        out.append(_energy(state, time))
    return out


def _strategies(state: TabState) -> list[Update]:
    """The Strategies tab's picture, stale mark and rows, once a table has landed: resent on a
    new snapshot of the table, a change of the ringed entry or of the stale mark."""
    view = table_view(state)
    if view is None:
        return []
    shown, animated, stale = view
    key = (shown.number, animated, stale)
    return [Update("strategies", 0, key, lambda: table_contents(shown, animated, stale))]


def _cheap(state: TabState) -> list[Update]:
    """Elements that follow the state at once (small messages, any thread may send them)."""
    anim, time, pin = state.animation, state.time, state.pin
    out = [
        Update("status", 0, state.status.markdown(), state.status.markdown()),
        Update("play", 0, anim.playing, anim.playing),
        Update("exaggeration", 0, anim.exaggeration, anim.exaggeration),
        Update("clear pin", 0, pin is None, pin is None),
    ]
    note = "" if pin is None else f"**Pinned:** {describe_design(pin.scenario)}."
    out.append(Update("pin info", 0, note, note))
    if time is not None and time.duration_s > 0:
        shown_s = min(anim.time_s, time.duration_s)
        html = cursor_html(shown_s / time.duration_s)
        out += [Update("cursor", 0, html, html), Update("time slider", 0, round(shown_s, 2),
                                                       round(shown_s, 2))]  # fmt: skip
    return out


CHEAP = frozenset(
    {"status", "play", "exaggeration", "clear pin", "pin info", "cursor", "time slider"}
)
"""Elements any thread may send: small messages, no figure or mesh."""
STRATEGIES = frozenset({"strategies"})
"""The Strategies tab's element (its picture, stale mark and rows), sent by the tab's worker
and, when a snapshot of the table lands, by the table's own thread."""
ELEMENTS = (
    *CHEAP, "bode", "psd", "cars", "pinned car", "time range", "voltage", "metrics", "about",
    "energy", *STRATEGIES,
)  # fmt: skip
"""Every element :func:`plan` plans."""
_MAIN = frozenset(ELEMENTS) - CHEAP - STRATEGIES


def initial_shown(about_ready: bool) -> dict[str, Hashable]:
    """What a newly built page shows (its widgets' initial contents), by element."""
    return {
        "status": "*starting…*", "play": True, "exaggeration": DEFAULT_EXAGGERATION,
        "clear pin": True, "pin info": "", "time slider": 0.0, "about": about_ready,
        "pinned car": None,
    }  # fmt: skip


def plan(shown: Shown, state: TabState, only: frozenset[str] | None = None) -> list[Update]:
    """The updates that bring a page showing ``shown`` (element → content key) to ``state``,
    stage by stage, in the order to send them; ``only`` restricts them to some elements.

    Content that is costly to build is a callable in ``Update.content`` (called once sent).
    """

    def wanted(names: frozenset[str]) -> bool:
        return only is None or bool(only & names)

    candidates: list[Update | None] = [*_cheap(state)] if wanted(CHEAP) else []
    if wanted(_MAIN):
        candidates += [_bode(state, shown), _psd(state, shown), *_simulated(state)]
    if wanted(STRATEGIES):
        candidates += _strategies(state)
    out = [
        u
        for u in candidates
        if u is not None
        and (only is None or u.element in only)
        and (u.element not in shown or shown[u.element] != u.key)
    ]
    return sorted(out, key=lambda u: u.stage)


def shown_after(shown: Shown, updates: list[Update]) -> dict[str, Hashable]:
    """What the page shows once ``updates`` are sent."""
    return {**shown, **{u.element: u.key for u in updates}}


def content_of(update: Update) -> Any:
    """The content of ``update`` (built now if it is a callable)."""
    content = update.content
    return content() if callable(content) else content
