"""SAEMSS-A: the paper's on-off hybrid law, Eq. 17–18.

R = α R_s + (1 − α) R_g, R_s = R_min if ż_s ż_su ≥ 0 else R_max (skyhook part), R_g = R_min if
−ż_u ż_su ≥ 0 else R_max (groundhook part); compiled as
:func:`model.timedomain.controllers.hybrid_resistance`.
"""

from __future__ import annotations

from model.params import SuspensionParams
from model.timedomain.laws.rows import limits
from model.timedomain.laws.spec import LawSpec

__all__ = ["LAW"]


def _constants(params: SuspensionParams) -> tuple[float, ...]:
    return (params.alpha, *limits(params))


LAW = LawSpec(
    name="hybrid",
    kind=1,
    label="SAEMSS-A on-off hybrid, Eq. 17–18 (the paper's)",
    short_label="SAEMSS-A",
    reads=frozenset({"alpha", "R_min", "R_max"}),
    constants=_constants,
    colour="#1f77b4",
    paper_equation="Eq. 17–18",
)
