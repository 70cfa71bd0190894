"""PEMSS: the paper's passive EMD, a fixed circuit resistance R (paper Section 2)."""

from __future__ import annotations

from model.params import SuspensionParams
from model.timedomain.laws.spec import LawSpec

__all__ = ["LAW"]


def _constants(params: SuspensionParams) -> tuple[float, ...]:
    return (params.R,)


LAW = LawSpec(
    name="passive",
    kind=0,
    label="PEMSS, fixed R (the paper's passive EMD)",
    short_label="PEMSS",
    reads=frozenset({"R"}),
    constants=_constants,
    colour="#7f7f7f",
    paper_equation="fixed R",
    switches=False,
)
