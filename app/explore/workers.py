"""What runs in each worker process of a study's cluster (:mod:`app.explore.engine`): its
allocator tuned, the compiled loop loaded at start, the task that runs a batch, and the
environment that gives every worker a writable numba cache.

Memory: Dask's nanny starts its workers with ``MALLOC_TRIM_THRESHOLD_=65536``, which also pins
glibc's mmap threshold at 128 KiB, so every run's arrays (~7 MB for 10 s) are mapped afresh and
zero-filled — ~2500 page faults a run, measured 120 instead of 180 runs/s per worker. Each
worker process therefore sets both thresholds once (:func:`tune_malloc`, ``mallopt``) to the
ceiling glibc's own adaptive rule reaches (32 MiB mmap, 64 MiB trim), before its first batch.
"""

from __future__ import annotations

import ctypes
import functools
import logging
import os
import tempfile
from collections.abc import Sequence

from model.studies.runs import RunOutcome, RunSetup, RunSpec, run_batch
from model.timedomain.simulate import warm_up

__all__ = [
    "MMAP_THRESHOLD_BYTES",
    "TRIM_THRESHOLD_BYTES",
    "tune_malloc",
    "prepare_worker",
    "run_tuned_batch",
    "worker_environment",
]

MMAP_THRESHOLD_BYTES = 32 * 2**20
TRIM_THRESHOLD_BYTES = 64 * 2**20
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3  # glibc's mallopt parameters


@functools.cache
def tune_malloc() -> bool:
    """Set glibc's mmap and trim thresholds of this process (once); False where there is no
    glibc ``mallopt`` (the run is then only slower)."""
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return False
    mmap_ok = mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES)
    trim_ok = mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES)
    return bool(mmap_ok and trim_ok)


class _HeartbeatAtShutdown(logging.Filter):
    """Drops distributed's "Failed to communicate with scheduler during heartbeat" record."""

    def filter(self, record: logging.LogRecord) -> bool:
        return not record.getMessage().startswith("Failed to communicate with scheduler")


def prepare_worker(embedded: bool = False) -> bool:
    """Run on every worker at start: tune its allocator, load the passive law's compiled loop
    (the others load on their first run); returns whether the allocator was tuned.

    ``embedded``: a worker of this process's own cluster. Its scheduler lives in this process,
    so a heartbeat that finds the scheduler gone is this process closing the cluster (a
    heartbeat in flight during the close): distributed's traceback of it is dropped.
    """
    tuned = tune_malloc()
    warm_up(("passive",))  # the other laws' loops load on their first run
    if embedded:
        logging.getLogger("distributed.worker").addFilter(_HeartbeatAtShutdown())
    return tuned


def run_tuned_batch(setup: RunSetup, specs: Sequence[RunSpec]) -> tuple[RunOutcome, ...]:
    """The task: :func:`model.studies.runs.run_batch` in a worker whose allocator is tuned (also
    on a worker that joined an external cluster after the start)."""
    tune_malloc()
    return run_batch(setup, specs)


def worker_environment() -> dict[str, str]:
    """Environment of the embedded workers: a writable ``NUMBA_CACHE_DIR``.

    This process's ``NUMBA_CACHE_DIR`` if it is set (and writable), else none when the package's
    own ``__pycache__`` is writable (numba caches next to the sources, shared with this process),
    else a directory under the system's temporary directory.
    """
    given = os.environ.get("NUMBA_CACHE_DIR")
    if given and _writable(given):
        return {"NUMBA_CACHE_DIR": given}
    source_dir = os.path.dirname(os.path.abspath(warm_up.__code__.co_filename))
    if _writable(os.path.join(source_dir, "__pycache__")):
        return {}
    fallback = os.path.join(tempfile.gettempdir(), f"emd-lab-numba-{os.getuid()}")
    os.makedirs(fallback, exist_ok=True)
    return {"NUMBA_CACHE_DIR": fallback}


def _writable(path: str) -> bool:
    try:
        os.makedirs(path, exist_ok=True)
    except OSError:
        return False
    return os.access(path, os.W_OK | os.X_OK)
