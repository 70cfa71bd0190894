"""The coalescing recompute worker (no browser): newest request wins, a stale result never
lands."""

from __future__ import annotations

import threading
import time

from app.dashboard.spine.worker import RecomputeWorker
from tests.waiting import wait_until


def _wait_idle(worker: RecomputeWorker, timeout_s: float = 10.0) -> None:
    wait_until(worker.idle, timeout_s, "the worker to become idle", interval_s=0.005)


def test_bursts_are_coalesced_and_results_land_in_order() -> None:
    started: list[int] = []
    landed: list[int] = []

    def compute(gen: int, is_current) -> None:
        started.append(gen)
        time.sleep(0.01)  # "heavy" work
        if is_current():
            landed.append(gen)

    worker = RecomputeWorker(compute, name="test-worker")
    lock = threading.Lock()
    requests = [0]

    def submit() -> None:
        with lock:  # as the tab's owner does: count the request, hand its generation over
            requests[0] += 1
            worker.submit(requests[0])

    worker.start()
    threads = [threading.Thread(target=lambda: [submit() for _ in range(50)]) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    _wait_idle(worker)
    worker.stop()
    assert worker.newest == 200
    assert len(started) < 50, f"{len(started)} computations for 200 requests: not coalesced"
    assert started == sorted(started) and landed == sorted(landed)
    assert landed[-1] == 200, "the newest request must be the one that lands last"
    assert not worker.alive


def test_the_worker_counts_no_request_of_its_own() -> None:
    """The generations are the state's: an older one than the newest is not a new request."""
    computed: list[int] = []
    worker = RecomputeWorker(lambda gen, is_current: computed.append(gen), name="test-gen")
    worker.start()
    worker.submit(7)
    _wait_idle(worker)
    worker.submit(5)  # stale: the owner never does this, the worker ignores it
    worker.submit(7)
    assert worker.newest == 7 and worker.idle()
    worker.submit(9)
    _wait_idle(worker)
    worker.stop()
    assert computed == [7, 9]


def test_an_exception_does_not_kill_the_worker(caplog) -> None:
    calls: list[int] = []

    def compute(gen: int, is_current) -> None:
        calls.append(gen)
        if gen == 1:
            raise RuntimeError("boom")

    worker = RecomputeWorker(compute, name="test-worker")
    worker.start()
    worker.submit(1)
    _wait_idle(worker)
    worker.submit(2)
    _wait_idle(worker)
    worker.stop()
    assert calls == [1, 2]
    assert "recompute failed" in caplog.text


def test_stop_is_prompt_when_idle() -> None:
    worker = RecomputeWorker(lambda gen, is_current: None, name="test-worker")
    worker.start()
    t0 = time.monotonic()
    worker.stop()
    assert time.monotonic() - t0 < 1.0
    assert not worker.alive


def test_newer_arrives_within_says_whether_a_newer_request_came() -> None:
    worker = RecomputeWorker(lambda gen, is_current: None, name="test-wait")
    gen = 1
    worker.submit(gen)
    t0 = time.monotonic()
    assert worker.newer_arrives_within(gen, 0.05) is False  # nothing newer: waits it out
    assert time.monotonic() - t0 >= 0.045
    threading.Timer(0.02, worker.submit, args=(gen + 1,)).start()
    t0 = time.monotonic()
    assert worker.newer_arrives_within(gen, 5.0) is True
    assert time.monotonic() - t0 < 1.0, "a newer request must end the wait at once"
    assert worker.newer_arrives_within(gen, 0.0) is True  # already stale: no wait at all
    newest = worker.newest
    worker.stop()
    t0 = time.monotonic()
    assert worker.newer_arrives_within(newest, 5.0) is True, "a stopped worker's work is stale"
    assert time.monotonic() - t0 < 0.1
