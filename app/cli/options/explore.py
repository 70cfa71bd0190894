"""Options of ``emd-lab explore`` (run by :func:`app.cli.explore.run_explore`) and the engine
options it shares with ``emd-lab strategies``."""

from __future__ import annotations

import argparse
from typing import Any

from app.cli import arguments
from app.explore.settings import DEFAULT_GENERATIONS, SCHEDULER_ENV
from model.limits import (
    LARGE_STUDY_RUNS,
    LARGE_STUDY_SIMULATED_S,
    MAX_STUDY_RUNS,
    MAX_STUDY_SIMULATED_S,
)
from model.roads.spectrum import ROAD_NAMES
from model.studies.inputs import DEFAULT_STUDY_DURATION_S, SAMPLERS
from model.studies.objectives import DEFAULT_OBJECTIVES, OBJECTIVE_METRICS, objectives_text
from model.timedomain.laws.registry import CONTROLLER_NAMES

__all__ = ["register", "add_engine_options"]


def register(sub: Any) -> None:
    """Add the ``explore`` sub-command to the ``emd-lab`` parser."""
    p = arguments.add_command(
        sub,
        "explore",
        "design study: sample parameter ranges, simulate each design on N road seeds, Pareto set",
        "Vary model parameters over ranges, simulate every design on the same N synthesised "
        "roads (the metrics of 'emd-lab sim'), report per design the mean and 95 % "
        "t-interval over the seeds and the Pareto set of the objectives. Runs on an embedded "
        "Dask cluster (one worker process per core) or an existing one (--scheduler). Writes "
        "DIR/designs.csv|.parquet, DIR/runs.csv|.parquet, DIR/pareto.html and DIR/study.json. "
        f"A study of more than {LARGE_STUDY_SIMULATED_S:,.0f} simulated seconds (designs × "
        f"seeds × duration) or {LARGE_STUDY_RUNS} runs needs --yes; above "
        f"{MAX_STUDY_SIMULATED_S:,.0f} s or {MAX_STUDY_RUNS} runs it is refused.",
    )
    _add_design_options(p)
    _add_search_options(p)
    add_engine_options(p)
    p.add_argument("--out", required=True, metavar="DIR", help="directory of the output files")


def _add_design_options(p: argparse.ArgumentParser) -> None:
    """What a design is: ranges, strategies, roads, duration; how many and which."""
    p.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="NAME=LO:HI[:log]",
        help="a parameter range in SI units (repeatable; ':log' samples uniformly in log)",
    )
    p.add_argument(
        "--strategy",
        default=None,
        metavar="NAME[,NAME...]",
        help=f"resistance law(s): {', '.join(CONTROLLER_NAMES)} (default hybrid, or the "
        "scenario's). Several, comma-separated, make the law a design variable: every sampled "
        "point is run under every law on the same road seeds, one Pareto set across them "
        "(with --optimize the law is a variable of NSGA-II)",
    )
    arguments.add_param_options(p)
    p.add_argument(
        "--road",
        default=None,
        metavar="NAME[,NAME...]",
        help=f"synthesised road class(es): {', '.join(ROAD_NAMES)} (default C, or the "
        "scenario's); several, comma-separated, are a design variable like --strategy",
    )
    arguments.add_number_option(
        p,
        "--duration",
        "S",
        f"simulated time of each run [s] (default {DEFAULT_STUDY_DURATION_S:g})",
    )
    p.add_argument(
        "--samples",
        type=int,
        default=256,
        help="points to sample (default 256; each is run under every strategy and road)",
    )
    p.add_argument(
        "--sampler",
        default="sobol",
        metavar="NAME",
        help=f"{', '.join(SAMPLERS)} (default sobol; grid: ⌊samples^(1/d)⌋ points per axis)",
    )
    p.add_argument("--seeds", type=int, default=10, help="road seeds per design (default 10)")
    p.add_argument(
        "--seed", type=int, default=0, help="root seed of the designs and the road seeds (0)"
    )


def _add_search_options(p: argparse.ArgumentParser) -> None:
    """The objectives and NSGA-II."""
    p.add_argument(
        "--objectives",
        default=objectives_text(DEFAULT_OBJECTIVES),
        metavar="LIST",
        help=f"comma-separated, of {', '.join(OBJECTIVE_METRICS)}; a leading '-' maximises "
        f"(default {objectives_text(DEFAULT_OBJECTIVES)})",
    )
    p.add_argument(
        "--optimize",
        action="store_true",
        help="search with NSGA-II instead of sampling once (population: the --samples points "
        "under every strategy and road)",
    )
    p.add_argument(
        "--generations",
        type=int,
        default=None,
        help=f"NSGA-II generations with --optimize (default {DEFAULT_GENERATIONS})",
    )


def add_engine_options(p: argparse.ArgumentParser) -> None:
    """``--workers``, ``--scheduler`` and ``--yes`` (run a large study without asking)."""
    p.add_argument("--workers", type=int, default=None, help="local worker processes (cores)")
    p.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDR",
        help=f"existing Dask scheduler, e.g. tcp://HOST:8786 (default ${SCHEDULER_ENV}, else an "
        "embedded cluster)",
    )
    p.add_argument(
        "--yes",
        action="store_true",
        help=f"run a large study (over {LARGE_STUDY_SIMULATED_S:,.0f} simulated s or "
        f"{LARGE_STUDY_RUNS} runs) without asking; over {MAX_STUDY_SIMULATED_S:,.0f} s or "
        f"{MAX_STUDY_RUNS} runs a study is refused",
    )
