"""Parameters of the electromagnetic-damper quarter car (paper Table 1 and Section 3).

All values are SI. :class:`SuspensionParams` is frozen and validated on construction, so every
model function can trust the numbers it receives.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Collection
from dataclasses import dataclass
from typing import Any

__all__ = ["SuspensionParams", "PARAM_UNITS", "PARAM_DESCRIPTIONS", "LAW_PARAM_RANGES"]

PARAM_UNITS: dict[str, str] = {
    "ms": "kg",
    "mu": "kg",
    "ks": "N/m",
    "kt": "N/m",
    "phi": "N/A",
    "Ie": "kg",
    "ce": "N s/m",
    "R": "Ω",
    "Li": "H",
    "m_emd": "kg",
    "ka": "N/m",
    "c_cap": "F",
    "R_min": "Ω",
    "R_max": "Ω",
    "R_c": "Ω",
    "alpha": "-",
    "speed": "m/s",
    "f_cross": "Hz",
    "lqr_q_tyre": "1/s⁴",
    "lqr_q_travel": "1/s⁴",
    "lqr_r_force": "1/kg²",
}

PARAM_DESCRIPTIONS: dict[str, str] = {
    "ms": "sprung mass (quarter body)",
    "mu": "unsprung mass (wheel, without the EMD)",
    "ks": "suspension spring stiffness",
    "kt": "tyre stiffness",
    "phi": "motor constant Φ = (2π/L_b)·k_m",
    "Ie": "equivalent inertia of rotor + ball screw",
    "ce": "mechanical (friction) damping of the EMD",
    "R": "circuit resistance of the passive EMD",
    "Li": "coil inductance",
    "m_emd": "EMD mass",
    "ka": "spring in series with the EMD (modified model)",
    "c_cap": "capacitor storing the regenerated energy",
    "R_min": "lowest resistance the controller may set (most damping)",
    "R_max": "highest resistance the controller may set (least damping)",
    "R_c": "constant of the continuous skyhook law",
    "alpha": "skyhook/groundhook ratio of the on-off hybrid law",
    "speed": "vehicle speed",
    "f_cross": "crossover frequency of the SH-ADD law (skyhook below, ADD above)",
    "lqr_q_tyre": "weight of the tyre deflection (z_u − z_g)² beside z̈_s² in the LQR cost",
    "lqr_q_travel": "weight of the suspension travel (z_s − z_u)² beside z̈_s² in the LQR cost",
    "lqr_r_force": "weight of the EMD force u² beside z̈_s² in the LQR cost",
}

# Ranges of the parameters of the laws beyond the paper (docs/model.md §3c): name → (low,
# high, low included). f_cross spans well below the body mode to well above wheel hop.
LAW_PARAM_RANGES: dict[str, tuple[float, float, bool]] = {
    "f_cross": (0.1, 50.0, True),
    "lqr_q_tyre": (0.0, 1e12, True),
    "lqr_q_travel": (0.0, 1e12, True),
    "lqr_r_force": (0.0, 1.0, False),
}

_STRICTLY_POSITIVE: tuple[str, ...] = (
    *("ms", "mu", "ks", "kt", "phi", "Ie", "R", "Li", "m_emd", "ka", "c_cap"),
    *("R_min", "R_max", "speed"),
)


@dataclass(frozen=True)
class SuspensionParams:
    """Every physical parameter of the model, SI units, defaults = the paper's values.

    Parameters
    ----------
    ms : float
        Sprung mass m_s [kg] (344).
    mu : float
        Unsprung mass m_u without the EMD [kg] (40).
    ks : float
        Suspension spring k_s [N/m] (20053).
    kt : float
        Tyre stiffness k_t [N/m] (182087).
    phi : float
        Motor constant Φ [N/A = V s/m] (66).
    Ie : float
        Equivalent inertia of rotor and ball screw I_e [kg] (18).
    ce : float
        Mechanical damping of the EMD c_e [N s/m] (20); may be zero.
    R : float
        Circuit resistance of the passive EMD [Ω] (5.5).
    Li : float
        Coil inductance L_i [H] (0.002).
    m_emd : float
        EMD mass m_EMD [kg] (10).
    ka : float
        Spring in series with the EMD k_a [N/m] (200000).
    c_cap : float
        Capacitor c_cap [F] (10).
    R_min, R_max : float
        Resistance range of the semi-active controller [Ω] (1.16, 5.5); R_min < R_max for the
        laws that read them (:meth:`check_coupled`).
    R_c : float
        Continuous skyhook constant [Ω] (1.5); R_min < R_c < R_max for the laws that read it
        (:meth:`check_coupled`).
    alpha : float
        Skyhook/groundhook ratio α of the on-off hybrid law [-] (0.2), 0 ≤ α ≤ 1.
    speed : float
        Vehicle speed v [m/s] (20 = 72 km/h).
    f_cross : float
        Crossover frequency of the SH-ADD law [Hz], 0.1–50 (docs/model.md §3c); default 0.4,
        the lowest mean RI of docs/experiments/f_cross.md.
    lqr_q_tyre, lqr_q_travel : float
        Weights of the tyre deflection and the suspension travel in the LQR cost [1/s⁴],
        0–10¹² (:mod:`model.timedomain.lqr`); defaults 10⁴ and 0, from docs/experiments/lqr.md.
    lqr_r_force : float
        Weight of the EMD force in the LQR cost [1/kg²], 0 < r ≤ 1; default 10⁻⁶.

    Raises
    ------
    ValueError
        If a value is not a finite number or lies outside its allowed range; the message names
        the parameter, its value and the range.
    """

    ms: float = 344.0
    mu: float = 40.0
    ks: float = 20053.0
    kt: float = 182087.0
    phi: float = 66.0
    Ie: float = 18.0
    ce: float = 20.0
    R: float = 5.5
    Li: float = 0.002
    m_emd: float = 10.0
    ka: float = 200000.0
    c_cap: float = 10.0
    R_min: float = 1.16
    R_max: float = 5.5
    R_c: float = 1.5
    alpha: float = 0.2
    speed: float = 20.0
    f_cross: float = 0.4
    lqr_q_tyre: float = 1e4
    lqr_q_travel: float = 0.0
    lqr_r_force: float = 1e-6

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(
                    f"{field.name} must be a number, got {value!r} ({type(value).__name__})"
                )
            try:
                number = float(value)
            except OverflowError:
                number = math.inf
            if not math.isfinite(number):
                shown = f"{value:.6g}" if isinstance(value, float) else "an over-long integer"
                raise ValueError(f"{field.name} must be finite, got {shown}")
            object.__setattr__(self, field.name, number)
        for name in _STRICTLY_POSITIVE:
            value = getattr(self, name)
            if value <= 0.0:
                raise ValueError(
                    f"{name} = {value:g} {PARAM_UNITS[name]} is out of range: allowed > 0"
                )
        if self.ce < 0.0:
            raise ValueError(f"ce = {self.ce:g} N s/m is out of range: allowed ≥ 0")
        if not 0.0 <= self.alpha <= 1.0:
            raise ValueError(f"alpha = {self.alpha:g} is out of range: allowed 0 ≤ alpha ≤ 1")
        for name, (low, high, closed) in LAW_PARAM_RANGES.items():
            value = getattr(self, name)
            if not ((value >= low if closed else value > low) and value <= high):
                unit = PARAM_UNITS[name]
                raise ValueError(
                    f"{name} = {value:g} {unit} is out of range: allowed "
                    f"{low:g} {'≤' if closed else '<'} {name} ≤ {high:g} {unit}"
                )

    def check_coupled(self, reads: Collection[str], law: str) -> None:
        """Check the ranges that tie parameters together, for a law reading ``reads``.

        R_min < R_max where the law reads R_min or R_max, and R_min < R_c < R_max where it reads
        R_c (the skyhook laws): a parameter constrains only the laws that read it, so the hybrid
        law runs with R_min = 2 Ω beside R_c = 1.5 Ω (docs/model.md §1).

        Raises
        ------
        ValueError
            Naming the parameter, its value, what is allowed and the law ``law``.
        """
        why = f" (the {law} law reads {{}})"
        if ({"R_min", "R_max"} & set(reads)) and self.R_min >= self.R_max:
            raise ValueError(
                f"R_min = {self.R_min:g} Ω is out of range: "
                f"allowed R_min < R_max = {self.R_max:g} Ω" + why.format("R_min and R_max")
            )
        if "R_c" in reads and not self.R_min < self.R_c < self.R_max:
            raise ValueError(
                f"R_c = {self.R_c:g} Ω is out of range: allowed "
                f"{self.R_min:g} Ω < R_c < {self.R_max:g} Ω (R_min < R_c < R_max)"
                + why.format("R_c")
            )

    def replace(self, **changes: Any) -> SuspensionParams:
        """Return a copy with ``changes`` applied (validated again).

        Raises
        ------
        ValueError
            If a name is not a parameter, or a new value is out of range.
        """
        unknown = sorted(set(changes) - {f.name for f in dataclasses.fields(self)})
        if unknown:
            raise ValueError(
                f"unknown parameter {', '.join(unknown)}; allowed: {', '.join(PARAM_UNITS)}"
            )
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict[str, float]:
        """All parameters as a plain ``{name: value}`` dict (SI)."""
        return dataclasses.asdict(self)

    @property
    def unsprung_mass_passive(self) -> float:
        """Unsprung mass of the passive model, m_u + m_EMD [kg] (paper Section 2)."""
        return self.mu + self.m_emd
