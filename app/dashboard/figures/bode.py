"""The Bode plot: H1–H3 of the paper's Section 2, of the modified model, and estimated from the
animated strategy's simulation — each curve says in the legend which model it comes from.

* solid: the paper's Section 2 PEMSS at R (EMD mass on the wheel, no k_a; docs/model.md §2);
* dashed: the modified model of the simulation (k_a in series, m_EMD between, E = 0;
  docs/model.md §2b) at the PEMSS's R — or, for a semi-active strategy, a magnitude band between
  R_min and R_max, the range its controller sets;
* dots: Ĥ = P_zg,x/P_zg,zg of the animated strategy's run where its coherence γ² > 0.9
  (where the run behaves linearly);
* grey: the pinned reference's modified-model curves, under the current ones.

Magnitude [dB] on top (H1 re 1 s⁻², H2 and H3 dimensionless), phase [°] below.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from app.dashboard.compute.pipeline import FrequencyOutputs, TimeOutputs
from app.dashboard.figures.plot_style import (
    FREQ_RANGE_HZ,
    GHOST_COLOR,
    H_COLORS,
    base_layout,
    decibels,
    figure,
    line_trace,
    log_x,
    merged_by_axes,
    stamped,
)
from app.plots import PrebuiltFigure, f32
from model.frequency.performance import FrequencyPanel
from model.timedomain.controllers import CONTROLLER_SHORT_LABELS

__all__ = ["BODE_LAYOUT", "COHERENCE_MIN", "bode_figure"]

COHERENCE_MIN = 0.9
"""Ĥ is drawn where γ² exceeds this."""
_ESTIMATE_POINTS = 40  # per H: dots at most, spread evenly on the log axis (each is an SVG node)
_H_NAMES = ("H1 body acc./z_g", "H2 susp. travel/z_g", "H3 tyre defl./z_g")
_MAG, _PHASE = ("x", "y"), ("x2", "y2")

BODE_LAYOUT: dict[str, Any] = {
    **base_layout("bode", "Bode of H1–H3: the paper's model and the simulated system"),
    "xaxis": log_x("y", showticklabels=False),
    "xaxis2": log_x("y2", "frequency [Hz]", matches="x"),
    "yaxis": {"domain": [0.53, 1.0], "title": {"text": "magnitude [dB] (H1 re 1/s²)"}},
    "yaxis2": {
        "domain": [0.0, 0.47],
        "title": {"text": "phase [°]"},
        "range": [-200, 200],
        "tickvals": [-180, -90, 0, 90, 180],
    },
}
BODE_LAYOUT["margin"] = {**BODE_LAYOUT["margin"], "b": 92}


def _responses(panel: FrequencyPanel) -> tuple[NDArray[np.complex128], ...]:
    r = panel.response
    return r.h1, r.h2, r.h3


def _curves(
    panel: FrequencyPanel, group: str, title: str, style: dict[str, Any], named: bool
) -> list[dict[str, Any]]:
    """Magnitude and phase of H1–H3 of one model: one legend entry per H (``named``, the name
    says the model) or one for all three (``title``)."""
    f = f32(panel.freq_hz)
    model = title.split(",")[0]
    out = []
    for k, (h, name, color) in enumerate(zip(_responses(panel), _H_NAMES, H_COLORS, strict=True)):
        label = f"{model}: {name}" if named else title
        common: dict[str, Any] = {"legendgroup": group, "line": {"color": color, **style}}
        entry: dict[str, Any] = {"showlegend": named or k == 0}
        out.append(line_trace(f, f32(decibels(h)), label, _MAG, **common, **entry))
        out.append(line_trace(f, f32(np.degrees(np.angle(h))), label, _PHASE, **common,
                              showlegend=False))  # fmt: skip
    return out


def _band(low: FrequencyPanel, high: FrequencyPanel, title: str) -> list[dict[str, Any]]:
    """Filled magnitude band between the curves of two panels, one legend entry."""
    f = f32(np.concatenate([low.freq_hz, low.freq_hz[::-1]]))
    out = []
    for k, (a, b, color) in enumerate(
        zip(_responses(low), _responses(high), H_COLORS, strict=True)
    ):
        y = f32(np.concatenate([decibels(a), decibels(b)[::-1]]))
        out.append(line_trace(
            f, y, title, _MAG, legendgroup="modified", fill="toself", opacity=0.35,
            line={"color": color, "width": 0.8, "dash": "dash"}, hoverinfo="skip",
            showlegend=k == 0,
        ))  # fmt: skip
    return out


def _estimated(time: TimeOutputs) -> list[dict[str, Any]]:
    est = time.run.estimate
    label = CONTROLLER_SHORT_LABELS[time.selected]
    title = f"Ĥ of the {label} simulation, γ² > {COHERENCE_MIN:g}"
    band = (est.freq_hz >= FREQ_RANGE_HZ[0]) & (est.freq_hz <= FREQ_RANGE_HZ[1])
    out = []
    responses = zip(
        (est.h1, est.h2, est.h3), (est.coherence1, est.coherence2, est.coherence3), H_COLORS,
        strict=True,
    )  # fmt: skip
    for k, (h, coh, color) in enumerate(responses):
        keep = np.flatnonzero(band & (coh > COHERENCE_MIN) & np.isfinite(h))
        keep = _thin_log(est.freq_hz, keep)
        f = f32(est.freq_hz[keep])
        marker = {"mode": "markers", "marker": {"color": color, "size": 4, "symbol": "circle"}}
        entry = {"showlegend": k == 0, "legendgroup": "estimate"}
        out.append(line_trace(f, f32(decibels(h[keep])), title, _MAG, **marker, **entry))
        out.append(line_trace(f, f32(np.degrees(np.angle(h[keep]))), title, _PHASE, **marker,
                              legendgroup="estimate", showlegend=False))  # fmt: skip
    return out


def _thin_log(freq_hz: NDArray[np.float64], index: NDArray[np.intp]) -> NDArray[np.intp]:
    """At most :data:`_ESTIMATE_POINTS` of ``index``, evenly spread on a log frequency axis."""
    if index.size <= _ESTIMATE_POINTS:
        return index
    f = freq_hz[index]
    targets = np.geomspace(f[0], f[-1], _ESTIMATE_POINTS)
    return np.unique(index[np.clip(np.searchsorted(f, targets), 0, index.size - 1)])


def _ghost(panels: Sequence[FrequencyPanel]) -> list[dict[str, Any]]:
    style = {"width": 1.0, "color": GHOST_COLOR}
    title = "pinned design (modified model)"
    return merged_by_axes(
        [t for panel in panels for t in _curves(panel, "pinned", title, style, named=False)]
    )


def bode_figure(
    freq: FrequencyOutputs,
    time: TimeOutputs | None,
    gen: int = 0,
    pinned: FrequencyOutputs | None = None,
    stage: str | None = None,
) -> PrebuiltFigure:
    """The Bode plot of the scenario (see the module docstring); ``time`` adds Ĥ.

    ``stage`` (``layout.meta.stage``): the recompute stage that sends the figure; by default
    ``"time"`` with Ĥ, else ``"frequency"``.
    """
    data = _ghost(pinned.animated) if pinned is not None else []
    data += _curves(freq.paper, "paper", f"Section 2 PEMSS (paper), R = {freq.r_ohm:g} Ω",
                    {"width": 1.6}, named=True)  # fmt: skip
    if freq.bounds:
        low, high = freq.bounds
        r_min, r_max = freq.bounds_ohm
        data += _band(low, high, f"modified model, E = 0: R_min … R_max = {r_min:g} … {r_max:g} Ω")
    else:
        title = f"modified model (simulated system), R = {freq.r_ohm:g} Ω, E = 0"
        data += _curves(freq.modified, "modified", title, {"width": 1.4, "dash": "dash"},
                        named=False)  # fmt: skip
    if time is not None:
        data += _estimated(time)
    stage = stage or ("time" if time is not None else "frequency")
    return figure(data, stamped(BODE_LAYOUT, gen, stage))
