"""Options of ``emd-lab sim`` (run by :func:`app.cli.sim.run_sim`)."""

from __future__ import annotations

from typing import Any

from app.cli import arguments
from model.defaults import DEFAULT_DURATION_S, SYNTHESISED_SETTLE_S
from model.roads.events import EVENT_KINDS
from model.roads.spectrum import ROAD_NAMES
from model.timedomain.convergence import CAUTION_LIMIT
from model.timedomain.laws.registry import CONTROLLER_LABELS, CONTROLLER_NAMES
from model.timedomain.timeseries import OUT_COLUMNS

__all__ = ["register"]


def register(sub: Any) -> None:
    """Add the ``sim`` sub-command to the ``emd-lab`` parser."""
    p = arguments.add_command(
        sub,
        "sim",
        "time-domain simulation of the semi-active EMD suspension (paper Section 3)",
        "Simulate the modified EMD suspension (series spring k_a, EMD mass, regenerating "
        "circuit with capacitor) over a road profile and report RI, MST, MTD, the final "
        "capacitor voltage and the energy balance.",
    )
    p.add_argument(
        "--controller",
        default=None,
        metavar="NAME",
        help="resistance law: "
        + ", ".join(f"{n} = {CONTROLLER_LABELS[n]}" for n in CONTROLLER_NAMES)
        + " (default passive, or the scenario's)",
    )
    arguments.add_param_options(p)
    p.add_argument(
        "--road",
        default=None,
        metavar="NAME|EVENT|PATH.csv",
        help=f"road: {', '.join(ROAD_NAMES)} (ISO 8608 synthesis with --seed); an event "
        "road KIND[:KEY=VALUE,...], every key optional, in m: "
        + "; ".join(
            f"{kind} ({', '.join(f'{key}={v:g}' for key, v in keys.items())})"
            for kind, keys in EVENT_KINDS.items()
        )
        + "; or a CSV file with header distance_m,elevation_m or time_s,elevation_m "
        "(default C, or the scenario's)",
    )
    arguments.add_number_option(
        p,
        "--duration",
        "S",
        f"simulated time [s] (default {DEFAULT_DURATION_S:g}, or the CSV's length)",
    )
    p.add_argument(
        "--seed", type=int, default=None, help="seed of the synthesised road (default 0)"
    )
    arguments.add_number_option(
        p, "--settle", "S", "settling time excluded from RI, MST, MTD [s] (default "
        f"{SYNTHESISED_SETTLE_S:g} on a synthesised road, 0 on a CSV road)",
    )  # fmt: skip
    p.add_argument(
        "--verify",
        action="store_true",
        # argparse %-formats help texts: the percent sign doubled
        help="rerun at half the time step and report each metric's relative change "
        f'(JSON: "convergence"); above {CAUTION_LIMIT:.0%}% the run has no converged answer; '
        'and what the integrator did (JSON: "integrator": switches located, of the law and of '
        "the circuit, switches taken at a step's end, held steps)",
    )
    p.add_argument(
        "--out",
        metavar="PATH.csv",
        help="write the time series as CSV: " + ", ".join(OUT_COLUMNS),
    )
