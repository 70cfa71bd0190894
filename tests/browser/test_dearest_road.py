"""Two browser tabs on the dearest road the controls allow leave the server alive and below
:data:`MAX_SERVER_RSS_GB`.

The dearest road: the finest sine the wavelength box allows (0.01 m) at the slider's top speed
(150 km/h) over as much of the page's 10 s run as the road's sample budget allows (its start
at the first 0.1 m that fits; 3.2·10⁶ road samples, 8.3·10⁵ steps per law), with the LQR
strategy (a fourth law); each tab then pins it and moves to another road, so the pinned design
is simulated again there.
"""

from __future__ import annotations

import time

import pytest

from app.dashboard.panels.specs import strategy_label
from tests.browser.harness import DashboardPage, ServerProcess
from tests.server_harness import PeakRss
from tests.test_dashboard_extremes import FINEST_M, TOP_SPEED_KMH, finest_sine_start_m

pytestmark = pytest.mark.browser

MAX_SERVER_RSS_GB = 3.0
"""Bound on the server's RSS with its children while two tabs ride the dearest road [GB]."""


def _fill(tab: DashboardPage, box: object, value: str) -> None:
    box.fill(value)  # type: ignore[attr-defined]
    box.press("Enter")  # type: ignore[attr-defined]


def _wait_readout(tab: DashboardPage, needle: str, timeout_s: float) -> str:
    """Wait until the status says "up to date" and the readout holds ``needle``; the page's
    HTML then (a request's status changes only once its results land, so the status alone
    does not tell a request still running from one that never came)."""
    deadline = time.monotonic() + timeout_s
    while True:
        html = str(tab.page.content())
        if needle in html and "up to date" in tab.status_text():
            return html
        assert time.monotonic() < deadline, f"no {needle!r} in the readout: {tab.status_text()!r}"
        time.sleep(0.5)


def _dearest_road(tab: DashboardPage, start_m: float) -> None:
    _fill(tab, tab.slider_box("speed [km/h]"), f"{TOP_SPEED_KMH:g}")
    tab.select("strategy", strategy_label("lqr"))
    tab.select("road", "sine wave")
    _fill(tab, tab.number_box("event start [m]"), f"{start_m:g}")
    _fill(tab, tab.number_box("sine wavelength [m]"), f"{FINEST_M:g}")


def test_two_tabs_on_the_dearest_road_leave_the_server_alive_and_below_3_gb(
    open_dashboard, dashboard_server: ServerProcess
) -> None:
    start_m = finest_sine_start_m(TOP_SPEED_KMH)
    with PeakRss(dashboard_server.pid) as rss:
        tabs = [open_dashboard(), open_dashboard()]
        for tab in tabs:
            _dearest_road(tab, start_m)
        for tab in tabs:
            html = _wait_readout(tab, f"wavelength {FINEST_M:g} m, start {start_m:g} m", 180)
            assert "10 s at 150 km/h" in html
            assert "Finer time step" in html  # the readout says why
        for tab in tabs:
            n = tab.update_number()
            tab.page.get_by_role("button", name="Pin as reference").click()
            tab.wait_up_to_date(after=n, timeout_s=120)
        for tab in tabs:  # the pinned design is simulated again on the new road
            tab.select("road", "bump (half-cosine)")
        for tab in tabs:
            _wait_readout(tab, "vs the pinned design", 180)
            _wait_readout(tab, "150 km/h on bump", 180)
    peak_gb = rss.peak_bytes / 1e9
    print(f"peak server RSS with two tabs on the dearest road: {peak_gb:.2f} GB")
    assert dashboard_server.proc.poll() is None, "the server died"
    assert 0 < peak_gb <= MAX_SERVER_RSS_GB, peak_gb
    assert "Traceback" not in dashboard_server.log_text()
