"""The server's simulation budget (app/dashboard/compute/budget.py), no browser: a fair FIFO
gate of N slots — never more than N at once, first come first served, a superseded waiter
leaves without a slot, each waiter knows its place — and a tab's stage that waits says so in
its status line.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Any

import pytest

from app.dashboard.compute.budget import SimulationBudget, default_slots, waiting_message
from app.dashboard.compute.pipeline import dashboard_scenario
from app.dashboard.spine.stages import StagedRecompute
from app.dashboard.state.owner import TabOwner
from app.dashboard.state.tab import SetInputs
from model.params import SuspensionParams
from model.scenario import Scenario
from tests.waiting import wait_until


def _wait(condition: Callable[[], object], what: str, timeout_s: float = 10.0) -> None:
    wait_until(condition, timeout_s, what, interval_s=0.002)


def _queue_behind(
    budget: SimulationBudget, n: int, got: list[int], hold_s: float = 0.0
) -> list[threading.Thread]:
    """``n`` threads queued one after the other (each starts once the one before waits); each
    holds its slot ``hold_s`` [s]."""
    threads: list[threading.Thread] = []
    start = budget.waiting
    for i in range(n):

        def take(i: int = i) -> None:
            assert budget.acquire()
            got.append(i)
            time.sleep(hold_s)
            budget.release()

        thread = threading.Thread(target=take)
        thread.start()
        _wait(lambda: budget.waiting == start + len(threads) + 1, f"waiter {i} queued")
        threads.append(thread)
    return threads


def test_default_slots_are_the_cores_of_this_process(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("EMD_LAB_SIMULATION_SLOTS", raising=False)
    assert default_slots() == len(__import__("os").sched_getaffinity(0))
    monkeypatch.setenv("EMD_LAB_SIMULATION_SLOTS", "3")
    assert default_slots() == 3
    with pytest.raises(ValueError):
        SimulationBudget(0)


def test_a_free_slot_is_taken_at_once_without_waiting() -> None:
    budget = SimulationBudget(2)
    told: list[int] = []
    assert budget.acquire(on_wait=told.append) and budget.acquire(on_wait=told.append)
    assert budget.running == 2 and told == []
    budget.release()
    budget.release()
    with pytest.raises(RuntimeError):
        budget.release()


def test_waiters_get_the_slot_in_their_order_of_arrival() -> None:
    budget = SimulationBudget(1)
    assert budget.acquire()
    got: list[int] = []
    threads = _queue_behind(budget, 6, got)
    budget.release()
    for t in threads:
        t.join(10)
    assert got == list(range(6))
    assert budget.running == 0 and budget.waiting == 0


def test_a_newcomer_does_not_overtake_the_queue() -> None:
    budget = SimulationBudget(1)
    assert budget.acquire()
    got: list[int] = []
    threads = _queue_behind(budget, 1, got)
    budget.release()  # the slot is free: the waiter, not a newcomer, takes it next
    assert budget.acquire()
    assert got == [0]
    budget.release()
    threads[0].join(10)


def test_never_more_than_n_at_once_under_threads() -> None:
    budget = SimulationBudget(2, poll_s=0.005)
    lock = threading.Lock()
    inside = [0]
    peak = [0]
    done = [0]

    def work() -> None:
        for _ in range(20):
            assert budget.acquire()
            with lock:
                inside[0] += 1
                peak[0] = max(peak[0], inside[0])
            time.sleep(0.001)
            with lock:
                inside[0] -= 1
            budget.release()
        with lock:
            done[0] += 1

    threads = [threading.Thread(target=work) for _ in range(12)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(60)
    assert done[0] == 12
    assert peak[0] == 2 and budget.peak_running == 2
    assert budget.running == 0 and budget.waiting == 0


def test_a_superseded_waiter_leaves_the_queue_without_a_slot() -> None:
    budget = SimulationBudget(1)
    assert budget.acquire()
    current = threading.Event()
    current.set()
    result: list[bool] = []
    waiter = threading.Thread(target=lambda: result.append(budget.acquire(current.is_set)))
    waiter.start()
    _wait(lambda: budget.waiting == 1, "the first waiter queued")
    got: list[int] = []
    behind = _queue_behind(budget, 1, got)  # second in line
    current.clear()  # a newer request of the first waiter's tab
    budget.wake()
    waiter.join(5)
    assert result == [False]
    assert budget.waiting == 1 and budget.running == 1  # it left; the other still waits
    budget.release()
    behind[0].join(5)
    assert got == [0] and budget.running == 0 and budget.waiting == 0


def test_each_waiter_is_told_its_place_as_it_moves_up() -> None:
    budget = SimulationBudget(1)
    assert budget.acquire()
    places: dict[int, list[int]] = {i: [] for i in range(3)}
    threads: list[threading.Thread] = []
    for i in range(3):

        def take(i: int = i) -> None:
            assert budget.acquire(on_wait=places[i].append)
            time.sleep(0.02)
            budget.release()

        threads.append(threading.Thread(target=take))
        threads[-1].start()
        _wait(lambda: places[len(threads) - 1], f"waiter {i} told")
    assert places == {0: [0], 1: [1], 2: [2]}
    budget.release()
    for t in threads:
        t.join(10)
    assert places == {0: [0], 1: [1, 0], 2: [2, 1, 0]}


def test_a_lease_takes_a_slot_on_first_need_only() -> None:
    budget = SimulationBudget(1)
    with budget.lease(lambda: True) as lease:
        assert budget.running == 0 and not lease.held  # nothing simulated yet: no slot
        assert lease() and lease() and budget.running == 1
    assert budget.running == 0
    stale = budget.lease(lambda: False)
    assert not stale() and budget.running == 0


def test_waiting_message() -> None:
    assert waiting_message(3) == "waiting for a simulation slot: 3 tabs ahead"
    assert waiting_message(1) == "waiting for a simulation slot: 1 tab ahead"
    assert waiting_message(0) == "waiting for a simulation slot: next in line"


class _Page:
    def refresh(self, cheap_only: bool = False) -> None:
        pass


class _Worker:
    def newer_arrives_within(self, gen: int, timeout_s: float) -> bool:
        return False


def test_a_tab_that_waits_for_a_slot_says_so_and_then_computes() -> None:
    """Two other tabs hold the only slot and wait for it: this tab's status says "2 tabs
    ahead", then "1 tab ahead", and "up to date" once it has simulated."""
    budget = SimulationBudget(1)
    owner = TabOwner()
    scenario = dashboard_scenario(SuspensionParams(R=7.3), "passive", "C", 11)
    owner.dispatch(SetInputs(scenario))
    stages = StagedRecompute(owner, _Page(), _Worker(), lambda: None, budget)  # type: ignore[arg-type]
    assert budget.acquire()
    got: list[int] = []
    others = _queue_behind(budget, 2, got, hold_s=0.3)
    seen: list[str] = []
    tab = threading.Thread(target=stages, args=(owner.state.gen, lambda: True))
    tab.start()
    _wait(lambda: owner.state.status.kind == "waiting", "the tab to wait")
    seen.append(owner.state.status.markdown())
    budget.release()
    _wait(lambda: "1 tab ahead" in owner.state.status.message, "the tab to move up")
    seen.append(owner.state.status.markdown())
    tab.join(60)
    for t in others:
        t.join(5)
    assert seen == [
        "⏳ *waiting for a simulation slot: 2 tabs ahead* (update 1)",
        "⏳ *waiting for a simulation slot: 1 tab ahead* (update 1)",
    ]
    assert owner.state.status.kind == "ok" and owner.state.stage >= 2
    assert budget.running == 0 and budget.waiting == 0


def test_a_superseded_request_leaves_the_queue_without_simulating(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    simulated: list[str] = []
    simulate = Scenario.simulate

    def counted(self: Scenario, *args: Any, **kwargs: Any) -> Any:
        simulated.append(self.controller)
        return simulate(self, *args, **kwargs)

    monkeypatch.setattr(Scenario, "simulate", counted)
    budget = SimulationBudget(1)
    owner = TabOwner()
    owner.dispatch(SetInputs(dashboard_scenario(SuspensionParams(R=7.7), "passive", "C", 12)))
    stages = StagedRecompute(owner, _Page(), _Worker(), lambda: None, budget)  # type: ignore[arg-type]
    assert budget.acquire()
    current = threading.Event()
    current.set()
    tab = threading.Thread(target=stages, args=(owner.state.gen, current.is_set))
    tab.start()
    _wait(lambda: owner.state.status.kind == "waiting", "the tab to wait")
    current.clear()
    tab.join(5)
    assert not tab.is_alive() and budget.waiting == 0
    assert owner.state.time is None and simulated == []
    budget.release()
