"""A whole tab's session in this process: a dashboard server (viser, no paper data) and a tab
that speaks viser's websocket protocol like a browser, without one.

What the session sends, stage by stage (``PageWriter.history``), what a programmatic change
does (nothing), how a burst of events coalesces, what moves while the animation plays, and
what a disconnect releases.
"""

from __future__ import annotations

import time
from collections.abc import Iterator

import pytest

from app.dashboard.panels.specs import set_value
from app.dashboard.spine.server import DashboardServer
from app.dashboard.spine.session import ClientSession
from app.dashboard.state.tab import TabState
from tests.server_harness import HeadlessTab, free_port
from tests.waiting import wait_until

pytestmark = pytest.mark.server


@pytest.fixture(scope="module")
def dashboard() -> Iterator[DashboardServer]:
    server = DashboardServer(port=free_port(), warm_up=False, paper=False)
    yield server
    server.stop()


@pytest.fixture
def tab(dashboard: DashboardServer) -> Iterator[tuple[HeadlessTab, ClientSession]]:
    before = set(dashboard.sessions)
    with HeadlessTab(f"http://127.0.0.1:{dashboard.port}") as headless:
        headless.wait_status("up to date", timeout_s=300)
        (client_id,) = set(dashboard.sessions) - before
        yield headless, dashboard.sessions[client_id]


def _sent(session: ClientSession, gen: int) -> list[tuple[int, tuple[str, ...]]]:
    return [(stage, elements) for g, stage, elements in session.page.history if g == gen]


def test_a_slider_change_goes_out_stage_by_stage(tab: tuple[HeadlessTab, ClientSession]) -> None:
    headless, session = tab
    n = headless.update_number()
    headless.set_value("k_a [kN/m]", 150.0)
    headless.wait_status("up to date", after=n)
    gen = session.state.gen
    wait_until(
        lambda: ("metrics",) in [e for s, e in _sent(session, gen) if s == 4], 60, "the checks"
    )
    sent = _sent(session, gen)
    stages = [stage for stage, _ in sent]
    assert stages == sorted(stages) and stages[0] == 1, sent
    first = {stage: elements for stage, elements in reversed(sent)}
    assert set(first[1]) == {"bode", "psd"}
    assert {"voltage", "metrics", "cars", "status"} <= set(first[2])
    assert {"bode", "psd", "energy"} == set(first[3]), "the run's spectra once E(t) is drawn"
    assert first[4] == ("metrics",)
    assert session.state.inputs is not None and session.state.inputs.params.ka == 150e3
    assert headless.figures["voltage"]["layout"]["meta"]["gen"] == gen


def test_a_programmatic_change_makes_no_request(tab: tuple[HeadlessTab, ClientSession]) -> None:
    _, session = tab
    gen = session.state.gen
    set_value(session.model.handles.sliders["R"], 9.0)  # fires on_update, event.client None
    set_value(session.animation.exaggeration, 12.0)
    time.sleep(0.5)
    assert session.state.gen == gen, "a programmatic change must not produce an intent"
    assert session.state.animation.exaggeration != 12.0


def test_a_burst_of_events_is_coalesced_and_ends_on_the_newest(
    tab: tuple[HeadlessTab, ClientSession],
) -> None:
    headless, session = tab
    n = session.state.gen
    values = [5.6 + 0.1 * k for k in range(20)]
    for value in values:
        headless.set_value("R [Ω]", round(value, 1))
    wait_until(
        lambda: session.state.gen == n + 20 and session.state.stage >= 3, 60, "the last request"
    )
    computed = {g for g, stage, _ in session.page.history if g > n and stage >= 2}
    assert len(computed) < 20, f"{len(computed)} simulations landed for 20 events"
    assert max(computed) == n + 20, "the newest request lands last"
    assert session.state.inputs is not None
    assert pytest.approx(values[-1]) == session.state.inputs.params.R


def test_playing_moves_the_cursor_and_never_resends_e_t(
    tab: tuple[HeadlessTab, ClientSession],
) -> None:
    _, session = tab
    wait_until(lambda: session.state.stage == 4 and session.state.animation.playing, 60, "playing")
    time.sleep(0.5)  # the checks' readout goes out; the hold after the result ends
    start = len(session.page.history)
    t0 = session.state.animation.time_s
    time.sleep(2.0)
    sent = list(session.page.history)[start:]
    elements = {e for _, _, elements in sent for e in elements}
    assert elements == {"cursor", "time slider"}, elements
    assert len(sent) >= 4, "the cursor follows a few times a second"
    assert session.state.animation.time_s != t0
    assert session.animator.frames_sent > 40


def test_a_pin_and_its_clearing_through_the_buttons(
    tab: tuple[HeadlessTab, ClientSession],
) -> None:
    headless, session = tab
    n = headless.update_number()
    headless.set_value("Pin as reference", True)
    headless.wait_status("up to date", after=n)
    gen = session.state.gen
    wait_until(lambda: any("energy" in e for _, e in _sent(session, gen)), 60, "the pinned spectra")
    assert session.state.pin is not None and session.state.pin.number == 1
    sent = {e for _, elements in _sent(session, gen) for e in elements}
    assert {"pinned car", "voltage", "energy", "pin info", "clear pin"} <= sent
    n = headless.update_number()
    headless.set_value("Clear pin", True)
    headless.wait_status("up to date", after=n)
    assert session.state.pin is None


def test_a_closed_tab_releases_its_threads(dashboard: DashboardServer) -> None:
    before = set(dashboard.sessions)
    with HeadlessTab(f"http://127.0.0.1:{dashboard.port}") as headless:
        headless.wait_status("up to date", timeout_s=300)
        (client_id,) = set(dashboard.sessions) - before
        session = dashboard.sessions[client_id]
        assert session.worker.alive and session.animator.alive
    wait_until(lambda: client_id not in dashboard.sessions, 60, "the disconnect")
    wait_until(
        lambda: not session.worker.alive and not session.animator.alive, 60, "the threads' end"
    )
    # close() drops the results right after both threads end: wait for it, not race it
    wait_until(
        lambda: session.state.time is None and session.state.freq is None, 60, "the results' drop"
    )
    assert session.state == TabState()
