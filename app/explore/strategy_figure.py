"""The strategy table's picture (docs/model.md §6), as a plain plotly.js dict.

Comfort (RI, W_k-weighted r.m.s. body acceleration [m/s²]) against road holding (r.m.s. tyre
deflection [mm]); lower left is better. The passive EMD swept over R is a line — the envelope
a semi-active law must beat — and each strategy a point with its 95 % interval bars on both
axes; the harvested energy ½ c_cap E² is the colour of every marker (one colour scale). Every
trace's legend says it is a simulation and of which model. With ``animated`` (the dashboard's
Strategies tab: the entry the tab animates) that entry's legend says "animated" and a red
ring, a trace of its own at the end, marks its point. SI values are converted here only.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from model.studies.strategy_table import PASSIVE_CURVE, STRATEGY, TableResult
from model.timedomain.controllers import CONTROLLER_SHORT_LABELS

__all__ = ["COMFORT_KEY", "ROAD_HOLDING_KEY", "ENERGY_KEY", "strategy_table_spec"]

COMFORT_KEY = "ride_index_m_s2"
ROAD_HOLDING_KEY = "rms_tyre_deflection_m"
ENERGY_KEY = "energy_capacitor_j"
_MM = 1e3
_SYMBOLS = (
    *("circle", "square", "diamond", "cross", "x", "triangle-up", "triangle-down", "star"),
    *("pentagon", "hexagram", "star-diamond", "hourglass", "triangle-left", "triangle-right"),
)
"""A marker per strategy (distinct for up to 14)."""


def _points(result: TableResult, rows: tuple[int, ...]) -> dict[str, list[float]]:
    """x, y and energy of ``rows`` with their interval half-widths, in display units."""
    ri, ri_lo, ri_hi = (v[list(rows)] for v in result.interval(COMFORT_KEY))
    td, td_lo, td_hi = (v[list(rows)] * _MM for v in result.interval(ROAD_HOLDING_KEY))
    energy = result.interval(ENERGY_KEY)[0][list(rows)]
    return {
        "x": td.tolist(),
        "x_plus": (td_hi - td).tolist(),
        "x_minus": (td - td_lo).tolist(),
        "y": ri.tolist(),
        "y_plus": (ri_hi - ri).tolist(),
        "y_minus": (ri - ri_lo).tolist(),
        "energy": energy.tolist(),
    }


def _bars(plus: list[float], minus: list[float]) -> dict[str, Any]:
    return {"type": "data", "symmetric": False, "array": plus, "arrayminus": minus, "width": 3}


def _hover(result: TableResult, k: int) -> str:
    entry = result.study.entries()[k]
    parts = [f"{entry.name}; {result.interval_note()}:"]
    for key, unit, scale in (
        (COMFORT_KEY, "m/s²", 1.0),
        (ROAD_HOLDING_KEY, "mm", _MM),
        (ENERGY_KEY, "J", 1.0),
    ):
        mean, lo, hi = (float(v[k]) * scale for v in result.interval(key))
        parts.append(f"{key} {mean:.4g} [{lo:.4g}, {hi:.4g}] {unit}")
    command = " ".join(entry.sim_args())
    return f"{entry.label}<br>" + "<br>".join(parts) + f"<br>emd-lab sim {command}"


def _curve_trace(result: TableResult) -> dict[str, Any]:
    rows = tuple(k for k in result.study.rows(PASSIVE_CURVE) if not result.reasons[k])
    p = _points(result, rows)
    r_ohm = [result.study.entries()[k].params.R for k in result.study.rows(PASSIVE_CURVE)]
    return {
        "type": "scatter",
        "mode": "lines+markers",
        "name": f"simulation: passive EMD ({CONTROLLER_SHORT_LABELS['passive']}) over R = "
        f"{min(r_ohm):.3g}–{max(r_ohm):.3g} Ω, the envelope to beat",
        "x": p["x"],
        "y": p["y"],
        "error_x": _bars(p["x_plus"], p["x_minus"]),
        "error_y": _bars(p["y_plus"], p["y_minus"]),
        "text": [_hover(result, k) for k in rows],
        "hovertemplate": "%{text}<extra></extra>",
        "line": {"color": "#555555", "width": 1.5},
        "marker": {"color": p["energy"], "coloraxis": "coloraxis", "size": 7},
        "meta": {"entries": [result.study.entries()[k].name for k in rows]},
    }


def _strategy_traces(result: TableResult, animated: int | None) -> list[dict[str, Any]]:
    traces = []
    for n, k in enumerate(result.study.rows(STRATEGY)):
        if result.reasons[k]:
            continue
        entry = result.study.entries()[k]
        p = _points(result, (k,))
        now = " — animated" if k == animated else ""
        traces.append(
            {
                "type": "scatter",
                "mode": "markers",
                "name": f"simulation: {entry.label}{now}",
                "x": p["x"],
                "y": p["y"],
                "error_x": _bars(p["x_plus"], p["x_minus"]),
                "error_y": _bars(p["y_plus"], p["y_minus"]),
                "text": [_hover(result, k)],
                "hovertemplate": "%{text}<extra></extra>",
                "marker": {
                    "color": p["energy"],
                    "coloraxis": "coloraxis",
                    "size": 12,
                    "symbol": _SYMBOLS[n % len(_SYMBOLS)],
                    "line": {"color": "black", "width": 1},
                },
                "meta": {"entries": [entry.name]},
            }
        )
    return traces


def _animated_trace(result: TableResult, k: int) -> dict[str, Any]:
    """A red ring around entry ``k``'s point: the entry the tab animates."""
    p = _points(result, (k,))
    return {
        "type": "scatter",
        "mode": "markers",
        "name": f"animated: simulation of {result.study.entries()[k].label}",
        "x": p["x"],
        "y": p["y"],
        "hoverinfo": "skip",
        "marker": {
            "symbol": "circle-open",
            "size": 26,
            "color": "#d62728",
            "line": {"color": "#d62728", "width": 3},
        },
        "meta": {"entries": [result.study.entries()[k].name], "animated": True},
    }


def strategy_table_spec(result: TableResult, animated: int | None = None) -> dict[str, Any]:
    """The comfort/road-holding plane of ``result`` (see the module docstring); ``animated``
    is the row of the entry the dashboard animates (marked), None for none."""
    t = result.study
    energy = result.interval(ENERGY_KEY)[0]
    finite = energy[np.isfinite(energy)]
    entries = t.entries()
    missing = [f"{e.name} ({r})" for e, r in zip(entries, result.reasons, strict=True) if r]
    note = f"; no results: {', '.join(missing)}" if missing else ""
    title = (
        f"Strategy table — simulations on road {t.road} at {t.base.speed * 3.6:.4g} km/h, "
        f"{t.duration_s:g} s per run, mean of {t.n_seeds} road seeds<br><sub>"
        f"bars: {result.interval_note()}; lower left is better: a semi-active law must lie "
        f"below or left of the passive curve{note}</sub>"
    )
    layout = {
        "title": {"text": title, "font": {"size": 13}},
        "xaxis": {"title": {"text": "road holding: r.m.s. tyre deflection [mm]"}},
        "yaxis": {"title": {"text": "comfort: RI, W_k-weighted r.m.s. body acceleration [m/s²]"}},
        "coloraxis": {
            "colorscale": "Viridis",
            "cmin": float(finite.min()) if finite.size else 0.0,
            "cmax": float(finite.max()) if finite.size else 1.0,
            "colorbar": {"title": {"text": "harvested energy ½ c_cap E² [J]", "side": "right"}},
        },
        "legend": {"orientation": "h", "yanchor": "top", "y": -0.15},
        "height": 800,
        "width": 1100,
        "paper_bgcolor": "white",
        "plot_bgcolor": "white",
        "meta": {"kind": "strategy-table", "entries": [e.name for e in entries]},
    }
    data = [_curve_trace(result), *_strategy_traces(result, animated)]
    if animated is not None and not result.reasons[animated]:
        data.append(_animated_trace(result, animated))
    return {"data": data, "layout": layout}
