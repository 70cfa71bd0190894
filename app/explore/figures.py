"""Figures of a design study, as plain plotly.js dicts (display units on every axis).

* :func:`pareto_matrix_spec` — scatter matrix of the objectives, every design with results in
  grey, the Pareto set in red (``pareto.html``);
* :func:`pareto_scatter_spec` — RI against MTD, colour = harvested energy, the Pareto set
  ringed (the dashboard's Explore tab).

Both titles say which strategies, roads and speed the simulations are of; with several
categories (strategy, road) the matrix shows the Pareto set of each in its own colour, and
every hover names the design's category. SI values are converted here only: MST and MTD in
mm, RI in m/s², energy in J.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from model.params import PARAM_UNITS
from model.studies.objectives import OBJECTIVE_METRICS
from model.studies.results import StudyResult
from model.timedomain.controllers import CONTROLLER_LABELS

__all__ = [
    "DISPLAY_UNITS",
    "axis_title",
    "study_title",
    "pareto_matrix_spec",
    "pareto_scatter_spec",
]

DISPLAY_UNITS: dict[str, tuple[float, str]] = {
    name: (1e3, "mm") if metric.unit == "m" else (1.0, metric.unit)
    for name, metric in OBJECTIVE_METRICS.items()
}
"""Objective name → (display value per SI value, display unit)."""
_GREY, _RED = "#9a9a9a", "#d62728"
CATEGORY_COLOURS: tuple[str, ...] = (
    *("#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2"),
    *("#17becf", "#bcbd22", "#7f7f7f"),
)
"""Colours of the categories' Pareto sets (plotly's defaults), repeated beyond ten."""


def axis_title(name: str) -> str:
    """E.g. ``"MTD [mm]"`` for the objective ``name``."""
    return f"{OBJECTIVE_METRICS[name].label} [{DISPLAY_UNITS[name][1]}]"


def study_title(result: StudyResult) -> str:
    """What the simulations are: strategies, roads, speed, duration and seeds."""
    s = result.study
    speed = "speed varied" if "speed" in s.names else f"{s.base.speed * 3.6:.4g} km/h"
    laws = ", ".join(CONTROLLER_LABELS[n] for n in s.strategies)
    roads = f"road{'s' if len(s.roads) > 1 else ''} {', '.join(s.roads)}"
    return (
        f"Simulations of {laws} — {roads}, {speed}, "
        f"{s.duration_s:g} s, mean of {s.n_seeds} road seed{'s' if s.n_seeds > 1 else ''}"
    )


def category_label(strategy: str, road: str) -> str:
    """E.g. ``"SAEMSS-A on-off hybrid, road C"``."""
    return f"{CONTROLLER_LABELS[strategy]}, road {road}"


def _values(result: StudyResult, name: str, rows: np.ndarray) -> list[float]:
    scale = DISPLAY_UNITS[name][0]
    return [float(v) for v in result.metric(OBJECTIVE_METRICS[name].key)[rows] * scale]


def _hover(result: StudyResult, rows: np.ndarray) -> list[str]:
    out = []
    for k in rows:
        d = result.designs[int(k)]
        parts = [
            f"{n} = {v:.4g} {PARAM_UNITS[n]}"
            for n, v in zip(result.study.names, d.values, strict=True)
        ]
        category = f"{d.strategy}, road {d.road}"
        out.append(f"design {d.index}<br>" + "<br>".join([*parts, category]))
    return out


def _split(result: StudyResult) -> tuple[np.ndarray, np.ndarray]:
    """Rows with results that are not in the Pareto set, and those that are."""
    ok = result.has_result
    return np.flatnonzero(ok & ~result.pareto), np.flatnonzero(ok & result.pareto)


def pareto_matrix_spec(result: StudyResult) -> dict[str, Any]:
    """Scatter matrix of the study's objectives (per-design means), Pareto set highlighted."""
    names = [o.name for o in result.study.objectives]
    rest, front = _split(result)
    groups = [(rest, "dominated designs", _GREY, 5)]
    categories = result.study.categories
    if len(categories) == 1:
        groups.append((front, "Pareto set", _RED, 8))
    for k, (strategy, road) in enumerate(categories if len(categories) > 1 else ()):
        mine = np.array(
            [i for i in front if (result.designs[i].strategy, result.designs[i].road)
             == (strategy, road)], dtype=int,
        )  # fmt: skip
        colour = CATEGORY_COLOURS[k % len(CATEGORY_COLOURS)]
        groups.append((mine, f"Pareto set: {category_label(strategy, road)}", colour, 8))
    traces = [_splom(result, names, *group) for group in groups]
    goals = ", ".join(o.description for o in result.study.objectives)
    missing = int(np.count_nonzero(~result.has_result))
    layout = {
        "title": {
            "text": f"{study_title(result)}<br><sub>Pareto set (in colour) over: {goals}; "
            f"{result.interval_note()}; {missing} design(s) without results "
            "(see designs.csv)</sub>"
        },
        "height": 300 + 220 * len(names),
        "width": 300 + 220 * len(names),
        "legend": {"orientation": "h", "y": -0.08},
        "dragmode": "select",
        "meta": {"kind": "explore-matrix"},
    }
    return {"data": traces, "layout": layout}


def _splom(
    result: StudyResult, names: list[str], rows: np.ndarray, label: str, colour: str, size: int
) -> dict[str, Any]:
    return {
        "type": "splom",
        "name": f"{label} ({len(rows)})",
        "dimensions": [{"label": axis_title(n), "values": _values(result, n, rows)} for n in names],
        "text": _hover(result, rows),
        "hovertemplate": "%{text}<extra></extra>",
        "marker": {"color": colour, "size": size, "line": {"width": 0}},
        "diagonal": {"visible": len(names) > 1},
        "showupperhalf": False,
    }


def pareto_scatter_spec(result: StudyResult, meta: dict[str, Any]) -> dict[str, Any]:
    """RI against MTD, colour = harvested energy, the Pareto set ringed in red."""
    rows = np.flatnonzero(result.has_result)
    front = np.flatnonzero(result.has_result & result.pareto)
    energy = _values(result, "energy", rows)
    points = {
        "type": "scatter",
        "mode": "markers",
        "name": f"designs ({len(rows)} of {len(result.designs)})",
        "x": _values(result, "mtd", rows),
        "y": _values(result, "ri", rows),
        "text": _hover(result, rows),
        "hovertemplate": "%{text}<br>MTD %{x:.4g} mm, RI %{y:.4g} m/s²<extra></extra>",
        "marker": {
            "color": energy,
            "colorscale": "Viridis",
            "size": 7,
            "colorbar": {"title": {"text": axis_title("energy"), "side": "right"}, "thickness": 12},
        },
    }
    ringed = {
        "type": "scatter",
        "mode": "markers",
        "name": f"Pareto set ({len(front)})",
        "x": _values(result, "mtd", front),
        "y": _values(result, "ri", front),
        "text": _hover(result, front),
        "hovertemplate": "%{text}<extra>Pareto set</extra>",
        "marker": {"color": "rgba(0,0,0,0)", "size": 13, "line": {"color": _RED, "width": 2}},
    }
    goals = ", ".join(o.text for o in result.study.objectives)
    layout = {
        "title": {
            "text": f"{study_title(result)}<br><sub>Pareto set over {goals} "
            f"(done {result.n_done}/{len(result.runs)} runs)</sub>",
            "font": {"size": 11},
            "x": 0.02,
            "xanchor": "left",
        },
        "xaxis": {"title": {"text": axis_title("mtd")}, "showgrid": True},
        "yaxis": {"title": {"text": axis_title("ri")}, "showgrid": True},
        "legend": {"orientation": "h", "yref": "container", "y": 0.0, "yanchor": "bottom"},
        "paper_bgcolor": "white",
        "plot_bgcolor": "white",
        "font": {"size": 10},
        "margin": {"l": 55, "r": 10, "t": 50, "b": 70, "autoexpand": False},
        "meta": meta,
    }
    return {"data": [points, ringed], "layout": layout}
