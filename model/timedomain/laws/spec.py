"""What a resistance law is, as the rest of the lab reads it (:class:`LawSpec`).

Light on purpose (no numba, no python-control at import): the command line lists the laws and
the page greys out the controls a law does not read without loading the compiled kernel.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from model.params import SuspensionParams

__all__ = ["LAW_PARAMETERS", "LawSpec"]

LAW_PARAMETERS: frozenset[str] = frozenset(
    {"R", "alpha", "R_c", "R_min", "R_max", "f_cross", "lqr_q_tyre", "lqr_q_travel", "lqr_r_force"}
)
"""The parameters of :class:`~model.params.SuspensionParams` that belong to the laws: every law
reads some of them and ignores the others (the suspension's parameters every law reads)."""


@dataclass(frozen=True)
class LawSpec:
    """One resistance law R(t) of the EMD circuit (docs/model.md §3c).

    Attributes
    ----------
    name : str
        The name a user types (``--controller``, scenario files, tables); stable.
    kind : int
        The law's number in the compiled kernel (its branches in
        :mod:`model.timedomain.switching`, :mod:`model.timedomain.step` and
        :mod:`model.timedomain.sliding` are chosen by it).
    label : str
        Descriptive name, saying whether the law is the paper's.
    short_label : str
        Legends, table headers, file names.
    reads : frozenset of str
        The law's parameters (of :data:`LAW_PARAMETERS`) it reads; the others are ignored:
        runs that differ only there are equal, the page greys their controls out, and ranges
        tying them (R_min < R_c < R_max) are checked only for the laws that read them.
    constants : callable
        ``constants(params)`` → the law's constants as the compiled loop takes them
        ((p0, R_min, R_max, signal row of 9) or fewer; :mod:`model.timedomain.controllers`).
    colour : str
        Colour of the law's curves on the page (CSS hex).
    paper_equation : str
        Where the paper states the law (e.g. ``"Eq. 17–18"``); empty for a law beyond it.
    switches : bool
        Whether R switches (every law but a fixed R): the step is then kept below the coil's
        time constant L_i/R_max (:func:`model.timedomain.simulate.default_time_step`).
    coil_fraction : float
        The step as a fraction of that time constant (1: the time constant itself).
    """

    name: str
    kind: int
    label: str
    short_label: str
    reads: frozenset[str]
    constants: Callable[[SuspensionParams], tuple[float, ...]]
    colour: str
    paper_equation: str = ""
    switches: bool = True
    coil_fraction: float = 1.0

    def __post_init__(self) -> None:
        unknown = self.reads - LAW_PARAMETERS
        if unknown:
            raise ValueError(f"law {self.name!r} reads unknown parameters {sorted(unknown)}")

    @property
    def paper(self) -> bool:
        """Whether the law is one of the paper's (Section 3)."""
        return bool(self.paper_equation)

    @property
    def ignores(self) -> frozenset[str]:
        """The law parameters this law does not read."""
        return LAW_PARAMETERS - self.reads
