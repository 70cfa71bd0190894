"""SH-ADD, the mixed skyhook–ADD law (Savaresi & Spelta 2007; not in the paper).

Two-state skyhook below the crossover f_cross, ADD above it, the selector ż_s² − a² z̈_s² with
a = 1/(2π f_cross) [s]; compiled as :func:`model.timedomain.controllers.sh_add_resistance`.
"""

from __future__ import annotations

import math

from model.params import SuspensionParams
from model.timedomain.laws.add import ACCELERATION_LAW_COIL_FRACTION
from model.timedomain.laws.rows import body_acceleration_row, limits
from model.timedomain.laws.spec import LawSpec

__all__ = ["LAW"]


def _constants(params: SuspensionParams) -> tuple[float, ...]:
    a_s = 1.0 / (2.0 * math.pi * params.f_cross)
    return (a_s, *limits(params), *body_acceleration_row(params))


LAW = LawSpec(
    name="sh-add",
    kind=5,
    label="SH-ADD, mixed skyhook–ADD (Savaresi & Spelta 2007; not in the paper)",
    short_label="SH-ADD",
    reads=frozenset({"R_min", "R_max", "f_cross"}),
    constants=_constants,
    colour="#e377c2",
    coil_fraction=ACCELERATION_LAW_COIL_FRACTION,
)
