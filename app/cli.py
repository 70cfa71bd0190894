"""Command-line interface ``emd-lab``: ``freq``, ``sim`` and ``serve`` (the default).

Bad input ends with exit status 2 and one line on stderr naming what is wrong; never a traceback.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable, Sequence
from typing import Any, NoReturn

import numpy as np

from model.params import PARAM_DESCRIPTIONS, PARAM_UNITS, SuspensionParams
from model.road import ROAD_NAMES, RoadSpectrum, road_spectrum
from model.scenario import Scenario, ScenarioError, load_scenario

__all__ = ["main", "build_parser"]

EXIT_USAGE = 2


class UsageError(Exception):
    """Bad input from the user: reported as one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see --help)\n")


def _parse_float(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"{what}: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise UsageError(f"{what} must be finite, got {text!r}")
    return value


def load_scenario_arg(path: str | None) -> Scenario | None:
    """The scenario of ``--scenario FILE``, or None."""
    if path is None:
        return None
    try:
        return load_scenario(path)
    except ScenarioError as exc:
        raise UsageError(f"--scenario {path!r}: {exc}") from None


def params_from_args(
    sets: Sequence[str], speed_m_s: float | None, base: SuspensionParams | None = None
) -> SuspensionParams:
    """Build parameters from ``--set NAME=VALUE`` items and ``--speed`` (all SI) over ``base``."""
    changes: dict[str, float] = {}
    for item in sets:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise UsageError(f"--set expects NAME=VALUE, got {item!r}")
        if name not in PARAM_UNITS:
            raise UsageError(f"unknown parameter {name!r}; allowed: {', '.join(PARAM_UNITS)}")
        changes[name] = _parse_float(text, name)
    if speed_m_s is not None:
        if "speed" in changes and changes["speed"] != speed_m_s:
            raise UsageError("speed given twice (--speed and --set speed=...): give it once")
        changes["speed"] = speed_m_s
    try:
        return (base or SuspensionParams()).replace(**changes)
    except ValueError as exc:
        raise UsageError(str(exc)) from None


def _road_from_args(args: argparse.Namespace) -> RoadSpectrum:
    if args.waviness is not None and args.csp is None:
        raise UsageError("--waviness needs --csp")
    if args.csp is not None:
        if args.road is not None:
            raise UsageError("give either --road or --csp/--waviness, not both")
        try:
            return RoadSpectrum(
                csp=args.csp, waviness=2.0 if args.waviness is None else args.waviness
            )
        except ValueError as exc:
            raise UsageError(str(exc)) from None
    try:
        return road_spectrum(args.road or "smooth-highway")
    except ValueError as exc:
        raise UsageError(str(exc)) from None


def _parse_freq_list(text: str) -> np.ndarray:
    values = [_parse_float(t, "--freq-hz") for t in text.split(",") if t.strip()]
    if not values:
        raise UsageError("--freq-hz needs at least one frequency, e.g. 0.5,1,2")
    f = np.array(values)
    if np.any(f <= 0):
        raise UsageError(f"--freq-hz: frequencies must be > 0 Hz, got {text!r}")
    return f


def _float_arg(what: str) -> Callable[[str], float]:
    def convert(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{what} must be finite, got {text!r}")
        return value

    return convert


def _add_param_options(p: argparse.ArgumentParser) -> None:
    names = ", ".join(f"{n} [{u}]" for n, u in PARAM_UNITS.items())
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help=f"override a model parameter (SI units; repeatable). Names: {names}",
    )
    p.add_argument(
        "--speed",
        type=_float_arg("--speed"),
        metavar="M_PER_S",
        help="vehicle speed [m/s] (default 20 = 72 km/h)",
    )
    p.add_argument(
        "--scenario",
        metavar="FILE",
        help="start from a scenario JSON (downloaded from the dashboard); --set, --speed "
        "and the other options given override it",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")


def build_parser() -> argparse.ArgumentParser:
    """The ``emd-lab`` argument parser (every option documented in ``--help``)."""
    parser = _Parser(
        prog="emd-lab",
        description="EMD Suspension Lab: quarter car with an energy-harvesting electromagnetic "
        "damper. Without a command, starts the dashboard (same as 'emd-lab serve').",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    freq = sub.add_parser(
        "freq",
        help="frequency-domain analysis of the passive EMD suspension (paper Section 2)",
        description="H1–H3, road and output PSDs (Eq. 10, 11), ride index (ISO 2631-1 W_k) "
        "and PSD peaks of the passive EMD suspension (PEMSS).",
    )
    _add_param_options(freq)
    freq.add_argument(
        "--road",
        metavar="NAME",
        help=f"road: {', '.join(ROAD_NAMES)} (default smooth-highway: C_sp=4.8e-7, N=2.1)",
    )
    freq.add_argument(
        "--csp",
        type=_float_arg("--csp"),
        metavar="C",
        help="custom road roughness C_sp of Eq. 11 [m³·(cycles/m)^N], instead of --road",
    )
    freq.add_argument(
        "--waviness",
        type=_float_arg("--waviness"),
        metavar="N",
        help="custom road waviness N of Eq. 11 (0.5–4, default 2), with --csp",
    )
    freq.add_argument(
        "--freq-hz",
        metavar="F1,F2,...",
        help="frequencies [Hz] to report H1–H3 at (default 500 log-spaced, 0.1–100 Hz)",
    )
    freq.set_defaults(handler=_run_freq)

    serve = sub.add_parser(
        "serve",
        help="start the interactive dashboard (default command)",
        description="Start the viser dashboard and print its URL.",
    )
    serve.add_argument(
        "--host",
        default="127.0.0.1",
        help="interface to listen on (default 127.0.0.1; 0.0.0.0 for all interfaces)",
    )
    serve.add_argument(
        "--port", type=int, default=8080, help="TCP port (default 8080; taken = error)"
    )
    serve.set_defaults(handler=_run_serve)

    _register_extra_commands(sub)
    return parser


def _register_extra_commands(sub: Any) -> None:
    """Commands that live in their own modules (time-domain simulation, …)."""
    from app import cli_sim, reproduce

    cli_sim.register(sub, _add_param_options)
    reproduce.register(sub)


def _run_freq(args: argparse.Namespace) -> int:
    from model.spectral import default_display_grid, frequency_panel

    scenario = load_scenario_arg(args.scenario)
    params = params_from_args(args.set, args.speed, scenario.params if scenario else None)
    if scenario is not None and args.road is None and args.csp is None:
        if scenario.profile is not None:
            raise UsageError(
                f"--scenario {args.scenario!r} uses a measured road profile, which has no PSD: "
                "give --road or --csp for the frequency domain"
            )
        args.road = scenario.road
    road = _road_from_args(args)
    freq_hz = default_display_grid() if args.freq_hz is None else _parse_freq_list(args.freq_hz)
    try:
        panel = frequency_panel(params, road, freq_hz=freq_hz)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    resp = panel.response
    if args.json:
        out = {
            "ride_index_m_s2": panel.ride_index_m_s2,
            "max_psd_suspension_travel": panel.max_psd_suspension_travel,
            "max_psd_tyre_deflection": panel.max_psd_tyre_deflection,
            "freq_hz": resp.freq_hz.tolist(),
        }
        for key, h in (("H1", resp.h1), ("H2", resp.h2), ("H3", resp.h3)):
            out[key] = {"mag": np.abs(h).tolist(), "phase_deg": np.degrees(np.angle(h)).tolist()}
        print(json.dumps(out, allow_nan=False))
        return 0
    changed = {k: v for k, v in params.as_dict().items() if v != getattr(SuspensionParams(), k)}
    lines = [
        "Passive EMD suspension (PEMSS), frequency domain",
        f"  road            {road.name} (C_sp = {road.csp:.4g}, N = {road.waviness:g})",
        f"  speed           {params.speed:g} m/s ({params.speed * 3.6:g} km/h)",
        f"  R, L_i          {params.R:g} Ω, {params.Li * 1e3:g} mH",
    ]
    for k, v in changed.items():
        if k not in ("speed", "R", "Li"):
            lines.append(f"  {k:<15} {v:g} {PARAM_UNITS[k]}   ({PARAM_DESCRIPTIONS[k]})")
    lines += [
        f"  ride index RI   {panel.ride_index_m_s2:.4g} m/s² (ISO 2631-1 W_k, 0.5–80 Hz)",
        f"  max G_Zsu       {panel.max_psd_suspension_travel:.4g} m²/(rad/s) "
        f"at {panel.peak_freq_suspension_travel_hz:.3g} Hz",
        f"  max G_Zug       {panel.max_psd_tyre_deflection:.4g} m²/(rad/s) "
        f"at {panel.peak_freq_tyre_deflection_hz:.3g} Hz",
        f"  H1–H3           {resp.freq_hz.size} frequencies, "
        f"{resp.freq_hz[0]:g}–{resp.freq_hz[-1]:g} Hz (use --json for the values)",
    ]
    print("\n".join(lines))
    return 0


def _run_serve(args: argparse.Namespace) -> int:
    from app.server import serve

    return serve(host=args.host, port=args.port)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``emd-lab`` console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        args = parser.parse_args(["serve"])
    try:
        return int(args.handler(args))
    except UsageError as exc:
        print(f"emd-lab {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
