"""The files of a study, one writer for every kind: its tables as CSV and Parquet, its figure
as HTML (plotly.js embedded: the file opens offline), its definition as JSON.

:func:`write_output` writes a :class:`StudyOutput` — what a study's result is as files — into
one directory. There are two:

* :func:`study_output` (``emd-lab explore``): ``designs.csv``/``.parquet``, a row per design
  (:func:`model.studies.results.design_table`); ``runs.csv``/``.parquet``, a row per run
  (:func:`model.studies.results.run_table`); ``pareto.html``, the scatter matrix of the
  objectives with the Pareto set highlighted; ``study.json``, the definition (the strategies
  and roads compared, duration, ranges, seeds, objectives, the base parameters): with a row of
  ``runs.csv`` (its ``strategy``, ``road``, ``seed`` and parameters) it is the ``emd-lab sim``
  command of that run;
* :func:`table_output` (``emd-lab strategies``): ``strategies.csv``/``.parquet``, a row per
  entry (:func:`model.studies.strategy_table.entries_table`); ``runs.csv``/``.parquet``
  (:func:`~model.studies.strategy_table.table_runs`, each row an ``emd-lab sim`` command with
  the table's duration); ``strategies.html``, the comfort/road-holding plane
  (:mod:`app.explore.strategy_figure`); ``strategies.json``
  (:func:`~model.studies.strategy_table.table_document`).

CSV cells: numbers in Python's shortest round-trip form (``repr``: read back, they are the same
floats), ``true``/``false``, an empty cell where a value is missing (a design without results).
Parquet columns are typed (int64, double with nulls, bool, string). Neither depends on the
order the runs finished in.
"""

from __future__ import annotations

import csv
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import plotly.graph_objects as go
import pyarrow as pa
import pyarrow.parquet as pq

from app.explore.figures import pareto_matrix_spec
from app.explore.strategy_figure import strategy_table_spec
from model.studies.definition import Study
from model.studies.objectives import objectives_text
from model.studies.results import StudyResult, design_table, run_table
from model.studies.strategy_table import TableResult, entries_table, table_document, table_runs

__all__ = [
    "STUDY_FORMAT",
    "StudyOutput",
    "StudyFiles",
    "study_document",
    "study_output",
    "table_output",
    "write_output",
    "write_study",
    "write_table_csv",
    "write_table_parquet",
    "csv_cell",
]


STUDY_FORMAT = "emd-suspension-lab/study"
_CROSSED = "every sampled point under every strategy and road, on the same road seeds"
_SEARCHED = (
    "strategy and road are variables of the search; its first generation is every sampled "
    "point under every one"
)


@dataclass(frozen=True)
class StudyOutput:
    """A study's result as files: tables (file stem → ``{column: values}``, in order), a figure
    (a plotly.js dict) and a JSON-able document, each under its file stem."""

    tables: dict[str, dict[str, list[Any]]]
    figure_stem: str
    figure: dict[str, Any]
    document_stem: str
    document: dict[str, Any]


@dataclass(frozen=True)
class StudyFiles:
    """The files :func:`write_output` wrote: ``paths``, each table's CSV then Parquet, the
    HTML, the JSON, in ``directory``."""

    directory: Path
    paths: tuple[Path, ...]

    @property
    def names(self) -> str:
        """E.g. ``"designs.csv, designs.parquet, runs.csv, …, study.json"``."""
        return ", ".join(p.name for p in self.paths)

    def path(self, name: str) -> Path:
        """The path of the file ``name`` (e.g. ``"pareto.html"``).

        Raises
        ------
        KeyError
            If no file of that name was written.
        """
        found = [p for p in self.paths if p.name == name]
        if not found:
            raise KeyError(f"no file {name!r} among {self.names}")
        return found[0]


def study_document(result: StudyResult[Study], generations: int | None = None) -> dict[str, Any]:
    """The study's definition as a JSON-able dict (SI units)."""
    s = result.study
    return {
        "format": STUDY_FORMAT,
        "version": 2,
        "strategies": list(s.strategies),
        "roads": list(s.roads),
        "categories": _CROSSED if generations is None else _SEARCHED,
        "duration_s": s.duration_s,
        "settle_s": s.scenario(s.base, 0).settle,
        "ranges": [{"name": r.name, "lo": r.lo, "hi": r.hi, "scale": r.scale} for r in s.ranges],
        "sampler": s.sampler,
        "samples": s.samples,
        "generations": generations,
        "root_seed": s.root_seed,
        "road_seeds": list(s.road_seeds()),
        "objectives": objectives_text(s.objectives),
        "interval": result.interval_note(),
        "base": s.base.as_dict(),
    }


def study_output(result: StudyResult[Study], generations: int | None = None) -> StudyOutput:
    """The files of a design study; ``generations`` (of a search) adds the ``generation``
    column to the designs."""
    designs = design_table(result, generations=generations is not None)
    return StudyOutput(
        tables={"designs": designs, "runs": run_table(result)},
        figure_stem="pareto",
        figure=pareto_matrix_spec(result),
        document_stem="study",
        document=study_document(result, generations),
    )


def table_output(result: TableResult) -> StudyOutput:
    """The files of a strategy table."""
    return StudyOutput(
        tables={"strategies": entries_table(result), "runs": table_runs(result)},
        figure_stem="strategies",
        figure=strategy_table_spec(result),
        document_stem="strategies",
        document=table_document(result),
    )


def csv_cell(value: Any) -> str:
    """One CSV cell: ``repr`` of a float, ``true``/``false``, "" for None."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def write_table_csv(path: Path, table: dict[str, list[Any]]) -> None:
    """Write ``{column: values}`` as CSV with a header row (``\\n`` line ends)."""
    columns = list(table)
    n = len(next(iter(table.values()))) if table else 0
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh, lineterminator="\n")
        writer.writerow(columns)
        for k in range(n):
            writer.writerow([csv_cell(table[c][k]) for c in columns])


def write_table_parquet(path: Path, table: dict[str, list[Any]]) -> None:
    pq.write_table(pa.table(table), path)


def write_output(out_dir: str | os.PathLike[str], output: StudyOutput) -> StudyFiles:
    """Write every file of ``output`` into ``out_dir`` (created if needed).

    Raises
    ------
    OSError
        If the directory or a file cannot be written.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths: list[Path] = []
    for stem, table in output.tables.items():
        paths += [out / f"{stem}.csv", out / f"{stem}.parquet"]
        write_table_csv(paths[-2], table)
        write_table_parquet(paths[-1], table)
    paths.append(out / f"{output.figure_stem}.html")
    go.Figure(output.figure).write_html(paths[-1], include_plotlyjs=True, full_html=True)
    paths.append(out / f"{output.document_stem}.json")
    document = json.dumps(output.document, indent=2, allow_nan=False)
    paths[-1].write_text(document + "\n", encoding="utf-8")
    return StudyFiles(out, tuple(paths))


def write_study(
    out_dir: str | os.PathLike[str], result: StudyResult[Study], generations: int | None = None
) -> StudyFiles:
    """Write the files of a design study (:func:`study_output`) into ``out_dir``."""
    return write_output(out_dir, study_output(result, generations))
