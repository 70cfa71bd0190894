"""Where the energy goes: a Sankey diagram of the mechanical energy into the EMD over the run.

The EMD takes in ∫(Φ i + c_e v) v dt (v = ż_sE; its inertia I_e only stores and returns
kinetic energy). That splits into friction ∫c_e v² dt and the circuit's ∫Φ i v dt, which in
turn ends in the resistor ∫R i² dt, the capacitor ½ c_cap E² and the coil ½ L_i i² (at the
end of the run). The integrator's energy balance closes to the reported error (docs/model.md §3):
the four flows add up to the input within it. With a pinned reference its flow is drawn beside.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from app.dashboard.compute.pipeline import ControllerRun, TimeOutputs
from app.dashboard.figures.plot_style import base_layout, figure, stamped
from app.plots import PrebuiltFigure
from model.timedomain.controllers import CONTROLLER_SHORT_LABELS

__all__ = ["EnergyFlows", "energy_flows", "ENERGY_LAYOUT", "energy_figure"]

_NODES = (
    "mechanical energy into the EMD",
    "friction ∫c_e v² dt",
    "resistor ∫R i² dt",
    "capacitor ½c_cap E²",
    "coil ½L_i i²",
)
_COLORS = ("#7f7f7f", "#8c564b", "#d62728", "#2ca02c", "#9467bd")

ENERGY_LAYOUT: dict[str, Any] = {
    **base_layout("energy", "Energy flow over the run (simulation) [J]"),
    "margin": {"l": 10, "r": 10, "t": 30, "b": 10, "autoexpand": False},
}


@dataclass(frozen=True)
class EnergyFlows:
    """The energies of one run [J] (see the module docstring)."""

    mechanical_in_j: float
    friction_j: float
    resistor_j: float
    capacitor_j: float
    coil_j: float

    @property
    def flows_j(self) -> tuple[float, float, float, float]:
        """Friction, resistor, capacitor, coil [J]."""
        return self.friction_j, self.resistor_j, self.capacitor_j, self.coil_j

    @property
    def balance_error_j(self) -> float:
        """Input minus the four flows [J]: the integrator's closing error."""
        return self.mechanical_in_j - sum(self.flows_j)


def energy_flows(run: ControllerRun) -> EnergyFlows:
    """The energy flows of ``run`` from its metrics and final state."""
    m, series = run.metrics, run.series
    coil = 0.5 * series.params.Li * float(series.current_a[-1]) ** 2
    return EnergyFlows(
        mechanical_in_j=m.energy_mechanical_in_j + m.energy_friction_j,
        friction_j=m.energy_friction_j,
        resistor_j=m.energy_resistor_j,
        capacitor_j=m.energy_capacitor_j,
        coil_j=coil,
    )


def _sankey(flows: EnergyFlows, title: str, domain: list[float]) -> dict[str, Any]:
    labels = [
        f"{name}: {value:.3g} J"
        for name, value in zip(_NODES, (flows.mechanical_in_j, *flows.flows_j), strict=True)
    ]
    return {
        "type": "sankey",
        "name": title,
        "domain": {"x": domain, "y": [0.0, 0.9]},
        "arrangement": "fixed",
        "valueformat": ".3g",
        "valuesuffix": " J",
        "node": {"label": labels, "color": list(_COLORS), "pad": 12, "thickness": 12},
        "link": {
            "source": [0, 0, 0, 0],
            "target": [1, 2, 3, 4],
            "value": [max(v, 0.0) for v in flows.flows_j],
            "color": ["rgba(140,86,75,0.4)", "rgba(214,39,40,0.4)", "rgba(44,160,44,0.4)",
                      "rgba(148,103,189,0.4)"],
        },
    }  # fmt: skip


def _annotation(flows: EnergyFlows, title: str, x: float) -> dict[str, Any]:
    error = flows.balance_error_j
    share = error / flows.mechanical_in_j if flows.mechanical_in_j > 0 else 0.0
    return {
        "text": f"{title} — balance error {error:+.2g} J ({share:+.1e} of the input)",
        "xref": "paper", "yref": "paper", "x": x, "y": 0.97, "xanchor": "center",
        "showarrow": False, "font": {"size": 9},
    }  # fmt: skip


def energy_figure(
    time: TimeOutputs, gen: int = 0, pinned: TimeOutputs | None = None
) -> PrebuiltFigure:
    """The animated strategy's energy flow (and the pinned reference's beside it)."""
    parts = [(time, "now")] if pinned is None else [(time, "now"), (pinned, "pinned")]
    width = 1.0 / len(parts)
    data, notes, flows_meta = [], [], []
    for k, (t, which) in enumerate(parts):
        flows = energy_flows(t.run)
        title = f"{which}: {CONTROLLER_SHORT_LABELS[t.selected]}"
        data.append(_sankey(flows, title, [k * width + 0.01, (k + 1) * width - 0.01]))
        notes.append(_annotation(flows, title, (k + 0.5) * width))
        flows_meta.append({"mechanical_in_j": flows.mechanical_in_j, "flows_j": flows.flows_j,
                           "balance_error_j": flows.balance_error_j})  # fmt: skip
    layout = stamped(ENERGY_LAYOUT, gen)
    layout["annotations"] = notes
    layout["meta"]["flows"] = flows_meta
    return figure(data, layout)
