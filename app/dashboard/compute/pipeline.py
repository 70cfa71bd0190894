"""The dashboard's computations for one scenario: model calls, caching, data reduction.

No GUI here. The tab's worker hands a :class:`model.scenario.Scenario` to
:func:`compute_frequency` (fast, ~3 ms) and :func:`compute_time` (the paper's three laws, and
the animated one if it is another: ~30–60 ms). Results are reduced to what the page shows —
decimated traces for the E(t) plot and the animation, Welch PSDs, metrics — so a tab keeps
kilobytes, not the full-rate records. Every result carries a content key: equal keys, equal
content, so :func:`app.dashboard.spine.plan.plan` resends a figure only when its key changes.
Everything is SI; conversion for display happens in the figure modules and ``specs.py``.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import dataclasses
import math
import sys
from collections.abc import Callable, Hashable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from app.dashboard.compute.cache import TimeCache
from app.dashboard.compute.laws import time_laws
from model.frequency.models import ModelName
from model.frequency.performance import FrequencyPanel, frequency_panel
from model.params import SuspensionParams
from model.roads.profiles import RoadProfile
from model.roads.spectrum import road_spectrum
from model.scenario import DEFAULT_DURATION_S, PROFILE_ROAD, Scenario, ScenarioError
from model.timedomain.controllers import IGNORED_PARAMS
from model.timedomain.convergence import relative_differences
from model.timedomain.estimate import EstimatedResponse, estimate_from_series
from model.timedomain.metrics import SimulationMetrics, WelchPsds, spectra_series, welch_from_series
from model.timedomain.simulate import SimulationResult

__all__ = [
    "ANIMATION_RATE_HZ",
    "DISPLAY_FREQ_HZ",
    "MIN_PROFILE_S",
    "PAPER_FREQ_PARAMS",
    "MODIFIED_FREQ_PARAMS",
    "PSD_PARAMS",
    "dashboard_scenario",
    "scenario_key",
    "FrequencyOutputs",
    "ControllerRun",
    "TimeOutputs",
    "compute_frequency",
    "compute_time",
    "verify_time",
    "time_key",
    "release_freed_memory",
    "TRIM_SAMPLES",
]

DISPLAY_FREQ_HZ = np.logspace(-1.0, 2.0, 241)
"""Frequency grid of the Bode and analytic PSD plots, 0.1–100 Hz, 80 points per decade [Hz].

Plenty for the smooth responses, and half the default 500: every plotted point is an SVG path
vertex the browser has to lay out and rasterise (in software in headless Chromium)."""
ANIMATION_RATE_HZ = 200.0
"""Sample rate of the reduced traces kept for the animation and the E(t) plot [Hz]."""
MIN_PROFILE_S = 1.0
"""Shortest usable record after the settling time: an uploaded road must cover it [s]."""

PAPER_FREQ_PARAMS = frozenset({"ms", "mu", "ks", "kt", "phi", "Ie", "ce", "R", "Li", "m_emd"})
"""The parameters the paper's Section 2 model uses (docs/model.md §2); every other one — k_a,
the capacitor, the laws' constants, any parameter added later — leaves its curves alone."""
MODIFIED_FREQ_PARAMS = PAPER_FREQ_PARAMS | {"ka"}
"""The parameters the modified model of docs/model.md §2b uses (R_min and R_max enter the
bands of a semi-active strategy apart, as the R of each bound)."""
PSD_PARAMS = frozenset({"speed"})
"""The parameters the analytic PSDs use besides the models' (the road is passed at the speed)."""


TRIM_SAMPLES = 2**18
"""Road samples or run steps above which the memory freed after building a road or reducing
a run is handed back to the OS (a run's record is then ≥ 34 MB; a default run has 5·10⁴)."""
_LIBC = ctypes.CDLL(ctypes.util.find_library("c")) if sys.platform.startswith("linux") else None


def release_freed_memory() -> None:
    """Hand the memory freed since to the operating system (glibc's ``malloc_trim``).

    A run's full-rate record and road table are a few hundred MB freed once it is reduced;
    glibc would keep much of it in the heap of the worker's thread (each thread has its own),
    so a server of many tabs would hold the peak of each. Called after a large road or run
    (:data:`TRIM_SAMPLES`); a no-op elsewhere than Linux.
    """
    if _LIBC is not None:
        _LIBC.malloc_trim(0)


def dashboard_scenario(
    params: SuspensionParams,
    controller: str,
    road: str,
    seed: int,
    profile: RoadProfile | None = None,
) -> Scenario:
    """The run the dashboard shows: :data:`DEFAULT_DURATION_S` [s], or less on a short profile.

    Raises
    ------
    ScenarioError
        For bad entries, or an uploaded road covering less than :data:`MIN_PROFILE_S` at the
        speed (the message says how to fix it).
    """
    if road != PROFILE_ROAD:
        return Scenario(params, controller, road, seed, DEFAULT_DURATION_S)
    if profile is None:
        raise ScenarioError("no road CSV uploaded yet: use “Upload road CSV” first")
    available = profile.max_duration_s(params.speed)
    if available < MIN_PROFILE_S:
        raise ScenarioError(
            f"the uploaded road covers only {available:.3g} s at {params.speed * 3.6:.4g} km/h; "
            f"at least {MIN_PROFILE_S:g} s is needed (a longer file or a lower speed)"
        )
    duration = min(DEFAULT_DURATION_S, math.floor(available * 1000.0) / 1000.0)
    return Scenario(params, controller, PROFILE_ROAD, seed, duration, profile=profile)


def _road_key(scenario: Scenario) -> Hashable:
    """Identifies the road input (content and speed)."""
    road = (
        scenario.profile.digest if scenario.profile is not None else (scenario.road, scenario.seed)
    )
    return (road, scenario.params.speed, scenario.duration_s)


def _run_key(scenario: Scenario, controller: str) -> Hashable:
    ignored = IGNORED_PARAMS[controller]
    values = tuple((k, v) for k, v in scenario.params.as_dict().items() if k not in ignored)
    return (controller, values, _road_key(scenario), scenario.settle)


def time_key(scenario: Scenario) -> Hashable:
    """The content key :func:`compute_time` will give ``scenario``'s result (no simulation)."""
    laws = time_laws(scenario.controller)
    return (scenario.controller, *(_run_key(scenario, n) for n in laws))


def scenario_key(scenario: Scenario) -> Hashable:
    """Identifies a scenario's content (scenarios holding a profile do not compare with ``==``)."""
    return (
        tuple(scenario.params.as_dict().items()), scenario.controller, _road_key(scenario),
        scenario.settle,
    )  # fmt: skip


@dataclass(frozen=True)
class FrequencyOutputs:
    """Frequency-domain results of one scenario: the paper's model and the modified one.

    Attributes
    ----------
    paper : FrequencyPanel
        The paper's Section 2 PEMSS at R (EMD mass on the wheel, no k_a): H1–H3 on
        0.1–100 Hz and, for a road with a PSD, the PSDs of Eq. 10 and RI.
    modified : FrequencyPanel
        The modified model of Section 3 (docs/model.md §2b: k_a in series, m_EMD between, E = 0)
        at R: the analytic counterpart of the simulated PEMSS.
    bounds : tuple of FrequencyPanel
        The modified model at R_min and R_max when the animated strategy is semi-active (its
        R moves between them), else empty.
    has_road_psd : bool
        False for a road without a PSD (an uploaded profile, an event road): the PSD fields
        of the panels then belong to the smooth highway and must not be shown.
    r_ohm : float
        R of ``paper`` and ``modified`` [Ω].
    bounds_ohm : tuple of float
        R_min and R_max of ``bounds`` [Ω] (empty with it).
    bode_key, psd_key : Hashable
        Content keys of the H1–H3 curves and of the analytic PSDs.
    """

    paper: FrequencyPanel
    modified: FrequencyPanel
    bounds: tuple[FrequencyPanel, ...]
    has_road_psd: bool
    r_ohm: float
    bounds_ohm: tuple[float, ...]
    bode_key: Hashable
    psd_key: Hashable

    @property
    def animated(self) -> tuple[FrequencyPanel, ...]:
        """The modified model at the animated strategy's R: (R,) or (R_min, R_max)."""
        return self.bounds or (self.modified,)


def _params_key(params: SuspensionParams, used: frozenset[str]) -> tuple[tuple[str, float], ...]:
    return tuple((k, v) for k, v in params.as_dict().items() if k in used)


def compute_frequency(scenario: Scenario) -> FrequencyOutputs:
    """H1–H3, the analytic PSDs and RI of both linear models (~5 ms).

    Raises
    ------
    ValueError
        If a model overflows for these parameters.
    """
    has_psd = scenario.road_kind == "synthesised"
    spectrum = road_spectrum(scenario.road if has_psd else "smooth-highway")
    p = scenario.params

    def panel(params: SuspensionParams, model: ModelName, every: int = 1) -> FrequencyPanel:
        return frequency_panel(params, spectrum, freq_hz=DISPLAY_FREQ_HZ[::every], model=model)

    bounds_ohm = (p.R_min, p.R_max) if scenario.controller != "passive" else ()
    # the bands need no more than every other frequency (half the bytes and SVG vertices)
    bounds = tuple(panel(p.replace(R=r), "modified", every=2) for r in bounds_ohm)
    modified = panel(p, "modified", every=1 if not bounds_ohm else 4)  # for its RI then
    bode_key = (
        _params_key(p, PAPER_FREQ_PARAMS),
        _params_key(p, MODIFIED_FREQ_PARAMS),
        bounds_ohm,
    )
    psd_key = (
        (bode_key, scenario.road, _params_key(p, PSD_PARAMS)) if has_psd else ("no PSD", bode_key)
    )
    return FrequencyOutputs(
        paper=panel(p, "paper"),
        modified=modified,
        bounds=bounds,
        has_road_psd=has_psd,
        r_ohm=p.R,
        bounds_ohm=bounds_ohm,
        bode_key=bode_key,
        psd_key=psd_key,
    )


@dataclass(frozen=True)
class ControllerRun:
    """One simulation, reduced to what the dashboard shows.

    Attributes
    ----------
    controller : str
    metrics : SimulationMetrics
        Of the full-rate record.
    welch : WelchPsds
        Welch PSDs per Hz after the settling time.
    estimate : EstimatedResponse
        H1–H3 estimated from the run, and their coherences (docs/model.md §2b).
    series : SimulationResult
        The record at :data:`ANIMATION_RATE_HZ`: every n-th integration step and the final one
        (its ``time_step_s`` is the reduced step; the last interval may be shorter).
    power_w : ndarray
        Mean mechanical power into the circuit over each reduced step [W].
    """

    controller: str
    metrics: SimulationMetrics
    welch: WelchPsds
    estimate: EstimatedResponse
    series: SimulationResult
    power_w: NDArray[np.float64]


def _reduce(result: SimulationResult, scenario: Scenario) -> ControllerRun:
    stride = max(round(1.0 / (ANIMATION_RATE_HZ * result.time_step_s)), 1)
    n = result.time_s.size
    sl = np.arange(0, n, stride)
    if sl[-1] != n - 1:  # keep the final state (final E of the metrics)
        sl = np.append(sl, n - 1)
    arrays = {
        f.name: getattr(result, f.name)[sl]
        for f in dataclasses.fields(result)
        if isinstance(getattr(result, f.name), np.ndarray)
    }
    series = dataclasses.replace(result, time_step_s=stride * result.time_step_s, **arrays)
    t, w = series.time_s, series.energy_mechanical_in_j
    power = np.empty_like(w)
    power[1:] = np.diff(w) / np.maximum(np.diff(t), 1e-12)
    power[0] = power[1] if power.size > 1 else 0.0
    spectra, fs = spectra_series(result, settle_s=scenario.settle)  # decimated once for both
    return ControllerRun(
        controller=result.controller,
        metrics=scenario.metrics(result),
        welch=welch_from_series(spectra, fs),
        estimate=estimate_from_series(spectra[:4], fs),
        series=series,
        power_w=power,
    )


@dataclass(frozen=True)
class TimeOutputs:
    """Time-domain results of the shown strategies on one road (paper Section 3).

    Attributes
    ----------
    runs : dict
        Law → :class:`ControllerRun`, for :func:`time_laws` of ``selected`` in that order.
    selected : str
        The strategy shown in the animation and the Welch PSDs.
    duration_s, speed_m_s : float
    road_label : str
    run_keys : dict
        Strategy → content key of its run (its inputs).
    key : Hashable
        Content key of the whole: the selected strategy and every run's key.
    road_key : Hashable
        Content key of the road input (profile and speed).
    resolution_notes : tuple of str
        Where the resolution rule refined a law's time step (:meth:`model.scenario.Scenario.
        resolution_note`: the step chosen and why), each note once; empty when none was.
    """

    runs: dict[str, ControllerRun]
    selected: str
    duration_s: float
    speed_m_s: float
    road_label: str
    run_keys: dict[str, Hashable]
    key: Hashable
    road_key: Hashable
    resolution_notes: tuple[str, ...] = ()

    @property
    def run(self) -> ControllerRun:
        """The selected strategy's run."""
        return self.runs[self.selected]


def _simulated_run(strategy: Scenario) -> ControllerRun:
    """One law's run, reduced. The road is built (and cached) first and its temporaries freed
    before the run allocates its record, which is freed once reduced — where they are large
    (:data:`TRIM_SAMPLES`: ``malloc_trim`` costs ~0.5 ms, a tenth of a default run)."""
    if strategy.road_profile().x.size > TRIM_SAMPLES:
        release_freed_memory()
    result = strategy.simulate()
    large = result.time_s.size > TRIM_SAMPLES
    run = _reduce(result, strategy)
    del result
    if large:
        release_freed_memory()
    return run


def compute_time(
    scenario: Scenario,
    cache: TimeCache[ControllerRun] | None = None,
    is_current: Callable[[], bool] = lambda: True,
    selected_only: bool = False,
) -> TimeOutputs | None:
    """Simulate :func:`time_laws` on the scenario's road (cached by the inputs each uses).

    Parameters
    ----------
    scenario : Scenario
        Its ``controller`` is the selected (animated) strategy.
    cache : TimeCache, optional
    is_current : callable, optional
        Returns False once newer inputs are waiting; the computation then stops early and
        returns None (its result would be stale).
    selected_only : bool
        Simulate the selected strategy only (``runs`` then holds it alone).

    Raises
    ------
    ValueError, FloatingPointError
        For parameters too stiff to simulate, or a simulation that diverges.
    """
    cache = cache if cache is not None else TimeCache()
    runs: dict[str, ControllerRun] = {}
    keys: dict[str, Hashable] = {}
    # The selected strategy first: it drives the animation and the Welch plot.
    laws = time_laws(scenario.controller)
    others = () if selected_only else tuple(n for n in laws if n != scenario.controller)
    order = (scenario.controller, *others)
    notes: dict[str, None] = {}
    for name in order:
        note = scenario.replace(controller=name).resolution_note
        if note is not None:
            notes[note] = None
        keys[name] = _run_key(scenario, name)
        run = cache.run(keys[name])
        if run is None:
            if not is_current():
                return None
            run = _simulated_run(scenario.replace(controller=name))
            cache.put_run(keys[name], run)
        runs[name] = run
    return TimeOutputs(
        runs={n: runs[n] for n in laws if n in runs},
        selected=scenario.controller,
        duration_s=scenario.duration_s,
        speed_m_s=scenario.params.speed,
        road_label=scenario.road_profile().name,
        run_keys=keys,
        key=time_key(scenario)
        if not selected_only
        else (scenario.controller, keys[scenario.controller]),
        road_key=_road_key(scenario),
        resolution_notes=tuple(notes),
    )


def verify_time(
    scenario: Scenario,
    time: TimeOutputs,
    cache: TimeCache[ControllerRun],
    is_current: Callable[[], bool] = lambda: True,
) -> dict[str, dict[str, float]] | None:
    """Each strategy's metrics rerun at half the time step: strategy → metric → relative change
    (:func:`model.timedomain.convergence.verify`; cached by run). None if newer inputs arrived
    meanwhile.

    Raises
    ------
    ValueError, FloatingPointError
        If a rerun fails.
    """
    out: dict[str, dict[str, float]] = {}
    for name in (time.selected, *(n for n in time.runs if n != time.selected)):
        key = time.run_keys[name]
        check = cache.check(key)
        if check is None:
            if not is_current():
                return None
            strategy = scenario.replace(controller=name)
            run = time.runs[name]
            half = strategy.simulate(time_step_s=run.metrics.time_step_s / 2.0)
            check = relative_differences(run.metrics, strategy.metrics(half))
            large = half.time_s.size > TRIM_SAMPLES
            del half
            if large:
                release_freed_memory()
            cache.put_check(key, check)
        out[name] = check
    return out
