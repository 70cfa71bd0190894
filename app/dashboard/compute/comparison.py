"""Pin and compare: a reference design kept beside the one the user moves.

"Pin as reference" keeps the design on screen (parameters, strategy, road, seed) and its
results (:class:`app.dashboard.state.tab.Pin`). Every later result is compared with it on the same
road: when the road changes, the pinned design is simulated again on the new one (its own
parameters, strategy and speed, :class:`PinRoads`), so the two cars ride the same road and
the differences compare like with like. One pin per browser tab; "Clear pin" removes it.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable

from app.dashboard.compute.cache import TimeCache
from app.dashboard.compute.pipeline import ControllerRun, TimeOutputs, compute_time
from model.params import SuspensionParams
from model.scenario import Scenario
from model.timedomain.controllers import CONTROLLER_SHORT_LABELS

__all__ = ["PinRoads", "describe_design", "road_of", "moved_to_road"]


def describe_design(scenario: Scenario) -> str:
    """One markdown line: strategy, road, speed and the parameters that differ from Table 1."""
    defaults = SuspensionParams().as_dict()
    changed = [
        f"{k} = {v:g}" for k, v in scenario.params.as_dict().items()
        if v != defaults[k] and k != "speed"
    ]  # fmt: skip
    road = scenario.road + (
        f", seed {scenario.seed}" if scenario.road_kind == "synthesised" else ""
    )
    extra = f"; {', '.join(changed)}" if changed else "; paper parameters"
    return (
        f"{CONTROLLER_SHORT_LABELS[scenario.controller]} on {road} at "
        f"{scenario.params.speed * 3.6:.4g} km/h{extra}"
    )


def road_of(scenario: Scenario) -> Hashable:
    """The road a scenario rides (not its speed): name, seed or profile, duration."""
    profile = scenario.profile.digest if scenario.profile is not None else None
    return (scenario.road, scenario.seed, profile, scenario.duration_s)


def moved_to_road(pinned: Scenario, scenario: Scenario) -> Scenario:
    """The pinned design (its parameters, strategy and speed) on ``scenario``'s road."""
    return pinned.replace(
        road=scenario.road, seed=scenario.seed, profile=scenario.profile,
        duration_s=scenario.duration_s,
    )  # fmt: skip


class PinRoads:
    """The pinned design's runs on the roads it was shown on (a few per tab).

    Parameters
    ----------
    cache : TimeCache
        The tab's run cache (the pinned design's runs are cached there too).
    keep : int
        Roads kept per pin.
    """

    def __init__(self, cache: TimeCache[ControllerRun], keep: int = 4) -> None:
        self._cache = cache
        self._keep = keep
        self._lock = threading.Lock()
        self._roads: OrderedDict[Hashable, TimeOutputs] = OrderedDict()

    def on_road(
        self,
        pinned: Scenario,
        number: int,
        scenario: Scenario,
        is_current: Callable[[], bool] = lambda: True,
    ) -> TimeOutputs | None:
        """Pin ``number`` (design ``pinned``) on ``scenario``'s road, simulated there if
        needed; None when newer inputs arrived meanwhile.

        Raises
        ------
        ValueError, FloatingPointError
            If the pinned design cannot be simulated on this road.
        """
        key = (number, road_of(scenario))
        with self._lock:
            time = self._roads.get(key)
        if time is None:
            time = compute_time(moved_to_road(pinned, scenario), self._cache, is_current,
                                selected_only=True)  # fmt: skip
            if time is None:
                return None
            with self._lock:
                self._roads[key] = time
                while len(self._roads) > self._keep:
                    self._roads.popitem(last=False)
        return time

    def clear(self) -> None:
        """Drop everything (on disconnect)."""
        with self._lock:
            self._roads.clear()
