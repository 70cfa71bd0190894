"""One browser tab of the dashboard, assembled from its components.

Data run one way. Each component builds its widgets beside its callbacks: the model's controls
(:mod:`model_panel`), the animation's (:mod:`animation_panel`), the pin's (:mod:`pin_panel`),
the files (:mod:`files`), the Paper, Explore and Strategies tabs. A user's event becomes one
intent for the tab's :class:`~app.dashboard.state.owner.TabOwner`, the one owner of its
:class:`~app.dashboard.state.tab.TabState`. A model request goes to the tab's coalescing
:class:`~app.dashboard.spine.worker.RecomputeWorker`, which runs
:class:`~app.dashboard.spine.stages.StagedRecompute` for the newest one (the model calls of
:mod:`pipeline`) and lands each stage with the owner. The
:class:`~app.dashboard.spine.page.PageWriter` sends the page what
:func:`app.dashboard.spine.plan.plan` says differs from what it shows; the
:class:`~app.dashboard.scene.animator.Animator` draws the 3D cars from the state's snapshot.
Both threads stop, and the tab's results are dropped, on disconnect.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Hashable

import viser

from app.dashboard.panels.animation_panel import AnimationPanel
from app.dashboard.panels.files import FilesPanel
from app.dashboard.panels.model_panel import ModelPanel
from app.dashboard.panels.pin_panel import PinPanel
from app.dashboard.scene.animator import Animator
from app.dashboard.scene.cars import Cars
from app.dashboard.sidetabs.about import MisprintNote
from app.dashboard.sidetabs.explore import ExploreTab
from app.dashboard.sidetabs.paper import PaperTab
from app.dashboard.sidetabs.strategies import StrategiesTab
from app.dashboard.spine.layout import build_main_panel, build_views, configure_page
from app.dashboard.spine.page import PageHandles, PageWriter
from app.dashboard.spine.plan import STRATEGIES, initial_shown
from app.dashboard.spine.stages import StagedRecompute
from app.dashboard.spine.worker import RecomputeWorker
from app.dashboard.state.owner import TabOwner
from app.dashboard.state.tab import (
    Intent,
    Outcome,
    Reject,
    TabState,
    animation_at,
    landed_table,
)
from app.paper.data import PaperData
from model.quoted_facts import ModelFacts
from model.scenario import Scenario
from model.studies.strategy_table import TableResult

__all__ = ["ClientSession"]

log = logging.getLogger("emd_lab.dashboard")


class ClientSession:
    """Everything one browser tab owns, assembled (see the module docstring).

    Parameters
    ----------
    client : viser.ClientHandle
        The tab; its ``client.gui`` and ``client.scene`` are private to it.
    paper : PaperData, optional
        The server's shared paper data (the "Paper" tab); without it the tab says so.
    facts : callable, optional
        Returns the model's numbers the text quotes (:func:`model.quoted_facts.model_facts`),
        or None while the server still computes them.
    """

    def __init__(
        self,
        client: viser.ClientHandle,
        paper: PaperData | None = None,
        facts: Callable[[], ModelFacts | None] = lambda: None,
    ) -> None:
        self.client = client
        self.client_id = client.client_id
        client.camera.position = (1.05, -2.2, 1.1)
        client.camera.look_at = (0.0, 0.0, 0.6)
        gui = client.gui
        configure_page(gui)
        self.worker = RecomputeWorker(
            lambda gen, is_current: self.stages(gen, is_current), name=f"recompute-{self.client_id}"
        )
        self.owner = TabOwner(on_request=self.worker.submit)
        main = build_main_panel(gui)
        self.model = ModelPanel(gui, main.model, self.dispatch, self.notify)
        self.animation = AnimationPanel(gui, main.animation, self.dispatch)
        self.pins = PinPanel(gui, main.compare, self.dispatch)
        self.files = FilesPanel(gui, client, self.model, lambda: self.owner.state.time,
                                self.report)  # fmt: skip
        shown_facts = facts()
        views = build_views(gui, shown_facts)
        with views.paper:
            self.paper_tab = PaperTab(gui, paper, self.model.apply, self.report_notify)
        with views.explore:
            self.explore = ExploreTab(gui, apply=self.model.apply, report=self.report_notify,
                                      current=self.model.read)  # fmt: skip
        with views.strategies:
            self.strategies = StrategiesTab(gui, lambda: self.owner.state, self.model.apply,
                                            self.report_notify, self._table_landed)  # fmt: skip
        self.misprint = MisprintNote(views.misprint, paper)
        self.cars = Cars(client)
        handles = PageHandles(
            status=main.status, bode=views.bode, psd=views.psd, voltage=views.voltage,
            cursor=views.cursor, energy=views.energy, metrics=views.metrics, about=views.about,
            time=self.animation.time, play=self.animation.play, clear_pin=self.pins.clear,
            pin_info=self.pins.info, strategies=self.strategies.handles,
        )  # fmt: skip
        shown = initial_shown(about_ready=shown_facts is not None)
        self.page = PageWriter(client, self.owner, handles, self.cars, shown)
        self.stages = StagedRecompute(self.owner, self.page, self.worker, facts)
        self.animator = Animator(lambda: self.owner.state, self.cars, self._animation_at,
                                 name=f"animate-{self.client_id}")  # fmt: skip
        self.worker.start()
        self.animator.start()
        self.model.submit()

    @property
    def state(self) -> TabState:
        """The tab's state (a snapshot)."""
        return self.owner.state

    def dispatch(self, intent: Intent) -> Outcome:
        """Hand a user's intent to the owner (cheap: callbacks call it); the cheap elements of
        the page follow at once, the rest with the worker."""
        outcome = self.owner.dispatch(intent)
        if not outcome.compute:
            self.page.refresh(cheap_only=True)
        if outcome.refused:
            self.notify(outcome.refused)
        return outcome

    def notify(self, message: str) -> None:
        """A red notification naming a rejected input."""
        self.client.add_notification("Input rejected", message, color="red",
                                     auto_close_seconds=8.0)  # fmt: skip

    def report(self, message: str, notify: bool) -> None:
        """Show ``message`` in the status line (and as a notification)."""
        self.dispatch(Reject(message))
        if notify:
            self.notify(message)

    def report_notify(self, message: str) -> None:
        """Show ``message`` in the status line and as a notification."""
        self.report(message, True)

    def apply(self, scenario: Scenario) -> None:
        """Set every model control from ``scenario`` and recompute once (see
        :meth:`app.dashboard.panels.model_panel.ModelPanel.apply`)."""
        self.model.apply(scenario)

    def _table_landed(self, result: TableResult, run: int, key: Hashable) -> None:
        """A snapshot of the Strategies tab's table lands in the state; the page shows it."""
        self.owner.land(lambda state, _now: landed_table(state, result, run, key))
        self.page.refresh(only=STRATEGIES)

    def _animation_at(self, time_s: float) -> None:
        """The animator shows ``time_s`` [s]: the time slider and the E(t) cursor follow."""
        self.owner.land(lambda state, _now: animation_at(state, time_s))
        self.page.refresh(cheap_only=True)

    def close(self) -> None:
        """Stop both threads and drop the results (on disconnect)."""
        self.page.close()
        self.paper_tab.close()
        self.explore.close()
        self.strategies.close()
        self.misprint.close()
        self.worker.stop()
        self.animator.stop()
        self.stages.clear()
        self.owner.land(lambda _state, _now: TabState())
