"""``emd-lab sim``: time-domain simulation of the semi-active EMD suspension (paper Section 3).

Its options are declared in :mod:`app.cli.options.sim`.
"""

from __future__ import annotations

import argparse
import json
import os
from typing import Any

from app.cli import common
from app.cli.common import UsageError
from model.limits import TimeStep, check_duration
from model.roads.profiles import RoadProfileError, load_profile_csv
from model.scenario import PROFILE_ROAD, Scenario
from model.timedomain.controllers import CONTROLLER_LABELS
from model.timedomain.convergence import CAUTION_LIMIT, verify, worst
from model.timedomain.metrics import SimulationMetrics
from model.timedomain.simulate import SimulationResult
from model.timedomain.timeseries import write_time_series

__all__ = ["run_sim", "scenario_from_args"]


def _is_csv(road: str) -> bool:
    return road.lower().endswith(".csv") or os.path.sep in road


def scenario_from_args(args: argparse.Namespace) -> Scenario:
    """The run ``emd-lab sim`` describes: the ``--scenario`` (or the defaults), overridden by
    the options given.

    Raises
    ------
    UsageError
        For any bad value, with the message of the check that failed.
    """
    base = common.load_scenario_arg(args.scenario) or Scenario()
    changes: dict[str, Any] = {"params": common.params_from_args(args.set, args.speed, base.params)}
    if args.controller is not None:
        changes["controller"] = args.controller.strip().lower()
    if args.seed is not None:
        if args.seed < 0:
            raise UsageError(f"--seed = {args.seed} is out of range: allowed ≥ 0")
        changes["seed"] = args.seed
    try:
        if args.road is not None and _is_csv(args.road):
            profile = load_profile_csv(args.road)
            changes.update(road=PROFILE_ROAD, profile=profile)
            if args.duration is None:
                changes["duration_s"] = profile.max_duration_s(changes["params"].speed)
        elif args.road is not None:
            changes.update(road=args.road, profile=None)
        if args.duration is not None:
            changes["duration_s"] = check_duration(args.duration, "--duration")
        if args.settle is not None:
            changes["settle_s"] = args.settle
        return base.replace(**changes)
    except (RoadProfileError, ValueError) as exc:
        raise UsageError(str(exc)) from None


def run_sim(args: argparse.Namespace) -> int:
    """Run ``emd-lab sim`` (raises :class:`UsageError` on bad input)."""
    scenario = scenario_from_args(args)
    try:
        step = scenario.time_step()
        result = scenario.simulate()
        metrics = scenario.metrics(result)
        convergence = verify(scenario, result) if args.verify else None
    except (ValueError, FloatingPointError) as exc:
        raise UsageError(str(exc)) from None
    if args.out:
        try:
            write_time_series(args.out, result)
        except OSError as exc:
            raise UsageError(f"--out {args.out!r}: {exc.strerror}") from None
    if args.json:
        summary: dict[str, Any] = metrics.as_dict()
        summary["default_time_step_s"] = step.default_step_s
        summary["time_step_reason"] = step.reason
        if step.note is not None:
            summary["resolution_note"] = step.note
        if convergence is not None:
            summary["convergence"] = convergence
            if result.integrator is not None:
                summary["integrator"] = result.integrator.as_dict()
        print(json.dumps(summary, allow_nan=False))
    else:
        print(_report(scenario, result, metrics, args.out, convergence, step))
    return 0


def _report(
    scenario: Scenario,
    result: SimulationResult,
    m: SimulationMetrics,
    out: str | None,
    convergence: dict[str, float] | None,
    step: TimeStep,
) -> str:
    speed = scenario.params.speed
    lines = [
        f"{CONTROLLER_LABELS[scenario.controller]}, modified EMD suspension, time domain",
        f"  road                  {scenario.road_profile().name}",
        f"  speed                 {speed:g} m/s ({speed * 3.6:g} km/h)",
        f"  duration, step        {m.duration_s:g} s, {result.time_step_s:g} s "
        f"(metrics after {m.settle_s:g} s)",
        f"  step {'refined' if step.note else 'chosen '}          {step.reason}",
        f"  ride index RI         {m.ride_index_m_s2:.4g} m/s² (ISO 2631-1 W_k)",
        f"  max susp. travel MST  {m.max_suspension_travel_m * 1e3:.4g} mm",
        f"  max tyre defl. MTD    {m.max_tyre_deflection_m * 1e3:.4g} mm",
        f"  capacitor voltage     {m.capacitor_voltage_final_v:.4g} V (final)",
        f"  energy in (Φ·i·v)     {m.energy_mechanical_in_j:.4g} J",
        f"  stored in capacitor   {m.energy_capacitor_j:.4g} J",
        f"  dissipated in R       {m.energy_resistor_j:.4g} J",
        f"  friction c_e          {m.energy_friction_j:.4g} J",
        f"  energy balance error  {m.energy_balance_error:.2e} (relative)",
    ]
    if convergence is not None:
        key, change = worst(convergence)
        verdict = "converged" if change <= CAUTION_LIMIT else "CAUTION: no converged answer"
        lines.append(f"  at half the step      largest change {change:.2%} ({key}): {verdict}")
        if result.integrator is not None:
            n = result.integrator
            lines.append(
                f"  integrator            {n.located_switches} switches located "
                f"({n.located_controller_switches} of the law, {n.located_circuit_switches} of "
                f"the circuit), {n.step_end_fallbacks} at a step's end without a located zero, "
                f"{n.held_steps} held steps"
            )
    if out:
        lines.append(f"  time series written   {out}")
    return "\n".join(lines)
