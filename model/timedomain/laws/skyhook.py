"""SAEMSS-B: the paper's continuous skyhook law, Eq. 19 as printed.

If ż_s ż_su ≥ 0, R = min(R_max, max(R_c ż_s/ż_su, R_min)), else R_max; compiled as
:func:`model.timedomain.controllers.skyhook_resistance`.
"""

from __future__ import annotations

from model.params import SuspensionParams
from model.timedomain.laws.rows import limits
from model.timedomain.laws.spec import LawSpec

__all__ = ["LAW", "constants"]


def constants(params: SuspensionParams) -> tuple[float, ...]:
    """(R_c, R_min, R_max) [Ω]: the constants of both skyhook laws."""
    return (params.R_c, *limits(params))


LAW = LawSpec(
    name="skyhook",
    kind=2,
    label="SAEMSS-B continuous skyhook, Eq. 19 as printed",
    short_label="SAEMSS-B",
    reads=frozenset({"R_c", "R_min", "R_max"}),
    constants=constants,
    colour="#d62728",
    paper_equation="Eq. 19 as printed",
)
