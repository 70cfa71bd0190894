"""The dashboard's computations: model calls, caching and data reduction (no GUI imports).

The session (``app.session``) turns the controls into :class:`Inputs`, then calls
:func:`compute_frequency` (fast, ~3 ms) and :func:`compute_time` (three simulations, ~30–60 ms).
Results are reduced here to what the page shows — decimated traces for the E(t) plot and the
animation, Welch PSDs, metrics — so a session keeps kilobytes, not the full-rate records.
Everything is SI; conversion for display happens in ``app.figures`` and ``app.gui``.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Hashable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from model.controllers import CONTROLLER_NAMES, controller_from_name
from model.params import SuspensionParams
from model.road import ROAD_NAMES, RoadSpectrum, road_spectrum
from model.road_profile import RoadProfile, RoadProfileError, iso_profile_for_run
from model.sim_metrics import SimulationMetrics, WelchPsds, simulation_metrics, welch_psds
from model.simulation import SimulationResult, simulate
from model.spectral import FrequencyPanel, frequency_panel

__all__ = [
    "DURATION_S",
    "SETTLE_S",
    "CSV_ROAD",
    "ROAD_KEYS",
    "ANIMATION_RATE_HZ",
    "DISPLAY_FREQ_HZ",
    "Inputs",
    "FrequencyOutputs",
    "ControllerRun",
    "TimeOutputs",
    "TimeCache",
    "compute_frequency",
    "compute_time",
    "passive_key",
]

DURATION_S = 10.0
"""Simulated time of each time-domain run [s]."""
SETTLE_S = 1.0
"""Settling time excluded from RI, MST, MTD and the Welch PSDs [s]."""
MIN_DURATION_S = SETTLE_S + 1.0
"""Shortest usable run (an uploaded road must cover it at the chosen speed) [s]."""
CSV_ROAD = "csv"
"""Road key of an uploaded profile."""
ROAD_KEYS: tuple[str, ...] = (*ROAD_NAMES, CSV_ROAD)
DISPLAY_FREQ_HZ = np.logspace(-1.0, 2.0, 241)
"""Frequency grid of the Bode and analytic PSD plots, 0.1–100 Hz, 80 points per decade [Hz].

Plenty for the smooth responses, and half the default 500: every plotted point is an SVG path
vertex the browser has to lay out and rasterise (in software in headless Chromium)."""
ANIMATION_RATE_HZ = 200.0
"""Sample rate of the reduced traces kept for the animation and the E(t) plot [Hz]."""

# Parameters each resistance law ignores (MODEL.md §3): runs differing only there are equal.
_IGNORED: dict[str, frozenset[str]] = {
    "passive": frozenset({"alpha", "R_c", "R_min", "R_max"}),
    "hybrid": frozenset({"R", "R_c"}),
    "skyhook": frozenset({"R", "alpha"}),
}
# Parameters the passive frequency-domain model (H1–H3) does not use (MODEL.md §2).
_NOT_PASSIVE_FREQ = frozenset({"ka", "c_cap", "R_min", "R_max", "R_c", "alpha", "speed"})


@dataclass(frozen=True)
class Inputs:
    """One complete, validated set of dashboard inputs (SI).

    Attributes
    ----------
    params : SuspensionParams
    controller : str
        Animated / highlighted strategy, one of ``CONTROLLER_NAMES``.
    road : str
        ``"smooth-highway"``, ``"A"`` … ``"H"`` or ``"csv"``.
    seed : int
        Seed of the synthesised road (ignored for a CSV road).
    profile : RoadProfile or None
        The uploaded profile when ``road == "csv"``.
    """

    params: SuspensionParams
    controller: str
    road: str
    seed: int = 0
    profile: RoadProfile | None = None

    def __post_init__(self) -> None:
        if self.controller not in CONTROLLER_NAMES:
            raise ValueError(f"unknown strategy {self.controller!r}")
        if self.road not in ROAD_KEYS:
            raise ValueError(f"unknown road {self.road!r}; allowed: {', '.join(ROAD_KEYS)}")
        if self.road == CSV_ROAD and self.profile is None:
            raise ValueError("no road CSV uploaded yet: use “Upload road CSV” first")
        if self.seed < 0:
            raise ValueError(f"seed = {self.seed} is out of range: allowed ≥ 0")

    @property
    def spectrum(self) -> RoadSpectrum | None:
        """The road's PSD (Eq. 11), or None for an uploaded profile."""
        return None if self.road == CSV_ROAD else road_spectrum(self.road)

    def road_key(self) -> Hashable:
        """Identifies the road input (profile and speed) for caching."""
        if self.road == CSV_ROAD:
            return (CSV_ROAD, id(self.profile), self.params.speed)
        return (self.road, self.seed, self.params.speed)


def passive_key(params: SuspensionParams) -> tuple[tuple[str, float], ...]:
    """The parameters that determine H1–H3 of the passive model (for change detection)."""
    return tuple((k, v) for k, v in params.as_dict().items() if k not in _NOT_PASSIVE_FREQ)


def _run_key(inputs: Inputs, controller: str, duration_s: float) -> Hashable:
    ignored = _IGNORED[controller]
    values = tuple((k, v) for k, v in inputs.params.as_dict().items() if k not in ignored)
    return (controller, values, inputs.road_key(), duration_s)


@dataclass(frozen=True)
class FrequencyOutputs:
    """Frequency-domain results of the passive model (paper Section 2).

    Attributes
    ----------
    panel : FrequencyPanel
        H1–H3 on 0.1–100 Hz and, for a named road, the PSDs of Eq. 10 and RI.
    has_road_psd : bool
        False for an uploaded road: it has no analytic PSD, the PSD fields of ``panel`` then
        belong to the smooth highway and must not be shown.
    """

    panel: FrequencyPanel
    has_road_psd: bool


def compute_frequency(inputs: Inputs) -> FrequencyOutputs:
    """H1–H3, the analytic PSDs and RI of the passive model (~3 ms)."""
    spectrum = inputs.spectrum
    has_psd = spectrum is not None
    panel = frequency_panel(
        inputs.params,
        spectrum if has_psd else road_spectrum(ROAD_NAMES[0]),
        freq_hz=DISPLAY_FREQ_HZ,
    )
    return FrequencyOutputs(panel=panel, has_road_psd=has_psd)


@dataclass(frozen=True)
class ControllerRun:
    """One simulation, reduced to what the dashboard shows.

    Attributes
    ----------
    controller : str
    metrics : SimulationMetrics
    welch : WelchPsds
        Welch PSDs per Hz after the settling time.
    time_s : ndarray
        Reduced time grid at :data:`ANIMATION_RATE_HZ` [s]: every n-th integration step and
        the final one (the last interval may be shorter).
    zg_m, zs_m, zemd_m, zu_m : ndarray
        Displacements on ``time_s`` [m].
    body_acc_m_s2 : ndarray
        Body acceleration on ``time_s`` [m/s²].
    current_a, capacitor_v : ndarray
        Coil current [A] and capacitor voltage E [V] on ``time_s``.
    resistance_ohm : ndarray
        Circuit resistance set by the controller on ``time_s`` [Ω].
    power_w : ndarray
        Mean mechanical power into the circuit over each reduced step [W].
    """

    controller: str
    metrics: SimulationMetrics
    welch: WelchPsds
    time_s: NDArray[np.float64]
    zg_m: NDArray[np.float64]
    zs_m: NDArray[np.float64]
    zemd_m: NDArray[np.float64]
    zu_m: NDArray[np.float64]
    body_acc_m_s2: NDArray[np.float64]
    current_a: NDArray[np.float64]
    capacitor_v: NDArray[np.float64]
    resistance_ohm: NDArray[np.float64]
    power_w: NDArray[np.float64]


def _reduce(result: SimulationResult) -> ControllerRun:
    stride = max(round(1.0 / (ANIMATION_RATE_HZ * result.time_step_s)), 1)
    n = result.time_s.size
    sl = np.arange(0, n, stride)
    if sl[-1] != n - 1:  # keep the final state (final E of the metrics)
        sl = np.append(sl, n - 1)
    t = result.time_s[sl]
    w = result.energy_mechanical_in_j[sl]
    power = np.empty_like(w)
    power[1:] = np.diff(w) / np.maximum(np.diff(t), 1e-12)
    power[0] = power[1] if power.size > 1 else 0.0
    return ControllerRun(
        controller=result.controller,
        metrics=simulation_metrics(result, settle_s=SETTLE_S),
        welch=welch_psds(result, settle_s=SETTLE_S),
        time_s=t,
        zg_m=result.zg_m[sl],
        zs_m=result.zs_m[sl],
        zemd_m=result.zemd_m[sl],
        zu_m=result.zu_m[sl],
        body_acc_m_s2=result.body_acc_m_s2[sl],
        current_a=result.current_a[sl],
        capacitor_v=result.capacitor_v[sl],
        resistance_ohm=result.resistance_ohm[sl],
        power_w=power,
    )


@dataclass(frozen=True)
class TimeOutputs:
    """Time-domain results of the three strategies on one road (paper Section 3).

    Attributes
    ----------
    runs : dict
        ``CONTROLLER_NAMES`` → :class:`ControllerRun`.
    selected : str
        The strategy shown in the animation and the Welch PSDs.
    duration_s : float
    speed_m_s : float
    road_label : str
    """

    runs: dict[str, ControllerRun]
    selected: str
    duration_s: float
    speed_m_s: float
    road_label: str

    @property
    def run(self) -> ControllerRun:
        """The selected strategy's run."""
        return self.runs[self.selected]


class TimeCache:
    """Small LRU caches of reduced runs and road profiles (thread-safe).

    One instance per browser session: a slider that one strategy ignores (α for the PEMSS, …)
    re-simulates only the strategies it affects.
    """

    def __init__(self, max_runs: int = 9, max_profiles: int = 3) -> None:
        self._runs: OrderedDict[Hashable, ControllerRun] = OrderedDict()
        self._profiles: OrderedDict[Hashable, tuple[RoadProfile, NDArray, NDArray]] = OrderedDict()
        self._max_runs = max_runs
        self._max_profiles = max_profiles
        self._lock = threading.Lock()

    @staticmethod
    def _get(store: OrderedDict, key: Hashable) -> Any:
        value = store.get(key)
        if value is not None:
            store.move_to_end(key)
        return value

    @staticmethod
    def _put(store: OrderedDict, key: Hashable, value: object, limit: int) -> None:
        store[key] = value
        store.move_to_end(key)
        while len(store) > limit:
            store.popitem(last=False)

    def run(self, key: Hashable) -> ControllerRun | None:
        """The cached run for ``key``, or None."""
        with self._lock:
            return self._get(self._runs, key)

    def put_run(self, key: Hashable, run: ControllerRun) -> None:
        """Store ``run`` under ``key``."""
        with self._lock:
            self._put(self._runs, key, run, self._max_runs)

    def profile(self, key: Hashable) -> RoadProfile | None:
        with self._lock:
            return self._get(self._profiles, key)

    def put_profile(self, key: Hashable, value: RoadProfile) -> None:
        with self._lock:
            self._put(self._profiles, key, value, self._max_profiles)

    def clear(self) -> None:
        """Drop everything (on disconnect)."""
        with self._lock:
            self._runs.clear()
            self._profiles.clear()


def run_duration_s(inputs: Inputs) -> float:
    """Simulated time for ``inputs``: :data:`DURATION_S`, or less for a short uploaded road.

    Raises
    ------
    RoadProfileError
        If an uploaded road covers less than :data:`MIN_DURATION_S` at the chosen speed.
    """
    if inputs.road != CSV_ROAD:
        return DURATION_S
    assert inputs.profile is not None
    available = inputs.profile.max_duration_s(inputs.params.speed)
    if available < MIN_DURATION_S:
        raise RoadProfileError(
            f"the uploaded road covers only {available:.3g} s at "
            f"{inputs.params.speed * 3.6:.4g} km/h; at least {MIN_DURATION_S:g} s is needed "
            "(a longer file or a lower speed)"
        )
    return min(DURATION_S, float(np.floor(available * 1000.0) / 1000.0))


def compute_time(
    inputs: Inputs, cache: TimeCache | None = None, is_current=lambda: True
) -> TimeOutputs | None:
    """Simulate the three strategies on the inputs' road (cached by the parameters they use).

    Parameters
    ----------
    inputs : Inputs
    cache : TimeCache, optional
    is_current : callable, optional
        Returns False once newer inputs are waiting; the computation then stops early and
        returns None (its result would be stale).

    Raises
    ------
    RoadProfileError, ValueError, FloatingPointError
        For a road that is too short, or a simulation that diverges.
    """
    cache = cache or TimeCache()
    duration = run_duration_s(inputs)
    road_key = (inputs.road_key(), duration)
    cached_profile = cache.profile(road_key)
    if cached_profile is None:
        if inputs.road == CSV_ROAD:
            assert inputs.profile is not None
            profile = inputs.profile
        else:
            spectrum = inputs.spectrum
            assert spectrum is not None
            profile = iso_profile_for_run(spectrum, inputs.params.speed, duration, inputs.seed)
        cache.put_profile(road_key, profile)
    else:
        profile = cached_profile
    runs: dict[str, ControllerRun] = {}
    # The selected strategy first: it drives the animation and the Welch plot.
    order = (inputs.controller, *(n for n in CONTROLLER_NAMES if n != inputs.controller))
    for name in order:
        key = _run_key(inputs, name, duration)
        run = cache.run(key)
        if run is None:
            if not is_current():
                return None
            controller = controller_from_name(name, inputs.params)
            run = _reduce(simulate(inputs.params, controller, profile, duration))
            cache.put_run(key, run)
        runs[name] = run
    return TimeOutputs(
        runs={n: runs[n] for n in CONTROLLER_NAMES},
        selected=inputs.controller,
        duration_s=duration,
        speed_m_s=inputs.params.speed,
        road_label=profile.name,
    )
