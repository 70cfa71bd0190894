"""Stopping ``emd-lab serve`` (SIGTERM as ``docker stop`` sends it, SIGINT as Ctrl-C): the
server exits within 10 s, prints no traceback and leaves no child process behind — idle,
while an Explore-tab study runs on its embedded cluster, and while that cluster is closing
(the study done and its tab just closed). The tab is a headless one (tests/server_harness.py)
that clicks the Explore tab's buttons as the page would."""

from __future__ import annotations

import contextlib
import signal
import time
from pathlib import Path
from typing import Any

import psutil
import pytest

from tests.server_harness import HeadlessTab, ServerProcess
from tests.waiting import wait_until

pytestmark = [pytest.mark.server, pytest.mark.slow]

EXIT_WITHIN_S = 10.0
SIGNALS = {"SIGTERM": signal.SIGTERM, "SIGINT": signal.SIGINT}


def _explore_meta(tab: HeadlessTab) -> dict[str, Any]:
    figure = tab.figures.get("explore")
    return dict(figure["layout"]["meta"]) if figure else {}


def _start_study(server: ServerProcess, tab: HeadlessTab, samples: int, duration_s: float) -> None:
    try:
        tab.wait_status("up to date", timeout_s=60)
    except TimeoutError as exc:
        raise AssertionError(f"{exc}\n{server.log_text()}") from None
    tab.set_value("designs [–]", samples)
    tab.set_value("road seeds per design [–]", 1)
    tab.set_value("duration per run [s]", duration_s)
    time.sleep(0.3)  # the values land before the click (callbacks run in a thread pool)
    tab.click("Run study")


def _tree(pid: int) -> list[psutil.Process]:
    return psutil.Process(pid).children(recursive=True)


def _alive(procs: list[psutil.Process]) -> list[str]:
    left = []
    for p in procs:
        try:
            if p.is_running() and p.status() != psutil.STATUS_ZOMBIE:
                left.append(f"{p.pid} {' '.join(p.cmdline())[:120]}")
        except psutil.NoSuchProcess:
            pass
    return left


def _stop_and_check(server: ServerProcess, signum: int, children: list[psutil.Process]) -> float:
    """Send ``signum``; check the exit time, the log and the children; return the exit time."""
    t0 = time.monotonic()
    server.proc.send_signal(signum)
    try:
        code = server.proc.wait(EXIT_WITHIN_S + 20)
    except Exception:
        server.proc.kill()
        raise
    elapsed = time.monotonic() - t0
    log = server.log_text()
    print(f"{signal.Signals(signum).name}: exit {code} after {elapsed:.2f} s, "
          f"{len(children)} children")  # fmt: skip
    # Up to 5 s for the children to go (reaped by init, or the last one finishing its exit); a
    # timeout is reported by the assertions below, after the ones on the exit and the log.
    with contextlib.suppress(AssertionError):
        wait_until(lambda: not _alive(children), 5, "the children's exit", interval_s=0.1)
    left = _alive(children)
    for p in children:  # never leave them to the next test (psutil checks the pid's identity)
        with contextlib.suppress(psutil.NoSuchProcess):
            p.kill()
    assert elapsed < EXIT_WITHIN_S, f"exited after {elapsed:.1f} s:\n{log}"
    assert code == 0, log
    assert "Traceback" not in log, log
    assert not left, f"left behind: {left}\n{log}"
    return elapsed


@pytest.fixture
def server(tmp_path: Path):
    srv = ServerProcess(tmp_path / "server.log")
    yield srv
    srv.stop()


@pytest.mark.parametrize("name", SIGNALS)
def test_idle_server_stops(server: ServerProcess, name: str) -> None:
    _stop_and_check(server, SIGNALS[name], _tree(server.pid))


@pytest.mark.parametrize("name", SIGNALS)
def test_server_stops_while_an_explore_study_runs(server: ServerProcess, name: str) -> None:
    tab = HeadlessTab(server.url)
    try:
        _start_study(server, tab, samples=2000, duration_s=10.0)
        tab.wait_until(lambda t: _explore_meta(t).get("done", 0) > 0, timeout_s=90)
        meta = _explore_meta(tab)
        assert meta["done"] < meta["total"], meta  # still running
        children = _tree(server.pid)
        assert len(children) >= 2, children  # the cluster's nanny and worker at least
        tab.keep_reading()
        _stop_and_check(server, SIGNALS[name], children)
    finally:
        tab.close()


@pytest.mark.parametrize("name", SIGNALS)
def test_server_stops_while_the_explore_cluster_closes(server: ServerProcess, name: str) -> None:
    tab = HeadlessTab(server.url)
    try:
        _start_study(server, tab, samples=4, duration_s=2.0)
        tab.wait_until(
            lambda t: (m := _explore_meta(t)).get("total", 0) > 0 and m["done"] == m["total"],
            timeout_s=90,
        )
        children = _tree(server.pid)
        assert len(children) >= 2, children
    finally:
        tab.close()  # the session closes: the tab's cluster starts closing
    time.sleep(0.2)
    print(f"{len(_alive(children))} of {len(children)} children alive at the signal")
    _stop_and_check(server, SIGNALS[name], children)


@pytest.mark.parametrize("name", SIGNALS)
def test_server_stops_while_the_explore_cluster_starts(server: ServerProcess, name: str) -> None:
    """The signal a moment after "Run study": the cluster is being started (~1–2 s) by the
    study's thread; the server waits for it, closes it and exits."""
    tab = HeadlessTab(server.url)
    try:
        _start_study(server, tab, samples=2000, duration_s=10.0)
        wait_until(lambda: _tree(server.pid), 30, "a cluster process to start")
        time.sleep(0.3)  # a moment into the cluster's start
        children = _tree(server.pid)
        assert children, "no cluster process started"
        print(f"{len(children)} children at the signal")
        tab.keep_reading()
        _stop_and_check(server, SIGNALS[name], children)
    finally:
        tab.close()
