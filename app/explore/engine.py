"""The Dask engine of design studies: a cluster, batches of runs as tasks, progress, cancel.

By default :class:`Engine` starts an embedded ``LocalCluster`` with one single-threaded worker
process per core (``threads_per_worker=1, processes=True``, no diagnostics dashboard); with a
scheduler address (``tcp://HOST:PORT``, or :data:`SCHEDULER_ENV` in the environment) it uses
an existing cluster instead, giving up after :data:`CONNECT_TIMEOUT_S`. Every worker loads the
compiled simulation loop of the passive law at its start (``client.run(prepare_worker)``:
:func:`model.timedomain.simulate.warm_up`; a failure to load it is reported then) and each
other law's loop on its first run — loading all seven took ~5 s, which a study's start and a
server's shutdown during it waited for;
the embedded workers get a writable ``NUMBA_CACHE_DIR`` (:func:`worker_environment`).

What runs in each worker (its allocator tuned, the loop loaded, the batch task, its
environment) is :mod:`app.explore.workers`.

One run costs ~6 ms per 10 s simulated, far less than a task's scheduling cost, so runs go
in batches of about :data:`TASK_TARGET_S` of work (:func:`runs_per_task`), each on one road
(:func:`model.studies.runs.road_batches`: a road costs more to synthesise than a short run).
Results are keyed by run id: they do not depend on the batches, the workers or the order the
batches finish in. Progress comes from ``distributed.as_completed(..., with_results=True)``;
:meth:`Engine.cancel` (from any thread) cancels the outstanding tasks with ``client.cancel``.
"""

from __future__ import annotations

import math
import os
import threading
import uuid
import weakref
from collections.abc import Callable, Sequence
from time import monotonic as time_monotonic
from typing import Any, TypeVar

from distributed import Client, LocalCluster, as_completed
from distributed.deploy.spec import SpecCluster

from app.explore.interrupts import InterruptCancels, children_ignore_sigint
from app.explore.settings import SCHEDULER_ENV
from app.explore.workers import prepare_worker, run_tuned_batch, tune_malloc, worker_environment
from model.studies.definition import Design
from model.studies.results import DesignSet, StudyResult, summarise
from model.studies.runs import RunOutcome, RunSetup, RunSpec, plan_runs, road_batches

__all__ = [
    "CONNECT_TIMEOUT_S",
    "TASK_TARGET_S",
    "RUN_COST_S_PER_SIMULATED_S",
    "EngineError",
    "StudyCancelledError",
    "Engine",
    "ProgressCallback",
    "runs_per_task",
    "worker_environment",
    "tune_malloc",
    "prepare_worker",
    "run_tuned_batch",
    "study_setup",
    "run_study",
    "close_all_engines",
]

CONNECT_TIMEOUT_S = 5.0
"""How long to try to reach an existing scheduler [s]."""
TASK_TARGET_S = 0.2
"""Work per task [s]: well above the scheduler's per-task cost (~1 ms) and the ≥ 100 ms rule."""
RUN_COST_S_PER_SIMULATED_S = 0.8e-3
"""Estimated cost of one run per simulated second (simulation, road synthesis, metrics) [s/s].
Measured here 0.55–0.6 ms/s (SAEMSS-A, ISO C, 72 km/h, tuned allocator): a task then holds
~140 ms of work."""

ProgressCallback = Callable[[int, int, Callable[[], StudyResult[Any]]], None]
"""``(runs done, runs in all, snapshot)``; ``snapshot()`` summarises the runs done so far."""
D = TypeVar("D", bound=DesignSet)


class EngineError(RuntimeError):
    """The engine could not start or a task failed; the message says what happened."""


class StudyCancelledError(Exception):
    """The study was cancelled (:meth:`Engine.cancel`) before it finished."""


def runs_per_task(duration_s: float) -> int:
    """Runs per task so that a task holds about :data:`TASK_TARGET_S` of work."""
    return max(1, math.ceil(TASK_TARGET_S / (RUN_COST_S_PER_SIMULATED_S * duration_s)))


class Engine:
    """A Dask client for studies: embedded cluster or an existing scheduler.

    Parameters
    ----------
    workers : int, optional
        Worker processes of the embedded cluster (default: one per core). Ignored with a
        scheduler.
    scheduler : str, optional
        Address of an existing scheduler, e.g. ``tcp://10.0.0.5:8786``; default the
        environment's :data:`SCHEDULER_ENV`, else an embedded cluster.
    connect_timeout_s : float
        How long to try to reach the scheduler [s].

    Use as a context manager (``with Engine(2) as engine: ...``) or call :meth:`start` and
    :meth:`close`.
    """

    def __init__(
        self,
        workers: int | None = None,
        scheduler: str | None = None,
        connect_timeout_s: float = CONNECT_TIMEOUT_S,
    ) -> None:
        if workers is not None and (isinstance(workers, bool) or workers < 1):
            raise EngineError(f"workers = {workers!r} is out of range: allowed ≥ 1")
        self.scheduler = scheduler or os.environ.get(SCHEDULER_ENV) or None
        self.requested_workers = workers or os.cpu_count() or 1
        self.connect_timeout_s = connect_timeout_s
        self._cluster: LocalCluster | None = None
        self._client: Client | None = None
        self._lock = threading.Lock()
        self._futures: list[Any] = []
        self._cancelled = threading.Event()
        self._interrupt = InterruptCancels(self.cancel)  # Ctrl-C in a ``with`` block
        self._life = threading.RLock()  # start and close, one at a time
        self._closing = threading.Event()  # a close() waits for a start in progress

    # ------------------------------------------------------------------ lifecycle
    def start(self) -> Engine:
        """Start (or connect to) the cluster and load the compiled loop on every worker.

        Raises
        ------
        EngineError
            If the scheduler cannot be reached in time, its address is malformed, or the
            workers cannot be started.
        """
        with self._life:
            if self._client is not None:
                return self
            if _SHUTDOWN.is_set():
                raise EngineError("the program is shutting down: no new cluster")
            self._closing.clear()
            _ENGINES.add(self)
            return self._start()

    def _start(self) -> Engine:
        try:
            if self.scheduler:
                self._client = Client(self.scheduler, timeout=self.connect_timeout_s)
            else:
                with children_ignore_sigint():
                    self._cluster = LocalCluster(
                        n_workers=self.requested_workers,
                        threads_per_worker=1,
                        processes=True,
                        dashboard_address=None,
                        # the scheduler's health/metrics HTTP server on a free local port, not
                        # 8787 (taken by a second cluster: a warning, then a random port anyway)
                        scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
                        env=worker_environment(),
                    )
                if self._closing.is_set():  # closed while its workers started: not a minute more
                    self.close()
                    raise EngineError("the engine was closed while its cluster started")
                self._client = Client(self._cluster)
        except (OSError, ValueError, TimeoutError) as exc:
            self.close()
            where = f"the scheduler at {self.scheduler}" if self.scheduler else "a local cluster"
            raise EngineError(f"cannot use {where}: {exc}") from None
        try:
            self._client.run(prepare_worker, self._cluster is not None)
        except Exception as exc:  # whatever the workers raised: one line, then stop
            self.close()
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
            raise EngineError(
                f"the workers could not load the simulation: {type(exc).__name__}: {first}"
            ) from None
        return self

    def close(self) -> None:
        """Cancel what is outstanding, disconnect and stop the embedded cluster.

        Safe from any thread and more than once: a second caller waits until the first one's
        close is done (so a program exiting can wait for a close in progress elsewhere). A
        :meth:`start` in progress in another thread stops as soon as its cluster is up, before
        the workers load the simulation.
        """
        self.cancel()
        self._closing.set()
        with self._life:
            client, cluster = self._client, self._cluster
            self._client = self._cluster = None
            if client is not None:
                client.close()
            if cluster is not None:
                cluster.close()

    def __enter__(self) -> Engine:
        """Start; in the main thread, Ctrl-C (SIGINT) then cancels the running study and ends
        it with ``KeyboardInterrupt`` from :meth:`evaluate` (within a batch's time), until
        the block ends. Python's own handler raises ``KeyboardInterrupt`` wherever the main
        thread is — inside one of distributed's gc callbacks Python ignores it, and the study
        ran on to its end. A second Ctrl-C raises at once."""
        self.start()
        self._interrupt.install()
        return self

    def __exit__(self, *exc: object) -> None:
        self._interrupt.restore()
        self.close()

    def _stopped(self) -> BaseException:
        """What a cancelled :meth:`evaluate` raises: KeyboardInterrupt after a Ctrl-C."""
        interrupted = self._interrupt.interrupted.is_set()
        return KeyboardInterrupt() if interrupted else StudyCancelledError()

    @property
    def client(self) -> Client:
        """The Dask client (after :meth:`start`)."""
        if self._client is None:
            raise EngineError("the engine is not started")
        return self._client

    @property
    def n_workers(self) -> int:
        """Worker threads of the cluster now (one per single-threaded worker process)."""
        return sum(int(n) for n in self.client.nthreads().values())

    # ------------------------------------------------------------------ work
    def cancel(self) -> None:
        """Cancel the outstanding tasks of the current :meth:`evaluate` (any thread)."""
        self._cancelled.set()
        with self._lock:
            futures, self._futures = self._futures, []
        if futures and self._client is not None:
            self._client.cancel(futures)

    def evaluate(
        self,
        setup: RunSetup,
        runs: Sequence[RunSpec],
        on_batch: Callable[[tuple[RunOutcome, ...]], None] | None = None,
    ) -> dict[int, RunOutcome]:
        """Run every one of ``runs`` on the cluster; returns the outcomes by run id.

        ``on_batch`` is called (on this thread) with each batch's outcomes as it arrives.

        Raises
        ------
        StudyCancelledError
            If :meth:`cancel` was called (before or during).
        KeyboardInterrupt
            After a Ctrl-C inside the engine's ``with`` block (:meth:`__enter__`).
        EngineError
            If a task failed on a worker (e.g. the worker died).
        """
        client = self.client
        token = uuid.uuid4().hex[:12]
        size = runs_per_task(setup.duration_s)
        with self._lock:
            if self._cancelled.is_set():
                raise self._stopped()
            futures = [
                client.submit(
                    run_tuned_batch, setup, batch, key=f"emd-runs-{token}-{k}", pure=False
                )
                for k, batch in enumerate(road_batches(runs, size))
            ]
            self._futures = futures
        outcomes: dict[int, RunOutcome] = {}
        try:
            for _future, result in as_completed(futures, with_results=True):
                if self._cancelled.is_set():
                    raise self._stopped()
                if isinstance(result, BaseException):  # cancelled by someone else
                    raise EngineError(f"a batch of runs was cancelled on the cluster: {result!r}")
                outcomes.update((o.run, o) for o in result)
                if on_batch is not None:
                    on_batch(result)
        except (StudyCancelledError, EngineError, KeyboardInterrupt):
            self.cancel()
            raise
        except Exception as exc:  # a worker died or a task raised: report it, stop the rest
            self.cancel()
            raise EngineError(f"a batch of runs failed on the cluster: {exc}") from exc
        finally:
            with self._lock:
                if self._futures is futures:
                    self._futures = []
        return outcomes

    def reset_cancel(self) -> None:
        """Allow a new study after a cancelled one."""
        self._cancelled.clear()
        self._interrupt.interrupted.clear()


_ENGINES: weakref.WeakSet[Engine] = weakref.WeakSet()
"""Every engine started in this process (and not yet collected)."""
_SHUTDOWN = threading.Event()


def close_all_engines(timeout_s: float = 8.0, refuse_new: bool = True) -> list[Engine]:
    """Close every engine of this process (and, with ``refuse_new``, refuse to start any
    engine from then on); returns those still closing after ``timeout_s``.

    For a program's shutdown (``emd-lab serve`` on SIGTERM or Ctrl-C): an embedded cluster
    left to the interpreter's exit is closed by distributed's own ``atexit`` hook with its
    event loop already stopping, which prints a traceback and may leave its worker processes
    behind. The engines are closed in parallel, each waiting for a close already in progress
    in another thread (:meth:`Engine.close`), within ``timeout_s`` in all; distributed's hook
    is then told to skip any cluster still not closed (see :func:`_skip_exit_hook`).
    """
    if refuse_new:
        _SHUTDOWN.set()
    closers = [
        threading.Thread(target=e.close, name="engine-close", daemon=True) for e in list(_ENGINES)
    ]
    for thread in closers:
        thread.start()
    deadline = time_monotonic() + timeout_s
    for thread in closers:
        thread.join(max(deadline - time_monotonic(), 0.0))
    left = [e for e in list(_ENGINES) if e._client is not None or e._cluster is not None]
    if left or any(thread.is_alive() for thread in closers):
        _skip_exit_hook()
    return left


def _skip_exit_hook() -> None:
    """Keep distributed's ``atexit`` hook off the clusters not closed in time (one still
    starting its workers, say): on the interpreter's stopping event loop it prints a
    traceback. Their worker processes are daemonic children of their nannies' process, which
    :mod:`multiprocessing`'s own exit hook terminates."""
    for cluster in list(SpecCluster._instances):
        cluster.shutdown_on_close = False


def study_setup(study: DesignSet) -> RunSetup:
    """What every run of ``study`` shares."""
    return RunSetup(study.duration_s)


def run_study(
    engine: Engine, study: D, on_progress: ProgressCallback | None = None
) -> StudyResult[D]:
    """Evaluate every design of ``study`` on every road seed: the sampled designs of a
    :class:`~model.studies.definition.Study`, the entries of a strategy table.

    Raises
    ------
    StudyCancelledError, EngineError
        See :meth:`Engine.evaluate`.
    """
    designs = study.designs()
    runs = plan_runs(designs, study.road_seeds())
    return evaluate_designs(engine, study, designs, runs, {}, on_progress, len(runs))


def evaluate_designs(
    engine: Engine,
    study: D,
    designs: Sequence[Design],
    runs: Sequence[RunSpec],
    outcomes: dict[int, RunOutcome],
    on_progress: ProgressCallback | None,
    total: int,
) -> StudyResult[D]:
    """Evaluate the runs of ``runs`` not in ``outcomes`` (which is updated) and summarise.

    ``total`` is the number of runs of the whole study, for the progress report.
    """
    todo = [r for r in runs if r.run not in outcomes]

    def snapshot() -> StudyResult[D]:
        return summarise(study, designs, runs, outcomes)

    def batch_done(batch: tuple[RunOutcome, ...]) -> None:
        outcomes.update((o.run, o) for o in batch)
        if on_progress is not None:
            on_progress(len(outcomes), total, snapshot)

    engine.evaluate(study_setup(study), todo, batch_done)
    return snapshot()
