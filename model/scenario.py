"""Scenarios: the one description of a run (parameters, strategy, road and seed, duration,
settling time), and its JSON file.

The dashboard, ``emd-lab sim`` and the paper's experiments all build a :class:`Scenario`;
validation and defaults live here only. A scenario file written by the dashboard or by
:func:`scenario_to_json` loads back into the same :class:`Scenario`, so a run can be repeated
exactly from the CLI (``--scenario FILE``).
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from model import limits
from model.defaults import DEFAULT_DURATION_S, SYNTHESISED_SETTLE_S
from model.limits import LimitError, RoadFeature, TimeStep
from model.params import PARAM_UNITS, SuspensionParams
from model.roads import events
from model.roads.events import (
    EVENT_KINDS,
    EventRoadError,
    event_profile,
    is_event_road,
    parse_event_road,
)
from model.roads.profiles import RoadProfile, RoadProfileError, check_plausible
from model.roads.spectrum import ROAD_NAMES, road_spectrum
from model.roads.synthesis import FINEST_WAVELENGTH_M, iso_profile_for_run
from model.timedomain.controllers import (
    CONTROLLER_NAMES,
    Controller,
    check_law_params,
    controller_from_name,
)
from model.timedomain.metrics import SimulationMetrics, simulation_metrics
from model.timedomain.simulate import SimulationResult, default_time_step, simulate

__all__ = [
    "Scenario",
    "ScenarioError",
    "SCENARIO_FORMAT",
    "DEFAULT_DURATION_S",
    "SYNTHESISED_SETTLE_S",
    "MIN_METRIC_WINDOW_S",
    "PROFILE_ROAD",
    "scenario_to_json",
    "scenario_from_json",
    "load_scenario",
]

SCENARIO_FORMAT = "emd-suspension-lab/scenario"
SCENARIO_VERSION = 1
MAX_SCENARIO_BYTES = 20 * 1024 * 1024
MIN_METRIC_WINDOW_S = 0.5
"""Shortest record the metrics need after the settling time [s]."""
PROFILE_ROAD = "profile"
"""Road name of a scenario whose road is a stored :class:`RoadProfile`."""


class ScenarioError(ValueError):
    """A scenario that cannot be run; the message says which entry is wrong and what is allowed."""


def _number(value: object) -> float | None:
    """``value`` as a finite float, or None if it is not a finite real number."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    try:
        number = float(value)
    except OverflowError:
        return None
    return number if math.isfinite(number) else None


@dataclass(frozen=True)
class Scenario:
    """One run of the model (SI units).

    Attributes
    ----------
    params : SuspensionParams
        Every physical parameter and the vehicle speed.
    controller : str
        ``"passive"``, ``"hybrid"`` or ``"skyhook"``.
    road : str
        A road name (``"smooth-highway"``, ``"A"`` … ``"H"``, case-insensitive) synthesised
        with ``seed``; an event road (``"bump:height=0.05,length=0.5"``, see
        :mod:`model.roads.events`; stored with every key written); or ``"profile"`` when
        ``profile`` holds the road (e.g. from a CSV).
    seed : int
        Seed of the synthesised road, ≥ 0.
    duration_s : float
        Simulated time [s], > 0; a stored profile must cover it at the speed.
    settle_s : float, optional
        Settling time excluded from the metrics [s]; default :data:`SYNTHESISED_SETTLE_S` on a
        synthesised road, 0 on an event road or a stored profile. At most ``duration_s`` −
        0.5 s.
    profile : RoadProfile or None
        The road itself, when it is not synthesised.

    Raises
    ------
    ScenarioError
        For an unknown controller or road, a bad seed, duration or settling time, a profile
        that is too short, or a run beyond the limits of :mod:`model.limits` (duration, road
        length and samples, resolution), checked before any road is built; the message names
        the entry and what is allowed.
    """

    params: SuspensionParams = field(default_factory=SuspensionParams)
    controller: str = "passive"
    road: str = "C"
    seed: int = 0
    duration_s: float = DEFAULT_DURATION_S
    settle_s: float | None = None
    profile: RoadProfile | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.params, SuspensionParams):
            raise ScenarioError("params must be a SuspensionParams")
        if not isinstance(self.controller, str) or self.controller not in CONTROLLER_NAMES:
            raise ScenarioError(
                f"unknown controller {self.controller!r}; allowed: {', '.join(CONTROLLER_NAMES)}"
            )
        try:
            check_law_params(self.controller, self.params)
        except ValueError as exc:
            raise ScenarioError(str(exc)) from None
        self._check_road()
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ScenarioError(f"seed = {self.seed!r} is out of range: allowed an integer ≥ 0")
        try:
            duration = limits.check_duration(self.duration_s, "duration_s")
        except LimitError as exc:
            raise ScenarioError(str(exc)) from None
        object.__setattr__(self, "duration_s", duration)
        default_settle = SYNTHESISED_SETTLE_S if self.road_kind == "synthesised" else 0.0
        settle = default_settle if self.settle_s is None else _number(self.settle_s)
        if settle is not None and settle >= 0.0 and duration < settle + MIN_METRIC_WINDOW_S:
            raise ScenarioError(
                limits.short_run_message(
                    duration, settle, self.settle_s is None, MIN_METRIC_WINDOW_S
                )
            )
        if settle is None or not 0.0 <= settle <= duration - MIN_METRIC_WINDOW_S:
            shown = (
                f"{settle:g} s (the default on this road)"
                if self.settle_s is None
                else (f"{self.settle_s!r}")
            )
            raise ScenarioError(
                f"settle_s = {shown} is out of range: allowed 0 … duration_s − "
                f"{MIN_METRIC_WINDOW_S:g} s = {max(duration - MIN_METRIC_WINDOW_S, 0.0):g} s"
            )
        object.__setattr__(self, "settle_s", settle)
        if self.profile is not None:
            available = self.profile.max_duration_s(self.params.speed)
            if duration > available * (1.0 + 1e-9):
                raise ScenarioError(
                    f"road {self.profile.name!r} is too short: it covers {available:.4g} s at "
                    f"{self.params.speed * 3.6:.4g} km/h, {duration:g} s requested"
                )
        try:
            self._check_limits()
        except (LimitError, EventRoadError) as exc:
            raise ScenarioError(str(exc)) from None

    def _check_limits(self) -> None:
        """The road length and samples and the resolution rule (:mod:`model.limits`)."""
        speed = self.params.speed
        if self.profile is None or self.profile.axis == "distance":
            limits.check_distance(speed, self.duration_s)
        if self.road_kind == "event":
            length = self._road_length_m()
            try:
                count = events.event_sample_count(parse_event_road(self.road), length)
                limits.check_road_samples(count, f"{self.road} over {length:.4g} m")
            except (LimitError, EventRoadError) as exc:
                raise LimitError(
                    f"{exc} (a run of {self.duration_s:g} s at {limits.speed_text(speed)})"
                ) from None
        elif self.profile is not None:
            limits.check_road_samples(self.profile.x.size, f"road {self.profile.name!r}")
        limits.check_resolvable(self.finest_feature, speed)

    def _road_length_m(self) -> float:
        """Length of the synthesised or event road a run drives (plus a margin) [m]."""
        return self.params.speed * self.duration_s + 1.0

    def _check_road(self) -> None:
        if self.profile is not None:
            if not isinstance(self.profile, RoadProfile):
                raise ScenarioError("profile must be a RoadProfile")
            if self.road != PROFILE_ROAD:
                raise ScenarioError(f"a scenario with a profile must have road = {PROFILE_ROAD!r}")
            return
        if not isinstance(self.road, str):
            raise ScenarioError(f"unknown road {self.road!r}; allowed: {_ROADS_ALLOWED}")
        try:
            if is_event_road(self.road):
                name = parse_event_road(self.road).spec
            else:
                name = road_spectrum(self.road).name
        except EventRoadError as exc:
            raise ScenarioError(str(exc)) from None
        except ValueError:
            raise ScenarioError(f"unknown road {self.road!r}; allowed: {_ROADS_ALLOWED}") from None
        object.__setattr__(self, "road", name)

    @property
    def settle(self) -> float:
        """The settling time [s] (``settle_s`` with its default resolved)."""
        assert self.settle_s is not None  # resolved in __post_init__
        return self.settle_s

    @property
    def road_kind(self) -> str:
        """``"synthesised"`` (a road PSD and a seed), ``"event"`` or ``"profile"``."""
        if self.profile is not None:
            return "profile"
        return "event" if is_event_road(self.road) else "synthesised"

    def replace(self, **changes: Any) -> Scenario:
        """A copy with ``changes`` applied, validated again.

        A new road or profile without a new ``settle_s`` takes that road's default settling
        time.

        Raises
        ------
        ScenarioError
            For an unknown field or a bad value.
        """
        unknown = sorted(set(changes) - {f.name for f in dataclasses.fields(self)})
        if unknown:
            raise ScenarioError(f"unknown scenario entries {', '.join(unknown)}")
        if ("road" in changes or "profile" in changes) and "settle_s" not in changes:
            changes["settle_s"] = None
        return dataclasses.replace(self, **changes)

    def controller_obj(self) -> Controller:
        """The resistance law with its constants from ``params``."""
        return controller_from_name(self.controller, self.params)

    def road_profile(self) -> RoadProfile:
        """The road: the stored profile, or the synthesised one (cached, it is deterministic)."""
        if self.profile is not None:
            return self.profile
        if self.road_kind == "event":
            return _event(self.road, self._road_length_m())
        return _synthesised(self.road, self.params.speed, self.duration_s, self.seed)

    @property
    def finest_feature(self) -> RoadFeature | None:
        """The road's finest wavelength or event length, which a run must resolve
        (docs/model.md §3.4): a loaded profile's from its content
        (:attr:`RoadProfile.content_feature`); None for a step or a road without content."""
        if self.profile is not None:
            return self.profile.content_feature
        if self.road_kind == "event":
            return events.finest_feature(parse_event_road(self.road))
        return RoadFeature(FINEST_WAVELENGTH_M, "distance", "the ISO road's finest wavelength")

    def time_step(self) -> TimeStep:
        """The run's step: the controller's default, refined by the resolution rule.

        Raises
        ------
        ValueError
            For parameters too stiff to simulate.
        """
        default = default_time_step(self.params, self.controller_obj())
        feature, speed = self.finest_feature, self.params.speed
        return limits.choose_time_step(default, feature, speed, self.controller)

    @property
    def resolution_note(self) -> str | None:
        """Why the run's step is finer than the controller's default, or None."""
        return self.time_step().note

    def simulate(self, time_step_s: float | None = None) -> SimulationResult:
        """Run the time-domain model (:func:`model.timedomain.simulate.simulate`) on this scenario.

        Parameters
        ----------
        time_step_s : float, optional
            Integration step [s]; default :meth:`time_step` (the resolution rule). A given
            step is used as given (e.g. half the step, to check convergence). The steps budget
            is checked before the road is built.

        Raises
        ------
        ValueError, FloatingPointError
            For a step out of range, too many steps (:mod:`model.limits`),
            parameters too stiff to simulate or a run that diverges.
        """
        if time_step_s is None:
            h = self.time_step().time_step_s
        else:
            h = limits.check_time_step(time_step_s)
        limits.check_steps(self.duration_s, h)
        return simulate(self.params, self.controller_obj(), self.road_profile(), self.duration_s, h)

    def metrics(self, result: SimulationResult) -> SimulationMetrics:
        """The metrics of ``result`` after this scenario's settling time."""
        return simulation_metrics(result, self.settle)


_ROADS_ALLOWED = (
    f"{', '.join(ROAD_NAMES)}, an event road ({', '.join(EVENT_KINDS)}) or {PROFILE_ROAD!r} "
    "with a profile"
)


@lru_cache(maxsize=4)
def _synthesised(road: str, speed_m_s: float, duration_s: float, seed: int) -> RoadProfile:
    return iso_profile_for_run(road_spectrum(road), speed_m_s, duration_s, seed)


@lru_cache(maxsize=4)
def _event(spec: str, length_m: float) -> RoadProfile:
    return event_profile(parse_event_road(spec), length_m)


def scenario_to_json(scenario: Scenario) -> str:
    """Serialise ``scenario`` as a JSON document (SI units, every parameter)."""
    doc: dict[str, Any] = {
        "format": SCENARIO_FORMAT,
        "version": SCENARIO_VERSION,
        "params": scenario.params.as_dict(),
        "controller": scenario.controller,
        "road": scenario.road,
        "seed": scenario.seed,
        "duration_s": scenario.duration_s,
        "settle_s": scenario.settle,
    }
    if scenario.profile is not None:
        p = scenario.profile
        doc["profile"] = {
            "axis": p.axis,
            "name": p.name,
            "x": p.x.tolist(),
            "elevation_m": p.elevation_m.tolist(),
        }
    return json.dumps(doc, indent=2, allow_nan=False)


_KEYS = {"format", "version", "params", "controller", "road", "seed", "duration_s", "settle_s"}
_PROFILE_KEYS = {"axis", "name", "x", "elevation_m"}


def _parse_document(text: str | bytes) -> dict[str, Any]:
    if len(text) > MAX_SCENARIO_BYTES:
        raise ScenarioError(f"scenario is larger than {MAX_SCENARIO_BYTES // 2**20} MiB")
    try:
        doc = json.loads(text)
    except RecursionError:
        raise ScenarioError("not a scenario: the JSON is nested too deeply") from None
    except (ValueError, UnicodeDecodeError) as exc:  # JSONDecodeError, over-long integers
        raise ScenarioError(f"not a JSON document: {exc}") from None
    if not isinstance(doc, dict):
        raise ScenarioError("a scenario must be a JSON object")
    if doc.get("format") != SCENARIO_FORMAT:
        raise ScenarioError(f"format is {doc.get('format')!r}; expected {SCENARIO_FORMAT!r}")
    if doc.get("version") != SCENARIO_VERSION or isinstance(doc.get("version"), bool):
        raise ScenarioError(f"version {doc.get('version')!r} is not supported; expected 1")
    unknown = sorted(set(doc) - _KEYS - {"profile"})
    if unknown:
        raise ScenarioError(
            f"unknown entries {', '.join(unknown)}; allowed: {', '.join(sorted(_KEYS))}, profile"
        )
    return doc


def _parse_params(doc: object) -> SuspensionParams:
    if not isinstance(doc, dict):
        raise ScenarioError("params must be an object {name: value}")
    bad = sorted(set(doc) - set(PARAM_UNITS))
    if bad:
        raise ScenarioError(
            f"unknown parameter {', '.join(bad)}; allowed: {', '.join(PARAM_UNITS)}"
        )
    try:
        return SuspensionParams(**doc)
    except ValueError as exc:
        raise ScenarioError(f"params: {exc}") from None


def _parse_profile(doc: object) -> RoadProfile:
    if not isinstance(doc, dict) or set(doc) - _PROFILE_KEYS:
        raise ScenarioError("profile must be an object with axis, name, x, elevation_m")
    axis, name = doc.get("axis"), doc.get("name", PROFILE_ROAD)
    if axis not in ("distance", "time") or not isinstance(name, str):
        raise ScenarioError("profile: axis must be 'distance' or 'time' and name a string")
    try:
        x = np.asarray(doc.get("x"), dtype=float)
        z = np.asarray(doc.get("elevation_m"), dtype=float)
        profile = RoadProfile(axis=axis, x=x, elevation_m=z, name=name)
        check_plausible(profile.axis, profile.x, profile.elevation_m, lambda k: f"sample {k}")
    except (RoadProfileError, TypeError, ValueError, OverflowError) as exc:
        raise ScenarioError(f"profile: {exc}") from None
    return profile


def scenario_from_json(text: str | bytes) -> Scenario:
    """Parse and validate a scenario document.

    Raises
    ------
    ScenarioError
        Whatever ``text`` holds, if it is not a valid scenario: not JSON (or nested too
        deeply), wrong format or version, unknown or missing entries, bad values, an
        implausible road profile; the message names the entry and what is allowed. No other
        exception escapes.
    """
    doc = _parse_document(text)
    params = _parse_params(doc.get("params", {}))
    profile = _parse_profile(doc["profile"]) if "profile" in doc else None
    kwargs = {
        k: doc[k] for k in ("controller", "road", "seed", "duration_s", "settle_s") if k in doc
    }
    return Scenario(params=params, profile=profile, **kwargs)


def load_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Read a scenario file (see :func:`scenario_from_json`).

    Raises
    ------
    ScenarioError
        If the file cannot be read or is not a valid scenario.
    """
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_SCENARIO_BYTES + 1)
    except (OSError, ValueError) as exc:  # ValueError: a path with a NUL byte
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise ScenarioError(f"cannot read {os.fspath(path)!r}: {reason}") from None
    return scenario_from_json(data)
