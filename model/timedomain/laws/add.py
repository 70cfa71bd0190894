"""ADD, the acceleration-driven damper (Savaresi et al. 2005; not in the paper).

R = R_min if z̈_s v_su > 0, else R_max; z̈_s from its linear row (:mod:`.rows`); compiled as
:func:`model.timedomain.controllers.add_resistance`. Its step is half the coil's time constant
(it slides along z̈_s v_su = 0; docs/model.md §3c).
"""

from __future__ import annotations

from model.params import SuspensionParams
from model.timedomain.laws.rows import body_acceleration_row, limits
from model.timedomain.laws.spec import LawSpec

__all__ = ["ACCELERATION_LAW_COIL_FRACTION", "LAW"]

ACCELERATION_LAW_COIL_FRACTION = 0.5
"""The step of ADD and SH-ADD as a fraction of the coil time constant L_i/R_max
(:mod:`model.timedomain.simulate`'s docstring)."""


def _constants(params: SuspensionParams) -> tuple[float, ...]:
    return (0.0, *limits(params), *body_acceleration_row(params))


LAW = LawSpec(
    name="add",
    kind=4,
    label="ADD, acceleration-driven (Savaresi 2005; not in the paper)",
    short_label="ADD",
    reads=frozenset({"R_min", "R_max"}),
    constants=_constants,
    colour="#8c564b",
    coil_fraction=ACCELERATION_LAW_COIL_FRACTION,
)
