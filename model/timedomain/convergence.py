"""Does a run have a converged answer? Its metrics rerun at half the time step.

Some closed loops have none (docs/model.md §3; notes: hybrid α = 0.6, R_min 0.6 Ω, R_max 20 Ω,
L_i = 20 mH on ISO C at 30 m/s changes its MTD by 12 % between 10 µs and 5 µs steps, in two
independent integrators). A metric whose value moves by more than :data:`CAUTION_LIMIT` when
the step is halved is not a number to print without a caution.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from model.limits import MIN_TIME_STEP_S

if TYPE_CHECKING:  # annotations only: light to import, `emd-lab sim --help` quotes CAUTION_LIMIT
    from model.scenario import Scenario
    from model.timedomain.metrics import SimulationMetrics
    from model.timedomain.simulate import SimulationResult

__all__ = ["CAUTION_LIMIT", "CHECKED_METRICS", "relative_differences", "verify", "worst"]

CAUTION_LIMIT = 0.01
"""Relative change at half the step above which a metric gets a caution (1 %)."""
CHECKED_METRICS: tuple[str, ...] = (
    "ride_index_m_s2",
    "max_suspension_travel_m",
    "max_tyre_deflection_m",
    "capacitor_voltage_final_v",
    "energy_mechanical_in_j",
    "energy_resistor_j",
    "energy_friction_j",
    "energy_capacitor_j",
    "rms_suspension_travel_m",
    "rms_tyre_deflection_m",
    "mean_power_w",
)
"""The metrics compared (the energy-balance error, ~1e-6, has no meaningful relative change)."""


def relative_differences(a: SimulationMetrics, b: SimulationMetrics) -> dict[str, float]:
    """|a − b| / |b| for each of :data:`CHECKED_METRICS` (0 where both are 0)."""
    out = {}
    for key in CHECKED_METRICS:
        x, y = getattr(a, key), getattr(b, key)
        scale = max(abs(x), abs(y))
        out[key] = 0.0 if scale == 0.0 else abs(x - y) / max(abs(y), 1e-300)
    return out


def verify(scenario: Scenario, result: SimulationResult) -> dict[str, float]:
    """The relative change of every checked metric of ``result`` when ``scenario`` is rerun
    at half its time step.

    Raises
    ------
    ValueError
        If half the step is below the smallest allowed step (the run is already as fine as
        the integrator goes).
    """
    step = result.time_step_s / 2.0
    if step < MIN_TIME_STEP_S:
        raise ValueError(
            f"--verify cannot rerun at half the time step: {step:.3g} s is below the smallest "
            f"time step {MIN_TIME_STEP_S:g} s (this run's {result.time_step_s:.3g} s is already "
            "near the finest the integrator takes); run without --verify"
        )
    half = scenario.simulate(time_step_s=step)
    return relative_differences(scenario.metrics(result), scenario.metrics(half))


def worst(differences: dict[str, float]) -> tuple[str, float]:
    """The metric that changed most, and by how much."""
    key = max(differences, key=lambda k: differences[k] if math.isfinite(differences[k]) else 1e300)
    return key, differences[key]
