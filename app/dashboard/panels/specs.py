"""The dashboard's control specifications: every slider and number box with its label, unit,
range and step (display units), the dropdowns' options, and the R_c rule.

Units are on every label; :class:`ControlSpec` converts between display units and SI. Where
:mod:`model.limits` bounds a run (the speed a 10 s run may drive at, the shortest event the
integrator resolves), the control's range is clipped to it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TypeVar

from app.dashboard.compute.laws import paper_equation
from app.dashboard.compute.pipeline import ANIMATION_RATE_HZ
from model import limits, params
from model.params import PARAM_DESCRIPTIONS, PARAM_UNITS, SuspensionParams
from model.roads.events import EVENT_KINDS
from model.roads.spectrum import ISO_CLASSES, ROAD_NAMES
from model.scenario import DEFAULT_DURATION_S, PROFILE_ROAD
from model.timedomain.controllers import CONTROLLER_LABELS, CONTROLLER_NAMES
from model.timedomain.timeseries import OUT_COLUMNS

__all__ = [
    "InputError",
    "set_value",
    "show_running",
    "user_only",
    "ControlSpec",
    "SLIDERS",
    "ADVANCED",
    "EventBox",
    "EVENT_BOXES",
    "STRATEGY_OPTIONS",
    "strategy_label",
    "ROAD_OPTIONS",
    "label_of",
    "r_c_range",
]

_PAPER = SuspensionParams()
T = TypeVar("T")


class InputError(ValueError):
    """A control holds a value the model cannot use; the message is shown in the page."""


def set_value(handle: Any, value: T) -> None:
    """``handle.value = value`` for a viser input handle.

    viser defines the ``value`` setter apart from its getter, which mypy then takes for a
    read-only property; this is the one place that assignment is made. viser then calls the
    handle's ``on_update`` callbacks with ``event.client`` None: :func:`user_only` callbacks
    ignore it.
    """
    handle.value = value


def show_running(run: Any, cancel: Any, progress: Any, running: bool) -> None:
    """A background job's controls: while ``running`` Run is disabled, Cancel enabled and the
    progress bar shown (from 0); else the reverse, the bar hidden."""
    run.disabled, cancel.disabled = running, not running
    if running:
        set_value(progress, 0.0)
    progress.visible = running


def user_only(callback: Callable[[Any], None]) -> Callable[[Any], None]:
    """``callback`` for a user's event only.

    A programmatic ``handle.value = …`` (the page following the state, a loaded scenario
    setting every control) fires ``on_update`` with ``event.client`` None: it must produce no
    intent.
    """

    def on_event(event: Any) -> None:
        if event.client is not None:
            callback(event)

    return on_event


@dataclass(frozen=True)
class ControlSpec:
    """One numeric control: label with unit, range and step in display units.

    Attributes
    ----------
    name : str
        Parameter name in :class:`SuspensionParams`.
    label : str
        Label with its unit, e.g. ``"L_i [mH]"``.
    to_si : float
        SI value = display value × ``to_si``.
    lo, hi, step : float
        Allowed range and step (display units).
    hint : str
        Tooltip.
    """

    name: str
    label: str
    to_si: float
    lo: float
    hi: float
    step: float
    hint: str

    def shown(self, params: SuspensionParams) -> float:
        """This control's value for ``params`` (display units)."""
        return round(getattr(params, self.name) / self.to_si, 10)

    @property
    def default(self) -> float:
        """The paper's value in display units."""
        return self.shown(_PAPER)

    def check(self, value: float) -> float:
        """Return ``value`` in SI units.

        Raises
        ------
        InputError
            If ``value`` is not finite or outside [lo, hi] (the message names the range).
        """
        v = float(value)
        tol = 1e-9 * max(abs(self.lo), abs(self.hi), 1.0)
        if not math.isfinite(v) or v < self.lo - tol or v > self.hi + tol:
            raise InputError(
                f"{self.label} = {value:g} is out of range: allowed {self.lo:g} … {self.hi:g}"
            )
        return v * self.to_si


_MAX_SPEED_KMH = min(150.0, 3.6 * limits.max_speed_m_s(DEFAULT_DURATION_S))
# The shortest event length the integrator resolves at the highest speed of the slider.
_SHORTEST_EVENT_M = limits.MIN_STEPS_PER_FEATURE * limits.MIN_TIME_STEP_S * _MAX_SPEED_KMH / 3.6

SLIDERS: tuple[ControlSpec, ...] = (
    ControlSpec("R", "R [Ω]", 1.0, 0.5, 30.0, 0.1, "Circuit resistance of the passive EMD "
                "(PEMSS); damping ≈ Φ²/R, so a larger R damps less"),
    ControlSpec("Li", "L_i [mH]", 1e-3, 0.5, 50.0, 0.1, "Coil inductance of the EMD motor"),
    ControlSpec("ka", "k_a [kN/m]", 1e3, 20.0, 2000.0, 10.0,
                "Spring in series with the EMD (modified model of Section 3)"),
    ControlSpec("alpha", "α [–]", 1.0, 0.0, 1.0, 0.01,
                "Skyhook/groundhook ratio of the SAEMSS-A on-off hybrid law (0 = groundhook)"),
    ControlSpec("R_c", "R_c [Ω]", 1.0, _PAPER.R_min, _PAPER.R_max, 0.01,
                "Constant of the SAEMSS-B continuous skyhook law, R_min < R_c < R_max"),
    ControlSpec("speed", "speed [km/h]", 1.0 / 3.6, 10.0, _MAX_SPEED_KMH, 1.0, "Vehicle speed"),
)  # fmt: skip
"""The six main sliders (issue 4 §2)."""

# The laws beyond the paper (docs/model.md §3c): label, SI per display unit, step.
_LAW_CONTROLS = {
    "f_cross": ("f_cross (SH-ADD) [Hz]", 1.0, 0.1),
    "lqr_q_tyre": ("LQR q_tyre [1/s⁴]", 1.0, 1.0),
    "lqr_q_travel": ("LQR q_travel [1/s⁴]", 1.0, 1.0),
    "lqr_r_force": ("LQR r_force [1/kg²]", 1.0, 1e-8),
}


def _law_controls() -> tuple[ControlSpec, ...]:
    """Number boxes of the laws' parameters that :class:`SuspensionParams` has, in the ranges
    the model allows (:data:`model.params.LAW_PARAM_RANGES`)."""
    ranges: dict[str, tuple[float, float, bool]] = getattr(params, "LAW_PARAM_RANGES", {})
    out = []
    for name, (low, high, closed) in ranges.items():
        fallback = (f"{name} [{PARAM_UNITS[name]}]", 1.0, 0.01)
        label, to_si, step = _LAW_CONTROLS.get(name, fallback)
        lo = low / to_si if closed else max(low / to_si, step)  # an open bound: one step in
        hint = PARAM_DESCRIPTIONS[name]
        out.append(ControlSpec(name, label, to_si, lo, high / to_si, step, hint))
    return tuple(out)


ADVANCED: tuple[ControlSpec, ...] = (
    ControlSpec("ms", "m_s [kg]", 1.0, 50.0, 2000.0, 1.0, PARAM_DESCRIPTIONS["ms"]),
    ControlSpec("mu", "m_u [kg]", 1.0, 5.0, 300.0, 1.0, PARAM_DESCRIPTIONS["mu"]),
    ControlSpec("ks", "k_s [kN/m]", 1e3, 1.0, 500.0, 0.001, PARAM_DESCRIPTIONS["ks"]),
    ControlSpec("kt", "k_t [kN/m]", 1e3, 10.0, 5000.0, 0.001, PARAM_DESCRIPTIONS["kt"]),
    ControlSpec("phi", "Φ [N/A]", 1.0, 1.0, 500.0, 0.1, PARAM_DESCRIPTIONS["phi"]),
    ControlSpec("Ie", "I_e [kg]", 1.0, 0.1, 500.0, 0.1, PARAM_DESCRIPTIONS["Ie"]),
    ControlSpec("ce", "c_e [N·s/m]", 1.0, 0.0, 5000.0, 1.0, PARAM_DESCRIPTIONS["ce"]),
    ControlSpec("m_emd", "m_EMD [kg]", 1.0, 0.5, 200.0, 0.1, PARAM_DESCRIPTIONS["m_emd"]),
    ControlSpec("c_cap", "c_cap [F]", 1.0, 0.01, 1000.0, 0.01, PARAM_DESCRIPTIONS["c_cap"]),
    ControlSpec("R_min", "R_min [Ω]", 1.0, 0.05, 50.0, 0.01, PARAM_DESCRIPTIONS["R_min"]),
    ControlSpec("R_max", "R_max [Ω]", 1.0, 0.1, 100.0, 0.01, PARAM_DESCRIPTIONS["R_max"]),
    *_law_controls(),
)
"""Every other parameter of docs/model.md §1 and §3c (the "advanced" folder)."""


def strategy_label(name: str) -> str:
    """The strategy dropdown's label of the law ``name``: it says whether the law is the
    paper's (and where: "Eq. 19 as printed") or not."""
    equation = paper_equation(name)
    label = CONTROLLER_LABELS[name]
    if equation is None:
        return label if "not in the paper" in label else f"{label} (not in the paper)"
    short = label.split(",")[0].split(" (")[0]
    return f"{short}, {equation} (the paper's)"


STRATEGY_OPTIONS: dict[str, str] = {strategy_label(n): n for n in CONTROLLER_NAMES}
"""Dropdown label → controller name, every law of the model (the paper's first)."""

ROAD_OPTIONS: dict[str, str] = {
    "smooth highway (paper)": ROAD_NAMES[0],
    **{f"ISO 8608 class {c}": c for c in ISO_CLASSES},
    "bump (half-cosine)": "bump",
    "pothole (half-cosine)": "pothole",
    "step": "step",
    "sine wave": "sine",
    "uploaded CSV": PROFILE_ROAD,
}
"""Dropdown label → road name of the scenario (an event road's kind, its values in boxes)."""


@dataclass(frozen=True)
class EventBox:
    """A number box of the event roads (docs/model.md §3 (c)).

    Attributes
    ----------
    key : str
        Key of the event road text (``height``, ``length``, …).
    label : str
        Label with its unit.
    to_si : float
        SI value = display value × ``to_si``.
    lo, hi, step : float
        Range and step (display units).
    """

    key: str
    label: str
    to_si: float
    lo: float
    hi: float
    step: float

    def default(self) -> float:
        """The default of docs/model.md (display units)."""
        value = next(v[self.key] for v in EVENT_KINDS.values() if self.key in v)
        return round(value / self.to_si, 10)


EVENT_BOXES: tuple[EventBox, ...] = (
    EventBox("height", "event height [mm]", 1e-3, 1.0, 1000.0, 1.0),
    EventBox("length", "event length [m]", 1.0, max(0.01, _SHORTEST_EVENT_M), 100.0, 0.01),
    EventBox("amplitude", "sine amplitude [mm]", 1e-3, 1.0, 1000.0, 1.0),
    EventBox("wavelength", "sine wavelength [m]", 1.0, max(0.01, _SHORTEST_EVENT_M), 1000.0, 0.1),
    EventBox("start", "event start [m]", 1.0, 0.0, 1000.0, 0.1),
)
"""The boxes of every event road; each kind shows those of its keys."""

CSV_FORMAT_HINT = (
    "CSV with header `distance_m,elevation_m` (profile along the road, passed at the chosen "
    "speed) or `time_s,elevation_m` (elevation met by the tyre over time), one row per sample."
)
SCENARIO_HINT = (
    "A scenario JSON downloaded from this page (or written for `emd-lab sim --scenario`): "
    "sets every parameter, the strategy, the road and its seed; a stored road profile loads "
    "like an uploaded CSV."
)
SERIES_HINT = (
    f"Time series of the animated strategy, columns {', '.join(OUT_COLUMNS)} — at the run's "
    f"stored resolution, {ANIMATION_RATE_HZ:g} Hz (every n-th integration step, plus the final "
    "one); `emd-lab sim --scenario FILE --out series.csv` writes every step"
)


def label_of(options: dict[str, str], key: str) -> str:
    """The dropdown label of ``key`` in ``options`` (label → key).

    Raises
    ------
    InputError
        If no option has that key.
    """
    for label, value in options.items():
        if value == key:
            return label
    raise InputError(f"{key!r} is not one of {', '.join(options.values())}")


def r_c_range(r_min: float, r_max: float) -> tuple[float, float]:
    """Allowed R_c [Ω]: strictly inside (R_min, R_max), on the R_c slider's 0.01 Ω grid.

    The one place of the rule R_min < R_c < R_max in the dashboard: the slider's range follows
    it, and a scenario whose R_c is outside it does not fit the controls.
    """
    lo = math.floor(r_min * 100.0 + 1.0 + 1e-9) / 100.0
    hi = math.ceil(r_max * 100.0 - 1.0 - 1e-9) / 100.0
    return lo, max(hi, lo)
