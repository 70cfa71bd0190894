"""The clipped LQR force, realised by R (not in the paper; :mod:`model.timedomain.lqr`).

R = Φ²|v_sE|/|u*| clipped to [R_min, R_max] where u* opposes v_sE, else R_max; u* from its
linear row (the LQR gain); compiled as :func:`model.timedomain.controllers.lqr_resistance`.
"""

from __future__ import annotations

from model.params import SuspensionParams
from model.timedomain.laws.rows import limits
from model.timedomain.laws.spec import LawSpec
from model.timedomain.lqr import lqr_force_row

__all__ = ["LAW"]


def _constants(params: SuspensionParams) -> tuple[float, ...]:
    return (params.phi, *limits(params), *lqr_force_row(params))


LAW = LawSpec(
    name="lqr",
    kind=6,
    label="clipped LQR force, realised by R (not in the paper)",
    short_label="LQR",
    reads=frozenset({"R_min", "R_max", "lqr_q_tyre", "lqr_q_travel", "lqr_r_force"}),
    constants=_constants,
    colour="#17becf",
)
