"""The model's controls of one browser tab: a factory building one dataclass of handles, and
the conversion of their values (display units) into a scenario (SI).

:func:`build_model_handles` adds the parameter, strategy and road controls to a client's own
GUI (``client.gui``) and returns a :class:`ModelHandles` holding the typed handles. Units are
on every label; values are converted to SI and validated only by :func:`read_scenario` (the
display edge), which raises :class:`InputError` with a message for the page.
:func:`set_controls` does the reverse (reset, a loaded scenario, a paper figure);
:func:`r_c_range` is the one rule that keeps R_c strictly between R_min and R_max. The
callbacks live in :mod:`app.dashboard.panels.model_panel`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import viser
from viser import Icon

from app.dashboard.compute.pipeline import dashboard_scenario
from app.dashboard.panels.specs import (
    ADVANCED,
    CSV_FORMAT_HINT,
    EVENT_BOXES,
    ROAD_OPTIONS,
    SLIDERS,
    STRATEGY_OPTIONS,
    InputError,
    label_of,
    r_c_range,
    set_value,
    strategy_label,
)
from model.params import SuspensionParams
from model.roads.events import EVENT_KINDS, parse_event_road
from model.roads.profiles import RoadProfile
from model.scenario import Scenario

__all__ = [
    "ModelFolders",
    "ModelHandles",
    "InputError",
    "build_model_handles",
    "read_scenario",
    "set_controls",
    "set_parameters",
    "check_control_ranges",
]

_PAPER = SuspensionParams()


@dataclass(frozen=True)
class ModelFolders:
    """Where the model's controls go: the main sliders, strategy and road, the advanced
    parameters (folders placed by the session, in the page's order)."""

    suspension: viser.GuiFolderHandle
    road: viser.GuiFolderHandle
    advanced: viser.GuiFolderHandle


@dataclass(frozen=True)
class ModelHandles:
    """Handles of every model control of one tab (built by :func:`build_model_handles`)."""

    sliders: dict[str, viser.GuiSliderHandle[float]]
    strategy: viser.GuiDropdownHandle[str]
    road: viser.GuiDropdownHandle[str]
    seed: viser.GuiNumberHandle[int]
    events: dict[str, viser.GuiNumberHandle[float]]
    upload: viser.GuiUploadButtonHandle
    road_info: viser.GuiMarkdownHandle
    advanced: dict[str, viser.GuiNumberHandle[float]]
    reset: viser.GuiButtonHandle

    def numeric(self) -> dict[str, viser.GuiSliderHandle[float] | viser.GuiNumberHandle[float]]:
        """Every parameter control, by parameter name (sliders and advanced)."""
        return {**self.sliders, **self.advanced}

    def follow_road(self) -> None:
        """Show the number boxes of the chosen event road (and hide the others)."""
        keys = EVENT_KINDS.get(ROAD_OPTIONS.get(self.road.value, ""), {})
        for key, box in self.events.items():
            box.visible = key in keys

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


def _sliders(gui: viser.GuiApi) -> dict[str, viser.GuiSliderHandle[float]]:
    out = {}
    for spec in SLIDERS:
        lo, hi = (spec.lo, spec.hi) if spec.name != "R_c" else r_c_range(_PAPER.R_min, _PAPER.R_max)
        out[spec.name] = gui.add_slider(
            spec.label, min=lo, max=hi, step=spec.step, initial_value=spec.default,
            hint=spec.hint,
        )  # fmt: skip
    return out


def _road_controls(
    gui: viser.GuiApi,
) -> tuple[
    viser.GuiDropdownHandle[str],
    viser.GuiNumberHandle[int],
    dict[str, viser.GuiNumberHandle[float]],
]:
    road = gui.add_dropdown(
        "road", tuple(ROAD_OPTIONS), initial_value=next(iter(ROAD_OPTIONS)),
        hint="Road input: the paper's smooth highway (C_sp = 4.8e-7, N = 2.1), an ISO 8608 "
        "class synthesised from its PSD, or an uploaded profile",
    )  # fmt: skip
    seed = gui.add_number(
        "road seed [–]", 0, min=0, max=1_000_000, step=1,
        hint="Seed of the random phases of the synthesised road (same seed, same road)",
    )  # fmt: skip
    events = {
        box.key: gui.add_number(
            box.label, box.default(), min=box.lo, max=box.hi, step=box.step, visible=False,
            hint="Of the event road chosen above (docs/model.md §3 c); the event starts this "
            "far from the start of the road" if box.key == "start" else None,
        )
        for box in EVENT_BOXES
    }  # fmt: skip
    return road, seed, events


def build_model_handles(gui: viser.GuiApi, folders: ModelFolders) -> ModelHandles:
    """Add the model's controls to one client's GUI, in ``folders``; return the handles.

    Parameters
    ----------
    gui : viser.GuiApi
        ``client.gui`` of a newly connected tab (never ``server.gui``: shared by all tabs).
    folders : ModelFolders
    """
    with folders.suspension:
        sliders = _sliders(gui)
    with folders.road:
        strategy = gui.add_dropdown(
            "strategy", tuple(STRATEGY_OPTIONS), initial_value=strategy_label("hybrid"),
            hint="Resistance law animated and shown in the Welch PSDs; E(t) and the metrics "
            "compare it with the paper's three laws",
        )  # fmt: skip
        road, seed, events = _road_controls(gui)
        upload = gui.add_upload_button(
            "Upload road CSV", icon=Icon.UPLOAD, mime_type=".csv,text/csv", hint=CSV_FORMAT_HINT
        )
        road_info = gui.add_markdown(f"<small>{CSV_FORMAT_HINT}</small>")
    advanced: dict[str, viser.GuiNumberHandle[float]] = {}
    with folders.advanced:
        for spec in ADVANCED:
            advanced[spec.name] = gui.add_number(
                spec.label, spec.default, min=spec.lo, max=spec.hi, step=spec.step,
                hint=spec.hint,
            )  # fmt: skip
    reset = gui.add_button(
        "Reset to the paper's values", icon=Icon.REFRESH, hint="Every parameter back to Table 1"
    )
    return ModelHandles(
        sliders=sliders, strategy=strategy, road=road, seed=seed, events=events, upload=upload,
        road_info=road_info, advanced=advanced, reset=reset,
    )  # fmt: skip


def read_scenario(controls: ModelHandles, profile: RoadProfile | None) -> Scenario:
    """Read and validate every model input of the tab (display units → SI).

    Parameters
    ----------
    controls : ModelHandles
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
    if road in EVENT_KINDS:
        road = _event_spec(controls, road)
    try:
        params = SuspensionParams(**values)
        return dashboard_scenario(params, strategy, road, int(seed), profile)
    except ValueError as exc:  # SuspensionParams' and Scenario's messages
        raise InputError(str(exc)) from None


def _event_spec(controls: ModelHandles, kind: str) -> str:
    """The event road text of the boxes of ``kind`` (SI, e.g. ``bump:height=0.05,…``)."""
    values = []
    for box in EVENT_BOXES:
        if box.key in EVENT_KINDS[kind]:
            value = float(controls.events[box.key].value)
            if not math.isfinite(value):
                raise InputError(f"{box.label} must be a finite number")
            values.append(f"{box.key}={value * box.to_si!r}")
    return f"{kind}:{','.join(values)}"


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


def set_parameters(controls: ModelHandles, params: SuspensionParams) -> None:
    """Set every parameter control from ``params`` (SI; R_min and R_max first, so the R_c
    slider's range follows)."""
    numeric = controls.numeric()
    for name in ("R_min", "R_max"):
        set_value(numeric[name], _SPECS[name].shown(params))
    r_c = controls.sliders["R_c"]
    r_c.min, r_c.max = r_c_range(params.R_min, params.R_max)
    for name, handle in numeric.items():
        set_value(handle, _SPECS[name].shown(params))


def set_controls(controls: ModelHandles, scenario: Scenario) -> None:
    """Set every model control of the tab from ``scenario``: parameters, strategy, road, seed.

    Checks first (:func:`check_control_ranges`) and changes nothing if a value does not fit.

    Raises
    ------
    InputError
        If a value does not fit its control.
    """
    check_control_ranges(scenario.params)
    event = parse_event_road(scenario.road) if scenario.road_kind == "event" else None
    road_label = label_of(ROAD_OPTIONS, event.kind if event else scenario.road)
    strategy = label_of(STRATEGY_OPTIONS, scenario.controller)
    boxes = {box.key: box for box in EVENT_BOXES}
    shown = {
        key: round(value / boxes[key].to_si, 10) for key, value in (event.values if event else ())
    }
    for key, value in shown.items():
        box = boxes[key]
        if not box.lo <= value <= box.hi:
            raise InputError(
                f"{box.label} = {value:g} is out of range: allowed {box.lo:g} … {box.hi:g}"
            )
    set_parameters(controls, scenario.params)
    for key, value in shown.items():
        set_value(controls.events[key], value)
    set_value(controls.strategy, strategy)
    set_value(controls.road, road_label)
    set_value(controls.seed, scenario.seed)
    controls.follow_road()
