"""The dashboard server's warm-up (app/dashboard/spine/server.py, no server started): the
loops of the laws every page simulates come first and set ``warm``; the model's facts follow;
then every other law's loop, whose failure is logged without undoing what is ready."""

from __future__ import annotations

import threading
from types import SimpleNamespace
from typing import Any

import pytest

from app.dashboard.compute.laws import time_laws
from app.dashboard.spine import server as server_module
from app.dashboard.spine.server import DashboardServer
from model.timedomain.laws.registry import CONTROLLER_NAMES


def _record(monkeypatch: pytest.MonkeyPatch, fail_second: bool = False) -> tuple[Any, list]:
    fake = SimpleNamespace(warm=threading.Event(), facts_ready=threading.Event())
    calls: list[tuple[Any, ...]] = []

    def warm_up(names: tuple[str, ...]) -> None:
        calls.append((tuple(names), fake.warm.is_set(), fake.facts_ready.is_set()))
        if fail_second and len(calls) == 3:
            raise RuntimeError("no loop")

    monkeypatch.setattr(server_module, "warm_up", warm_up)
    monkeypatch.setattr(server_module, "model_facts", lambda: calls.append(("facts",)))
    return fake, calls


def test_the_pages_laws_first_then_the_facts_then_every_other_law(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    fake, calls = _record(monkeypatch)
    DashboardServer._warm_up(fake)  # type: ignore[arg-type]
    (first, warm0, _), facts, (rest, warm1, facts1) = calls
    assert facts == ("facts",) and not warm0 and warm1 and facts1
    assert first == time_laws("hybrid") == ("passive", "hybrid", "skyhook")  # the page's start
    assert set(first).isdisjoint(rest) and sorted(first + rest) == sorted(CONTROLLER_NAMES)


def test_a_failure_of_the_other_laws_is_logged_and_what_is_ready_stays(
    monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    fake, calls = _record(monkeypatch, fail_second=True)
    DashboardServer._warm_up(fake)  # type: ignore[arg-type]
    assert len(calls) == 3 and fake.warm.is_set() and fake.facts_ready.is_set()
    assert "loading the other laws' simulation loops failed" in caplog.text
