"""``emd-lab sim``: time-domain simulation of the semi-active EMD suspension (paper Section 3)."""

from __future__ import annotations

import argparse
import json
import os
from collections.abc import Callable
from typing import IO, Any

import numpy as np

from model.controllers import CONTROLLER_LABELS, CONTROLLER_NAMES
from model.road import ROAD_NAMES

__all__ = ["register", "OUT_COLUMNS", "write_time_series"]

OUT_COLUMNS = (
    "time_s",
    "zg_m",
    "zs_m",
    "zemd_m",
    "zu_m",
    "body_acc_m_s2",
    "current_a",
    "capacitor_v",
    "resistance_ohm",
)
DEFAULT_DURATION_S = 10.0


def register(sub: Any, add_param_options: Callable[[argparse.ArgumentParser], None]) -> None:
    """Add the ``sim`` sub-command to the ``emd-lab`` parser."""
    from app.cli import _float_arg

    p = sub.add_parser(
        "sim",
        help="time-domain simulation of the semi-active EMD suspension (paper Section 3)",
        description="Simulate the modified EMD suspension (series spring k_a, EMD mass, "
        "regenerating circuit with capacitor) over a road profile and report RI, MST, MTD, "
        "the final capacitor voltage and the energy balance.",
    )
    p.add_argument(
        "--controller",
        default=None,
        metavar="NAME",
        help="resistance law: "
        + ", ".join(f"{n} = {CONTROLLER_LABELS[n]}" for n in CONTROLLER_NAMES)
        + " (default passive, or the scenario's)",
    )
    add_param_options(p)
    p.add_argument(
        "--road",
        default=None,
        metavar="NAME|PATH.csv",
        help=f"road: {', '.join(ROAD_NAMES)} (ISO 8608 synthesis) or a CSV file with header "
        "distance_m,elevation_m or time_s,elevation_m (default C, or the scenario's)",
    )
    p.add_argument(
        "--duration",
        type=_float_arg("--duration"),
        metavar="S",
        help=f"simulated time [s] (default {DEFAULT_DURATION_S:g}, or the CSV's length)",
    )
    p.add_argument(
        "--seed", type=int, default=None, help="seed of the synthesised road (default 0)"
    )
    p.add_argument(
        "--settle",
        type=_float_arg("--settle"),
        default=None,
        metavar="S",
        help="settling time excluded from RI, MST, MTD [s] (default 1)",
    )
    p.add_argument(
        "--out",
        metavar="PATH.csv",
        help="write the time series as CSV: " + ", ".join(OUT_COLUMNS),
    )
    p.set_defaults(handler=run_sim)


def run_sim(args: argparse.Namespace) -> int:
    """Run ``emd-lab sim`` (raises app.cli.UsageError on bad input)."""
    from app.cli import UsageError, load_scenario_arg, params_from_args
    from model.controllers import controller_from_name
    from model.road import road_spectrum
    from model.road_profile import RoadProfileError, iso_profile_for_run, load_profile_csv
    from model.scenario import Scenario
    from model.sim_metrics import simulation_metrics
    from model.simulation import simulate

    scenario = load_scenario_arg(args.scenario) or Scenario()
    params = params_from_args(args.set, args.speed, scenario.params)
    try:
        controller = controller_from_name(args.controller or scenario.controller, params)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    seed = scenario.seed if args.seed is None else args.seed
    settle = scenario.settle_s if args.settle is None else args.settle
    if seed < 0:
        raise UsageError(f"--seed = {seed} is out of range: allowed ≥ 0")
    road = args.road
    if road is None and scenario.profile is None:
        road = scenario.road
    is_csv = road is not None and (road.lower().endswith(".csv") or os.path.sep in road)
    try:
        if road is None:  # the scenario's stored profile
            profile = scenario.profile
            duration = scenario.duration_s if args.duration is None else args.duration
        elif is_csv:
            profile = load_profile_csv(road)
            duration = args.duration
        else:
            duration = scenario.duration_s if args.duration is None else args.duration
            if duration <= 0:
                raise UsageError(f"--duration = {duration:g} s is out of range: allowed > 0")
            profile = iso_profile_for_run(road_spectrum(road), params.speed, duration, seed)
        result = simulate(params, controller, profile, duration)
        metrics = simulation_metrics(result, settle)
    except (RoadProfileError, ValueError, FloatingPointError) as exc:
        raise UsageError(str(exc)) from None
    if args.out:
        _write_csv(args.out, result)
    summary = {
        "ride_index_m_s2": metrics.ride_index_m_s2,
        "max_suspension_travel_m": metrics.max_suspension_travel_m,
        "max_tyre_deflection_m": metrics.max_tyre_deflection_m,
        "capacitor_voltage_final_v": metrics.capacitor_voltage_final_v,
        "energy_mechanical_in_j": metrics.energy_mechanical_in_j,
        "energy_resistor_j": metrics.energy_resistor_j,
        "energy_friction_j": metrics.energy_friction_j,
        "energy_capacitor_j": metrics.energy_capacitor_j,
        "energy_balance_error": metrics.energy_balance_error,
        "duration_s": metrics.duration_s,
        "time_step_s": result.time_step_s,
    }
    if args.json:
        print(json.dumps(summary, allow_nan=False))
        return 0
    print(
        "\n".join(
            [
                f"{controller.label}, modified EMD suspension, time domain",
                f"  road                  {profile.name}",
                f"  speed                 {params.speed:g} m/s ({params.speed * 3.6:g} km/h)",
                f"  duration, step        {metrics.duration_s:g} s, {result.time_step_s:g} s "
                f"(metrics after {metrics.settle_s:g} s)",
                f"  ride index RI         {metrics.ride_index_m_s2:.4g} m/s² (ISO 2631-1 W_k)",
                f"  max susp. travel MST  {metrics.max_suspension_travel_m * 1e3:.4g} mm",
                f"  max tyre defl. MTD    {metrics.max_tyre_deflection_m * 1e3:.4g} mm",
                f"  capacitor voltage     {metrics.capacitor_voltage_final_v:.4g} V (final)",
                f"  energy in (Φ·i·v)     {metrics.energy_mechanical_in_j:.4g} J",
                f"  stored in capacitor   {metrics.energy_capacitor_j:.4g} J",
                f"  dissipated in R       {metrics.energy_resistor_j:.4g} J",
                f"  friction c_e          {metrics.energy_friction_j:.4g} J",
                f"  energy balance error  {metrics.energy_balance_error:.2e} (relative)",
            ]
            + ([f"  time series written   {args.out}"] if args.out else [])
        )
    )
    return 0


def write_time_series(dest: str | IO[str], series: Any) -> None:
    """Write a run's time series as CSV: a header of :data:`OUT_COLUMNS`, one row per sample.

    Parameters
    ----------
    dest : str or text file
        Path or open text stream (e.g. ``io.StringIO``).
    series : object
        Has one array attribute per name of :data:`OUT_COLUMNS`, all of the same length: a
        ``model.simulation.SimulationResult`` (every integration step) or the dashboard's
        reduced ``app.compute.ControllerRun``.

    Raises
    ------
    OSError
        If ``dest`` cannot be written.
    """
    table = np.column_stack(
        [np.asarray(getattr(series, name), dtype=float) for name in OUT_COLUMNS]
    )
    np.savetxt(dest, table, delimiter=",", header=",".join(OUT_COLUMNS), comments="", fmt="%.9g")


def _write_csv(path: str, result: Any) -> None:
    from app.cli import UsageError

    try:
        write_time_series(path, result)
    except OSError as exc:
        raise UsageError(f"--out {path!r}: {exc.strerror}") from None
