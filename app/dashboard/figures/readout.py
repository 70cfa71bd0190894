"""The metrics readout (markdown): the RI of each model, why they differ, the time-domain table
of the shown strategies and, with a pinned reference, the signed differences to it.

Cautions below the table: a law whose metrics move by more than 1 % at half the time step
(no converged answer), and a law whose run had step-end fallbacks (a switch the integrator
could not locate inside its step, taken at the step's end; ``SimulationResult.integrator``),
and a run whose time step the resolution rule refined (docs/model.md §3: a short road feature
must pass in 20 steps), naming the step chosen and why. The table's header states the runs'
time step and why: each law's default (the road's finest feature passing in enough steps), or
refined by that rule.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from app.dashboard.compute.pipeline import FrequencyOutputs, TimeOutputs
from model.frequency.weighting import comfort_band
from model.limits import MIN_STEPS_PER_FEATURE
from model.quoted_facts import BACK_EMF_SEEDS, ModelFacts
from model.timedomain.controllers import CONTROLLER_SHORT_LABELS
from model.timedomain.convergence import CAUTION_LIMIT, worst
from model.timedomain.metrics import SimulationMetrics
from model.timedomain.simulate import SimulationResult

__all__ = ["metrics_markdown", "METRIC_ROWS", "step_end_fallbacks"]

_Row = tuple[str, Callable[[SimulationMetrics], float]]
_BASE_ROWS: tuple[_Row, ...] = (
    ("RI [m/s²]", lambda m: m.ride_index_m_s2),
    ("MST [mm]", lambda m: m.max_suspension_travel_m * 1e3),
    ("MTD [mm]", lambda m: m.max_tyre_deflection_m * 1e3),
    ("final E [V]", lambda m: m.capacitor_voltage_final_v),
    ("harvested ½cE² [J]", lambda m: m.energy_capacitor_j),
    ("dissipated ∫Ri² [J]", lambda m: m.energy_resistor_j),
    ("friction ∫c_e v² [J]", lambda m: m.energy_friction_j),
    ("mech. in ∫Φ i v [J]", lambda m: m.energy_mechanical_in_j),
)
_DELTA_ROWS = 5  # RI, MST, MTD, E, harvested energy
# The r.m.s. and power metrics of docs/model.md §3 (v3), after MTD: each row appears once
# SimulationMetrics has its field. (label, field, factor to the unit of the label)
_V3_ROWS = (
    ("r.m.s. susp. travel [mm]", "rms_suspension_travel_m", 1e3),
    ("r.m.s. tyre defl. [mm]", "rms_tyre_deflection_m", 1e3),
    ("mean power [W]", "mean_power_w", 1.0),
)


def _v3_row(label: str, name: str, factor: float) -> _Row:
    return label, lambda m: float(getattr(m, name)) * factor


_FIELDS = {f.name for f in dataclasses.fields(SimulationMetrics)}
METRIC_ROWS: tuple[_Row, ...] = (
    *_BASE_ROWS[:3],
    *(_v3_row(*row) for row in _V3_ROWS if row[1] in _FIELDS),
    *_BASE_ROWS[3:],
)
"""Rows of the time-domain table: label with its unit, value from the metrics."""
_METRIC_LABELS = {
    "ride_index_m_s2": "RI",
    "max_suspension_travel_m": "MST",
    "max_tyre_deflection_m": "MTD",
    "capacitor_voltage_final_v": "final E",
    "energy_mechanical_in_j": "mech. energy in",
    "energy_resistor_j": "energy in R",
    "energy_friction_j": "friction energy",
    "energy_capacitor_j": "harvested energy",
    "rms_suspension_travel_m": "r.m.s. suspension travel",
    "rms_tyre_deflection_m": "r.m.s. tyre deflection",
    "mean_power_w": "mean power",
}


def _fmt(value: float, digits: int = 3) -> str:
    return f"{value:.{digits}g}"


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return lines + ["| " + " | ".join(row) + " |" for row in rows]


def _models(
    freq: FrequencyOutputs, time: TimeOutputs | None, facts: ModelFacts | None
) -> list[str]:
    if not freq.has_road_psd:
        return ["**RI:** this road has no Eq. 11 PSD, so no analytic RI; simulated values below."]
    paper, modified = freq.paper.ride_index_m_s2, freq.modified.ride_index_m_s2
    lines = [
        f"**RI [m/s²]:** Section 2 PEMSS (paper's model, analytic) **{_fmt(paper)}** · "
        f"modified model PEMSS, E = 0 (analytic) **{_fmt(modified)}** — {comfort_band(modified)}"
        " · simulated: in the table.",
        "",
    ]
    why = (
        "*Why they differ:* Section 2 puts the EMD mass on the wheel and has no k_a; the "
        "simulation integrates the modified model, where the current is (Φ v − E)/R while the "
        "circuit regenerates: the capacitor's back-EMF lowers the current and the damping."
    )
    if time is not None:
        simulated = time.runs["passive"].metrics.ride_index_m_s2
        why += (
            f" Here the simulated PEMSS RI is {simulated / modified - 1:+.1%} off the E = 0 value"
        )
        why += (
            ""
            if facts is None
            else (
                f" (on ISO C at 72 km/h over 60 s: {facts.back_emf_excess:+.1%}, mean of "
                f"{len(BACK_EMF_SEEDS)} seeds)"
            )
        )
        why += "."
    return [*lines, why]


def _deltas(time: TimeOutputs, pinned: TimeOutputs) -> list[str]:
    now, ref = time.run.metrics, pinned.run.metrics
    rows = []
    for label, value in _BASE_ROWS[:_DELTA_ROWS]:
        a, b = value(now), value(ref)
        rel = f"{(a - b) / b:+.1%}" if b != 0 else "–"
        rows.append([label.replace("[", "Δ ["), f"{a - b:+.3g}", rel, _fmt(b), _fmt(a)])
    header = ["", "current − pinned", "%", "pinned", "current"]
    title = (
        f"**vs the pinned design** ({CONTROLLER_SHORT_LABELS[pinned.selected]} pinned, "
        f"{CONTROLLER_SHORT_LABELS[time.selected]} now; the animated strategy of each):"
    )
    return ["", title, "", *_table(header, rows)]


def step_end_fallbacks(series: SimulationResult) -> int | None:
    """Steps of a run whose switch was taken at the step's end, not located inside it (from
    ``series.integrator``); None where the run does not say."""
    counts = getattr(series, "integrator", None)
    value = getattr(counts, "step_end_fallbacks", None) if counts is not None else None
    return None if value is None else int(value)


def _convergence(
    time: TimeOutputs, checks: dict[str, dict[str, float]] | None
) -> tuple[list[str], list[str]]:
    """The table row "at half the step" and the cautions below the table."""
    row, cautions = ["at half the step"], []
    for name, run in time.runs.items():
        short = CONTROLLER_SHORT_LABELS[name]
        if checks is None or name not in checks:
            row.append("…")
        else:
            key, change = worst(checks[name])
            label = _METRIC_LABELS.get(key, key)
            if change > CAUTION_LIMIT:
                row.append(f"⚠ {label} {change:.1%}")
                cautions.append(
                    f"**⚠ {short} has no converged answer here:** its {label} changes by "
                    f"{change:.1%} when the time step is halved (more than "
                    f"{CAUTION_LIMIT:.0%}); read its numbers with care."
                )
            else:
                row.append(f"✓ < {CAUTION_LIMIT:.0%}")
        fallbacks = step_end_fallbacks(run.series)
        if fallbacks:
            cautions.append(
                f"**⚠ {short}: {fallbacks} step{'s' if fallbacks > 1 else ''} of its run took a "
                "switch at the step's end** (the integrator could not locate it inside the "
                "step); read its numbers with care."
            )
    return row, cautions


def _resolution_caution(note: str) -> str:
    """The caution of a run whose step the resolution rule refined (``note`` of
    :meth:`model.scenario.Scenario.resolution_note`)."""
    return (
        f"**⚠ Finer time step (resolution rule, docs/model.md §3):** {note}, so the run "
        "takes longer than at the default step."
    )


def _step(time: TimeOutputs) -> str:
    """The runs' time step(s) and why (docs/model.md §3.4): each law's default, the road's
    finest feature (if it has one) passing in enough steps; or refined by the resolution rule,
    whose note the cautions below the table give."""
    steps = " / ".join(
        f"{h * 1e3:.3g}" for h in sorted({r.metrics.time_step_s for r in time.runs.values()})
    )
    why = (
        "refined by the resolution rule (see below)"
        if time.resolution_notes
        else "each law's default: the road's finest feature, if any, passes in "
        f"≥ {MIN_STEPS_PER_FEATURE} steps"
    )
    return f"time step {steps} ms, {why}"


def metrics_markdown(
    freq: FrequencyOutputs | None,
    time: TimeOutputs | None,
    facts: ModelFacts | None = None,
    pinned: TimeOutputs | None = None,
    checks: dict[str, dict[str, float]] | None = None,
) -> str:
    """The readout: each model's RI, the time-domain metrics, differences to a pinned design.

    ``checks``: per strategy, each metric's relative change at half the time step
    (:func:`app.dashboard.compute.pipeline.verify_time`); "…" until it is computed.
    """
    lines = _models(freq, time, facts) if freq is not None else []
    if time is None:
        return "\n".join([*lines, "", "*time-domain results: computing…*"])
    header = ["", *(CONTROLLER_SHORT_LABELS[n] + (" ▶" if n == time.selected else "")
                    for n in time.runs)]  # fmt: skip
    metrics = [run.metrics for run in time.runs.values()]
    rows = [[label, *(_fmt(value(m)) for m in metrics)] for label, value in METRIC_ROWS]
    rows.insert(1, ["comfort (ISO 2631-1)", *(comfort_band(m.ride_index_m_s2) for m in metrics)])
    converged, cautions = _convergence(time, checks)
    cautions += [_resolution_caution(note) for note in time.resolution_notes]
    lines += [
        "",
        f"**Time domain, simulated** ({time.duration_s:g} s at {time.speed_m_s * 3.6:.4g} km/h "
        f"on {time.road_label}; metrics after {time.run.metrics.settle_s:g} s; {_step(time)}):",
        "",
        *_table(header, [*rows, converged]),
        *(f"\n{c}" for c in cautions),
    ]
    if pinned is not None:
        lines += _deltas(time, pinned)
    return "\n".join(lines)
