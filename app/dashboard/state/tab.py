"""One browser tab's state: a frozen snapshot, the intents that change it, and the pure rules
that give the next one.

:class:`TabState` holds everything a tab shows: the newest inputs (or why the controls give
none), the results of each stage for them, the pin, the convergence checks, the animation's
displayed settings and the status. Nothing here has a GUI handle or a thread; only
:class:`app.dashboard.state.owner.TabOwner` replaces the state, with :func:`reduce` (an intent of a
user event) or one of the ``landed_*`` functions (a result of the tab's worker). Each of those
returns None for a result of a request that is no longer the newest: a stale result never
lands after a newer one.

Stages of a model request (``TabState.stage``): 0 — requested; 1 — the analytic curves
(frequency domain); 2 — the simulation (cars, E(t), readout); 3 — the run's spectra (Welch
PSDs, Ĥ, energy flow) may be shown; 4 — the convergence checks are there.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Hashable
from dataclasses import dataclass, field
from typing import Any, Literal

from app.dashboard.compute.comparison import road_of
from app.dashboard.compute.pipeline import FrequencyOutputs, TimeOutputs, scenario_key
from model.quoted_facts import ModelFacts
from model.scenario import Scenario
from model.studies.strategy_table import TableResult

__all__ = [
    "RATE_OPTIONS",
    "DEFAULT_RATE",
    "DEFAULT_EXAGGERATION",
    "Animation",
    "Status",
    "Pin",
    "Checks",
    "TableShown",
    "TabState",
    "SetInputs",
    "PinDesign",
    "ClearPin",
    "Reject",
    "TogglePlaying",
    "SetRate",
    "Seek",
    "SetExaggeration",
    "Intent",
    "Outcome",
    "reduce",
    "landed_frequency",
    "landed_time",
    "released_spectra",
    "landed_checks",
    "landed_table",
    "failed",
    "animation_at",
    "waiting_for_slot",
    "slot_granted",
]

NOTHING_TO_PIN = "nothing to pin yet: wait for “up to date”"
RATE_OPTIONS: dict[str, float] = {"0.05×": 0.05, "0.1×": 0.1, "0.25×": 0.25, "0.5×": 0.5,
                                  "1× (real time)": 1.0}  # fmt: skip
DEFAULT_RATE = "0.25×"
DEFAULT_EXAGGERATION = 5.0
"""The animation's rates relative to real time (the rate dropdown's options), the rate it starts
at and the exaggeration of every displacement it starts with."""


@dataclass(frozen=True)
class Animation:
    """What the animation shows: play/pause, rate, exaggeration and the time on the slider.

    ``seek`` counts the user's jumps (the animator moves its clock to ``time_s`` when it
    changes); ``time_s`` otherwise follows the animator, a few times a second.
    """

    playing: bool = True
    rate: float = RATE_OPTIONS[DEFAULT_RATE]
    exaggeration: float = DEFAULT_EXAGGERATION
    time_s: float = 0.0
    seek: int = 0


@dataclass(frozen=True)
class Status:
    """The status line: starting, up to date (with timings), an error, or waiting for a slot of
    the server's simulation budget (:mod:`app.dashboard.compute.budget`).

    ``keep`` says what the page keeps after an error: ``"all"`` (every plot), ``"time"`` (the
    time-domain plots) or ``""`` (nothing shown yet). A ``"waiting"`` status keeps the one it
    replaced in ``previous``, shown again once the slot is granted.
    """

    kind: Literal["starting", "ok", "error", "waiting"] = "starting"
    message: str = ""
    gen: int | None = None
    keep: Literal["", "all", "time"] = ""
    frequency_ms: float = math.nan
    time_ms: float = math.nan
    previous: Status | None = None

    def markdown(self) -> str:
        """The status line as the page shows it."""
        if self.kind == "starting":
            return "*starting…*"
        stamp = "" if self.gen is None else f" (update {self.gen})"
        if self.kind == "waiting":
            return f"⏳ *{self.message}*{stamp}"
        if self.kind == "ok":
            return (
                f"✓ up to date{stamp} — computed in {self.frequency_ms:.0f} ms (frequency "
                f"domain) and {self.time_ms:.0f} ms (time domain)"
            )
        kept = {
            "all": " The plots keep the last valid state.",
            "time": " The time-domain plots keep the last valid result.",
            "": "",
        }[self.keep]
        return f"**⚠ {self.message}**{kept}{stamp}"


@dataclass(frozen=True)
class Pin:
    """A pinned reference design and its results on the road the tab now shows.

    Attributes
    ----------
    scenario : Scenario
        The design when it was pinned (parameters, strategy, road, seed).
    number : int
        Counts the tab's pins (part of every content key).
    time : TimeOutputs
        Its animated strategy's run on ``road``.
    road : Hashable
        The road of ``time`` (:func:`app.dashboard.compute.comparison.road_of`): the pin is shown
        with a time-domain result on the same road only.
    freq : FrequencyOutputs or None
        Its frequency-domain result (None until the worker computes it).
    """

    scenario: Scenario
    number: int
    time: TimeOutputs
    road: Hashable
    freq: FrequencyOutputs | None = None


@dataclass(frozen=True)
class Checks:
    """The convergence checks of one time-domain result: law → metric → relative change at
    half the time step."""

    time_key: Hashable
    changes: dict[str, dict[str, float]]


@dataclass(frozen=True)
class TableShown:
    """The Strategies tab's table, the last snapshot of its run: ``result`` (the entries
    finished so far), ``run`` (the tab's run number, its ``layout.meta.gen``), ``key`` (what
    it depends on among the inputs it ran for,
    :func:`app.dashboard.sidetabs.strategies_view.table_key`: inputs of another key make it
    stale) and ``number`` (counts the snapshots landed: the page resends on a new one)."""

    result: TableResult
    run: int
    key: Hashable
    number: int


@dataclass(frozen=True)
class TabState:
    """Everything one browser tab shows (see the module docstring).

    Attributes
    ----------
    gen : int
        The newest model request (inputs, pin, clear), as the status line numbers it.
    inputs : Scenario or None
        Its scenario; None when the controls give none (``status`` says why).
    stage : int
        How far the results of ``gen`` have landed (0–4, see the module docstring).
    freq, time : FrequencyOutputs, TimeOutputs or None
        The last frequency- and time-domain results (of ``gen`` from stages 1 and 2 on, else
        of an older request: the page keeps the last valid state).
    time_scenario : Scenario or None
        The scenario of ``time`` (what "Pin as reference" pins).
    pin : Pin or None
    pins : int
        Pins made so far.
    checks : Checks or None
        Of ``time`` when ``checks.time_key == time.key``.
    facts : ModelFacts or None
        The numbers the readout and the About tab quote, once the server has them.
    animation : Animation
    status : Status
    busy_since, settled_at : float
        Monotonic times [s]: since when ``gen`` waits for its plots (None when they are sent),
        and when the last request's plots were sent (the animation is held in between).
    table : TableShown or None
        The Strategies tab's table (:func:`landed_table`), independent of the model requests.
    """

    gen: int = 0
    inputs: Scenario | None = None
    stage: int = 0
    freq: FrequencyOutputs | None = None
    time: TimeOutputs | None = None
    time_scenario: Scenario | None = None
    pin: Pin | None = None
    pins: int = 0
    checks: Checks | None = None
    facts: ModelFacts | None = None
    animation: Animation = field(default_factory=Animation)
    table: TableShown | None = None
    status: Status = field(default_factory=Status)
    busy_since: float | None = None
    settled_at: float = -math.inf

    @property
    def keep(self) -> Literal["", "all"]:
        """What an error keeps on the page."""
        return "all" if self.time is not None or self.freq is not None else ""


# ---------------------------------------------------------------------------- intents
@dataclass(frozen=True)
class SetInputs:
    """The model controls changed: their scenario, or why they give none (``error``)."""

    scenario: Scenario | None
    error: str = ""


@dataclass(frozen=True)
class PinDesign:
    """Pin the design whose results are on screen."""


@dataclass(frozen=True)
class ClearPin:
    """Remove the pin."""


@dataclass(frozen=True)
class Reject:
    """A rejected file or entry: the status line says why; nothing else changes."""

    message: str


@dataclass(frozen=True)
class TogglePlaying:
    """Play or pause the animation."""


@dataclass(frozen=True)
class SetRate:
    """Animation speed relative to real time."""

    rate: float


@dataclass(frozen=True)
class Seek:
    """The user moved the time slider: jump there and pause."""

    time_s: float


@dataclass(frozen=True)
class SetExaggeration:
    """Draw every displacement ``value`` times larger."""

    value: float


Intent = (
    SetInputs | PinDesign | ClearPin | Reject | TogglePlaying | SetRate | Seek | SetExaggeration
)
"""What a callback hands the owner: one user event, cheap to make."""


@dataclass(frozen=True)
class Outcome:
    """The result of :func:`reduce`: the next state, whether the worker must take a new model
    request (``compute``), and why the intent was refused (``refused``, a notification)."""

    state: TabState
    compute: bool = False
    refused: str = ""


def _request(state: TabState, busy_since: float | None, **changes: Any) -> TabState:
    """A new model request: the next generation, nothing of it landed yet."""
    return dataclasses.replace(state, gen=state.gen + 1, stage=0, busy_since=busy_since, **changes)


def _animation(state: TabState, **changes: Any) -> TabState:
    return dataclasses.replace(state, animation=dataclasses.replace(state.animation, **changes))


def _pin(state: TabState) -> Pin | None:
    """The design on screen as a pin, or None while there is none."""
    if state.time is None or state.time_scenario is None:
        return None
    landed = scenario_key(state.time_scenario)
    freq = state.freq if state.inputs is not None and scenario_key(state.inputs) == landed else None
    road = road_of(state.time_scenario)
    return Pin(state.time_scenario, state.pins + 1, state.time, road, freq)


def reduce(state: TabState, intent: Intent, now: float) -> Outcome:
    """The state after ``intent`` at monotonic time ``now`` [s] (pure, cheap)."""
    if isinstance(intent, SetInputs):
        if intent.scenario is None:  # nothing to compute: the status says why at once
            error = Status("error", intent.error, state.gen + 1, state.keep)
            return Outcome(_request(state, None, inputs=None, status=error), True)
        return Outcome(_request(state, now, inputs=intent.scenario), True)
    if isinstance(intent, PinDesign):
        pin = _pin(state)
        if pin is None:
            return Outcome(dataclasses.replace(state, status=Status("error", NOTHING_TO_PIN,
                                                                    keep=state.keep)),
                           refused=NOTHING_TO_PIN)  # fmt: skip
        return Outcome(_request(state, now, pin=pin, pins=pin.number), True)
    if isinstance(intent, ClearPin):
        return Outcome(_request(state, now, pin=None), True)
    if isinstance(intent, Reject):
        status = Status("error", intent.message, state.gen, state.keep)
        return Outcome(dataclasses.replace(state, status=status))
    if isinstance(intent, TogglePlaying):
        return Outcome(_animation(state, playing=not state.animation.playing))
    if isinstance(intent, SetRate):
        return Outcome(_animation(state, rate=float(intent.rate)))
    if isinstance(intent, Seek):
        seek = state.animation.seek + 1
        return Outcome(_animation(state, time_s=max(float(intent.time_s), 0.0), playing=False,
                                  seek=seek))  # fmt: skip
    value = float(intent.value)
    if not (math.isfinite(value) and 1.0 <= value <= 50.0):
        return Outcome(state)
    return Outcome(_animation(state, exaggeration=value))


# ---------------------------------------------------------------------------- results
def _current(state: TabState, gen: int) -> bool:
    return gen == state.gen and state.inputs is not None


def landed_frequency(
    state: TabState, gen: int, freq: FrequencyOutputs, pin_freq: FrequencyOutputs | None = None
) -> TabState | None:
    """Stage 1: the frequency-domain result of request ``gen`` (and the pin's, if it had none
    yet); None if ``gen`` is stale."""
    if not _current(state, gen):
        return None
    pin = state.pin
    if pin is not None and pin.freq is None and pin_freq is not None:
        pin = dataclasses.replace(pin, freq=pin_freq)
    return dataclasses.replace(state, freq=freq, pin=pin, stage=1)


def landed_time(
    state: TabState,
    gen: int,
    time: TimeOutputs,
    pin_time: TimeOutputs | None,
    facts: ModelFacts | None,
    timings_ms: tuple[float, float],
) -> TabState | None:
    """Stage 2: the simulation of request ``gen`` (and the pin's run on its road); the status
    says "up to date". None if ``gen`` is stale."""
    if not _current(state, gen) or state.stage < 1:
        return None
    pin = state.pin
    if pin is not None and pin_time is not None and state.inputs is not None:
        pin = dataclasses.replace(pin, time=pin_time, road=road_of(state.inputs))
    status = Status("ok", gen=gen, frequency_ms=timings_ms[0], time_ms=timings_ms[1])
    return dataclasses.replace(
        state, time=time, time_scenario=state.inputs, pin=pin, facts=facts or state.facts,
        stage=2, status=status,
    )  # fmt: skip


def released_spectra(state: TabState, gen: int, now: float) -> TabState | None:
    """Stage 3: the run's spectra may be shown (E(t) has been drawn meanwhile); the animation
    is released. None if ``gen`` is stale."""
    if not _current(state, gen) or state.stage < 2:
        return None
    return dataclasses.replace(state, stage=3, busy_since=None, settled_at=now)


def landed_checks(state: TabState, gen: int, checks: Checks) -> TabState | None:
    """Stage 4: the convergence checks of the time-domain result; None if stale."""
    if not _current(state, gen) or state.time is None or checks.time_key != state.time.key:
        return None
    return dataclasses.replace(state, checks=checks, stage=4)


def landed_table(state: TabState, result: TableResult, run: int, key: Hashable) -> TabState | None:
    """A snapshot of the Strategies tab's run ``run`` (its table ``result``, run for inputs of
    ``key``); None for one of an older run than the table shown."""
    old = state.table
    if old is not None and run < old.run:
        return None
    number = 1 if old is None else old.number + 1
    return dataclasses.replace(state, table=TableShown(result, run, key, number))


def failed(state: TabState, gen: int, message: str, time_only: bool, now: float) -> TabState | None:
    """Request ``gen`` failed (``time_only``: its simulation; the frequency domain landed).
    The page keeps what it shows; the status says why. None if stale."""
    if gen != state.gen:
        return None
    keep: Literal["", "all", "time"] = "time" if time_only and state.time else state.keep
    status = Status("error", message, gen, keep)
    return dataclasses.replace(state, status=status, busy_since=None, settled_at=now)


def waiting_for_slot(state: TabState, gen: int, message: str) -> TabState | None:
    """Request ``gen`` waits for a simulation slot; the status says so (``message``, e.g.
    "waiting for a simulation slot: 3 tabs ahead") until :func:`slot_granted`. None if stale."""
    if not _current(state, gen):
        return None
    old = state.status
    previous = old.previous if old.kind == "waiting" else old
    if old.kind == "waiting" and old.gen == gen and old.message == message:
        return None
    status = Status("waiting", message, gen, state.keep, previous=previous)
    return dataclasses.replace(state, status=status)


def slot_granted(state: TabState, gen: int) -> TabState | None:
    """Request ``gen`` holds a simulation slot: a "waiting" status gives way to the one it
    replaced. None if stale or if the status does not say "waiting"."""
    if not _current(state, gen) or state.status.kind != "waiting":
        return None
    return dataclasses.replace(state, status=state.status.previous or Status())


def animation_at(state: TabState, time_s: float) -> TabState:
    """The animator shows ``time_s`` [s] now (the slider and the E(t) cursor follow)."""
    return _animation(state, time_s=float(time_s))
