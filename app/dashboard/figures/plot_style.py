"""What the dashboard's plots share: colours, the frequency axis, base layouts, placeholders.

Every figure's ``layout.meta`` carries ``{"kind": ..., "gen": ...}``: the kind names the plot
(``bode``, ``psd``, ``voltage``, …) and ``gen`` the recompute generation that produced it, so
the browser tests and the benchmark can tell when an update has been drawn.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from app.plots import PrebuiltFigure, message_annotation
from model.timedomain.laws.registry import LAWS

__all__ = [
    "FREQ_RANGE_HZ",
    "H_COLORS",
    "STRATEGY_COLORS",
    "GHOST_COLOR",
    "base_layout",
    "log_x",
    "stamped",
    "figure",
    "placeholder",
    "line_trace",
    "decibels",
]

FREQ_RANGE_HZ = (0.1, 100.0)
H_COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c")
"""Colours of H1 (body acceleration), H2 (suspension travel), H3 (tyre deflection), and of
the PSDs of the same quantities."""
STRATEGY_COLORS: dict[str, str] = {law.name: law.colour for law in LAWS}
"""Colour of each law's curves, from the law's module
(:attr:`~model.timedomain.laws.spec.LawSpec.colour`)."""
GHOST_COLOR = "rgba(120, 120, 120, 0.45)"
"""Grey of the pinned reference's curves, drawn under the current ones."""

_LEGEND = {
    "orientation": "h",
    "yref": "container",
    "y": 0.0,
    "yanchor": "bottom",
    "x": 0.0,
    "font": {"size": 9},
    "groupclick": "togglegroup",
}


def base_layout(kind: str, title: str) -> dict[str, Any]:
    """Title, white background, fixed margins, legend below, ``meta`` of plot ``kind``."""
    return {
        "title": {"text": title, "font": {"size": 12}, "x": 0.02, "xanchor": "left"},
        "paper_bgcolor": "white",
        "plot_bgcolor": "white",
        "font": {"size": 10},
        # Fixed margins: plotly's automatic margin pushes (legend outside the axes) raise
        # "_redrawFromAutoMarginCount" errors when viser re-mounts a plot during layout.
        "margin": {"l": 55, "r": 10, "t": 30, "b": 78, "autoexpand": False},
        "legend": dict(_LEGEND),
        "hovermode": "x unified",
        "meta": {"kind": kind, "gen": 0},
    }


def log_x(anchor: str, title: str | None = None, **extra: Any) -> dict[str, Any]:
    """A logarithmic frequency axis over :data:`FREQ_RANGE_HZ`."""
    axis: dict[str, Any] = {
        "type": "log",
        "range": [math.log10(FREQ_RANGE_HZ[0]), math.log10(FREQ_RANGE_HZ[1])],
        "anchor": anchor,
        "showgrid": True,
        **extra,
    }
    if title:
        axis["title"] = {"text": title, "standoff": 2}
    return axis


def stamped(template: Mapping[str, Any], gen: int, stage: str = "time") -> dict[str, Any]:
    """A copy of a layout template with ``meta.gen = gen`` and ``meta.stage = stage``.

    ``stage`` says which result the figure shows: ``"frequency"`` (the analytic models only)
    or ``"time"`` (it also holds results of the simulation).
    """
    layout = copy.deepcopy(dict(template))
    layout["meta"]["gen"] = int(gen)
    layout["meta"]["stage"] = stage
    return layout


def figure(data: list[dict[str, Any]], layout: dict[str, Any]) -> PrebuiltFigure:
    """The figure of ``data`` on ``layout``."""
    return PrebuiltFigure({"data": data, "layout": layout})


def placeholder(template: Mapping[str, Any], message: str = "computing…") -> PrebuiltFigure:
    """An empty plot on ``template`` with ``message`` in its middle (until a result lands)."""
    layout = stamped(template, 0)
    layout["annotations"] = [*layout.get("annotations", []), message_annotation(message)]
    return figure([], layout)


def line_trace(
    x: NDArray[Any], y: NDArray[Any], name: str, axes: tuple[str, str], **style: Any
) -> dict[str, Any]:
    """A scatter trace of lines on the subplot ``axes`` = (x axis, y axis)."""
    return {"type": "scatter", "mode": "lines", "x": x, "y": y, "name": name,
            "xaxis": axes[0], "yaxis": axes[1], **style}  # fmt: skip


def merged_by_axes(traces: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Line traces of one look joined into one trace per subplot, NaN between the pieces.

    Each trace costs plotly.js a draw of its own: the grey ghosts of a pin need no more than
    one per subplot. The first trace of each subplot gives the name, style and legend entry.
    """
    groups: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for trace in traces:
        groups.setdefault((trace["xaxis"], trace["yaxis"]), []).append(trace)
    legend = any(t.get("showlegend", True) for t in traces)
    gap = np.array([np.nan], dtype=np.float32)
    out = []
    for k, pieces in enumerate(groups.values()):
        joined = {**pieces[0], "showlegend": legend and k == 0}
        for axis in ("x", "y"):
            parts = [p for t in pieces for p in (np.asarray(t[axis], dtype=np.float32), gap)]
            joined[axis] = np.concatenate(parts[:-1])
        out.append(joined)
    return out


def decibels(h: NDArray[np.complex128]) -> NDArray[np.float64]:
    """20 log10 |h| [dB]."""
    return 20.0 * np.log10(np.maximum(np.abs(h), 1e-300))
