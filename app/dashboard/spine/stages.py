"""The one recompute path of a tab, run by its worker: a model request in stages.

:class:`StagedRecompute` takes the owner's newest request and computes it stage by stage (docs
of :mod:`app.dashboard.state.tab`): the frequency domain (~5 ms), the simulation of the shown
laws and of the pinned design on this road, then — once E(t) has been drawn — the spectra, and
last the convergence checks (each law again at half the step). The simulations of a stage run
only with a slot of the server's simulation budget (:mod:`app.dashboard.compute.budget`, at
most one simulation per core across every tab): the stage queues for one before its first
simulation and gives it back when its simulations are done; while the stage of the newest
request waits, the status line says how many tabs are ahead, and a request superseded while
queued leaves the queue without simulating. After each stage it lands the result with the owner
(a stale one does not land) and refreshes the page. The time-domain figures go out no sooner
than :data:`StagedRecompute.FREQUENCY_FIRST_S` after the frequency-domain ones, and the spectra
as long after E(t): arriving together, the browser would draw them all in one task and paint
the first ones only at its end.
"""

from __future__ import annotations

import time
from collections.abc import Callable

from app.dashboard.compute.budget import SimulationBudget, server_budget, waiting_message
from app.dashboard.compute.cache import TimeCache
from app.dashboard.compute.comparison import PinRoads
from app.dashboard.compute.pipeline import (
    ControllerRun,
    TimeOutputs,
    compute_frequency,
    compute_time,
    verify_time,
)
from app.dashboard.spine.page import PageWriter
from app.dashboard.spine.worker import RecomputeWorker
from app.dashboard.state.owner import TabOwner
from app.dashboard.state.tab import (
    Checks,
    Pin,
    failed,
    landed_checks,
    landed_frequency,
    landed_time,
    released_spectra,
    slot_granted,
    waiting_for_slot,
)
from model.quoted_facts import ModelFacts
from model.scenario import Scenario

__all__ = ["StagedRecompute"]

_MODEL_ERRORS = (ValueError, ArithmeticError)


class StagedRecompute:
    """The computation a tab's worker runs for each model request (see the module docstring).

    Parameters
    ----------
    owner : TabOwner
    page : PageWriter
    worker : RecomputeWorker
        Whose newer requests end a wait between stages.
    facts : callable
        The model's numbers the text quotes, or None while the server computes them.
    budget : SimulationBudget, optional
        The simulation slots shared with the other tabs; default the server's
        (:func:`app.dashboard.compute.budget.server_budget`).
    """

    FREQUENCY_FIRST_S = 0.08
    """The time-domain figures are sent no sooner than this after the frequency-domain ones,
    and the spectra no sooner after E(t) [s]: arriving together, the browser would draw all of
    them in one task (~30–60 ms later with software rendering)."""

    def __init__(
        self,
        owner: TabOwner,
        page: PageWriter,
        worker: RecomputeWorker,
        facts: Callable[[], ModelFacts | None],
        budget: SimulationBudget | None = None,
    ) -> None:
        self._budget = budget if budget is not None else server_budget()
        self._owner = owner
        self._page = page
        self._worker = worker
        self._facts = facts
        self.cache: TimeCache[ControllerRun] = TimeCache()
        self._pins = PinRoads(self.cache)

    def __call__(self, gen: int, is_current: Callable[[], bool]) -> None:
        """Compute request ``gen`` (the worker's callback; ``is_current`` turns False once a
        newer request waits)."""
        try:
            self._run(gen, is_current)
        except Exception as exc:  # a bug: tell the page, keep the state, log the traceback
            self._fail(gen, f"internal error ({type(exc).__name__}: {exc})", time_only=False)
            raise

    def clear(self) -> None:
        """Drop the cached runs (on disconnect)."""
        self.cache.clear()
        self._pins.clear()

    def _fail(self, gen: int, message: str, time_only: bool) -> None:
        self._owner.land(lambda s, now: failed(s, gen, message, time_only, now))
        self._page.refresh()

    def _run(self, gen: int, is_current: Callable[[], bool]) -> None:
        state = self._owner.state
        if state.gen != gen:
            return
        self._page.refresh()  # e.g. the status of controls that give no scenario
        scenario, pin = state.inputs, state.pin
        if scenario is None:
            return
        t0 = time.perf_counter()
        try:
            freq = compute_frequency(scenario)
            pin_freq = compute_frequency(pin.scenario) if pin and pin.freq is None else None
        except _MODEL_ERRORS as exc:
            self._fail(gen, f"the frequency-domain model failed: {exc}", time_only=False)
            return
        frequency_ms = 1e3 * (time.perf_counter() - t0)
        if not self._owner.land(lambda s, now: landed_frequency(s, gen, freq, pin_freq)):
            return
        self._page.refresh()
        sent = time.monotonic()
        if is_current():
            self._simulate(gen, scenario, pin, is_current, (sent, frequency_ms))

    def _waiting(self, gen: int, ahead: int) -> None:
        """Request ``gen`` queues for a simulation slot behind ``ahead`` others: say so."""
        message = waiting_message(ahead)
        if self._owner.land(lambda s, now: waiting_for_slot(s, gen, message)):
            self._page.refresh(cheap_only=True)

    def _granted(self, gen: int) -> None:
        """Request ``gen`` holds its slot: the status no longer says it waits."""
        if self._owner.state.status.kind == "waiting" and self._owner.land(
            lambda s, now: slot_granted(s, gen)
        ):
            self._page.refresh(cheap_only=True)

    def _simulate(
        self,
        gen: int,
        scenario: Scenario,
        pin: Pin | None,
        is_current: Callable[[], bool],
        frequency: tuple[float, float],
    ) -> None:
        """Stages 2–4 (the frequency domain was sent at monotonic time ``frequency[0]``)."""
        t0 = [time.perf_counter()]  # the time domain's timing starts once a slot is held

        def granted() -> None:
            t0[0] = time.perf_counter()
            self._granted(gen)

        lease = self._budget.lease(
            is_current, on_wait=lambda ahead: self._waiting(gen, ahead), on_granted=granted
        )
        try:
            with lease:  # asked right before each simulation, so cached runs never wait
                result = compute_time(scenario, self.cache, lease)
                pin_time = None
                if result is not None and pin is not None:
                    pin_time = self._pins.on_road(pin.scenario, pin.number, scenario, lease)
        except _MODEL_ERRORS as exc:
            self._fail(gen, f"the time-domain simulation failed: {exc}", time_only=True)
            return
        if result is None or not is_current():
            return
        timings = (frequency[1], 1e3 * (time.perf_counter() - t0[0]))
        gap = self.FREQUENCY_FIRST_S - (time.monotonic() - frequency[0])
        if gap > 0 and self._worker.newer_arrives_within(gen, gap):
            return
        facts = self._facts()
        landed = self._owner.land(
            lambda s, now: landed_time(s, gen, result, pin_time, facts, timings)
        )
        if not landed:
            return
        self._page.refresh()
        if self._worker.newer_arrives_within(gen, self.FREQUENCY_FIRST_S):  # E(t) is drawn
            return
        if self._owner.land(lambda s, now: released_spectra(s, gen, now)):
            self._page.refresh()
            self._verify(gen, scenario, result, is_current)

    def _verify(
        self, gen: int, scenario: Scenario, result: TimeOutputs, is_current: Callable[[], bool]
    ) -> None:
        """Stage 4: rerun each law at half the step; the readout cautions where a metric
        moves by more than 1 % (it has no converged answer)."""
        try:
            with self._budget.lease(is_current) as lease:  # the status stays "up to date"
                changes = verify_time(scenario, result, self.cache, lease)
        except _MODEL_ERRORS:  # e.g. half the step below the smallest allowed
            return
        if changes is None:
            return
        checks = Checks(result.key, changes)
        if self._owner.land(lambda s, now: landed_checks(s, gen, checks)):
            self._page.refresh()
