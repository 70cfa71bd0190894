"""Which resistance laws the dashboard simulates, and which of them are the paper's.

The model may hold more laws than the paper's three (docs/model.md §3c); the time domain
simulates the paper's three and the animated one if it is another, so that a slider move costs
at most four runs, not one per law.
"""

from __future__ import annotations

from model.timedomain.laws.registry import LAWS, law_named

__all__ = ["paper_laws", "time_laws", "paper_equation"]


def paper_laws() -> tuple[str, ...]:
    """The paper's resistance laws (PEMSS, SAEMSS-A, SAEMSS-B as printed), in their order
    (:attr:`model.timedomain.laws.spec.LawSpec.paper`)."""
    return tuple(law.name for law in LAWS if law.paper)


def time_laws(selected: str) -> tuple[str, ...]:
    """The laws the time domain simulates: the paper's three, and ``selected`` (the animated
    one) if it is another — not every law on every slider move."""
    paper = paper_laws()
    return paper if selected in paper else (*paper, selected)


def paper_equation(name: str) -> str | None:
    """Where the paper gives the law ``name`` ("Eq. 19 as printed", …), or None if it does not."""
    return law_named(name).paper_equation or None
