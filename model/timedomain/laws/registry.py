"""The registry of the resistance laws (:data:`LAWS`), one module each in this package.

A law's module holds what the law is (:class:`~model.timedomain.laws.spec.LawSpec`): its name
and labels, the parameters it reads, its constants, colour and step; everything else that
lists the laws — the command line's choices, scenario files, studies, the strategy table, the
page's menu and colours, the docs — reads :data:`LAWS`. Adding a law: docs/adding-a-law.md.

Imports no numba: the command line lists the laws without loading the kernel.
"""

from __future__ import annotations

from model.timedomain.laws import add, hybrid, lqr, passive, sh_add, skyhook, skyhook_physical
from model.timedomain.laws.spec import LAW_PARAMETERS, LawSpec

__all__ = [
    "LAWS",
    "LAW_PARAMETERS",
    "LawSpec",
    "law_named",
    "CONTROLLER_NAMES",
    "CONTROLLER_LABELS",
    "CONTROLLER_SHORT_LABELS",
    "PAPER_LAWS",
]

LAWS: tuple[LawSpec, ...] = (
    passive.LAW,
    hybrid.LAW,
    skyhook.LAW,
    skyhook_physical.LAW,
    add.LAW,
    sh_add.LAW,
    lqr.LAW,
)
"""Every law, the paper's three first; a law's :attr:`~LawSpec.kind` is its place here."""

_BY_NAME: dict[str, LawSpec] = {law.name: law for law in LAWS}
CONTROLLER_NAMES: tuple[str, ...] = tuple(_BY_NAME)
"""The laws' names, the paper's three first (stable: the UI, files and claims use them)."""
CONTROLLER_LABELS: dict[str, str] = {law.name: law.label for law in LAWS}
"""Law name → descriptive name, saying whether the law is the paper's."""
CONTROLLER_SHORT_LABELS: dict[str, str] = {law.name: law.short_label for law in LAWS}
"""Law name → short name (legends, table headers, file names)."""
PAPER_LAWS: dict[str, bool] = {law.name: law.paper for law in LAWS}
"""Law name → whether the law is one of the paper's (Section 3)."""


def law_named(name: str) -> LawSpec:
    """The law called ``name`` (case and surrounding spaces ignored).

    Raises
    ------
    ValueError
        For an unknown name, listing the allowed ones.
    """
    law = _BY_NAME.get(name.strip().lower()) if isinstance(name, str) else None
    if law is None:
        raise ValueError(f"unknown controller {name!r}; allowed: {', '.join(CONTROLLER_NAMES)}")
    return law
