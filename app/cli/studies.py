"""The one path of ``emd-lab explore`` and ``emd-lab strategies``: a study on the Dask engine.

A design study and the strategy table (a study over a fixed set of designs) run alike: each
command reads its options into a :class:`StudyCommand` — the study's size, notes for the user,
how to compute it on an :class:`~app.explore.engine.Engine`, its files
(:class:`app.explore.output.StudyOutput`), its JSON summary and its text report — and
:func:`run_study_command` does the rest: refuse a study above the limits (a large one needs
``--yes``), start or reach the cluster, show a progress bar on stderr, write the files, print
the summary (``--json``) or the report. The timing keys (``n_runs``, ``workers``, ``wall_s``,
``start_s``, ``compute_s``, ``runs_per_s``) and ``files`` are the same in both summaries.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from tqdm import tqdm

from app.cli import common
from app.cli.common import UsageError
from app.explore.engine import RUN_COST_S_PER_SIMULATED_S, Engine, EngineError, ProgressCallback
from app.explore.output import StudyFiles, StudyOutput, write_output
from app.explore.settings import SCHEDULER_ENV
from model.params import SuspensionParams
from model.scenario import PROFILE_ROAD, Scenario
from model.studies.inputs import StudyError
from model.studies.results import StudyResult
from model.studies.size import StudySize

__all__ = ["StudyCommand", "run_study_command", "study_base", "check_size", "progress_bar"]

R = TypeVar("R", bound=StudyResult[Any])


@dataclass(frozen=True)
class StudyCommand(Generic[R]):
    """What ``emd-lab explore`` or ``emd-lab strategies`` runs.

    Attributes
    ----------
    name : str
        The command (``"explore"``), in its messages and progress bar.
    size : StudySize
        The study's size (an upper bound for a search): checked against the limits, the
        progress bar's total.
    notes : tuple of str
        Printed to stderr before the study starts (``emd-lab NAME: note: …``).
    compute : callable
        ``compute(engine, on_progress)``: the study's result, computed on ``engine``.
    output : callable
        The files of a result.
    summary : callable
        ``summary(result, timing)``: the ``--json`` object, given the timing keys.
    report : callable
        ``report(result, summary, files)``: the text printed without ``--json``.
    """

    name: str
    size: StudySize
    notes: tuple[str, ...]
    compute: Callable[[Engine, ProgressCallback], R]
    output: Callable[[R], StudyOutput]
    summary: Callable[[R, dict[str, Any]], dict[str, Any]]
    report: Callable[[R, dict[str, Any], StudyFiles], str]


def study_base(args: argparse.Namespace, what: str) -> tuple[Scenario | None, SuspensionParams]:
    """The scenario of ``--scenario`` (or None) and the parameters of ``--set``/``--speed``
    over it; ``what`` names the study in the message for a scenario on a loaded road.

    Raises
    ------
    UsageError
        For a bad scenario or parameter, or a scenario whose road is not synthesised.
    """
    base = common.load_scenario_arg(args.scenario)
    if base is not None and base.road == PROFILE_ROAD:
        raise UsageError(f"--scenario {args.scenario!r}: {what} needs a synthesised road")
    return base, common.params_from_args(args.set, args.speed, base.params if base else None)


def check_size(size: StudySize, yes: bool, workers: int | None, scheduler: str | None) -> None:
    """Refuse a study above the limits; a large one needs ``--yes``.

    Raises
    ------
    UsageError
        Above the hard limit (naming the designs, seeds, duration and the limit), or for a
        large study without ``--yes`` (with its estimated run time and how to confirm).
    """
    if size.refusal:
        raise UsageError(size.refusal)
    if not size.large or yes:
        return
    one_worker = size.simulated_s * RUN_COST_S_PER_SIMULATED_S
    if scheduler:
        where = f"{_time_text(one_worker)} of one worker's time on {scheduler}"
    else:
        n = workers or os.cpu_count() or 1
        where = f"about {_time_text(one_worker / n)} on {n} worker{'s' if n > 1 else ''}"
    raise UsageError(f"the study is large: {size.text}, estimated {where}; add --yes to run it")


def _time_text(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


def progress_bar(bar: tqdm) -> Callable[[int, int, Any], None]:
    """A progress callback of the engine that moves ``bar``."""

    def update(done: int, total: int, _snapshot: Any) -> None:
        bar.total = max(total, done)
        bar.update(done - bar.n)
        if done == total:
            bar.refresh()

    return update


def run_study_command(args: argparse.Namespace, command: StudyCommand[R]) -> int:
    """Run ``command`` with the engine options of ``args`` (``--workers``, ``--scheduler``,
    ``--yes``, ``--out``, ``--json``); returns the exit status 0.

    Raises
    ------
    UsageError
        For bad engine options, a study above the limits (or large without ``--yes``), a
        cluster that cannot be used, or an output directory that cannot be written.
    """
    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers = {args.workers} is out of range: allowed ≥ 1")
    scheduler = args.scheduler or os.environ.get(SCHEDULER_ENV)
    if scheduler and args.workers is not None:
        print(f"emd-lab {command.name}: note: --workers is ignored on {scheduler}", file=sys.stderr)
    check_size(command.size, args.yes, args.workers, scheduler)
    for note in command.notes:
        print(f"emd-lab {command.name}: note: {note}", file=sys.stderr)
    t0 = time.perf_counter()
    try:
        with Engine(args.workers, args.scheduler) as engine:
            t1 = time.perf_counter()
            workers = engine.n_workers
            with tqdm(total=command.size.runs, unit="run", desc=command.name, file=sys.stderr,
                      mininterval=0.5) as bar:  # fmt: skip
                result = command.compute(engine, progress_bar(bar))
            t2 = time.perf_counter()
    except (EngineError, StudyError) as exc:
        raise UsageError(str(exc)) from None
    try:
        files = write_output(args.out, command.output(result))
    except OSError as exc:
        raise UsageError(f"--out {args.out!r}: {exc.strerror or exc}") from None
    n_runs, compute_s = len(result.runs), t2 - t1
    timing = {
        "n_runs": n_runs,
        "workers": workers,
        "wall_s": round(time.perf_counter() - t0, 3),
        "start_s": round(t1 - t0, 3),
        "compute_s": round(compute_s, 3),
        "runs_per_s": round(n_runs / compute_s, 2) if compute_s > 0 else 0.0,
    }
    summary = {**command.summary(result, timing), "files": [str(p) for p in files.paths]}
    if args.json:
        print(json.dumps(summary, allow_nan=False))
    else:
        print(command.report(result, summary, files))
    return 0
