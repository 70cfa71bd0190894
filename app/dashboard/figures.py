"""Plotly figures and text readouts of the dashboard, built from model results.

Display edge: SI values from the model are converted here (Hz, dB, degrees, mm, km/h). Figures
are assembled as plain dicts on a prebuilt layout and serialised directly
(:class:`app.plots.PrebuiltFigure`): ``make_subplots`` and plotly's validation would cost
10–30 ms per update.

Every figure's ``layout.meta`` carries ``{"kind": ..., "gen": ...}``: the kind names the plot
(``bode``, ``psd``, ``voltage``) and ``gen`` the recompute generation that produced it, so the
browser tests and the benchmark can tell when an update has been drawn.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from app.dashboard.pipeline import ControllerRun, FrequencyOutputs, TimeOutputs
from app.plots import PrebuiltFigure, f32, message_annotation
from model.controllers import CONTROLLER_NAMES, CONTROLLER_SHORT_LABELS
from model.weighting import comfort_band

__all__ = [
    "FREQ_RANGE_HZ",
    "STRATEGY_COLORS",
    "bode_figure",
    "psd_figure",
    "voltage_figure",
    "metrics_markdown",
    "empty_figure",
]

FREQ_RANGE_HZ = (0.1, 100.0)
STRATEGY_COLORS = {"passive": "#7f7f7f", "hybrid": "#1f77b4", "skyhook": "#d62728"}
_H_COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c")
_MAX_PLOT_POINTS = 600  # E(t) trace; E is smooth (the capacitor integrates)
_WELCH_POINTS = 150


def _font() -> dict[str, Any]:
    return {"size": 10}


_LEGEND = {
    "orientation": "h",
    "yref": "container",
    "y": 0.0,
    "yanchor": "bottom",
    "x": 0.0,
    "font": {"size": 9},
}


def _base_layout(kind: str, title: str) -> dict[str, Any]:
    return {
        "title": {"text": title, "font": {"size": 12}, "x": 0.02, "xanchor": "left"},
        "paper_bgcolor": "white",
        "plot_bgcolor": "white",
        "font": _font(),
        # Fixed margins: plotly's automatic margin pushes (legend outside the axes) raise
        # "_redrawFromAutoMarginCount" errors when viser re-mounts a plot during layout.
        "margin": {"l": 55, "r": 10, "t": 30, "b": 78, "autoexpand": False},
        "legend": _LEGEND,
        "hovermode": "x unified",
        "meta": {"kind": kind, "gen": 0},
    }


def _log_x(anchor: str, title: str | None = None, **extra: Any) -> dict[str, Any]:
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


_BODE_LAYOUT: dict[str, Any] = {
    **_base_layout("bode", "Bode — passive EMD (PEMSS): H1, H2, H3"),
    "xaxis": _log_x("y", showticklabels=False),
    "xaxis2": _log_x("y2", "frequency [Hz]", matches="x"),
    "yaxis": {"domain": [0.53, 1.0], "title": {"text": "magnitude [dB]"}},
    "yaxis2": {
        "domain": [0.0, 0.47],
        "title": {"text": "phase [°]"},
        "range": [-200, 200],
        "tickvals": [-180, -90, 0, 90, 180],
    },
}

_PSD_QUANTITIES = (
    ("road input z_g", "#555555", "x2", "y2"),
    ("body acceleration", _H_COLORS[0], "x", "y"),
    ("suspension travel", _H_COLORS[1], "x2", "y2"),
    ("tyre deflection", _H_COLORS[2], "x2", "y2"),
)
"""Name, colour (that of H1–H3 in the Bode plot) and axes of each PSD: body acceleration on
top, the three displacement PSDs (same unit) below. Two panels, not four: each plotly subplot
costs the browser ~8 ms per update."""


def _psd_layout() -> dict[str, Any]:
    layout = _base_layout("psd", _PSD_TITLE)
    domains_y = ([0.56, 0.93], [0.0, 0.42])
    units = ("body acc. [(m/s²)²/(rad/s)]", "displacements [m²/(rad/s)]")
    for k, (domain, unit) in enumerate(zip(domains_y, units, strict=True)):
        suffix = "" if k == 0 else "2"
        below = {"matches": "x"} if k == 1 else {"showticklabels": False}
        layout[f"xaxis{suffix}"] = _log_x(
            f"y{suffix}", "frequency [Hz]" if k == 1 else None, **below
        )
        layout[f"yaxis{suffix}"] = {
            "type": "log",
            "anchor": f"x{suffix}",
            "domain": domain,
            "exponentformat": "power",
            "showexponent": "all",
            "title": {"text": unit, "font": {"size": 9}},
        }
    layout["margin"] = {**layout["margin"], "l": 62, "b": 96}
    return layout


_PSD_TITLE = "PSDs: analytic PEMSS, Eq. 10–11 (solid) vs Welch of the simulation (dotted)"
_PSD_LAYOUT = _psd_layout()

_VOLTAGE_LAYOUT: dict[str, Any] = {
    **_base_layout("voltage", "Capacitor voltage E(t): PEMSS / SAEMSS-A / SAEMSS-B"),
    "xaxis": {"title": {"text": "time [s]", "standoff": 2}, "showgrid": True},
    "yaxis": {"title": {"text": "E [V]"}, "rangemode": "tozero"},
    "margin": {"l": 55, "r": 10, "t": 30, "b": 40, "autoexpand": False},
    "legend": {
        "x": 0.01,
        "y": 0.99,
        "xanchor": "left",
        "yanchor": "top",
        "font": {"size": 9},
        "bgcolor": "rgba(255,255,255,0.7)",
    },
}


def _layout(template: Mapping[str, Any], gen: int) -> dict[str, Any]:
    layout = copy.deepcopy(dict(template))
    layout["meta"]["gen"] = int(gen)
    return layout


def _figure(data: list[dict[str, Any]], layout: dict[str, Any]) -> PrebuiltFigure:
    return PrebuiltFigure({"data": data, "layout": layout})


def empty_figure(kind: str, message: str = "computing…") -> PrebuiltFigure:
    """Placeholder shown until the first result lands."""
    template = {"bode": _BODE_LAYOUT, "psd": _PSD_LAYOUT, "voltage": _VOLTAGE_LAYOUT}[kind]
    layout = _layout(template, 0)
    layout["annotations"] = [*layout.get("annotations", []), message_annotation(message)]
    return _figure([], layout)


def bode_figure(freq: FrequencyOutputs, gen: int = 0) -> PrebuiltFigure:
    """Magnitude [dB] and phase [°] of H1 (re 1 s⁻²), H2, H3 over 0.1–100 Hz (log)."""
    resp = freq.panel.response
    f = f32(resp.freq_hz)
    data: list[dict[str, Any]] = []
    names = ("H1 body acc./z_g [dB re 1/s²]", "H2 susp. travel/z_g", "H3 tyre defl./z_g")
    for h, name, color in zip((resp.h1, resp.h2, resp.h3), names, _H_COLORS, strict=True):
        mag_db = 20.0 * np.log10(np.maximum(np.abs(h), 1e-300))
        phase = np.degrees(np.angle(h))
        data.append(
            {
                "type": "scatter",
                "mode": "lines",
                "x": f,
                "y": f32(mag_db),
                "name": name,
                "legendgroup": name,
                "line": {"color": color, "width": 1.6},
                "xaxis": "x",
                "yaxis": "y",
            }
        )
        data.append(
            {
                "type": "scatter",
                "mode": "lines",
                "x": f,
                "y": f32(phase),
                "name": name,
                "legendgroup": name,
                "showlegend": False,
                "line": {"color": color, "width": 1.2},
                "xaxis": "x2",
                "yaxis": "y2",
            }
        )
    return _figure(data, _layout(_BODE_LAYOUT, gen))


def _welch_band(
    freq_hz: NDArray[np.float64], *psds: NDArray[np.float64]
) -> tuple[NDArray[np.float64], ...]:
    """Welch bins inside the plotted band, thinned to ~50 per decade on the log axis."""
    band = np.flatnonzero((freq_hz >= FREQ_RANGE_HZ[0]) & (freq_hz <= FREQ_RANGE_HZ[1]))
    if band.size == 0:
        return (freq_hz[band], *(p[band] for p in psds))
    targets = np.geomspace(freq_hz[band[0]], freq_hz[band[-1]], _WELCH_POINTS)
    keep = np.unique(band[np.clip(np.searchsorted(freq_hz[band], targets), 0, band.size - 1)])
    # per Hz → per rad/s (G(ω) = G(f) / 2π), to compare with Eq. 10–11
    return (freq_hz[keep], *(p[keep] / (2.0 * np.pi) for p in psds))


def psd_figure(
    freq: FrequencyOutputs | None, time: TimeOutputs | None, gen: int = 0
) -> PrebuiltFigure:
    """Road input, body acceleration, suspension travel and tyre deflection PSDs per rad/s.

    Solid lines: analytic PSDs of the passive model (Eq. 10, 11) for a named road, named
    ``"analytic: …"``. Dotted: Welch PSDs of the time simulation of the selected strategy
    (after the settling time), named ``"Welch: …"``, in the same colour.
    """
    data: list[dict[str, Any]] = []
    if freq is not None and freq.has_road_psd:
        p = freq.panel
        f = f32(p.freq_hz)
        analytic = (
            p.road_psd,
            p.psd_body_acceleration,
            p.psd_suspension_travel,
            p.psd_tyre_deflection,
        )
        for (name, color, xa, ya), y in zip(_PSD_QUANTITIES, analytic, strict=True):
            data.append(
                {
                    "type": "scatter",
                    "mode": "lines",
                    "x": f,
                    "y": f32(y),
                    "name": f"analytic: {name}",
                    "legendgroup": name,
                    "line": {"color": color, "width": 1.4},
                    "xaxis": xa,
                    "yaxis": ya,
                }
            )
    layout = _layout(_PSD_LAYOUT, gen)
    for axis, panel in (("yaxis", "y"), ("yaxis2", "y2")):
        curves = [t["y"] for t in data if t["yaxis"] == panel]
        if curves:  # fit the analytic curves; Welch bins beyond them (no road content) clip
            both = np.concatenate(curves)
            both = both[np.isfinite(both) & (both > 0)]
            if both.size:
                lo, hi = np.log10(both.min()), np.log10(both.max())
                layout[axis]["range"] = [float(lo) - 1.0, float(hi) + 1.0]
    if time is not None:
        run = time.run
        w = run.welch
        fw, road, body, travel, tyre = _welch_band(
            w.freq_hz, w.road_input, w.body_acc, w.suspension_travel, w.tyre_deflection
        )
        in_legend = not data  # beside analytic lines the title explains the dotted ones
        for (name, color, xa, ya), y in zip(
            _PSD_QUANTITIES, (road, body, travel, tyre), strict=True
        ):
            positive = y > 0
            data.append(
                {
                    "type": "scatter",
                    "mode": "lines",
                    "x": f32(fw[positive]),
                    "y": f32(y[positive]),
                    "name": f"Welch: {name}",
                    "legendgroup": name,
                    "showlegend": in_legend,
                    "line": {"color": color, "width": 1.2, "dash": "dot"},
                    "xaxis": xa,
                    "yaxis": ya,
                }
            )
        layout["title"]["text"] = _PSD_TITLE.replace(
            "the simulation", f"the {CONTROLLER_SHORT_LABELS[run.controller]} simulation"
        )
    if freq is not None and not freq.has_road_psd:
        layout["title"]["text"] = (
            "PSDs: Welch of the simulation (an uploaded road has no Eq. 11 PSD)"
        )
    return _figure(data, layout)


def _decimate(t: NDArray[np.float64], *ys: NDArray[np.float64]) -> tuple[NDArray[np.float32], ...]:
    stride = max(math.ceil(t.size / _MAX_PLOT_POINTS), 1)
    return tuple(f32(a[::stride]) for a in (t, *ys))


def voltage_figure(time: TimeOutputs, cursor_s: float = 0.0, gen: int = 0) -> PrebuiltFigure:
    """E(t) of the three strategies, the selected one thicker, with a cursor at ``cursor_s``."""
    data: list[dict[str, Any]] = []
    for name in CONTROLLER_NAMES:
        run: ControllerRun = time.runs[name]
        t, e = _decimate(run.series.time_s, run.series.capacitor_v)
        selected = name == time.selected
        data.append(
            {
                "type": "scatter",
                "mode": "lines",
                "x": t,
                "y": e,
                "name": CONTROLLER_SHORT_LABELS[name] + (" (animated)" if selected else ""),
                "line": {"color": STRATEGY_COLORS[name], "width": 2.6 if selected else 1.3},
                "hovertemplate": "%{y:.3f} V",
            }
        )
    layout = _layout(_VOLTAGE_LAYOUT, gen)
    layout["xaxis"]["range"] = [0.0, float(time.duration_s)]
    layout["shapes"] = [
        {
            "type": "line",
            "xref": "x",
            "yref": "paper",
            "x0": float(cursor_s),
            "x1": float(cursor_s),
            "y0": 0.0,
            "y1": 1.0,
            "line": {"color": "#ff7f0e", "width": 1.5, "dash": "dot"},
        }
    ]
    return _figure(data, layout)


def _fmt(value: float, digits: int = 3) -> str:
    return f"{value:.{digits}g}"


def metrics_markdown(freq: FrequencyOutputs | None, time: TimeOutputs | None) -> str:
    """Metrics readout: RI with its ISO 2631-1 band, MST, MTD, final E, energies (markdown)."""
    lines: list[str] = []
    if freq is not None and freq.has_road_psd:
        ri = freq.panel.ride_index_m_s2
        lines.append(
            f"**Frequency domain (PEMSS, Eq. 10):** RI = {_fmt(ri)} m/s² — {comfort_band(ri)}"
        )
    elif freq is not None:
        lines.append("**Frequency domain:** uploaded road, no analytic RI")
    if time is None:
        lines.append("")
        lines.append("*time-domain results: computing…*")
        return "\n".join(lines)
    header = [
        "",
        *(
            CONTROLLER_SHORT_LABELS[n] + (" ▶" if n == time.selected else "")
            for n in CONTROLLER_NAMES
        ),
    ]
    rows: list[list[str]] = [
        ["RI [m/s²]"],
        ["comfort (ISO 2631-1)"],
        ["MST [mm]"],
        ["MTD [mm]"],
        ["final E [V]"],
        ["harvested ½cE² [J]"],
        ["dissipated ∫Ri² [J]"],
        ["friction ∫c_e v² [J]"],
        ["mech. in ∫Φ i v [J]"],
    ]
    for name in CONTROLLER_NAMES:
        m = time.runs[name].metrics
        values = (
            _fmt(m.ride_index_m_s2),
            comfort_band(m.ride_index_m_s2),
            _fmt(m.max_suspension_travel_m * 1e3),
            _fmt(m.max_tyre_deflection_m * 1e3),
            _fmt(m.capacitor_voltage_final_v),
            _fmt(m.energy_capacitor_j),
            _fmt(m.energy_resistor_j),
            _fmt(m.energy_friction_j),
            _fmt(m.energy_mechanical_in_j),
        )
        for row, value in zip(rows, values, strict=True):
            row.append(value)
    lines.append("")
    lines.append(
        f"**Time domain** ({time.duration_s:g} s at {time.speed_m_s * 3.6:.4g} km/h on "
        f"{time.road_label}; metrics after {time.runs[time.selected].metrics.settle_s:g} s):"
    )
    lines.append("")
    lines.append("| " + " | ".join(header) + " |")
    lines.append("|" + "---|" * len(header))
    for row in rows:
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)
