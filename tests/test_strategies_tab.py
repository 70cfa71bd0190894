"""The dashboard's Strategies tab (app/dashboard/sidetabs/strategies.py) on a viser server in this
process, driven through its handles (no browser): a table for the tab's settings, its picture
(every strategy, the passive curve, the animated entry ringed), the stale mark, "Use this law",
cancel and close; and in a whole session (a dashboard server, a headless tab), "Use this law"
as one intent of the owner, the table landing in the tab's state and its stale mark following a
change of the inputs through the page's plan (no thread watches the state), and the tab closed
on disconnect."""

from __future__ import annotations

import dataclasses
import json
import threading
import time
from collections.abc import Hashable, Iterator
from typing import Any

import pytest
import viser

from app.cli.main import build_parser
from app.cli.strategies import table_from_args
from app.dashboard.panels.specs import set_value
from app.dashboard.sidetabs.strategies import StrategiesHandles, StrategiesTab, show_table
from app.dashboard.sidetabs.strategies_view import animated_row, cli_command, table_key
from app.dashboard.spine.plan import STRATEGIES, content_of, plan, shown_after
from app.dashboard.spine.server import DashboardServer
from app.dashboard.state.tab import TabState, landed_table
from model.params import SuspensionParams
from model.scenario import Scenario
from model.studies.strategy_table import PASSIVE_CURVE, STRATEGY, TableResult
from tests.server_harness import HeadlessTab, free_port
from tests.waiting import wait_until

pytestmark = pytest.mark.slow

CURRENT = Scenario(SuspensionParams().replace(speed=15.0, ms=300.0), "skyhook", "D", 3)


class Page:
    """The tab's state as the tab reads it, the scenarios applied and the messages reported;
    the table landing in the state and the page's plan writing it, as a session does."""

    def __init__(self) -> None:
        self.state = TabState(inputs=CURRENT, time_scenario=CURRENT)
        self.applied: list[Scenario] = []
        self.reports: list[str] = []
        self.handles: StrategiesHandles | None = None
        self._shown: dict[str, Hashable] = {}
        self._lock = threading.Lock()

    def apply(self, scenario: Scenario) -> None:
        self.applied.append(scenario)  # the owner's state follows, as SetInputs does
        self.state = dataclasses.replace(self.state, inputs=scenario, time_scenario=scenario)

    def land(self, result: TableResult, run: int, key: Hashable) -> None:
        with self._lock:
            new = landed_table(self.state, result, run, key)
            if new is not None:
                self.state = new
        self.refresh()

    def refresh(self) -> None:
        """What the session's page does on a new state: send what the plan says changed."""
        assert self.handles is not None
        with self._lock:
            updates = plan(self._shown, self.state, STRATEGIES)
            for update in updates:
                show_table(self.handles, content_of(update))
            self._shown = shown_after(self._shown, updates)


@pytest.fixture(scope="module")
def server() -> Iterator[viser.ViserServer]:
    s = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    yield s
    s.stop()


def _tab(server: viser.ViserServer, page: Page) -> StrategiesTab:
    tab = StrategiesTab(server.gui, lambda: page.state, page.apply, page.reports.append, page.land)
    page.handles = tab.handles
    return tab


@pytest.fixture(scope="module")
def tab(server: viser.ViserServer) -> Iterator[tuple[StrategiesTab, Page]]:
    page = Page()
    strategies = _tab(server, page)
    yield strategies, page
    strategies.close()
    if strategies.job.closing is not None:
        strategies.job.closing.join(30)


def _wait_done(tab: StrategiesTab, timeout_s: float = 120.0) -> None:
    wait_until(lambda: not tab.job.running, timeout_s, "the table's end", interval_s=0.05)


def _figure(tab: StrategiesTab) -> dict[str, Any]:
    return json.loads(tab.handles.plot.figure.to_json())


def _start_small_table(strategies: StrategiesTab) -> None:
    set_value(strategies.handles.seeds, 2)
    set_value(strategies.handles.duration, 2.0)
    strategies.start()


@pytest.fixture
def computed(tab: tuple[StrategiesTab, Page]) -> tuple[StrategiesTab, Page]:
    """The module's tab holding a complete small table of CURRENT (2 seeds × 2 s), computed
    here unless an earlier test left one: each test also passes alone or on its own worker."""
    strategies, page = tab
    page.state = dataclasses.replace(page.state, inputs=CURRENT, time_scenario=CURRENT)
    page.refresh()
    result = strategies.result
    if result is None or not result.complete or result.study.n_seeds != 2 or strategies.stale():
        _start_small_table(strategies)
        _wait_done(strategies)
    assert strategies.result is not None and strategies.result.complete
    return tab


def test_a_table_of_the_tabs_settings_fills_the_picture(tab: tuple[StrategiesTab, Page]) -> None:
    strategies, _ = tab
    h = strategies.handles
    _start_small_table(strategies)
    assert h.run.disabled and not h.cancel.disabled and h.progress.visible
    _wait_done(strategies)
    assert not h.run.disabled and h.cancel.disabled and not h.progress.visible
    result = strategies.result
    assert result is not None and result.complete, h.status.content
    t = result.study
    assert (t.road, t.base.speed, t.base.ms, t.n_seeds, t.duration_s) == ("D", 15.0, 300.0, 2, 2)
    assert h.progress.value == 100.0 and "✓ 22 entries × 2 road seeds" in h.status.content
    figure = _figure(strategies)
    meta = figure["layout"]["meta"]
    assert meta["kind"] == "strategy-table" and meta["done"] == meta["total"] == 44
    assert meta["animated"] == "skyhook" and meta["stale"] is False
    names = [trace["name"] for trace in figure["data"]]
    assert "passive EMD" in names[0] and "envelope" in names[0]
    points = [n for n in names[1:] if n.startswith("simulation: ")]
    assert len(points) == len(result.study.rows(STRATEGY)) >= 7
    assert sum("— animated" in n for n in points) == 1
    assert names[-1].startswith("animated: simulation of SAEMSS-B")
    assert len(figure["data"][0]["x"]) == len(result.study.rows(PASSIVE_CURVE))
    assert "simulation of SAEMSS-B" in h.rows.content and "**(animated)**" in h.rows.content
    assert h.stale.content == ""
    command = cli_command(t)
    assert f"`{command}`" in h.status.content
    args = build_parser().parse_args(command.split()[1:])
    assert table_from_args(args) == t  # the CLI computes the same table


def test_stale_after_a_settings_change_and_not_after_a_law_change(
    computed: tuple[StrategiesTab, Page],
) -> None:
    strategies, page = computed
    assert strategies.result is not None
    page.state = dataclasses.replace(page.state, inputs=CURRENT.replace(controller="lqr"))
    page.refresh()
    assert not strategies.stale() and strategies.handles.stale.content == ""
    faster = CURRENT.replace(params=CURRENT.params.replace(speed=25.0))
    page.state = dataclasses.replace(page.state, inputs=faster)
    page.refresh()
    assert strategies.stale() and "stale" in strategies.handles.stale.content
    assert _figure(strategies)["layout"]["meta"]["stale"] is True
    page.state = dataclasses.replace(page.state, inputs=CURRENT)
    page.refresh()
    assert not strategies.stale() and strategies.handles.stale.content == ""
    assert table_key("D", CURRENT.params) != table_key("C", CURRENT.params)
    assert table_key("D", CURRENT.params) == table_key("D", CURRENT.params.replace(alpha=0.9))


def test_use_this_law_sets_the_strategy_and_the_ring_follows(
    computed: tuple[StrategiesTab, Page],
) -> None:
    strategies, page = computed
    h = strategies.handles
    assert "hybrid:alpha=0.5" in h.law.options
    set_value(h.law, "hybrid:alpha=0.5")
    strategies.use_law(str(h.law.value))
    scenario = page.applied[-1]
    assert (scenario.controller, scenario.params.alpha, scenario.road) == ("hybrid", 0.5, "D")
    assert scenario.params.ms == 300.0 and "SAEMSS-A" in h.law_info.content
    page.refresh()
    meta = _figure(strategies)["layout"]["meta"]
    assert meta["animated"] == "hybrid:alpha=0.5" and meta["stale"] is False
    strategies.use_law("passive")
    assert page.applied[-1].controller == "passive" and page.applied[-1].params.R == 5.5
    result = strategies.result
    assert result is not None
    odd = CURRENT.replace(controller="hybrid", params=CURRENT.params.replace(alpha=0.3))
    assert animated_row(result, odd) is None  # not an entry of the table: nothing ringed
    strategies.use_law("no-such-law")
    assert "no law" in page.reports[-1]
    page.state = dataclasses.replace(page.state, inputs=CURRENT, time_scenario=CURRENT)


def test_a_bad_road_is_reported_and_not_started(tab: tuple[StrategiesTab, Page]) -> None:
    strategies, page = tab
    page.state = dataclasses.replace(page.state, inputs=CURRENT.replace(road="bump"))
    strategies.start()
    assert not strategies.job.running and "not started" in page.reports[-1]
    page.state = dataclasses.replace(page.state, inputs=CURRENT)


def test_cancel_stops_a_running_table(tab: tuple[StrategiesTab, Page]) -> None:
    strategies, _ = tab
    h = strategies.handles
    set_value(h.seeds, 100)
    set_value(h.duration, 30.0)
    strategies.start()
    wait_until(
        lambda: strategies.result is not None and strategies.result.study.n_seeds == 100,
        60,
        "progress of the 100-seed table",
        interval_s=0.05,
    )
    strategies.cancel()
    t0 = time.monotonic()
    _wait_done(strategies, 10.0)
    assert time.monotonic() - t0 < 5
    assert "cancelled" in h.status.content
    assert strategies.result is not None and not strategies.result.complete


def test_close_stops_the_cluster(server: viser.ViserServer) -> None:
    page = Page()
    strategies = _tab(server, page)
    assert not [t for t in threading.enumerate() if t.name == "strategies-watch"]  # none watches
    _start_small_table(strategies)
    strategies.close()  # while the table starts its cluster
    _wait_done(strategies)
    wait_until(lambda: strategies.job.engine is None, 30, "the engine's release", interval_s=0.05)
    if strategies.job.closing is not None:
        strategies.job.closing.join(30)
        assert not strategies.job.closing.is_alive()


@pytest.mark.server
def test_in_a_session_use_this_law_goes_through_the_owner_and_disconnect_closes() -> None:
    dashboard = DashboardServer(port=free_port(), warm_up=False, paper=False)
    try:
        with HeadlessTab(f"http://127.0.0.1:{dashboard.port}") as headless:
            headless.wait_status("up to date", timeout_s=300)
            (session,) = dashboard.sessions.values()
            gen = session.state.gen
            session.strategies.use_law("hybrid:alpha=0.5")
            inputs = session.state.inputs
            assert session.state.gen == gen + 1 and inputs is not None  # one SetInputs intent
            assert (inputs.controller, inputs.params.alpha) == ("hybrid", 0.5)
            assert session.model.handles.strategy.value.startswith("SAEMSS-A")
            strategies = session.strategies
            headless.wait_status("up to date", after=gen, timeout_s=120)
            _start_small_table(strategies)
            _wait_done(strategies)
            table = session.state.table  # landed in the tab's state, through its owner
            assert table is not None and table.result.complete, strategies.handles.status.content
            meta = _figure(strategies)["layout"]["meta"]
            assert (meta["gen"], meta["stale"], meta["animated"]) == (1, False, "hybrid:alpha=0.5")
            assert strategies.handles.stale.content == ""
            faster = session.state.inputs
            assert faster is not None
            session.apply(faster.replace(params=faster.params.replace(speed=25.0)))
            wait_until(  # the page's worker sends it from the new state: nothing polls
                lambda: "stale" in strategies.handles.stale.content,
                60,
                "the stale mark after a speed change",
            )
            assert _figure(strategies)["layout"]["meta"]["stale"] is True
        # the server forgets the tab, then its close() closes the tab's parts: wait for both
        wait_until(
            lambda: not dashboard.sessions and strategies.job.closed,
            30,
            "the tab forgotten and its parts closed",
            interval_s=0.05,
        )
        # close() drops the tab's results, the table too, as its last step
        wait_until(lambda: session.state.table is None, 30, "the table dropped with the tab")
    finally:
        dashboard.stop()
