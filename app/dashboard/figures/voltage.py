"""The capacitor voltage E(t) of the shown strategies, and the animation's cursor over it.

The cursor is not part of the figure: viser resends a whole plotly figure on every change, so
a cursor drawn in it would resend every E(t) curve a few times a second while the animation
plays. It is a tiny HTML element placed right after the plot (:func:`cursor_html`) and laid
over the plot's area: the figure has fixed pixel margins (:data:`MARGIN_PX`) and a fixed x
range 0 … duration, so the cursor's left edge is ``left margin + fraction × plot width``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from app.dashboard.compute.pipeline import TimeOutputs
from app.dashboard.figures.plot_style import (
    GHOST_COLOR,
    STRATEGY_COLORS,
    base_layout,
    figure,
    line_trace,
    stamped,
)
from app.plots import PrebuiltFigure, f32
from model.timedomain.controllers import CONTROLLER_SHORT_LABELS

__all__ = [
    "VOLTAGE_LAYOUT",
    "VOLTAGE_ASPECT",
    "MARGIN_PX",
    "CURSOR_COLOR",
    "voltage_figure",
    "cursor_html",
]

_MAX_PLOT_POINTS = 600  # per trace; E is smooth (the capacitor integrates)
VOLTAGE_ASPECT = 0.5
"""Height / width of the E(t) plot (viser sizes a plot by its width)."""
MARGIN_PX = {"l": 55, "r": 10, "t": 30, "b": 40}
"""Fixed margins of the E(t) plot [px]: the cursor is placed by them."""
CURSOR_COLOR = "#ff7f0e"

VOLTAGE_LAYOUT: dict[str, Any] = {
    **base_layout("voltage", "Capacitor voltage E(t), simulation of each strategy"),
    "xaxis": {"title": {"text": "time [s]", "standoff": 2}, "showgrid": True},
    "yaxis": {"title": {"text": "E [V]"}, "rangemode": "tozero"},
    "margin": {**MARGIN_PX, "autoexpand": False},
    "legend": {"x": 0.01, "y": 0.99, "xanchor": "left", "yanchor": "top", "font": {"size": 9},
               "bgcolor": "rgba(255,255,255,0.7)"},
}  # fmt: skip


def _decimate(t: NDArray[np.float64], y: NDArray[np.float64]) -> tuple[NDArray[np.float32], ...]:
    stride = max(math.ceil(t.size / _MAX_PLOT_POINTS), 1)
    return f32(t[::stride]), f32(y[::stride])


def voltage_figure(
    time: TimeOutputs, gen: int = 0, pinned: TimeOutputs | None = None
) -> PrebuiltFigure:
    """E(t) of every simulated strategy, the animated one thicker; the pinned reference's
    animated strategy in grey underneath. The x axis spans the run exactly (the cursor's
    scale)."""
    data: list[dict[str, Any]] = []
    if pinned is not None:
        label = CONTROLLER_SHORT_LABELS[pinned.selected]
        t, e = _decimate(pinned.run.series.time_s, pinned.run.series.capacitor_v)
        data.append(line_trace(t, e, f"pinned: {label}", ("x", "y"),
                               line={"color": GHOST_COLOR, "width": 2.0}))  # fmt: skip
    for name, run in time.runs.items():
        t, e = _decimate(run.series.time_s, run.series.capacitor_v)
        selected = name == time.selected
        label = CONTROLLER_SHORT_LABELS[name] + (" (animated)" if selected else "")
        color = STRATEGY_COLORS[name]
        line = {"color": color, "width": 2.6 if selected else 1.3}
        data.append(line_trace(t, e, label, ("x", "y"), line=line, hovertemplate="%{y:.3f} V"))
    layout = stamped(VOLTAGE_LAYOUT, gen)
    names = " / ".join(CONTROLLER_SHORT_LABELS[n] for n in time.runs)
    layout["title"]["text"] = f"Capacitor voltage E(t), simulation: {names}"
    layout["xaxis"]["range"] = [0.0, float(time.duration_s)]
    return figure(data, layout)


def cursor_html(fraction: float | None) -> str:
    """The E(t) cursor at ``fraction`` (0–1) of the run, as the content of a viser HTML
    element placed right after the E(t) plot; empty (no cursor) for None.

    The element is 0 px high; its content is laid over the plot above it. viser draws the
    plot in a box with margins ``--mantine-spacing-xs`` (as wide as the element otherwise)
    and a 1 px border, the plot as wide as the whole box and :data:`VOLTAGE_ASPECT` times as
    high, its top left corner inside the border; the box's padding (``xs − 0.5em``), border
    and margin lie between the plot's bottom and the element. (CSS percentages of padding
    refer to the width: ``padding-top`` gives the cursor its height.)
    """
    if fraction is None or not math.isfinite(fraction):
        return ""
    f = min(max(float(fraction), 0.0), 1.0)
    xs = "var(--mantine-spacing-xs)"
    m = MARGIN_PX
    plot_width = f"(100% - 2 * {xs})"
    left = f"calc({xs} + 1px + {m['l']}px + {f:.5f} * ({plot_width} - {m['l'] + m['r']}px))"
    bottom = f"calc(2 * {xs} - 0.5em + 1px + {m['b']}px)"
    height = f"calc({plot_width} * {VOLTAGE_ASPECT:g} - {m['t'] + m['b']}px)"
    line = (
        f"position:absolute;left:{left};bottom:{bottom};width:0;height:0;padding-top:{height};"
        f"border-left:1.5px dashed {CURSOR_COLOR};margin-left:-0.75px"
    )
    return (
        '<div style="position:relative;height:0;pointer-events:none">'
        f'<div data-kind="voltage-cursor" data-fraction="{f:.5f}" style="{line}"></div></div>'
    )
