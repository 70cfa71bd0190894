"""The physical continuous skyhook (not in the paper; docs/model.md §3c).

The inverse of Eq. 19's ratio: if ż_s v_su > 0, R = min(R_max, max(R_c v_su/ż_s, R_min)), else
R_max; compiled as :func:`model.timedomain.controllers.skyhook_physical_resistance`.
"""

from __future__ import annotations

from model.timedomain.laws import skyhook
from model.timedomain.laws.spec import LawSpec

__all__ = ["LAW"]

LAW = LawSpec(
    name="skyhook-physical",
    kind=3,
    label="physical continuous skyhook (not in the paper)",
    short_label="Skyhook-phys",
    reads=skyhook.LAW.reads,
    constants=skyhook.constants,
    colour="#9467bd",
)
