"""Resistance laws R(t) of the EMD circuit: the paper's passive, on-off hybrid (Eq. 17–18) and
continuous skyhook (Eq. 19, as printed), and four laws beyond the paper (docs/model.md §3c):
the physical skyhook, ADD, SH-ADD and a clipped LQR.

Each law is one compiled scalar function, callable from Python; the simulation loop follows
the same conditions through :mod:`model.timedomain.switching` (tests check that the two agree).
In the laws v_su = ż_su = ż_s − ż_u, as printed; R_min gives the most damping (c ≈ Φ²/R).

The acceleration-driven laws and the LQR law need a *signal* beyond the velocities: the body
acceleration z̈_s or the optimal force u*, both linear in the state x = (z_s, z_EMD, z_u, ż_s,
ż_EMD, ż_u, i, E, z_g). A law's constants therefore carry the signal's row of coefficients
(:data:`N_LAW` floats in all): (p0, R_min, R_max, g_0 … g_8), signal = g·x.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numba import njit

from model.params import SuspensionParams
from model.timedomain.laws.registry import (
    CONTROLLER_LABELS,
    CONTROLLER_NAMES,
    CONTROLLER_SHORT_LABELS,
    LAWS,
    PAPER_LAWS,
    add,
    hybrid,
    law_named,
    lqr,
    passive,
    sh_add,
    skyhook,
    skyhook_physical,
)
from model.timedomain.laws.rows import body_acceleration_row

__all__ = [
    "CONTROLLER_NAMES",
    "CONTROLLER_LABELS",
    "CONTROLLER_SHORT_LABELS",
    "PAPER_LAWS",
    "IGNORED_PARAMS",
    "check_law_params",
    "N_LAW",
    "Law",
    "Controller",
    "PASSIVE",
    "HYBRID",
    "SKYHOOK",
    "SKYHOOK_PHYSICAL",
    "ADD",
    "SH_ADD",
    "LQR",
    "body_acceleration_row",
    "controller_from_name",
    "passive_resistance",
    "hybrid_resistance",
    "skyhook_resistance",
    "skyhook_physical_resistance",
    "add_resistance",
    "sh_add_resistance",
    "lqr_resistance",
    "controller_resistance",
    "law_signal",
]

# The kinds, constants to the compiled code (numba freezes module globals)
PASSIVE, HYBRID, SKYHOOK = passive.LAW.kind, hybrid.LAW.kind, skyhook.LAW.kind
SKYHOOK_PHYSICAL, ADD, SH_ADD, LQR = (
    skyhook_physical.LAW.kind,
    add.LAW.kind,
    sh_add.LAW.kind,
    lqr.LAW.kind,
)
N_LAW = 12
"""Constants of a law as the compiled loop takes them: (p0, R_min, R_max, signal row of 9)."""
# The same as a tuple (Controller.coeff_array; arrays passed around compiled code cost refcounts)
Law = tuple[float, float, float, float, float, float, float, float, float, float, float, float]

IGNORED_PARAMS: dict[str, frozenset[str]] = {law.name: law.ignores for law in LAWS}
"""Parameters each resistance law does not use: runs that differ only there are equal
(:attr:`model.timedomain.laws.spec.LawSpec.reads`)."""


def check_law_params(name: str, params: SuspensionParams) -> None:
    """Check the ranges tying parameters together (R_min < R_max, R_min < R_c < R_max) for
    the parameters the law ``name`` reads only (:meth:`SuspensionParams.check_coupled`).

    Raises
    ------
    ValueError
        For an unknown law (the allowed ones listed) or a range the law's parameters break.
    """
    law = law_named(name)
    params.check_coupled(law.reads, law.name)


@njit(cache=True)
def passive_resistance(r_fixed: float) -> float:
    """PEMSS: the resistance is fixed, R [Ω]."""
    return r_fixed


@njit(cache=True)
def hybrid_resistance(
    zs_dot: float, zu_dot: float, alpha: float, r_min: float, r_max: float
) -> float:
    """SAEMSS-A on-off hybrid law, Eq. 17–18 [Ω].

    R = α R_s + (1 − α) R_g with R_s = R_min if ż_s ż_su ≥ 0 else R_max (skyhook part) and
    R_g = R_min if −ż_u ż_su ≥ 0 else R_max (groundhook part); ż_su = ż_s − ż_u [m/s].
    """
    zsu_dot = zs_dot - zu_dot
    r_sky = r_min if zs_dot * zsu_dot >= 0.0 else r_max
    r_ground = r_min if -zu_dot * zsu_dot >= 0.0 else r_max
    return alpha * r_sky + (1.0 - alpha) * r_ground


@njit(cache=True)
def skyhook_resistance(
    zs_dot: float, zu_dot: float, r_c: float, r_min: float, r_max: float
) -> float:
    """SAEMSS-B continuous skyhook law, Eq. 19 as printed [Ω].

    If ż_s ż_su ≥ 0: R = min(R_max, max(R_c ż_s / ż_su, R_min)); else R = R_max. Where
    ż_su = 0 the ratio is undefined and R = R_max (docs/model.md §3).
    """
    zsu_dot = zs_dot - zu_dot
    if zsu_dot == 0.0 or zs_dot * zsu_dot < 0.0:
        return r_max
    return min(r_max, max(r_c * zs_dot / zsu_dot, r_min))


@njit(cache=True)
def skyhook_physical_resistance(
    zs_dot: float, zu_dot: float, r_c: float, r_min: float, r_max: float
) -> float:
    """Physical continuous skyhook (not in the paper; docs/model.md §3c) [Ω].

    Skyhook wants the damping Φ²/R to follow c_sky ż_s/v_su, so R = R_c v_su/ż_s — the
    inverse of Eq. 19's ratio: if ż_s v_su > 0, R = min(R_max, max(R_c v_su/ż_s, R_min)),
    else R_max (v_su = ż_s − ż_u [m/s]).
    """
    zsu_dot = zs_dot - zu_dot
    if not zs_dot * zsu_dot > 0.0:
        return r_max
    return min(r_max, max(r_c * zsu_dot / zs_dot, r_min))


@njit(cache=True)
def add_resistance(
    zs_acc: float, zs_dot: float, zu_dot: float, r_min: float, r_max: float
) -> float:
    """ADD, acceleration-driven damper (Savaresi et al. 2005; not in the paper) [Ω].

    R = R_min (most damping) if z̈_s v_su > 0, else R_max; z̈_s [m/s²], v_su = ż_s − ż_u [m/s].
    The damper force −c v_su then opposes the body's acceleration whenever it can.
    """
    return r_min if zs_acc * (zs_dot - zu_dot) > 0.0 else r_max


@njit(cache=True)
def sh_add_resistance(
    zs_acc: float, zs_dot: float, zu_dot: float, a_s: float, r_min: float, r_max: float
) -> float:
    """SH-ADD, mixed skyhook–ADD (Savaresi & Spelta 2007; not in the paper) [Ω].

    With a = 1/(2π f_cross) [s]: R = R_min if (ż_s² − a² z̈_s² ≤ 0 and z̈_s v_su > 0) or
    (ż_s² − a² z̈_s² > 0 and ż_s v_su > 0), else R_max. Below the crossover the body velocity
    dominates and the law is two-state skyhook; above it acceleration dominates and it is ADD.

    Checked against the 2007 paper's one-sensor SH-ADD rule as recalled (no copy of the paper is
    in this repository): the damper is at c_max — here R_min — under exactly these two
    conditions and at c_min (R_max) otherwise; the selector compares ż_s² with α² z̈_s², α the
    inverse crossover pulsation, so a = α; the tie ż_s² = a² z̈_s² goes to the ADD branch, as
    docs/model.md §3c writes it (a set of measure zero). ż_s² − a² z̈_s² is evaluated as
    (ż_s − a z̈_s)(ż_s + a z̈_s), the product of the two switching functions the loop locates.
    """
    zsu_dot = zs_dot - zu_dot
    selector = (zs_dot - a_s * zs_acc) * (zs_dot + a_s * zs_acc)
    on = zs_acc * zsu_dot > 0.0 if selector <= 0.0 else zs_dot * zsu_dot > 0.0
    return r_min if on else r_max


@njit(cache=True)
def lqr_resistance(force_n: float, v_se: float, phi: float, r_min: float, r_max: float) -> float:
    """Clipped LQR (not in the paper; :mod:`model.timedomain.lqr`) [Ω].

    The EMD realises the optimal force u* [N] (on the body, between body and EMD mass) where
    it can: if u* opposes v_sE = ż_s − ż_EMD [m/s] (the damper only takes power),
    R = Φ²|v_sE|/|u*| clipped to [R_min, R_max] (the quasi-static force −Φ²v_sE/R is then
    u*); else R_max. Φ [N/A].
    """
    if not force_n * v_se < 0.0:
        return r_max
    return min(r_max, max(phi * phi * abs(v_se) / abs(force_n), r_min))


@njit(cache=True, error_model="numpy", inline="always")
def law_signal(law: Law, x: tuple[float, ...]) -> float:
    """The law's signal g·x at x = (z_s, …, z_g) (z̈_s [m/s²] for ADD and SH-ADD, u* [N] for
    LQR; module docstring)."""
    return (
        law[3] * x[0] + law[4] * x[1] + law[5] * x[2] + law[6] * x[3] + law[7] * x[4]
        + law[8] * x[5] + law[9] * x[6] + law[10] * x[7] + law[11] * x[8]
    )  # fmt: skip


@njit(cache=True)
def controller_resistance(kind: int, coeffs: np.ndarray, x: np.ndarray) -> float:
    """R [Ω] of the law ``kind`` with its ``coeffs`` (N_LAW) at x = (z_s, z_EMD, z_u [m],
    ż_s, ż_EMD, ż_u [m/s], i [A], E [V], z_g [m])."""
    vs, ve, vu = x[3], x[4], x[5]
    if kind == PASSIVE:
        return passive_resistance(coeffs[0])
    if kind == HYBRID:
        return hybrid_resistance(vs, vu, coeffs[0], coeffs[1], coeffs[2])
    if kind == SKYHOOK:
        return skyhook_resistance(vs, vu, coeffs[0], coeffs[1], coeffs[2])
    if kind == SKYHOOK_PHYSICAL:
        return skyhook_physical_resistance(vs, vu, coeffs[0], coeffs[1], coeffs[2])
    signal = 0.0
    for k in range(9):
        signal += coeffs[3 + k] * x[k]
    if kind == ADD:
        return add_resistance(signal, vs, vu, coeffs[1], coeffs[2])
    if kind == SH_ADD:
        return sh_add_resistance(signal, vs, vu, coeffs[0], coeffs[1], coeffs[2])
    return lqr_resistance(signal, vs - ve, coeffs[0], coeffs[1], coeffs[2])


@dataclass(frozen=True)
class Controller:
    """A resistance law with its constants.

    Attributes
    ----------
    name : str
        One of :data:`CONTROLLER_NAMES`.
    kind : int
        PASSIVE, HYBRID, SKYHOOK, SKYHOOK_PHYSICAL, ADD, SH_ADD or LQR (for the compiled loop).
    coeffs : tuple of float
        Passive: (R,). Hybrid: (α, R_min, R_max). Skyhook, physical skyhook: (R_c, R_min,
        R_max). ADD: (0, R_min, R_max, z̈_s row). SH-ADD: (a [s], R_min, R_max, z̈_s row).
        LQR: (Φ, R_min, R_max, u* row). Rows: 9 coefficients on x (module docstring).
    """

    name: str
    kind: int
    coeffs: tuple[float, ...]

    @property
    def label(self) -> str:
        """Human-readable name (says whether the law is the paper's)."""
        return CONTROLLER_LABELS[self.name]

    def coeff_array(self) -> np.ndarray:
        """Constants padded to :data:`N_LAW` floats, as the compiled loop takes them."""
        out = np.zeros(N_LAW)
        out[: len(self.coeffs)] = self.coeffs
        return out

    def resistance(self, state: Sequence[float], zg_m: float = 0.0) -> float:
        """R [Ω] at ``state`` = (z_s, z_EMD, z_u [m], ż_s, ż_EMD, ż_u [m/s], i [A], E [V])
        and road elevation z_g [m]."""
        values = np.asarray(state, dtype=np.float64).ravel()
        if values.shape != (8,):
            raise ValueError(f"state must have 8 entries (z_s … E), got {values.size}")
        x = np.append(values, float(zg_m))
        return float(controller_resistance(self.kind, self.coeff_array(), x))


def controller_from_name(name: str, params: SuspensionParams) -> Controller:
    """The controller ``name`` with its constants taken from ``params``.

    Raises
    ------
    ValueError
        For an unknown name (the message lists the allowed ones), or R_min, R_max, R_c out of
        the ranges that tie them, for a law that reads them (:func:`check_law_params`).
    """
    law = law_named(name)
    check_law_params(law.name, params)
    return Controller(law.name, law.kind, law.constants(params))
