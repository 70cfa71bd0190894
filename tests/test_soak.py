"""Soak: one ``emd-lab serve`` process, :data:`TABS` headless tabs for :data:`SOAK_S` seconds.

Each tab (viser's websocket protocol, no browser: :class:`tests.server_harness.HeadlessTab`)
moves sliders, switches roads — among them the dearest road the controls allow, the finest
sine (0.01 m) at the top speed (150 km/h) over the most road samples, 10 s (the page's
duration; every tab starts there, all at once, and pins it) — pins and clears the pin, a
change every :data:`PAUSE_S` seconds. Then every tab
makes one last change (the paper's road at a speed of its own) and waits for it.

Asserted: the server's RSS (with its children, sampled every :data:`SAMPLE_S` s) stays below
:data:`MAX_SERVER_RSS_MB`; every tab shows "up to date" for its last change within
:data:`MAX_UP_TO_DATE_S` of sending it; the server is alive and printed no traceback; and the
tabs waited for a simulation slot at times (the server's budget: one simulation per core).
"""

from __future__ import annotations

import contextlib
import random
import threading
import time
from pathlib import Path
from typing import Any

import pytest

from app.dashboard.panels.specs import EVENT_BOXES, ROAD_OPTIONS, SLIDERS
from tests.server_harness import HeadlessTab, PeakRss, ServerProcess
from tests.test_dashboard_extremes import FINEST_M, TOP_SPEED_KMH, finest_sine_start_m

pytestmark = pytest.mark.slow

TABS = 12
SOAK_S = 120.0
"""How long the tabs move the controls [s]."""
PAUSE_S = (0.4, 2.5)
"""Range of the pause between two changes of a tab [s]."""
MAX_SERVER_RSS_MB = 2000.0
"""Bound on the server's RSS with its children during the soak [MB, 10⁶ B]."""
MAX_UP_TO_DATE_S = 10.0
"""Bound on the time from a tab's last change to its "up to date" [s]."""
SAMPLE_S = 0.25
"""Sampling period of the server's RSS [s]."""
DEAREST_SHARE = 0.15
"""Share of a tab's changes that put it on the dearest road."""

_SLIDERS = {s.name: s for s in SLIDERS}
_MOVED = ("R", "Li", "ka", "alpha", "speed")
_ROADS = [label for label in ROAD_OPTIONS if ROAD_OPTIONS[label] != "profile"]
_BOXES = {b.key: b for b in EVENT_BOXES}
_FINAL_SPEEDS = range(11, 11 + TABS)  # km/h: never used before the last change


class SoakTab(HeadlessTab):
    """A headless tab that keeps the readout's text and skips decoding the plots."""

    def __init__(self, url: str) -> None:
        super().__init__(url)
        self.readout = ""
        self.statuses: set[str] = set()

    def _props(self, uuid: str, props: dict[str, Any]) -> None:
        content = props.get("_markdown")
        if isinstance(content, str):
            if "**Time domain, simulated**" in content:
                self.readout = content
            elif "(update " in content:
                self.status = content
                self.statuses.add(content.split("(update ")[0])

    def pump(self, seconds: float) -> None:
        """Receive for ``seconds``."""
        deadline = time.monotonic() + seconds
        while (left := deadline - time.monotonic()) > 0:
            try:
                self._receive(left)
            except TimeoutError:
                return

    def wait_for(self, speed_kmh: int, timeout_s: float) -> float:
        """Receive until the status says "up to date" with the readout at ``speed_kmh``;
        the seconds it took."""
        t0 = time.monotonic()
        needle = f" s at {speed_kmh} km/h on "
        while not ("up to date" in self.status and needle in self.readout):
            left = t0 + timeout_s - time.monotonic()
            if left <= 0:
                raise TimeoutError(f"tab never up to date at {speed_kmh} km/h: {self.status!r}")
            with contextlib.suppress(TimeoutError):
                self._receive(left)
        return time.monotonic() - t0


def _dearest(tab: SoakTab, start_m: float) -> None:
    tab.set_value("speed [km/h]", TOP_SPEED_KMH)
    tab.set_value("road", "sine wave")
    tab.set_value(_BOXES["start"].label, start_m)  # before the wavelength: fewer samples first
    tab.set_value(_BOXES["wavelength"].label, FINEST_M)


def _change(tab: SoakTab, rng: random.Random, start_m: float) -> str:
    """One random change, as a user would make it; what it was."""
    roll = rng.random()
    if roll < DEAREST_SHARE:
        _dearest(tab, start_m)
        return "dearest"
    if roll < 0.3:
        tab.set_value("road", rng.choice(_ROADS))
        return "road"
    if roll < 0.4:
        tab.set_value(rng.choice(("Pin as reference", "Pin as reference", "Clear pin")), True)
        return "pin"
    if roll < 0.48:
        box = _BOXES[rng.choice(("length", "height", "wavelength"))]
        value = round(rng.uniform(max(box.lo, 0.05), min(box.hi, 20.0)), 2)
        tab.set_value(box.label, value)
        return "event box"
    spec = _SLIDERS[rng.choice(_MOVED)]
    lo = 30.0 if spec.name == "speed" else spec.lo  # the final speeds stay unused
    value = round(round(rng.uniform(lo, spec.hi) / spec.step) * spec.step, 6)
    tab.set_value(spec.label, value)
    return "slider"


def test_twelve_tabs_for_two_minutes(tmp_path: Path) -> None:
    server = ServerProcess(tmp_path / "server.log", wait_paper=True)
    try:
        _soak(server)
    finally:
        server.stop()


def _soak(server: ServerProcess) -> None:
    start_m = finest_sine_start_m(TOP_SPEED_KMH)
    results: dict[int, dict[str, Any]] = {}
    errors: list[BaseException] = []
    t_end = time.monotonic() + SOAK_S

    def run_tab(i: int) -> None:
        rng = random.Random(1000 + i)
        try:
            tab = SoakTab(server.url)
            try:
                tab.wait_status("up to date", timeout_s=120)
                changes: dict[str, int] = {"dearest": 1, "pin": 1}
                _dearest(tab, start_m)  # every tab at once: the burst queues
                tab.pump(rng.uniform(*PAUSE_S))
                tab.set_value("Pin as reference", True)  # the pin then rides every road
                while time.monotonic() < t_end:
                    kind = _change(tab, rng, start_m)
                    changes[kind] = changes.get(kind, 0) + 1
                    tab.pump(min(rng.uniform(*PAUSE_S), max(t_end - time.monotonic(), 0)))
                final = _FINAL_SPEEDS[i]
                tab.set_value("road", "smooth highway (paper)")
                tab.set_value("speed [km/h]", float(final))
                seconds = tab.wait_for(final, MAX_UP_TO_DATE_S * 3)
                results[i] = {"changes": changes, "up_to_date_s": seconds,
                              "statuses": tab.statuses}  # fmt: skip
            finally:
                tab.close()
        except BaseException as exc:  # reported by the test
            errors.append(exc)

    threads = [threading.Thread(target=run_tab, args=(i,)) for i in range(TABS)]
    t0 = time.monotonic()
    with PeakRss(server.pid, SAMPLE_S) as rss:
        for t in threads:
            t.start()
        for t in threads:
            t.join(SOAK_S + 600)
    peak_mb = rss.peak_bytes / 1e6
    wall = time.monotonic() - t0
    worst = max((r["up_to_date_s"] for r in results.values()), default=float("nan"))
    waited = sum(any("waiting for a simulation slot" in s for s in r["statuses"])
                 for r in results.values())  # fmt: skip
    total: dict[str, int] = {}
    for r in results.values():
        for kind, n in r["changes"].items():
            total[kind] = total.get(kind, 0) + n
    print(f"soak: {TABS} tabs, {wall:.0f} s, changes {total}; peak server RSS {peak_mb:.0f} MB "
          f"(bound {MAX_SERVER_RSS_MB:g}); worst time to up to date {worst:.2f} s "
          f"(bound {MAX_UP_TO_DATE_S:g}); {waited} tabs waited for a slot")  # fmt: skip
    assert not errors, errors
    assert len(results) == TABS
    assert server.proc.poll() is None, "the server died"
    log = server.log_text()
    assert "Traceback" not in log, log[-5000:]
    assert peak_mb < MAX_SERVER_RSS_MB, peak_mb
    assert worst < MAX_UP_TO_DATE_S, {i: r["up_to_date_s"] for i, r in results.items()}
    assert total.get("dearest", 0) >= TABS, total
    assert waited >= 1, "no tab ever waited for a simulation slot"
