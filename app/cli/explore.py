"""``emd-lab explore``: a design study (docs/model.md §5) on a Dask cluster, and its Pareto set.

Its options are declared in :mod:`app.cli.options.explore`; it runs on the path of every study
command, :func:`app.cli.studies.run_study_command`.
"""

from __future__ import annotations

import argparse
from typing import Any

from app.cli.common import UsageError
from app.cli.studies import StudyCommand, run_study_command, study_base
from app.explore.engine import run_study
from app.explore.output import StudyFiles, study_output
from app.explore.search import optimise_study
from app.explore.settings import DEFAULT_GENERATIONS, MAX_GENERATIONS
from model.studies.definition import Study
from model.studies.inputs import DEFAULT_STUDY_DURATION_S, StudyError, parse_names, parse_range
from model.studies.objectives import ObjectiveError, objectives_text, parse_objectives
from model.studies.results import StudyResult
from model.timedomain.controllers import CONTROLLER_LABELS

__all__ = ["run_explore", "study_from_args"]


def study_from_args(args: argparse.Namespace) -> Study:
    """The study ``emd-lab explore`` describes.

    Raises
    ------
    UsageError
        For any bad value, with the message of the check that failed.
    """
    if not args.param:
        raise UsageError("give at least one --param NAME=LO:HI")
    base, params = study_base(args, "a study")
    try:
        strategies = parse_names(args.strategy, "strategy") if args.strategy else ()
        roads = parse_names(args.road, "road") if args.road else ()
        return Study(
            ranges=tuple(parse_range(text) for text in args.param),
            strategy="" if strategies else (base.controller if base else ""),
            road="" if roads else (base.road if base else ""),
            strategies=strategies,
            roads=roads,
            base=params,
            duration_s=args.duration or (base.duration_s if base else DEFAULT_STUDY_DURATION_S),
            n_seeds=args.seeds,
            samples=args.samples,
            sampler=args.sampler.strip().lower(),
            root_seed=args.seed,
            objectives=parse_objectives(args.objectives),
        )
    except (StudyError, ObjectiveError) as exc:
        raise UsageError(str(exc)) from None


def _generations(args: argparse.Namespace) -> int | None:
    if args.generations is not None and not args.optimize:
        raise UsageError("--generations needs --optimize")
    if not args.optimize:
        return None
    n = DEFAULT_GENERATIONS if args.generations is None else args.generations
    if not 1 <= n <= MAX_GENERATIONS:
        raise UsageError(f"--generations = {n} is out of range: allowed 1 … {MAX_GENERATIONS}")
    return int(n)


def run_explore(args: argparse.Namespace) -> int:
    """Run ``emd-lab explore`` (raises :class:`UsageError` on bad input)."""
    study = study_from_args(args)
    generations = _generations(args)
    notes = tuple(
        f"{name} does not act on {CONTROLLER_LABELS[strategy]} (its designs differing only "
        "there are equal)"
        for strategy in study.strategies
        for name in study.ignored_by(strategy)
    )
    command: StudyCommand[StudyResult[Study]] = StudyCommand(
        name="explore",
        size=study.size(generations or 1),  # an upper bound for a search, corrected as it runs
        notes=notes,
        compute=lambda engine, progress: (
            run_study(engine, study, progress)
            if generations is None
            else optimise_study(engine, study, generations, progress)
        ),
        output=lambda result: study_output(result, generations),
        summary=_summary,
        report=_report,
    )
    return run_study_command(args, command)


def _summary(result: StudyResult[Study], timing: dict[str, Any]) -> dict[str, Any]:
    return {
        "n_designs": len(result.designs),
        **timing,
        "pareto": list(result.pareto_ids),
        "n_without_results": int((~result.has_result).sum()),
        "objectives": objectives_text(result.study.objectives),
        "interval": result.interval_note(),
        "road_seeds": list(result.study.road_seeds()),
    }


def _report(result: StudyResult[Study], s: dict[str, Any], files: StudyFiles) -> str:
    study = result.study
    goals = ", ".join(o.description for o in study.objectives)
    ids = ", ".join(str(i) for i in s["pareto"][:30]) + (" …" if len(s["pareto"]) > 30 else "")
    return "\n".join(
        [
            f"{', '.join(CONTROLLER_LABELS[n] for n in study.strategies)} on road"
            f"{'s' if len(study.roads) > 1 else ''} {', '.join(study.roads)}, "
            f"{study.base.speed * 3.6:.4g} km/h, {study.duration_s:g} s per run",
            f"  designs            {s['n_designs']} ({s['n_without_results']} without results)",
            f"  runs               {s['n_runs']} ({study.n_seeds} road seed"
            f"{'s' if study.n_seeds > 1 else ''} each)",
            f"  workers            {s['workers']}",
            f"  wall time          {s['wall_s']:.3g} s (cluster start {s['start_s']:.2g} s), "
            f"{s['runs_per_s']:.4g} runs/s",
            f"  objectives         {goals}",
            f"  intervals          {s['interval']}",
            f"  Pareto set         {len(s['pareto'])} designs: {ids}",
            f"  written            {files.directory}/: {files.names}",
        ]
    )
