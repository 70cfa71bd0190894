"""The Dask engine of studies (app/explore/engine.py): progress, cancel, task size, the
workers' numba cache, and a study and a strategy table that lose a worker mid-way."""

from __future__ import annotations

import os
import signal
import threading
import time
import weakref
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import pytest
from distributed import LocalCluster

from app.explore import engine as engine_module
from app.explore import workers as workers_module
from app.explore.engine import (
    RUN_COST_S_PER_SIMULATED_S,
    Engine,
    EngineError,
    StudyCancelledError,
    close_all_engines,
    run_study,
    runs_per_task,
    study_setup,
    worker_environment,
)
from model.studies.definition import Study
from model.studies.inputs import parse_range
from model.studies.results import DesignSet, design_table, run_table, summarise
from model.studies.runs import RunSpec, plan_runs, run_batch
from model.studies.strategy_table import (
    StrategyTable,
    entries_table,
    table_runs,
)
from tests.waiting import wait_until

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def engine() -> Iterator[Engine]:
    with Engine(workers=1) as e:
        yield e


def _scheduler_tasks(engine: Engine) -> int:
    return int(engine.client.run_on_scheduler(lambda dask_scheduler: len(dask_scheduler.tasks)))


def test_progress_counts_every_run_and_snapshots_fill_in(engine: Engine) -> None:
    study = Study((parse_range("alpha=0:1"),), duration_s=2.0, n_seeds=2, samples=300)
    seen: list[tuple[int, int, int]] = []

    def progress(done: int, total: int, snapshot) -> None:
        seen.append((done, total, int(snapshot().has_result.sum())))

    result = run_study(engine, study, progress)
    assert result.complete and len(result.runs) == 600
    per_seed = -(-300 // runs_per_task(2.0))  # batches of one road each
    assert len(seen) == 2 * per_seed > 1  # one call per batch
    assert [t for _, t, _ in seen] == [600] * len(seen)
    done = [d for d, _, _ in seen]
    assert done == sorted(done) and done[-1] == 600
    assert seen[-1][2] == 300 and seen[0][2] < 300  # designs appear as their runs finish


def test_cancel_stops_the_outstanding_tasks(engine: Engine) -> None:
    study = Study((parse_range("alpha=0:1"),), duration_s=10.0, n_seeds=1, samples=600)
    started = threading.Event()
    errors: list[BaseException] = []

    def progress(done: int, total: int, snapshot) -> None:
        started.set()

    def work() -> None:
        try:
            run_study(engine, study, progress)
        except BaseException as exc:
            errors.append(exc)

    thread = threading.Thread(target=work)
    thread.start()
    assert started.wait(60)
    t0 = time.monotonic()
    engine.cancel()
    thread.join(30)
    assert not thread.is_alive() and time.monotonic() - t0 < 5
    assert len(errors) == 1 and isinstance(errors[0], StudyCancelledError)
    wait_until(  # nothing outstanding on the cluster
        lambda: _scheduler_tasks(engine) == 0, 10, "the scheduler's tasks to go", interval_s=0.1
    )
    with pytest.raises(StudyCancelledError):  # the engine stays cancelled …
        run_study(engine, Study((parse_range("alpha=0:1"),), duration_s=2.0, samples=2))
    engine.reset_cancel()  # … until reset
    assert run_study(engine, Study((parse_range("alpha=0:1"),), duration_s=2.0, samples=2)).complete


def test_the_cluster_has_one_single_threaded_worker_per_requested_process(engine: Engine) -> None:
    assert engine.n_workers == 1
    info = engine.client.scheduler_info()["workers"]
    assert [w["nthreads"] for w in info.values()] == [1]


def _worker_logs(messages: list[str]) -> list[str]:
    """On the worker: log ``messages`` to distributed.worker and return those that pass."""
    import logging

    logger = logging.getLogger("distributed.worker")
    kept: list[str] = []

    class Keep(logging.Handler):
        def emit(self, record: logging.LogRecord) -> None:
            kept.append(record.getMessage())

    handler = Keep()
    logger.addHandler(handler)
    try:
        for message in messages:
            logger.error(message)
    finally:
        logger.removeHandler(handler)
    return kept


def test_embedded_workers_drop_only_the_heartbeat_record_of_a_closing_cluster(
    engine: Engine,
) -> None:
    messages = [
        "Failed to communicate with scheduler during heartbeat.",
        "Unexpected exception during heartbeat. Closing worker.",
        "Compute Failed",
    ]
    (kept,) = engine.client.run(_worker_logs, messages).values()
    assert kept == messages[1:]


@pytest.mark.parametrize("duration", [1.5, 2.0, 10.0, 60.0, 600.0])
def test_a_task_holds_at_least_100_ms_of_runs(duration: float) -> None:
    n = runs_per_task(duration)
    assert n * RUN_COST_S_PER_SIMULATED_S * duration >= 0.2  # the estimate: ≥ 140 ms measured
    assert n == 1 or (n - 1) * RUN_COST_S_PER_SIMULATED_S * duration < 0.2


def test_workers_get_a_writable_numba_cache(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    assert worker_environment() == {"NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    monkeypatch.setenv("NUMBA_CACHE_DIR", "/proc/not-writable")
    monkeypatch.setattr(workers_module, "_writable", lambda path: path.startswith(str(tmp_path)))
    monkeypatch.setattr(workers_module.tempfile, "gettempdir", lambda: str(tmp_path))
    env = worker_environment()
    assert env == {"NUMBA_CACHE_DIR": os.path.join(str(tmp_path), f"emd-lab-numba-{os.getuid()}")}


# ----------------------------------------------------------------------------- a killed worker
def _killer(engine: Engine) -> tuple[Callable[..., None], list[int]]:
    """A progress callback that kills one worker process (SIGKILL) when the first batch is in."""
    pids = sorted(engine.client.run(os.getpid).values())
    killed: list[int] = []

    def progress(done: int, total: int, snapshot: object) -> None:
        if not killed and done < total:
            os.kill(pids[0], signal.SIGKILL)
            killed.append(pids[0])

    return progress, killed


def _same_after_a_killed_worker(
    study: DesignSet, runs: Sequence[RunSpec], tables: Sequence[Callable[[Any], Any]]
) -> None:
    """``run_study`` on two workers, one killed mid-way, gives every one of ``tables`` as
    ``runs`` computed in this process do."""
    outcomes = {o.run: o for o in run_batch(study_setup(study), runs)}
    reference = summarise(study, study.designs(), runs, outcomes)
    with Engine(workers=2) as two:
        progress, killed = _killer(two)
        result = run_study(two, study, progress)
    assert killed and result.complete
    assert result.runs == tuple(runs)
    for table in tables:
        assert table(result) == table(reference)


def test_a_study_survives_a_killed_worker_with_the_same_results() -> None:
    study = Study(
        (parse_range("alpha=0:1"), parse_range("ka=5e4:2e6:log")),
        strategies=("hybrid", "add"),
        duration_s=2.0,
        n_seeds=2,
        samples=200,
    )
    runs = plan_runs(study.designs(), study.road_seeds())
    _same_after_a_killed_worker(study, runs, (design_table, run_table))


def test_a_strategy_table_survives_a_killed_worker_with_the_same_results() -> None:
    table = StrategyTable(duration_s=10.0, n_seeds=3)
    runs = table.runs()
    assert runs_per_task(10.0) < len(runs) / 2  # several batches: one is still out at the kill
    _same_after_a_killed_worker(table, runs, (entries_table, table_runs))


# ----------------------------------------------------------------------------- external scheduler
def test_a_cancelled_study_leaves_no_task_on_an_external_scheduler() -> None:
    """A study on an existing scheduler (the address ``emd-lab explore --scheduler`` and
    ``DASK_SCHEDULER_ADDRESS`` give): cancelled mid-way, it leaves no task on that scheduler,
    neither while the engine stays connected nor after it closes; the cluster is not closed."""
    with LocalCluster(
        n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None,
        env=worker_environment(),
    ) as cluster:  # fmt: skip
        scheduler = cluster.scheduler
        assert scheduler is not None

        def tasks() -> int:
            return len(scheduler.tasks)

        study = Study((parse_range("alpha=0:1"),), duration_s=10.0, n_seeds=4, samples=600)
        with Engine(scheduler=cluster.scheduler_address) as external:
            assert external._cluster is None  # nothing embedded: the given scheduler
            started = threading.Event()
            errors: list[BaseException] = []

            def work() -> None:
                try:
                    run_study(external, study, lambda done, total, snapshot: started.set())
                except BaseException as exc:
                    errors.append(exc)

            thread = threading.Thread(target=work)
            thread.start()
            assert started.wait(60)
            before = tasks()
            assert before > 0  # the rest of the study is on the scheduler
            t0 = time.monotonic()
            external.cancel()
            thread.join(30)
            assert len(errors) == 1 and isinstance(errors[0], StudyCancelledError)
            wait_until(  # within 5 s of the cancel
                lambda: tasks() == 0,
                max(0.0, t0 + 5 - time.monotonic()),
                f"the scheduler to drop the cancelled study's {before} tasks",
                interval_s=0.05,
            )
            print(f"{before} tasks, 0 left {time.monotonic() - t0:.2f} s after the cancel")
        assert tasks() == 0
        assert cluster.status.name == "running" and len(scheduler.workers) == 1


# ----------------------------------------------------------------------------- shutdown
def test_close_all_engines_waits_for_a_close_in_progress_and_can_refuse_new_ones(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """What ``emd-lab serve`` calls on SIGTERM/SIGINT (tests/test_server_shutdown.py runs it)."""
    monkeypatch.setattr(engine_module, "_ENGINES", weakref.WeakSet())  # not the other tests'
    engine = Engine(workers=1).start()
    cluster = engine._cluster
    assert cluster is not None
    closing = threading.Thread(target=engine.close)  # as a closed Explore tab does
    closing.start()
    assert close_all_engines(timeout_s=30, refuse_new=False) == []
    assert cluster.status.name == "closed" and engine._client is None  # waited for it
    closing.join(10)
    assert not closing.is_alive()
    monkeypatch.setattr(engine_module, "_SHUTDOWN", threading.Event())
    assert close_all_engines(timeout_s=1) == []
    with pytest.raises(EngineError, match="shutting down"):
        Engine(workers=1).start()


def test_a_close_during_the_start_stops_it_once_its_cluster_is_up(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A tab closed (or the server stopped) while its first study starts the cluster: the start
    ends with its cluster, before the workers load the simulation, instead of running on."""
    monkeypatch.setattr(engine_module, "_ENGINES", weakref.WeakSet())
    loaded: list[bool] = []
    monkeypatch.setattr(engine_module, "prepare_worker", lambda *a: loaded.append(True))
    engine = Engine(workers=1)
    started = threading.Event()
    errors: list[BaseException] = []
    real_cluster = engine_module.LocalCluster

    def slow_cluster(*args: Any, **kwargs: Any) -> LocalCluster:
        started.set()
        cluster = real_cluster(*args, **kwargs)
        closer.join(5)  # the close() has been called (and waits for the start) by now
        return cluster

    closer = threading.Thread(target=lambda: (started.wait(30), engine.close()))
    monkeypatch.setattr(engine_module, "LocalCluster", slow_cluster)

    def start() -> None:
        try:
            engine.start()
        except EngineError as exc:
            errors.append(exc)

    closer.start()
    starter = threading.Thread(target=start)
    starter.start()
    starter.join(60)
    closer.join(30)
    assert not starter.is_alive() and not closer.is_alive()
    assert len(errors) == 1 and "closed while its cluster started" in str(errors[0]), errors
    assert engine._cluster is None and engine._client is None and not loaded


def test_clusters_not_closed_in_time_are_kept_from_distributeds_exit_hook(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """distributed's atexit hook closes what is left on a stopping loop (a traceback): those
    close_all_engines could not close in time are taken off it; the others keep it."""
    monkeypatch.setattr(engine_module, "_ENGINES", weakref.WeakSet())
    engine = Engine(workers=1).start()
    cluster = engine._cluster
    assert cluster is not None and cluster.shutdown_on_close
    release = threading.Event()
    real_close = engine.close
    monkeypatch.setattr(engine, "close", lambda: (release.wait(30), real_close()))
    try:
        left = close_all_engines(timeout_s=0.2, refuse_new=False)
        assert left == [engine] and not cluster.shutdown_on_close
    finally:
        release.set()
        real_close()
    assert close_all_engines(timeout_s=5, refuse_new=False) == []
