"""``emd-lab reproduce``: regenerate the paper's Figs. 4–9 and 13–18 and judge its claims."""

from __future__ import annotations

import argparse
import os
from typing import Any

from app.cli import common
from app.paper.report import reproduce

__all__ = ["register"]


def register(sub: Any) -> None:
    """Add the ``reproduce`` sub-command to the ``emd-lab`` parser."""
    p = common.add_command(
        sub,
        "reproduce",
        "regenerate the paper's figures (HTML, PNG, CSV) and a claims report",
        "Compute the data of Figs. 4–9 (PEMSS sweeps over R and L_i on the smooth highway) "
        "and Figs. 13–18 (PEMSS, SAEMSS-A for α = 0 … 1, SAEMSS-B on ISO B, C, D at 36 and "
        "72 km/h, 3 seeds each); write figNN.html/.png/.csv, runs.csv and claims.md.",
    )
    p.add_argument("--out", default="reproduce-out", metavar="DIR", help="output folder")
    p.add_argument(
        "--quick",
        action="store_true",
        help="coarser sweeps and 6 s records (every condition and seed kept)",
    )
    p.set_defaults(handler=_run)


def _run(args: argparse.Namespace) -> int:
    try:
        os.makedirs(args.out, exist_ok=True)
    except OSError as exc:
        raise common.UsageError(f"--out {args.out!r}: {exc.strerror}") from None
    reproduce(args.out, quick=args.quick)
    return 0
