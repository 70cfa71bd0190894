"""The dashboard's Explore tab (app/dashboard/sidetabs/explore.py) on a viser server in this
process, driven through its handles (no browser): study, scatter, show design, cancel, close."""

from __future__ import annotations

import json
import os
import signal
import time
from collections.abc import Callable, Iterator, Sequence
from typing import Any

import pytest
import viser

from app.dashboard.panels.specs import set_value
from app.dashboard.sidetabs.explore import ExploreTab
from app.explore.engine import Engine, runs_per_task, study_setup
from model.params import SuspensionParams
from model.scenario import Scenario
from model.studies.results import design_table, run_table, summarise
from model.studies.runs import RunOutcome, RunSetup, RunSpec, plan_runs, run_batch
from tests.server_harness import free_port
from tests.waiting import wait_until

pytestmark = pytest.mark.slow

CURRENT = Scenario(SuspensionParams().replace(speed=15.0, ms=300.0), "skyhook", "D", 3)


class Page:
    """What the tab was given: the scenarios applied and the messages reported."""

    def __init__(self) -> None:
        self.applied: list[Scenario] = []
        self.reports: list[str] = []


@pytest.fixture(scope="module")
def server() -> Iterator[viser.ViserServer]:
    s = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    yield s
    s.stop()


@pytest.fixture(scope="module")
def tab(server: viser.ViserServer) -> Iterator[tuple[ExploreTab, Page]]:
    page = Page()
    explore = ExploreTab(server.gui, page.applied.append, page.reports.append, lambda: CURRENT)
    yield explore, page
    explore.close()
    if explore.job.closing is not None:
        explore.job.closing.join(30)


def _wait_done(explore: ExploreTab, timeout_s: float = 120.0) -> None:
    wait_until(lambda: not explore.job.running, timeout_s, "the study's end", interval_s=0.05)


def _layout(explore: ExploreTab) -> dict[str, Any]:
    return json.loads(explore.plot.figure.to_json())["layout"]


def test_a_study_fills_the_scatter_and_a_design_sets_the_controls(
    tab: tuple[ExploreTab, Page],
) -> None:
    explore, page = tab
    set_value(explore.samples, 4)
    set_value(explore.seeds, 2)
    set_value(explore.duration, 2.0)
    explore.start()
    assert explore.run_button.disabled and not explore.cancel_button.disabled
    _wait_done(explore)
    assert not explore.run_button.disabled and explore.cancel_button.disabled
    result = explore.result
    assert result is not None and result.complete, explore.status.content
    study = result.study
    assert (study.strategy, study.road, study.base.speed, study.base.ms) == (
        "skyhook",
        "D",
        15,
        300,
    )
    assert study.names == ("alpha", "ka") and "alpha" in study.ignored  # skyhook ignores α
    layout = _layout(explore)
    assert layout["meta"] == {"kind": "explore", "gen": 1, "designs": 4, "done": 8, "total": 8}
    assert "SAEMSS-B" in layout["title"]["text"]
    assert (
        "[mm]" in layout["xaxis"]["title"]["text"] and "[m/s²]" in layout["yaxis"]["title"]["text"]
    )
    assert "✓ 4 designs" in explore.status.content
    explore.show_design(2)
    scenario = page.applied[-1]
    assert scenario.params == result.designs[2].params
    assert (scenario.controller, scenario.road, scenario.seed) == (
        "skyhook",
        "D",
        study.road_seeds()[0],
    )
    assert "design **#2**" in explore.design_info.content
    explore.show_design(99)
    assert "no design #99" in page.reports[-1]


def test_a_bad_study_is_reported_and_not_started(tab: tuple[ExploreTab, Page]) -> None:
    explore, page = tab
    set_value(explore.slots[0].lo, 0.8)
    set_value(explore.slots[0].hi, 0.2)
    explore.start()
    assert not explore.job.running
    assert "is empty" in page.reports[-1] and "is empty" in explore.status.content
    set_value(explore.slots[0].lo, 0.0)
    set_value(explore.slots[0].hi, 1.0)


def test_choosing_a_parameter_sets_its_control_range(tab: tuple[ExploreTab, Page]) -> None:
    explore, _ = tab
    slot = explore.slots[2]
    set_value(slot.choice, "R_c [Ω]")
    slot.follow(CURRENT)  # what the dropdown's callback does
    assert (slot.lo.value, slot.hi.value) == (1.17, 5.49)  # strictly inside R_min … R_max
    assert slot.lo.label == "3: from [Ω]" and not slot.lo.disabled
    set_value(slot.choice, "(none)")
    slot.follow(CURRENT)
    assert slot.lo.disabled and slot.range() is None


def test_cancel_stops_a_running_study(tab: tuple[ExploreTab, Page]) -> None:
    explore, _ = tab
    set_value(explore.samples, 2000)
    set_value(explore.seeds, 1)
    set_value(explore.duration, 10.0)
    explore.start()
    wait_until(
        lambda: explore.result is not None and explore.result.study.samples == 2000,
        60,
        "progress of the 2000-design study",
        interval_s=0.05,
    )
    explore.cancel()
    t0 = time.monotonic()
    _wait_done(explore, 10.0)
    assert time.monotonic() - t0 < 5
    assert "cancelled" in explore.status.content
    assert not explore.result.complete


def test_a_study_survives_its_killed_worker_with_the_same_results(
    tab: tuple[ExploreTab, Page], monkeypatch: pytest.MonkeyPatch
) -> None:
    """The tab's only worker process killed (SIGKILL) after the study's first batch: its nanny
    starts another, the study completes with the results of the runs done in this process."""
    explore, _ = tab
    set_value(explore.samples, 200)
    set_value(explore.seeds, 2)
    set_value(explore.duration, 2.0)
    evaluate = Engine.evaluate
    killed: list[int] = []

    def evaluate_and_kill(
        self: Engine,
        setup: RunSetup,
        runs: Sequence[RunSpec],
        on_batch: Callable[[tuple[RunOutcome, ...]], None] | None = None,
    ) -> dict[int, RunOutcome]:
        (pid,) = self.client.run(os.getpid).values()

        def batch_done(batch: tuple[RunOutcome, ...]) -> None:
            if not killed:
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
            if on_batch is not None:
                on_batch(batch)

        return evaluate(self, setup, runs, batch_done)

    monkeypatch.setattr(Engine, "evaluate", evaluate_and_kill)
    explore.start()
    _wait_done(explore)
    result = explore.result
    assert killed and result is not None and result.complete, explore.status.content
    assert "✓ 200 designs" in explore.status.content
    study = result.study
    designs = study.designs()
    runs = plan_runs(designs, study.road_seeds())
    assert len(runs) == 400 > runs_per_task(2.0)  # several batches: some were out at the kill
    here = {o.run: o for o in run_batch(study_setup(study), runs)}
    reference = summarise(study, designs, runs, here)
    assert design_table(result) == design_table(reference)
    assert run_table(result) == run_table(reference)


def test_close_shuts_the_cluster(server: viser.ViserServer) -> None:
    page = Page()
    explore = ExploreTab(server.gui, page.applied.append, page.reports.append, lambda: CURRENT)
    set_value(explore.samples, 2)
    set_value(explore.seeds, 1)
    set_value(explore.duration, 2.0)
    explore.start()
    explore.close()  # while the study starts its cluster
    _wait_done(explore)
    wait_until(lambda: explore.job.engine is None, 30, "the engine's release", interval_s=0.05)
    if explore.job.closing is not None:  # the cluster had started: it is being closed
        explore.job.closing.join(30)
        assert not explore.job.closing.is_alive()
