"""The dashboard's controls for one browser tab: a factory building one dataclass of handles,
and the conversion of their values (display units) into a scenario (SI).

:func:`build_controls` adds every control to a client's own GUI (``client.gui``) and returns a
:class:`DashboardControls` holding the typed handles. Units are on every label; values are
converted to SI and validated only by :func:`read_scenario` (the display edge), which raises
:class:`InputError` with a message for the page. :func:`set_controls` does the reverse
(reset, a loaded scenario, a paper figure); :func:`r_c_range` is the one rule that keeps R_c
strictly between R_min and R_max.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, TypeVar

import viser
from viser import Icon

from app.dashboard.pipeline import ANIMATION_RATE_HZ, dashboard_scenario
from model.controllers import CONTROLLER_LABELS, CONTROLLER_NAMES
from model.params import PARAM_DESCRIPTIONS, SuspensionParams
from model.road import ISO_CLASSES, ROAD_NAMES
from model.road_profile import RoadProfile
from model.scenario import PROFILE_ROAD, Scenario
from model.timeseries import OUT_COLUMNS

__all__ = [
    "ControlSpec",
    "SLIDERS",
    "ADVANCED",
    "STRATEGY_OPTIONS",
    "ROAD_OPTIONS",
    "RATE_OPTIONS",
    "DashboardControls",
    "InputError",
    "build_controls",
    "read_scenario",
    "set_controls",
    "set_parameters",
    "check_control_ranges",
    "r_c_range",
    "label_of",
    "set_value",
]

_PAPER = SuspensionParams()


T = TypeVar("T")


class InputError(ValueError):
    """A control holds a value the model cannot use; the message is shown in the page."""


def set_value(handle: Any, value: T) -> None:
    """``handle.value = value`` for a viser input handle.

    viser defines the ``value`` setter apart from its getter, which mypy then takes for a
    read-only property; this is the one place that assignment is made.
    """
    handle.value = value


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
    ControlSpec("speed", "speed [km/h]", 1.0 / 3.6, 10.0, 150.0, 1.0, "Vehicle speed"),
)  # fmt: skip
"""The six main sliders (issue 4 §2)."""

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
)
"""Every other parameter of MODEL.md §1 (the "advanced" folder)."""

STRATEGY_OPTIONS: dict[str, str] = {CONTROLLER_LABELS[n]: n for n in CONTROLLER_NAMES}
"""Dropdown label → controller name."""

ROAD_OPTIONS: dict[str, str] = {
    "smooth highway (paper)": ROAD_NAMES[0],
    **{f"ISO 8608 class {c}": c for c in ISO_CLASSES},
    "uploaded CSV": PROFILE_ROAD,
}
"""Dropdown label → road name of the scenario."""

RATE_OPTIONS: dict[str, float] = {"0.05×": 0.05, "0.1×": 0.1, "0.25×": 0.25, "0.5×": 0.5,
                                  "1× (real time)": 1.0}  # fmt: skip
DEFAULT_RATE = "0.25×"
DEFAULT_EXAGGERATION = 5.0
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


@dataclass(frozen=True)
class DashboardControls:
    """Handles of every control of one tab (built by :func:`build_controls`)."""

    status: viser.GuiMarkdownHandle
    sliders: dict[str, viser.GuiSliderHandle[float]]
    strategy: viser.GuiDropdownHandle[str]
    road: viser.GuiDropdownHandle[str]
    seed: viser.GuiNumberHandle[int]
    upload: viser.GuiUploadButtonHandle
    road_info: viser.GuiMarkdownHandle
    advanced: dict[str, viser.GuiNumberHandle[float]]
    reset: viser.GuiButtonHandle
    download: viser.GuiButtonHandle
    series_download: viser.GuiButtonHandle
    scenario_upload: viser.GuiUploadButtonHandle
    scenario_info: viser.GuiMarkdownHandle
    play: viser.GuiButtonHandle
    rate: viser.GuiDropdownHandle[str]
    time: viser.GuiSliderHandle[float]
    exaggeration: viser.GuiSliderHandle[float]

    def numeric(self) -> dict[str, viser.GuiSliderHandle[float] | viser.GuiNumberHandle[float]]:
        """Every parameter control, by parameter name (sliders and advanced)."""
        return {**self.sliders, **self.advanced}

    def model_inputs(
        self,
    ) -> tuple[
        viser.GuiSliderHandle[float]
        | viser.GuiNumberHandle[float]
        | viser.GuiNumberHandle[int]
        | viser.GuiDropdownHandle[str],
        ...,
    ]:
        """Every control whose change needs a recompute."""
        return (*self.numeric().values(), self.strategy, self.road, self.seed)

    def follow_r_range(self) -> None:
        """Move the R_c slider's range (and value) inside the current R_min … R_max."""
        r_min = float(self.advanced["R_min"].value)
        r_max = float(self.advanced["R_max"].value)
        if not (math.isfinite(r_min) and math.isfinite(r_max) and 0 < r_min < r_max - 0.02):
            return  # read_scenario reports it
        lo, hi = r_c_range(r_min, r_max)
        r_c = self.sliders["R_c"]
        value = min(max(float(r_c.value), lo), hi)
        r_c.min, r_c.max = lo, hi
        set_value(r_c, round(value, 2))


_SPECS = {spec.name: spec for spec in (*SLIDERS, *ADVANCED)}


def build_controls(gui: viser.GuiApi) -> DashboardControls:
    """Add the controls to one client's GUI (its main panel) and return the handles.

    Parameters
    ----------
    gui : viser.GuiApi
        ``client.gui`` of a newly connected tab (never ``server.gui``: shared by all tabs).
    """
    status = gui.add_markdown("*starting…*")
    sliders: dict[str, viser.GuiSliderHandle[float]] = {}
    with gui.add_folder("Suspension"):
        for spec in SLIDERS:
            lo, hi = (
                (spec.lo, spec.hi) if spec.name != "R_c" else r_c_range(_PAPER.R_min, _PAPER.R_max)
            )
            sliders[spec.name] = gui.add_slider(
                spec.label, min=lo, max=hi, step=spec.step, initial_value=spec.default,
                hint=spec.hint,
            )  # fmt: skip
    with gui.add_folder("Strategy and road"):
        strategy = gui.add_dropdown(
            "strategy",
            tuple(STRATEGY_OPTIONS),
            initial_value=CONTROLLER_LABELS["hybrid"],
            hint="Resistance law animated and shown in the Welch PSDs; E(t) and the metrics "
            "compare all three",
        )
        road = gui.add_dropdown(
            "road",
            tuple(ROAD_OPTIONS),
            initial_value=next(iter(ROAD_OPTIONS)),
            hint="Road input: the paper's smooth highway (C_sp = 4.8e-7, N = 2.1), an ISO 8608 "
            "class synthesised from its PSD, or an uploaded profile",
        )
        seed = gui.add_number(
            "road seed [–]", 0, min=0, max=1_000_000, step=1,
            hint="Seed of the random phases of the synthesised road (same seed, same road)",
        )  # fmt: skip
        upload = gui.add_upload_button(
            "Upload road CSV", icon=Icon.UPLOAD, mime_type=".csv,text/csv", hint=CSV_FORMAT_HINT
        )
        road_info = gui.add_markdown(f"<small>{CSV_FORMAT_HINT}</small>")
    with gui.add_folder("Animation"):
        play = gui.add_button("Pause", icon=Icon.PLAYER_PAUSE, hint="Play or pause the animation")
        rate = gui.add_dropdown(
            "playback rate", tuple(RATE_OPTIONS), initial_value=DEFAULT_RATE,
            hint="Animation speed relative to real time",
        )  # fmt: skip
        time = gui.add_slider(
            "time [s]", min=0.0, max=10.0, step=0.01, initial_value=0.0,
            hint="Animation time; drag to scrub (pauses the animation)",
        )  # fmt: skip
        exaggeration = gui.add_slider(
            "motion exaggeration [×]", min=1.0, max=50.0, step=1.0,
            initial_value=DEFAULT_EXAGGERATION,
            hint="Every displacement (road, wheel, EMD, body) is drawn this many times larger",
        )  # fmt: skip
    advanced: dict[str, viser.GuiNumberHandle[float]] = {}
    with gui.add_folder("Advanced parameters", expand_by_default=False):
        for spec in ADVANCED:
            advanced[spec.name] = gui.add_number(
                spec.label, spec.default, min=spec.lo, max=spec.hi, step=spec.step,
                hint=spec.hint,
            )  # fmt: skip
    reset = gui.add_button(
        "Reset to the paper's values", icon=Icon.REFRESH, hint="Every parameter back to Table 1"
    )
    download = gui.add_button(
        "Download scenario (JSON)", icon=Icon.DOWNLOAD, color="gray",
        hint="Parameters, strategy and road of this tab; rerun it with "
        "`emd-lab sim --scenario FILE`",
    )  # fmt: skip
    series_download = gui.add_button(
        "Download time series (CSV)", icon=Icon.FILE_DOWNLOAD, color="gray", hint=SERIES_HINT
    )
    scenario_upload = gui.add_upload_button(
        "Load scenario (JSON)", icon=Icon.FILE_UPLOAD, color="gray",
        mime_type=".json,application/json", hint=SCENARIO_HINT,
    )  # fmt: skip
    scenario_info = gui.add_markdown("")
    return DashboardControls(
        status=status, sliders=sliders, strategy=strategy, road=road, seed=seed,
        upload=upload, road_info=road_info, advanced=advanced, reset=reset,
        download=download, series_download=series_download,
        scenario_upload=scenario_upload, scenario_info=scenario_info, play=play, rate=rate,
        time=time, exaggeration=exaggeration,
    )  # fmt: skip


def read_scenario(controls: DashboardControls, profile: RoadProfile | None) -> Scenario:
    """Read and validate every model input of the tab (display units → SI).

    Parameters
    ----------
    controls : DashboardControls
    profile : RoadProfile or None
        The tab's uploaded road, used when the road control says "uploaded CSV".

    Raises
    ------
    InputError
        For an out-of-range entry or inconsistent parameters; the message says which and why.
    """
    values: dict[str, float] = {}
    for name, handle in controls.numeric().items():
        spec = _SPECS[name]
        if name == "R_c":  # its range depends on R_min, R_max: SuspensionParams checks it
            values[name] = float(handle.value)
            if not math.isfinite(values[name]):
                raise InputError(f"{spec.label} must be a finite number")
            continue
        values[name] = spec.check(handle.value)
    seed = controls.seed.value
    if (
        not isinstance(seed, (int, float))
        or not math.isfinite(seed)
        or seed < 0
        or seed != int(seed)
    ):
        raise InputError(f"road seed = {seed!r} is out of range: allowed integers ≥ 0")
    road = ROAD_OPTIONS.get(controls.road.value)
    strategy = STRATEGY_OPTIONS.get(controls.strategy.value)
    if road is None or strategy is None:
        raise InputError("unknown road or strategy")
    try:
        params = SuspensionParams(**values)
        return dashboard_scenario(params, strategy, road, int(seed), profile)
    except ValueError as exc:  # SuspensionParams' and Scenario's messages
        raise InputError(str(exc)) from None


def check_control_ranges(params: SuspensionParams) -> None:
    """Check that every parameter fits its control (display range, R_c inside its slider).

    Raises
    ------
    InputError
        Naming the control, the value and the allowed range.
    """
    for name, spec in _SPECS.items():
        value = spec.shown(params)
        if name != "R_c":
            spec.check(value)
            continue
        lo, hi = r_c_range(params.R_min, params.R_max)
        if not lo - 1e-9 <= value <= hi + 1e-9:
            raise InputError(
                f"{spec.label} = {value:g} does not fit the dashboard's R_c slider: allowed "
                f"{lo:g} … {hi:g} for R_min = {params.R_min:g} Ω, R_max = {params.R_max:g} Ω"
            )


def set_parameters(controls: DashboardControls, params: SuspensionParams) -> None:
    """Set every parameter control from ``params`` (SI; R_min and R_max first, so the R_c
    slider's range follows)."""
    numeric = controls.numeric()
    for name in ("R_min", "R_max"):
        set_value(numeric[name], _SPECS[name].shown(params))
    r_c = controls.sliders["R_c"]
    r_c.min, r_c.max = r_c_range(params.R_min, params.R_max)
    for name, handle in numeric.items():
        set_value(handle, _SPECS[name].shown(params))


def set_controls(controls: DashboardControls, scenario: Scenario) -> None:
    """Set every model control of the tab from ``scenario``: parameters, strategy, road, seed.

    Checks first (:func:`check_control_ranges`) and changes nothing if a value does not fit.

    Raises
    ------
    InputError
        If a value does not fit its control.
    """
    check_control_ranges(scenario.params)
    road_label = label_of(ROAD_OPTIONS, scenario.road)
    strategy_label = label_of(STRATEGY_OPTIONS, scenario.controller)
    set_parameters(controls, scenario.params)
    set_value(controls.strategy, strategy_label)
    set_value(controls.road, road_label)
    set_value(controls.seed, scenario.seed)
