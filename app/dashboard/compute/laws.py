"""Which resistance laws the dashboard simulates, and which of them are the paper's.

The model may hold more laws than the paper's three (docs/model.md §3c); the time domain
simulates the paper's three and the animated one if it is another, so that a slider move costs
at most four runs, not one per law.
"""

from __future__ import annotations

from collections.abc import Mapping

from model.timedomain import controllers
from model.timedomain.controllers import CONTROLLER_NAMES

__all__ = ["paper_laws", "time_laws", "paper_equation"]

_PAPER_EQUATIONS = {"passive": "fixed R", "hybrid": "Eq. 17–18", "skyhook": "Eq. 19 as printed"}


def paper_laws() -> tuple[str, ...]:
    """The paper's resistance laws (PEMSS, SAEMSS-A, SAEMSS-B as printed), in their order.

    From :data:`model.timedomain.controllers.PAPER_LAWS` (law → whether it is the paper's)
    where the model has it, else the three laws the model had from the start.
    """
    laws = getattr(controllers, "PAPER_LAWS", None)
    if laws is None:
        return tuple(n for n in CONTROLLER_NAMES if n in _PAPER_EQUATIONS)
    if isinstance(laws, Mapping):
        return tuple(n for n in CONTROLLER_NAMES if laws.get(n))
    return tuple(n for n in CONTROLLER_NAMES if n in laws)


def time_laws(selected: str) -> tuple[str, ...]:
    """The laws the time domain simulates: the paper's three, and ``selected`` (the animated
    one) if it is another — not every law on every slider move."""
    paper = paper_laws()
    return paper if selected in paper else (*paper, selected)


def paper_equation(name: str) -> str | None:
    """Where the paper gives the law ``name`` ("Eq. 19 as printed", …), or None if it does not."""
    return _PAPER_EQUATIONS.get(name) if name in paper_laws() else None
