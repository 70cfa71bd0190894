"""The PSD plot: each simulated Welch PSD over the analytic PSD of the same model.

Body acceleration on top; road input, suspension travel and tyre deflection below (they share
m²/(rad/s)), per rad/s like Eq. 10–11, in the Bode colours:

* solid: the analytic PSDs (Eq. 10) of the modified model — the system the simulation
  integrates — at the PEMSS's R, or a band between R_min and R_max for a semi-active
  strategy; the road input of Eq. 11 in grey;
* dotted: Welch PSDs of the animated strategy's simulation (after the settling time);
* the paper's Section 2 PSDs are there too, hidden until clicked in the legend and labelled as
  the paper's model, not the simulated system;
* grey dots: the pinned reference's Welch PSDs.

Two panels, not four: each plotly subplot costs the browser ~8 ms per update.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from app.dashboard.compute.pipeline import FrequencyOutputs, TimeOutputs
from app.dashboard.figures.plot_style import (
    FREQ_RANGE_HZ,
    GHOST_COLOR,
    H_COLORS,
    base_layout,
    figure,
    line_trace,
    log_x,
    merged_by_axes,
    stamped,
)
from app.plots import PrebuiltFigure, f32
from model.frequency.performance import FrequencyPanel
from model.timedomain.controllers import CONTROLLER_SHORT_LABELS
from model.timedomain.metrics import WelchPsds

__all__ = ["PSD_LAYOUT", "psd_figure"]

_WELCH_POINTS = 150
_ROAD = ("road input z_g", "#555555", ("x2", "y2"))
_OUTPUTS = (
    ("body acceleration", H_COLORS[0], ("x", "y")),
    ("suspension travel", H_COLORS[1], ("x2", "y2")),
    ("tyre deflection", H_COLORS[2], ("x2", "y2")),
)


def _psd_layout() -> dict[str, Any]:
    layout = base_layout("psd", "PSDs of the simulated system: analytic (solid) and Welch (dotted)")
    domains_y = ([0.56, 0.93], [0.0, 0.42])
    units = ("body acc. [(m/s²)²/(rad/s)]", "displacements [m²/(rad/s)]")
    for k, (domain, unit) in enumerate(zip(domains_y, units, strict=True)):
        suffix = "" if k == 0 else "2"
        below = {"matches": "x"} if k == 1 else {"showticklabels": False}
        title = "frequency [Hz]" if k == 1 else None
        layout[f"xaxis{suffix}"] = log_x(f"y{suffix}", title, **below)
        layout[f"yaxis{suffix}"] = {
            "type": "log",
            "anchor": f"x{suffix}",
            "domain": domain,
            "exponentformat": "power",
            "showexponent": "all",
            "title": {"text": unit, "font": {"size": 9}},
        }
    layout["margin"] = {**layout["margin"], "l": 62, "b": 110}
    return layout


PSD_LAYOUT = _psd_layout()


def _outputs(panel: FrequencyPanel) -> tuple[NDArray[np.float64], ...]:
    return panel.psd_body_acceleration, panel.psd_suspension_travel, panel.psd_tyre_deflection


def _entry(group: str, title: str, first: bool) -> dict[str, Any]:
    return {"legendgroup": group, "showlegend": first, "name": title}


def _analytic(freq: FrequencyOutputs) -> list[dict[str, Any]]:
    f = f32(freq.paper.freq_hz)
    name, color, axes = _ROAD
    data = [line_trace(f, f32(freq.paper.road_psd), f"Eq. 11: {name}", axes,
                       line={"color": color, "width": 1.2}, legendgroup="road")]  # fmt: skip
    if freq.bounds:
        low, high = freq.bounds
        r_min, r_max = freq.bounds_ohm
        title = f"modified model, E = 0: band R_min … R_max = {r_min:g} … {r_max:g} Ω"
        ff = f32(np.concatenate([low.freq_hz, low.freq_hz[::-1]]))
        for k, (a, b, (_, color, axes)) in enumerate(
            zip(_outputs(low), _outputs(high), _OUTPUTS, strict=True)
        ):
            data.append(line_trace(ff, f32(np.concatenate([a, b[::-1]])), axes=axes,
                                   fill="toself", opacity=0.35, hoverinfo="skip",
                                   line={"color": color, "width": 0.8},
                                   **_entry("modified", title, k == 0)))  # fmt: skip
    else:
        title = f"modified model, E = 0: analytic at R = {freq.r_ohm:g} Ω"
        for k, (y, (_, color, axes)) in enumerate(
            zip(_outputs(freq.modified), _OUTPUTS, strict=True)
        ):
            data.append(line_trace(f, f32(y), axes=axes, line={"color": color, "width": 1.4},
                                   **_entry("modified", title, k == 0)))  # fmt: skip
    title = f"Section 2 PEMSS (paper's model, not simulated): R = {freq.r_ohm:g} Ω"
    for k, (y, (_, color, axes)) in enumerate(zip(_outputs(freq.paper), _OUTPUTS, strict=True)):
        data.append(line_trace(f, f32(y), axes=axes, visible="legendonly",
                               line={"color": color, "width": 1.0, "dash": "dashdot"},
                               **_entry("paper", title, k == 0)))  # fmt: skip
    return data


def _welch_band(w: WelchPsds) -> tuple[NDArray[np.float64], ...]:
    """Welch bins inside the plotted band, thinned to ~50 per decade, per rad/s."""
    freq_hz = w.freq_hz
    psds = (w.road_input, w.body_acc, w.suspension_travel, w.tyre_deflection)
    band = np.flatnonzero((freq_hz >= FREQ_RANGE_HZ[0]) & (freq_hz <= FREQ_RANGE_HZ[1]))
    if band.size:
        targets = np.geomspace(freq_hz[band[0]], freq_hz[band[-1]], _WELCH_POINTS)
        band = np.unique(band[np.clip(np.searchsorted(freq_hz[band], targets), 0, band.size - 1)])
    # per Hz → per rad/s (G(ω) = G(f) / 2π), to compare with Eq. 10–11
    return (freq_hz[band], *(p[band] / (2.0 * np.pi) for p in psds))


def _welch(w: WelchPsds, title: str, ghost: bool) -> list[dict[str, Any]]:
    fw, *psds = _welch_band(w)
    data = []
    for k, (y, (_, color, axes)) in enumerate(zip(psds, (_ROAD, *_OUTPUTS), strict=True)):
        positive = y > 0
        line = {"color": GHOST_COLOR if ghost else color, "width": 1.2, "dash": "dot"}
        entry = _entry("pinned" if ghost else "welch", title, k == 0)
        data.append(line_trace(f32(fw[positive]), f32(y[positive]), axes=axes, line=line, **entry))
    return merged_by_axes(data) if ghost else data


def _fit_ranges(layout: dict[str, Any], data: list[dict[str, Any]]) -> None:
    """y ranges fitted to the visible analytic curves (Welch bins beyond them clip)."""
    for axis, panel in (("yaxis", "y"), ("yaxis2", "y2")):
        curves = [t["y"] for t in data if t["yaxis"] == panel and t.get("visible", True) is True]
        values = np.concatenate(curves) if curves else np.empty(0)
        values = values[np.isfinite(values) & (values > 0)]
        if values.size:
            lo, hi = np.log10(values.min()), np.log10(values.max())
            layout[axis]["range"] = [float(lo) - 1.0, float(hi) + 1.0]


def psd_figure(
    freq: FrequencyOutputs | None,
    time: TimeOutputs | None,
    gen: int = 0,
    pinned: TimeOutputs | None = None,
    stage: str | None = None,
) -> PrebuiltFigure:
    """The PSD plot of the scenario (see the module docstring); ``stage`` as for
    :func:`app.dashboard.figures.bode.bode_figure` (``"time"`` with Welch PSDs by default)."""
    layout = stamped(PSD_LAYOUT, gen, stage or ("time" if time is not None else "frequency"))
    data = _analytic(freq) if freq is not None and freq.has_road_psd else []
    _fit_ranges(layout, data)
    if pinned is not None:
        label = CONTROLLER_SHORT_LABELS[pinned.selected]
        data = _welch(pinned.run.welch, f"pinned: Welch of its {label} simulation", True) + data
    if time is not None:
        label = CONTROLLER_SHORT_LABELS[time.selected]
        data += _welch(time.run.welch, f"Welch of the {label} simulation (dotted)", False)
    if freq is not None and not freq.has_road_psd:
        layout["title"]["text"] = "PSDs: Welch of the simulation (this road has no Eq. 11 PSD)"
    return figure(data, layout)
