"""The dashboard's controls and views for one browser tab: a factory building one dataclass.

:func:`build_gui` adds every element to a client's own GUI (``client.gui``) and returns a
:class:`DashboardGui` holding the handles. Units are on every label; values are converted to SI
only by :func:`read_inputs` (the display edge), which also validates them and raises
:class:`InputError` with a message for the page.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from app.about import ABOUT_MARKDOWN
from app.cli_sim import OUT_COLUMNS
from app.compute import ANIMATION_RATE_HZ, CSV_ROAD, Inputs
from app.figures import empty_figure
from app.paper_data import FIGURE_BUTTONS, paper_placeholder
from model.controllers import CONTROLLER_LABELS, CONTROLLER_NAMES
from model.params import PARAM_DESCRIPTIONS, SuspensionParams
from model.road import ISO_CLASSES, ROAD_NAMES
from model.road_profile import RoadProfile

__all__ = [
    "ControlSpec",
    "SLIDERS",
    "ADVANCED",
    "STRATEGY_OPTIONS",
    "ROAD_OPTIONS",
    "RATE_OPTIONS",
    "DashboardGui",
    "InputError",
    "build_gui",
    "read_inputs",
    "reset_to_paper",
    "check_control_ranges",
    "apply_controls",
    "PAPER_COMPUTING",
]

_PAPER = SuspensionParams()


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
                "Spring in series with the EMD (semi-active modified model, time domain)"),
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
    "uploaded CSV": CSV_ROAD,
}
"""Dropdown label → road key."""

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
PAPER_COMPUTING = "*computing the paper's figures…*"
"""What the Paper tab says until the server's paper data are ready."""


class InputError(ValueError):
    """A control holds a value the model cannot use; the message is shown in the page."""


@dataclass(frozen=True)
class DashboardGui:
    """Handles of every element of one tab's dashboard (built by :func:`build_gui`)."""

    status: Any
    sliders: dict[str, Any]
    strategy: Any
    road: Any
    seed: Any
    upload: Any
    road_info: Any
    advanced: dict[str, Any]
    reset: Any
    download: Any
    series_download: Any
    scenario_upload: Any
    scenario_info: Any
    play: Any
    rate: Any
    time: Any
    exaggeration: Any
    bode: Any
    psd: Any
    voltage: Any
    metrics: Any
    paper_status: Any
    paper_buttons: Any
    paper_note: Any
    paper_plot: Any
    paper_claims: Any
    panels: tuple[Any, ...] = field(default=())

    def numeric_controls(self) -> dict[str, Any]:
        """Every parameter control, by parameter name (sliders and advanced)."""
        return {**self.sliders, **self.advanced}

    def model_inputs(self) -> tuple[Any, ...]:
        """Every control whose change needs a recompute."""
        return (
            *self.sliders.values(),
            *self.advanced.values(),
            self.strategy,
            self.road,
            self.seed,
        )


def _spec(name: str) -> ControlSpec:
    for spec in (*SLIDERS, *ADVANCED):
        if spec.name == name:
            return spec
    raise KeyError(name)


def r_c_bounds(r_min: float, r_max: float) -> tuple[float, float]:
    """Slider range of R_c [Ω] strictly inside (R_min, R_max) on its 0.01 Ω grid."""
    lo = math.floor(r_min * 100.0 + 1.0 + 1e-9) / 100.0
    hi = math.ceil(r_max * 100.0 - 1.0 - 1e-9) / 100.0
    return lo, max(hi, lo)


def build_gui(gui: Any) -> DashboardGui:
    """Add the dashboard to one client's GUI and return the handles.

    Parameters
    ----------
    gui : viser.GuiApi
        ``client.gui`` of a newly connected tab (never ``server.gui``: shared by all tabs).
    """
    gui.configure_theme(control_width="large", show_share_button=False, dark_mode=False)
    main = gui.main_panel
    main.dock_left()
    main.set_width(340)
    status = gui.add_markdown("*starting…*")
    sliders: dict[str, Any] = {}
    with gui.add_folder("Suspension"):
        for spec in SLIDERS:
            lo, hi = spec.lo, spec.hi
            if spec.name == "R_c":
                lo, hi = r_c_bounds(_PAPER.R_min, _PAPER.R_max)
            sliders[spec.name] = gui.add_slider(
                spec.label,
                min=lo,
                max=hi,
                step=spec.step,
                initial_value=spec.default,
                hint=spec.hint,
            )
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
            "road seed [–]",
            0,
            min=0,
            max=1_000_000,
            step=1,
            hint="Seed of the random phases of the synthesised road (same seed, same road)",
        )
        upload = gui.add_upload_button(
            "Upload road CSV", icon="upload", mime_type=".csv,text/csv", hint=CSV_FORMAT_HINT
        )
        road_info = gui.add_markdown(f"<small>{CSV_FORMAT_HINT}</small>")
    with gui.add_folder("Animation"):
        play = gui.add_button("Pause", icon="player-pause", hint="Play or pause the animation")
        rate = gui.add_dropdown(
            "playback rate",
            tuple(RATE_OPTIONS),
            initial_value=DEFAULT_RATE,
            hint="Animation speed relative to real time",
        )
        time = gui.add_slider(
            "time [s]", min=0.0, max=10.0, step=0.01, initial_value=0.0,
            hint="Animation time; drag to scrub (pauses the animation)",
        )  # fmt: skip
        exaggeration = gui.add_slider(
            "motion exaggeration [×]",
            min=1.0,
            max=50.0,
            step=1.0,
            initial_value=DEFAULT_EXAGGERATION,
            hint="Every displacement (road, wheel, EMD, body) is drawn this many times larger",
        )
    advanced: dict[str, Any] = {}
    with gui.add_folder("Advanced parameters", expand_by_default=False):
        for spec in ADVANCED:
            advanced[spec.name] = gui.add_number(
                spec.label,
                spec.default,
                min=spec.lo,
                max=spec.hi,
                step=spec.step,
                hint=spec.hint,
            )
    reset = gui.add_button(
        "Reset to the paper's values", icon="refresh", hint="Every parameter back to Table 1"
    )
    download = gui.add_button(
        "Download scenario (JSON)",
        icon="download",
        color="gray",
        hint="Parameters, strategy and road of this tab; rerun it with "
        "`emd-lab sim --scenario FILE`",
    )
    series_download = gui.add_button(
        "Download time series (CSV)", icon="file-download", color="gray", hint=SERIES_HINT
    )
    scenario_upload = gui.add_upload_button(
        "Load scenario (JSON)", icon="file-upload", color="gray",
        mime_type=".json,application/json", hint=SCENARIO_HINT,
    )  # fmt: skip
    scenario_info = gui.add_markdown("")

    # Place the panels before filling them: a placement after the plots re-mounts them.
    freq_panel = gui.add_panel()
    freq_panel.dock_right()
    freq_panel.set_width(520)
    time_panel = gui.add_panel()
    time_panel.dock_below(freq_panel)
    with freq_panel.add_tab("Frequency domain", icon="wave-sine"):
        bode = gui.add_plotly(empty_figure("bode"), aspect=0.78)
        psd = gui.add_plotly(empty_figure("psd"), aspect=0.85)
    with time_panel.add_tab("Time domain", icon="bolt"):
        voltage = gui.add_plotly(empty_figure("voltage"), aspect=0.5)
        metrics = gui.add_markdown("*computing…*")
    with time_panel.add_tab("Paper", icon="file-text"):
        paper_status = gui.add_markdown(PAPER_COMPUTING)
        paper_buttons = gui.add_button_group(
            "paper figure",
            tuple(FIGURE_BUTTONS),
            hint="Set this tab's controls to the figure's conditions and show the figure",
        )
        paper_note = gui.add_markdown("")
        paper_plot = gui.add_plotly(
            paper_placeholder("choose a figure above"), aspect=0.75, visible=False
        )
        paper_claims = gui.add_markdown("")
    with time_panel.add_tab("About the model", icon="info-circle"):
        gui.add_markdown(ABOUT_MARKDOWN)
    return DashboardGui(
        status=status,
        sliders=sliders,
        strategy=strategy,
        road=road,
        seed=seed,
        upload=upload,
        road_info=road_info,
        advanced=advanced,
        reset=reset,
        download=download,
        series_download=series_download,
        scenario_upload=scenario_upload,
        scenario_info=scenario_info,
        play=play,
        rate=rate,
        time=time,
        exaggeration=exaggeration,
        bode=bode,
        psd=psd,
        voltage=voltage,
        metrics=metrics,
        paper_status=paper_status,
        paper_buttons=paper_buttons,
        paper_note=paper_note,
        paper_plot=paper_plot,
        paper_claims=paper_claims,
        panels=(freq_panel, time_panel),
    )


def read_inputs(gui: DashboardGui, profile: RoadProfile | None) -> Inputs:
    """Read and validate every model input of the tab (display units → SI).

    Raises
    ------
    InputError
        For an out-of-range entry or inconsistent parameters; the message says which and why.
    """
    values: dict[str, float] = {}
    for name, handle in gui.numeric_controls().items():
        spec = _spec(name)
        if name == "R_c":
            values[name] = float(handle.value)  # range checked by SuspensionParams below
            if not math.isfinite(values[name]):
                raise InputError(f"{spec.label} must be a finite number")
            continue
        values[name] = spec.check(handle.value)
    try:
        params = SuspensionParams(**values)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    seed_value = gui.seed.value
    if (
        not isinstance(seed_value, (int, float))
        or not math.isfinite(seed_value)
        or seed_value < 0
        or seed_value != int(seed_value)
    ):
        raise InputError(f"road seed = {seed_value!r} is out of range: allowed integers ≥ 0")
    road = ROAD_OPTIONS.get(gui.road.value)
    strategy = STRATEGY_OPTIONS.get(gui.strategy.value)
    if road is None or strategy is None:
        raise InputError("unknown road or strategy")
    if road == CSV_ROAD and profile is None:
        raise InputError("no road CSV uploaded yet: use “Upload road CSV” first")
    return Inputs(
        params=params,
        controller=strategy,
        road=road,
        seed=int(seed_value),
        profile=profile if road == CSV_ROAD else None,
    )


def reset_to_paper(gui: DashboardGui) -> None:
    """Set every parameter control back to the paper's values (Table 1, Section 3)."""
    _set_parameters(gui, _PAPER)


def _set_parameters(gui: DashboardGui, params: SuspensionParams) -> None:
    controls = gui.numeric_controls()
    for name in ("R_min", "R_max"):  # first: setting them moves the R_c slider's range
        controls[name].value = _spec(name).shown(params)
    lo, hi = r_c_bounds(params.R_min, params.R_max)
    r_c = gui.sliders["R_c"]
    r_c.min, r_c.max = lo, hi
    for name, handle in controls.items():
        handle.value = _spec(name).shown(params)


def check_control_ranges(params: SuspensionParams) -> None:
    """Check that every parameter fits its control (display range, R_c inside its slider).

    Raises
    ------
    InputError
        Naming the control, the value and the allowed range.
    """
    for name in (*(s.name for s in SLIDERS), *(s.name for s in ADVANCED)):
        spec = _spec(name)
        value = spec.shown(params)
        if name == "R_c":
            lo, hi = r_c_bounds(params.R_min, params.R_max)
            if not lo - 1e-9 <= value <= hi + 1e-9:
                raise InputError(
                    f"{spec.label} = {value:g} does not fit the dashboard's R_c slider: allowed "
                    f"{lo:g} … {hi:g} for R_min = {params.R_min:g} Ω, R_max = {params.R_max:g} Ω"
                )
            continue
        spec.check(value)


def apply_controls(
    gui: DashboardGui, params: SuspensionParams, controller: str, road: str, seed: int
) -> None:
    """Set every model control of the tab: parameters, strategy, road and seed.

    Parameters
    ----------
    gui : DashboardGui
    params : SuspensionParams
        SI values; checked with :func:`check_control_ranges` first.
    controller : str
        ``"passive"``, ``"hybrid"`` or ``"skyhook"``.
    road : str
        A key of :data:`ROAD_OPTIONS` values (``"smooth-highway"``, ``"A"`` … ``"H"``, ``"csv"``).
    seed : int

    Raises
    ------
    InputError
        If a value does not fit its control; nothing is changed then.
    """
    check_control_ranges(params)
    road_label = next((lab for lab, key in ROAD_OPTIONS.items() if key == road), None)
    strategy_label = next((lab for lab, key in STRATEGY_OPTIONS.items() if key == controller), None)
    if road_label is None or strategy_label is None:
        raise InputError(f"unknown road {road!r} or strategy {controller!r}")
    _set_parameters(gui, params)
    gui.strategy.value = strategy_label
    gui.road.value = road_label
    gui.seed.value = int(seed)
