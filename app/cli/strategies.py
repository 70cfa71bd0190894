"""``emd-lab strategies``: the strategy table (docs/model.md §6) on the Dask engine of studies.

Its options are declared in :mod:`app.cli.options.strategies`; the table is a study over fixed
designs and runs on the path of every study command,
:func:`app.cli.studies.run_study_command`.
"""

from __future__ import annotations

import argparse
from typing import Any

from app.cli.common import UsageError
from app.cli.options.strategies import RECOMMENDED_SEEDS
from app.cli.studies import StudyCommand, run_study_command, study_base
from app.explore.engine import run_study
from app.explore.output import StudyFiles, table_output
from model.studies.inputs import DEFAULT_TABLE_DURATION_S, StudyError
from model.studies.strategy_table import StrategyTable, TableResult, table_document

__all__ = ["run_strategies", "table_from_args"]


def table_from_args(args: argparse.Namespace) -> StrategyTable:
    """The table ``emd-lab strategies`` describes.

    Raises
    ------
    UsageError
        For any bad value, with the message of the check that failed.
    """
    base, params = study_base(args, "the table")
    duration = args.duration or (base.duration_s if base else DEFAULT_TABLE_DURATION_S)
    try:
        return StrategyTable(
            road=args.road or (base.road if base else "C"),
            base=params,
            duration_s=duration,
            n_seeds=args.seeds,
            root_seed=args.seed,
            passive_points=args.points,
        )
    except StudyError as exc:
        raise UsageError(str(exc)) from None


def run_strategies(args: argparse.Namespace) -> int:
    """Run ``emd-lab strategies`` (raises :class:`UsageError` on bad input)."""
    table = table_from_args(args)
    few = table.n_seeds < RECOMMENDED_SEEDS
    command: StudyCommand[TableResult] = StudyCommand(
        name="strategies",
        size=table.size(),
        notes=(
            f"{table.n_seeds} road seeds; docs/model.md §6 asks for at least {RECOMMENDED_SEEDS}",
        ) if few else (),
        compute=lambda engine, progress: run_study(engine, table, progress),
        output=table_output,
        summary=lambda result, timing: {**table_document(result), **timing},
        report=_report,
    )  # fmt: skip
    return run_study_command(args, command)


def _cell(summary: dict[str, Any], scale: float) -> str:
    if summary["mean"] is None:
        return f"{'—':>22}"
    lo, hi = summary["ci95"]
    return f"{summary['mean'] * scale:8.4g} [{lo * scale:.4g}, {hi * scale:.4g}]".rjust(22)


def _report(result: TableResult, d: dict[str, Any], files: StudyFiles) -> str:
    t = result.study
    lines = [
        f"Strategy table: road {t.road}, {t.base.speed * 3.6:.4g} km/h, {t.duration_s:g} s per "
        f"run, {t.n_seeds} road seeds ({result.interval_note()})",
        f"  {'entry':<24}{'RI [m/s²]':>22}{'rms tyre defl. [mm]':>22}{'energy [J]':>22}"
        f"{'mean power [W]':>22}",
    ]
    keys = (
        *(("ri_m_s2", 1.0), ("rms_tyre_deflection_m", 1e3)),
        *(("energy_capacitor_j", 1.0), ("mean_power_w", 1.0)),
    )
    for entry in [*d["strategies"], *d["passive_curve"]]:
        cells = "".join(_cell(entry[k], s) if k in entry else f"{'—':>22}" for k, s in keys)
        flag = f"  ({entry['error']})" if entry["error"] else ""
        lines.append(f"  {entry['name']:<24}{cells}{flag}")
    lines += [
        f"  {d['n_runs']} runs on {d['workers']} workers in {d['wall_s']:.3g} s (cluster start "
        f"{d['start_s']:.2g} s), {d['runs_per_s']:.4g} runs/s",
        f"  written {files.directory}/: {files.names}",
    ]
    return "\n".join(lines)
