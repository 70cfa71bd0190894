"""The configurations of the paper's time-domain comparison (Figs. 13–18, docs/model.md §4).

Each is a control law of :mod:`model.timedomain.controllers` with a few parameters set on the
paper's; adding a configuration is one entry of :data:`CONFIGURATIONS`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # annotations only: the plan and `emd-lab reproduce --help` quote these names
    from model.scenario import Scenario

__all__ = [
    "Configuration",
    "CONFIGURATIONS",
    "CONFIGS",
    "PAPER_CONFIGS",
    "ALPHA_CONFIGS",
    "SKYHOOK_CONFIGS",
    "PHYSICAL_SKYHOOK",
    "config_label",
    "config_scenario",
]


@dataclass(frozen=True)
class Configuration:
    """One configuration of the time-domain comparison: a control law and its settings.

    Attributes
    ----------
    name : str
        Its name in the runs table (``"PEMSS"``, ``"A alpha=0.2"``, ``"B"``, …).
    label : str
        Its name in the claims' text (``"PEMSS"``, ``"α = 0.2"``, ``"B"``, …).
    controller : str
        A name of :data:`model.timedomain.laws.registry.CONTROLLER_NAMES`.
    changes : tuple of (str, float)
        Parameters set on the paper's (``SuspensionParams`` fields, SI units).
    """

    name: str
    label: str
    controller: str
    changes: tuple[tuple[str, float], ...] = ()

    @property
    def alpha(self) -> float:
        """The hybrid law's α, NaN for the other laws."""
        return (
            dict(self.changes).get("alpha", math.nan) if self.controller == "hybrid" else math.nan
        )


PHYSICAL_SKYHOOK = "skyhook-physical"
"""The physical skyhook law (docs/model.md §3c); the paper's Eq. 19 as printed is ``skyhook``."""
CONFIGURATIONS: tuple[Configuration, ...] = (
    Configuration("PEMSS", "PEMSS", "passive", (("R", 5.5),)),
    *(
        Configuration(f"A alpha={a:.1f}", f"α = {a:g}", "hybrid", (("alpha", a),))
        for a in (0.0, 0.2, 0.4, 0.6, 0.8, 1.0)
    ),
    Configuration("B", "B", "skyhook"),
    Configuration("B physical", "B physical", PHYSICAL_SKYHOOK),
)
"""Configurations of Figs. 13–16: the passive EMD (R = 5.5 Ω), SAEMSS-A for α = 0 … 1,
SAEMSS-B (Eq. 19 as printed) and the physical skyhook with R_c (docs/model.md §3c, not in the
paper: judged beside Eq. 19 in C7 and C9)."""
CONFIGS: tuple[str, ...] = tuple(c.name for c in CONFIGURATIONS)
"""Names of :data:`CONFIGURATIONS`, in order."""
PAPER_CONFIGS: tuple[str, ...] = CONFIGS[:-1]
"""The paper's eight configurations (Figs. 13–18)."""
ALPHA_CONFIGS: tuple[str, ...] = tuple(c for c in CONFIGS if c.startswith("A "))
"""The SAEMSS-A configurations, α = 0, 0.2, …, 1."""
SKYHOOK_CONFIGS: tuple[str, ...] = ("B", "B physical")
"""The skyhook configurations C7 and C9 are judged with: Eq. 19 as printed, the physical law."""


_BY_NAME = {c.name: c for c in CONFIGURATIONS}


def config_label(config: str) -> str:
    """The name of configuration ``config`` in the claims' text (``"α = 0.2"``, ``"B"``)."""
    return _BY_NAME[config].label


def config_scenario(config: str, base: Scenario) -> tuple[Scenario, float]:
    """The run of configuration ``config`` of :data:`CONFIGS` on ``base``'s road, and its α.

    Raises
    ------
    ValueError
        For a name not in :data:`CONFIGS`.
    """
    if config not in _BY_NAME:
        raise ValueError(f"unknown configuration {config!r}; allowed: {', '.join(CONFIGS)}")
    c = _BY_NAME[config]
    params = base.params.replace(**dict(c.changes)) if c.changes else base.params
    return base.replace(controller=c.controller, params=params), c.alpha
