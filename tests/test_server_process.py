"""The dashboard server as a process: start-up, taken port, releasing tabs (no browser needed)."""

from __future__ import annotations

import contextlib
import gc
import re
import socket
import subprocess
import sys
import time

import psutil
import pytest

from app.cli.main import build_parser
from app.dashboard.spine.server import PortInUseError, check_port_free
from tests.server_harness import REPO, HeadlessTab, ServerProcess, free_port, headless_tab
from tests.waiting import wait_until


def test_serve_defaults_to_localhost_8080() -> None:
    args = build_parser().parse_args(["serve"])
    assert (args.host, args.port) == ("127.0.0.1", 8080)


@pytest.mark.server  # starts `emd-lab serve` in a subprocess (it exits at the port check)
def test_taken_port_is_a_clear_error_not_a_silent_move() -> None:
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        with pytest.raises(PortInUseError, match=f"port {port} .* already in use"):
            check_port_free("127.0.0.1", port)
        proc = subprocess.run(
            [sys.executable, "-m", "app.cli", "serve", "--port", str(port)],
            cwd=REPO,
            capture_output=True,
            text=True,
            timeout=60,
        )
    assert proc.returncode == 2
    assert f"port {port} on 127.0.0.1 is already in use" in proc.stderr
    assert "--port" in proc.stderr
    assert "Traceback" not in proc.stderr


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory):
    srv = ServerProcess(tmp_path_factory.mktemp("leak") / "server.log", wait_paper=True)
    yield srv
    srv.stop()


def test_prints_url(server: ServerProcess) -> None:
    assert f"EMD Suspension Lab dashboard: http://127.0.0.1:{server.port}" in server.log_text()


@pytest.mark.slow
def test_connect_disconnect_cycles_release_threads_and_memory(server: ServerProcess) -> None:
    """100 tabs opened and closed: no thread growth, < 50 MB memory growth (issue 4 §6)."""
    proc = psutil.Process(server.pid)
    # Warm-up: imports, caches, first allocations, and viser's callback thread pool (it grows
    # on demand up to 32 threads and keeps them) reaching its working size.
    for _ in range(10):
        headless_tab(server.url)
    time.sleep(1.0)
    threads0, rss0 = proc.num_threads(), proc.memory_info().rss
    for _ in range(100):
        headless_tab(server.url)
    # Up to 10 s for the tabs' threads to end; a timeout is no failure here: viser's pool may
    # keep a thread or two, which the assertion below allows.
    with contextlib.suppress(AssertionError):
        wait_until(
            lambda: proc.num_threads() <= threads0, 10, "the tabs' threads' end", interval_s=0.2
        )
    gc.collect()
    threads1, rss1 = proc.num_threads(), proc.memory_info().rss
    growth_mb = (rss1 - rss0) / 2**20
    print(f"threads {threads0} -> {threads1}, RSS {rss0 / 2**20:.0f} -> {rss1 / 2**20:.0f} MB")
    # Each tab owns two threads (recompute, animation): a leak would add 200. viser's callback
    # pool may still add a thread or two (it grows on demand up to 32 and keeps them).
    assert threads1 <= threads0 + 2, f"threads grew from {threads0} to {threads1}"
    last_close = re.findall(
        r"tab \d+ closed \((\d+) open, (\d+) tab threads alive\)", server.log_text()
    )
    assert last_close and last_close[-1] == ("0", "0"), last_close[-3:]
    assert growth_mb < 50, f"memory grew by {growth_mb:.1f} MB over 100 cycles"
    log = server.log_text()
    assert "Traceback" not in log, log


def test_free_port_helper() -> None:
    port = free_port()
    check_port_free("127.0.0.1", port)


def _bode_magnitudes(tab: HeadlessTab) -> list[str]:
    """The encoded magnitude data of the Bode plot's traces, as the server sent them."""
    return [str(t["y"]) for t in tab.figures["bode"]["data"] if t.get("yaxis") == "y"]


def test_headless_smoke_a_slider_change_flows_to_the_plots(server: ServerProcess) -> None:
    """No Chromium: a tab over viser's websocket gets the dashboard, its first result, and a
    new result (status and Bode plot) after it moves a slider, as the page would."""
    with HeadlessTab(server.url) as tab:
        tab.wait_status("up to date")
        first = tab.update_number()
        assert {"bode", "psd", "voltage"} <= set(tab.figures)
        assert tab.figures["bode"]["layout"]["meta"]["gen"] == first
        before = _bode_magnitudes(tab)
        tab.set_value("R [Ω]", 8.0)
        tab.wait_status("up to date", after=first)
        assert tab.figures["bode"]["layout"]["meta"]["gen"] == tab.update_number()
        assert _bode_magnitudes(tab) != before, "R moves the Bode plot"
        tab.set_value("R [Ω]", 100.0)  # outside the slider's 0.5 … 30 Ω
        text = tab.wait_status(r"R \[Ω\] = 100 is out of range", after=tab.update_number())
        assert "last valid state" in text
