"""Scenarios: everything that defines one run (parameters, controller, road, duration) as JSON.

A scenario file written by the dashboard or by :func:`scenario_to_json` loads back into the
same :class:`Scenario`, so a run can be repeated exactly from the CLI (``--scenario FILE``).
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from model.controllers import CONTROLLER_NAMES, Controller, controller_from_name
from model.params import PARAM_UNITS, SuspensionParams
from model.road import ROAD_NAMES, road_spectrum
from model.road_profile import RoadProfile, RoadProfileError, iso_profile_for_run

__all__ = [
    "Scenario",
    "ScenarioError",
    "SCENARIO_FORMAT",
    "scenario_to_json",
    "scenario_from_json",
    "load_scenario",
]

SCENARIO_FORMAT = "emd-suspension-lab/scenario"
SCENARIO_VERSION = 1
MAX_SCENARIO_BYTES = 20 * 1024 * 1024


class ScenarioError(ValueError):
    """A scenario file that cannot be used; the message says which entry is wrong."""


@dataclass(frozen=True)
class Scenario:
    """One run of the model.

    Attributes
    ----------
    params : SuspensionParams
    controller : str
        One of ``"passive"``, ``"hybrid"``, ``"skyhook"``.
    road : str
        A road name (``"smooth-highway"``, ``"A"`` … ``"H"``) used with ``seed``, or
        ``"profile"`` when ``profile`` holds a loaded profile (e.g. from a CSV).
    seed : int
        Seed of the synthesised road.
    duration_s, settle_s : float
        Simulated time and settling time excluded from the metrics [s].
    profile : RoadProfile or None
        The road itself, when it is not synthesised.
    """

    params: SuspensionParams = field(default_factory=SuspensionParams)
    controller: str = "passive"
    road: str = "C"
    seed: int = 0
    duration_s: float = 10.0
    settle_s: float = 1.0
    profile: RoadProfile | None = None

    def __post_init__(self) -> None:
        if self.controller not in CONTROLLER_NAMES:
            raise ScenarioError(
                f"controller {self.controller!r} is unknown; allowed: {', '.join(CONTROLLER_NAMES)}"
            )
        if self.profile is None and self.road not in ROAD_NAMES:
            raise ScenarioError(
                f"road {self.road!r} is unknown; allowed: {', '.join(ROAD_NAMES)} or a profile"
            )
        if self.profile is not None and self.road != "profile":
            raise ScenarioError("a scenario with a profile must have road = 'profile'")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ScenarioError(f"seed = {self.seed!r} is out of range: allowed an integer ≥ 0")
        for name in ("duration_s", "settle_s"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
                raise ScenarioError(f"{name} = {value!r} is out of range: allowed a number ≥ 0")
        if self.duration_s <= 0 or self.settle_s > self.duration_s - 0.5:
            raise ScenarioError(
                f"duration_s = {self.duration_s!r}, settle_s = {self.settle_s!r}: allowed "
                "duration_s > 0 and settle_s ≤ duration_s − 0.5"
            )

    def controller_obj(self) -> Controller:
        """The resistance law with its constants from ``params``."""
        return controller_from_name(self.controller, self.params)

    def road_profile(self) -> RoadProfile:
        """The road of this scenario: the stored profile or a synthesised one."""
        if self.profile is not None:
            return self.profile
        return iso_profile_for_run(
            road_spectrum(self.road), self.params.speed, self.duration_s, self.seed
        )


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
        "settle_s": scenario.settle_s,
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


def scenario_from_json(text: str | bytes) -> Scenario:
    """Parse and validate a scenario document.

    Raises
    ------
    ScenarioError
        Not JSON, wrong format or version, unknown or missing entries, bad values; the
        message names the entry and what is allowed.
    """
    if len(text) > MAX_SCENARIO_BYTES:
        raise ScenarioError(f"scenario is larger than {MAX_SCENARIO_BYTES // 2**20} MiB")
    try:
        doc = json.loads(text)
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"not a JSON document: {exc}") from None
    if not isinstance(doc, dict):
        raise ScenarioError("a scenario must be a JSON object")
    if doc.get("format") != SCENARIO_FORMAT:
        raise ScenarioError(f"format is {doc.get('format')!r}; expected {SCENARIO_FORMAT!r}")
    if doc.get("version") != SCENARIO_VERSION:
        raise ScenarioError(f"version {doc.get('version')!r} is not supported; expected 1")
    unknown = sorted(set(doc) - _KEYS - {"profile"})
    if unknown:
        raise ScenarioError(
            f"unknown entries {', '.join(unknown)}; allowed: {', '.join(sorted(_KEYS))}, profile"
        )
    params_doc = doc.get("params", {})
    if not isinstance(params_doc, dict):
        raise ScenarioError("params must be an object {name: value}")
    bad = sorted(set(params_doc) - set(PARAM_UNITS))
    if bad:
        raise ScenarioError(
            f"unknown parameter {', '.join(bad)}; allowed: {', '.join(PARAM_UNITS)}"
        )
    try:
        params = SuspensionParams(**params_doc)
    except ValueError as exc:
        raise ScenarioError(f"params: {exc}") from None
    profile = None
    if "profile" in doc:
        p = doc["profile"]
        if not isinstance(p, dict) or set(p) - {"axis", "name", "x", "elevation_m"}:
            raise ScenarioError("profile must be an object with axis, name, x, elevation_m")
        try:
            profile = RoadProfile(
                axis=p.get("axis"),
                x=np.asarray(p.get("x"), dtype=float),
                elevation_m=np.asarray(p.get("elevation_m"), dtype=float),
                name=str(p.get("name", "profile")),
            )
        except (RoadProfileError, TypeError, ValueError) as exc:
            raise ScenarioError(f"profile: {exc}") from None
    kwargs = {
        k: doc[k] for k in ("controller", "road", "seed", "duration_s", "settle_s") if k in doc
    }
    return Scenario(params=params, profile=profile, **kwargs)


def load_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Read a scenario file (see :func:`scenario_from_json`)."""
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_SCENARIO_BYTES + 1)
    except OSError as exc:
        raise ScenarioError(f"cannot read {os.fspath(path)!r}: {exc.strerror}") from None
    return scenario_from_json(data)
