"""Verdicts on the paper's conclusions C1–C10 (MODEL.md §4, v2), computed from experiment tables.

Each claim is split into its parts (C2: G_Zsu and G_Zug, each with R and with v; C5 and C7:
RI, MST, MTD; C8: least RI at α = 0.2, least MTD at α = 0.2, least MST at α = 0), and each part
gets its own verdict over the paper's operating range, plus where a wider sweep breaks it:

* :mod:`model.claims_freq` — C1–C4 from the deterministic sweeps of Figs. 4–9;
* :mod:`model.claims_time` — C5–C10 from the runs of Figs. 13–18 on independent roads;
* :mod:`model.claims_stats` — the intervals, the verdict rule (:data:`VERDICT_RULE`) and the one
  builder of a part (:func:`model.claims_stats.make_part`).
"""

from __future__ import annotations

from collections.abc import Sequence

from model.claims_freq import frequency_claims
from model.claims_stats import (
    FAILS,
    HOLDS,
    PARTLY,
    UNDECIDED,
    VERDICT_RULE,
    VERDICTS,
    Claim,
    ClaimPart,
)
from model.claims_time import time_claims
from model.paper import LI_RANGE_H, R_RANGE_OHM, Table

__all__ = [
    "Claim",
    "ClaimPart",
    "evaluate_claims",
    "claim_parts",
    "HOLDS",
    "PARTLY",
    "UNDECIDED",
    "FAILS",
    "VERDICTS",
    "VERDICT_RULE",
]


def evaluate_claims(
    sweep_r: Table,
    sweep_li: Table,
    runs: Table,
    r_range_ohm: tuple[float, float] = R_RANGE_OHM,
    li_range_h: tuple[float, float] = LI_RANGE_H,
) -> list[Claim]:
    """Judge C1–C10 from the frequency sweeps (Figs. 4–9) and the time-domain runs (13–18).

    Parameters
    ----------
    sweep_r, sweep_li : Table
        From :func:`model.paper.frequency_sweeps` (or read back from its CSV files).
    runs : Table
        From :func:`model.paper.time_comparison` (or its CSV file).
    r_range_ohm, li_range_h : (float, float)
        The operating range of R [Ω] and L_i [H] the frequency-domain verdicts are judged on.

    Returns
    -------
    list of Claim
        C1 … C10 in order, each with its parts.
    """
    return [
        *frequency_claims(sweep_r, sweep_li, r_range_ohm, li_range_h),
        *time_claims(runs),
    ]


def claim_parts(claims: Sequence[Claim]) -> list[ClaimPart]:
    """Every part of ``claims``, in order (one row each in the claims table)."""
    return [part for claim in claims for part in claim.parts]
