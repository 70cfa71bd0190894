"""Options of ``emd-lab strategies`` (run by :func:`app.cli.strategies.run_strategies`)."""

from __future__ import annotations

from typing import Any

from app.cli import arguments
from app.cli.options.explore import add_engine_options
from model.roads.spectrum import ROAD_NAMES
from model.studies.inputs import (
    DEFAULT_PASSIVE_POINTS,
    DEFAULT_TABLE_DURATION_S,
    HYBRID_ALPHAS,
    MAX_PASSIVE_POINTS,
    MIN_PASSIVE_POINTS,
    MIN_TABLE_SEEDS,
    PAPER_R_OHM,
    PASSIVE_CURVE_R_OHM,
)
from model.timedomain.laws.registry import CONTROLLER_NAMES

__all__ = ["register", "RECOMMENDED_SEEDS"]

RECOMMENDED_SEEDS = 10
"""Road seeds docs/model.md §6 asks for (the default)."""


def _entries_help() -> str:
    others = [n for n in CONTROLLER_NAMES if n not in ("passive", "hybrid")]
    alphas = ", ".join(f"hybrid:alpha={a:g}" for a in HYBRID_ALPHAS)
    lo, hi = PASSIVE_CURVE_R_OHM
    return (
        f"Entries: passive (the PEMSS at the paper's R = {PAPER_R_OHM:g} Ω); {alphas} (the "
        "on-off hybrid law at that α: 'hybrid:alpha=0.2' is the same run as 'emd-lab sim "
        "--controller hybrid --set alpha=0.2'); "
        + ", ".join(others)
        + f" (with the base parameters); and the passive curve passive:R=… at --points "
        f"log-spaced R over {lo:g}–{hi:g} Ω (the dashboard's R slider)."
    )


def register(sub: Any) -> None:
    """Add the ``strategies`` sub-command to the ``emd-lab`` parser."""
    p = arguments.add_command(
        sub,
        "strategies",
        "strategy table: every resistance law and the passive EMD over R on the same road seeds",
        "Simulate every strategy and the passive EMD swept over R on one synthesised road "
        "class and speed, all on the same N road seeds (derived from --seed as in 'emd-lab "
        "explore'), and report per entry the mean and 95 % t-interval over the seeds of RI "
        "(comfort), r.m.s. tyre deflection (road holding), harvested energy ½ c_cap E², mean "
        "power and every other metric of 'emd-lab sim'. "
        + _entries_help()
        + " Runs on the Dask engine of 'emd-lab explore'. Writes DIR/strategies.csv|.parquet, "
        "DIR/runs.csv|.parquet (a row per run: an 'emd-lab sim' command with --duration), "
        "DIR/strategies.html (comfort against road holding) and DIR/strategies.json.",
    )
    p.add_argument(
        "--road",
        default=None,
        metavar="CLASS",
        help=f"synthesised road: {', '.join(ROAD_NAMES)} (default C, or the scenario's)",
    )
    arguments.add_param_options(p)
    arguments.add_number_option(
        p,
        "--duration",
        "S",
        f"simulated time of each run [s] (default {DEFAULT_TABLE_DURATION_S:g})",
    )
    p.add_argument(
        "--seeds",
        type=int,
        default=RECOMMENDED_SEEDS,
        help=f"road seeds every entry runs on (default {RECOMMENDED_SEEDS}, as docs/model.md §6 "
        f"asks; at least {MIN_TABLE_SEEDS})",
    )
    p.add_argument("--seed", type=int, default=0, help="root seed of the road seeds (default 0)")
    p.add_argument(
        "--points",
        type=int,
        default=DEFAULT_PASSIVE_POINTS,
        help=f"R values of the passive curve ({MIN_PASSIVE_POINTS} … {MAX_PASSIVE_POINTS}, "
        f"default {DEFAULT_PASSIVE_POINTS})",
    )
    add_engine_options(p)
    p.add_argument("--out", required=True, metavar="DIR", help="directory of the output files")
