"""Benchmark of the strategy table (run: ``.venv/bin/python benchmarks/bench_strategies.py``).

The table of ``emd-lab strategies`` on ISO C at 20 m/s (72 km/h): every law of
:data:`~model.timedomain.controllers.CONTROLLER_NAMES` (≥ 8 entries with the hybrid's four α)
and the 12-value passive curve, each on 10 road seeds × 20 s, on an embedded cluster of 2
workers. Per repeat it times

* the cluster's start (workers started, compiled loop loaded),
* the runs (:func:`app.explore.engine.run_study`), and
* the files (``strategies.csv|.parquet``, ``runs.csv|.parquet``, ``strategies.html``, JSON),

and reports medians over the repeats: the wall time with the cluster start included (target
≤ 30 s on 2 cores) and without, and runs/s. Baseline, measured in the same run: the same runs
one after another in this process (:func:`model.studies.runs.run_batch`, no Dask), i.e. one
run's cost × the number of runs on one process; the ratio is the engine's speed-up.

Every timing also reports how many cores *other* processes used meanwhile: on a shared
machine a speed-up is only meaningful when that is near 0.

Options: ``--quick`` (one repeat, 3 seeds × 5 s, no target), ``--json`` (one JSON line at the
end). Exit status 1 if the target is missed. Run it when no other benchmark runs.
"""

from __future__ import annotations

import contextlib
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

import psutil

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from app.explore.engine import Engine, run_study  # noqa: E402
from app.explore.output import table_output, write_output  # noqa: E402
from benchmarks._timing import bench_arguments  # noqa: E402
from model.params import SuspensionParams  # noqa: E402
from model.studies.runs import RunSetup, run_batch  # noqa: E402
from model.studies.strategy_table import STRATEGY, StrategyTable  # noqa: E402
from model.timedomain.simulate import warm_up  # noqa: E402

TARGET_S = 30.0
WORKERS = 2
REPEATS = 3


class Others:
    """Cores used by other processes while the block runs (``with Others() as o: ...``)."""

    def __enter__(self) -> Others:
        self._t0, self._busy0, self._mine0 = time.perf_counter(), _busy(), _mine()
        return self

    def __exit__(self, *exc: object) -> None:
        wall = time.perf_counter() - self._t0
        others = (_busy() - self._busy0) - (_mine() - self._mine0)
        self.cores = max(others, 0.0) / wall if wall > 0 else 0.0


def _busy() -> float:
    t = psutil.cpu_times()
    return float(sum(t) - t.idle - getattr(t, "iowait", 0.0))


def _mine() -> float:
    me = psutil.Process()
    total = sum(me.cpu_times())
    for child in me.children(recursive=True):
        with contextlib.suppress(psutil.Error):
            total += sum(child.cpu_times()[:2])
    return float(total)


def one_table(table: StrategyTable, out: Path) -> dict[str, float]:
    """Start a cluster, run the table, write its files: the seconds of each step."""
    with Others() as others:
        t0 = time.perf_counter()
        with Engine(workers=WORKERS) as engine:
            t1 = time.perf_counter()
            result = run_study(engine, table)
            t2 = time.perf_counter()
        t3 = time.perf_counter()
        write_output(out, table_output(result))
        t4 = time.perf_counter()
    if not result.complete or any(result.reasons):
        raise RuntimeError(f"the table has entries without results: {result.reasons}")
    return {
        "start_s": t1 - t0,
        "runs_s": t2 - t1,
        "close_s": t3 - t2,
        "files_s": t4 - t3,
        "total_s": t4 - t0,
        "others_cores": others.cores,
    }


def serial_seconds(table: StrategyTable) -> tuple[float, float]:
    """Seconds of every run of ``table`` one after another in this process, and the cores
    other processes used meanwhile."""
    warm_up()
    runs = table.runs()
    with Others() as others:
        t0 = time.perf_counter()
        outcomes = run_batch(RunSetup(table.duration_s), runs)
        seconds = time.perf_counter() - t0
    if not all(o.ok for o in outcomes):
        raise RuntimeError("a run failed in the baseline")
    return seconds, others.cores


def main() -> int:
    args = bench_arguments(__doc__, "one repeat, 3 seeds × 5 s, no target")
    seeds, duration = (3, 5.0) if args.quick else (10, 20.0)
    repeats = 1 if args.quick else REPEATS
    table = StrategyTable("C", SuspensionParams(speed=20.0), duration, seeds)
    n_laws = sum(e.kind == STRATEGY for e in table.entries())
    n_runs = len(table.runs())
    print(
        f"strategy table: {n_laws} strategies + {table.passive_points} passive R values, "
        f"{seeds} seeds × {duration:g} s on ISO C at 20 m/s = {n_runs} runs, {WORKERS} workers"
    )
    baseline, baseline_others = serial_seconds(table)
    with tempfile.TemporaryDirectory() as tmp:
        times = [one_table(table, Path(tmp) / f"r{k}") for k in range(repeats)]
    median = {key: statistics.median(t[key] for t in times) for key in times[0]}
    for k, t in enumerate(times):
        print(
            f"  repeat {k}: total {t['total_s']:.2f} s = start {t['start_s']:.2f} + runs "
            f"{t['runs_s']:.2f} + close {t['close_s']:.2f} + files {t['files_s']:.2f} s "
            f"(other processes used {t['others_cores']:.2f} cores)"
        )
    without_start = median["total_s"] - median["start_s"]
    rate = n_runs / median["runs_s"]
    print(
        f"median wall time: {median['total_s']:.2f} s with the cluster start "
        f"(target ≤ {TARGET_S:g} s), {without_start:.2f} s without; cluster start "
        f"{median['start_s']:.2f} s; runs {median['runs_s']:.2f} s = {rate:.1f} runs/s"
    )
    print(
        f"baseline (same run): the {n_runs} runs one after another in this process "
        f"{baseline:.2f} s = {baseline / n_runs * 1e3:.1f} ms a run × {n_runs} (others "
        f"{baseline_others:.2f} cores); speed-up of the runs {baseline / median['runs_s']:.2f}×, "
        f"of the whole command {baseline / median['total_s']:.2f}×"
    )
    ok = args.quick or median["total_s"] <= TARGET_S
    if args.json:
        summary = {f"median_{k}": v for k, v in median.items()}
        summary |= {"runs": n_runs, "runs_per_s": rate, "baseline_serial_s": baseline}
        print(json.dumps({**summary, "ok": ok}))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
