"""The limits of a run (docs/model.md §3): what the time-domain model accepts, checked before
anything is allocated.

One place defines them; every check raises :class:`LimitError` (a ``ValueError``) whose message
names the user's quantity (speed in m/s and km/h, duration in s, a length in m, a number of
samples or steps) and what is allowed. :class:`model.scenario.Scenario` (and so the CLI, the
scenario loader and the dashboard) runs them before it builds a road.

* Duration: 0 < duration ≤ :data:`MAX_DURATION_S`.
* Road driven: speed × duration ≤ :data:`MAX_DISTANCE_M` (:func:`check_distance`,
  :func:`max_duration_s`, :func:`max_speed_m_s`).
* Road samples of event and CSV roads ≤ :data:`MAX_ROAD_SAMPLES` (:func:`check_road_samples`).
* Resolution: a road's finest wavelength or event length (a :class:`RoadFeature`) must pass in
  at least :data:`MIN_STEPS_PER_FEATURE` time steps at the chosen speed. The run's step is the
  controller's default refined to that (:func:`choose_time_step`, which says so in its
  ``note``), down to :data:`MIN_TIME_STEP_S`; a feature even that step does not resolve is
  refused (:func:`check_resolvable`).
* Steps: duration / step ≤ :data:`MAX_STEPS` (:func:`check_steps`), so that the run's arrays
  stay within :data:`MAX_RUN_ARRAY_BYTES`; :func:`estimate_peak_bytes` estimates the peak
  memory of a whole ``emd-lab sim`` run from the steps and road samples.
* Studies (docs/model.md §5, §6): designs × seeds × duration simulated seconds, in designs ×
  seeds runs. Above :data:`LARGE_STUDY_SIMULATED_S` or :data:`LARGE_STUDY_RUNS` a study is
  large (a front end asks before it starts), above :data:`MAX_STUDY_SIMULATED_S` or
  :data:`MAX_STUDY_RUNS` it is refused (:class:`model.studies.size.StudySize`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

__all__ = [
    "LimitError",
    "short_run_message",
    "MAX_DURATION_S",
    "MAX_DISTANCE_M",
    "MIN_TIME_STEP_S",
    "MAX_TIME_STEP_S",
    "MIN_STEPS_PER_FEATURE",
    "MAX_STEPS",
    "MAX_ROAD_SAMPLES",
    "RESULT_BYTES_PER_STEP",
    "PEAK_BYTES_PER_STEP",
    "PEAK_BYTES_PER_ROAD_SAMPLE",
    "BASE_PEAK_BYTES",
    "MAX_RUN_ARRAY_BYTES",
    "LARGE_STUDY_SIMULATED_S",
    "LARGE_STUDY_RUNS",
    "MAX_STUDY_SIMULATED_S",
    "MAX_STUDY_RUNS",
    "speed_text",
    "check_duration",
    "check_distance",
    "max_duration_s",
    "max_speed_m_s",
    "check_road_samples",
    "RoadFeature",
    "resolving_step_s",
    "check_resolvable",
    "TimeStep",
    "choose_time_step",
    "check_time_step",
    "steps_of",
    "check_steps",
    "estimate_peak_bytes",
]

MAX_DURATION_S = 600.0
"""Longest simulated time of one run [s]."""
MAX_DISTANCE_M = 60_000.0
"""Longest road one run drives, speed × duration [m]: 600 s at up to 100 m/s (360 km/h)."""
MIN_TIME_STEP_S = 1e-5
"""Smallest integration step [s] (:func:`model.timedomain.simulate.simulate` accepts no less)."""
MAX_TIME_STEP_S = 1e-3
"""Largest integration step [s]."""
MIN_STEPS_PER_FEATURE = 20
"""Time steps in which a road's finest wavelength or event length must pass (docs/model.md §3)."""
MAX_STEPS = 4_000_000
"""Most integration steps of one run: 600 s at 1.5·10⁻⁴ s, 40 s at the smallest step."""
MAX_ROAD_SAMPLES = 3_200_000
"""Most samples of a road profile (a 60 km synthesised road at 0.02 m is 3·10⁶)."""
RESULT_BYTES_PER_STEP = 129
"""Bytes per step of a run's result: the loop's 15 float64 rows, the time (float64) and the
regeneration flag (bool), 15·8 + 8 + 1 (measured: 129 B per step of RSS growth over 1.5·10⁶
steps)."""
PEAK_BYTES_PER_STEP = 160
"""Peak bytes per step of ``emd-lab sim``: the result with the metrics' temporaries (measured
≈ 148 B per step with ``--json``, 2026-12-24); tests/test_limits.py checks
:func:`estimate_peak_bytes` against measured peaks."""
PEAK_BYTES_PER_ROAD_SAMPLE = 30
"""Peak bytes per road sample: the profile (x, z) and the loop's road table (x, z, slope), the
table filled in place, of which only part is alive at the run's peak (measured ≈ 13 B on an
ISO road, more on a fine sine)."""
BASE_PEAK_BYTES = 340 * 2**20
"""Peak memory of a short run [B]: the interpreter with numpy, scipy and the compiled loop
loaded from numba's cache (measured 270–354 MiB on different machines). A cold compile of
the loop (after an edit of its sources) peaks higher than any run: that is not a run's
memory."""
MAX_RUN_ARRAY_BYTES = MAX_STEPS * RESULT_BYTES_PER_STEP
"""Bound on the arrays of one run's result [B] (≈ 516 MB); a whole ``emd-lab sim`` run stays
below :func:`estimate_peak_bytes` of the most steps and road samples, ≈ 1.09 GB."""

LARGE_STUDY_SIMULATED_S = 1.0e6
"""Simulated time above which a study is large [s] (~10 min of one core at ~0.6 ms per
simulated second)."""
LARGE_STUDY_RUNS = 100_000
"""Runs above which a study is large (its tables hold a row per run)."""
MAX_STUDY_SIMULATED_S = 1.0e7
"""Simulated time above which a study is refused [s] (~2 h of one core)."""
MAX_STUDY_RUNS = 500_000
"""Runs above which a study is refused (~1 GB of results in memory)."""


class LimitError(ValueError):
    """A run beyond the limits of docs/model.md §3; the message names the quantity and the
    allowed range."""


def speed_text(speed_m_s: float) -> str:
    """A speed as the user reads it, e.g. ``"20 m/s (72 km/h)"``."""
    return f"{speed_m_s:.4g} m/s ({speed_m_s * 3.6:.4g} km/h)"


def _positive(value: float, what: str, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise LimitError(f"{what} = {value!r} is not a number")
    number = float(value)
    if not (math.isfinite(number) and number > 0):
        raise LimitError(f"{what} = {value!r} {unit} is out of range: allowed > 0")
    return number


def check_duration(duration_s: float, name: str = "duration") -> float:
    """``duration_s`` [s] as a float, if 0 < duration ≤ :data:`MAX_DURATION_S`.

    ``name`` is what the message calls it (``"duration_s"`` in a scenario file).

    Raises
    ------
    LimitError
        Naming the duration and the allowed range.
    """
    if isinstance(duration_s, bool) or not isinstance(duration_s, (int, float)):
        raise LimitError(f"{name} = {duration_s!r} is not a number of seconds")
    try:
        d = float(duration_s)
    except OverflowError:
        d = math.inf
    if not (math.isfinite(d) and 0 < d <= MAX_DURATION_S):
        shown = f"{d:g}" if math.isfinite(d) else repr(duration_s)
        raise LimitError(
            f"{name} = {shown} s is out of range: allowed 0 < {name} ≤ {MAX_DURATION_S:g} s"
        )
    return d


def max_duration_s(speed_m_s: float) -> float:
    """Longest duration [s] allowed at ``speed_m_s`` [m/s] (duration and distance limits)."""
    return min(MAX_DURATION_S, MAX_DISTANCE_M / _positive(speed_m_s, "speed", "m/s"))


def max_speed_m_s(duration_s: float) -> float:
    """Highest speed [m/s] allowed for a run of ``duration_s`` [s] (distance limit)."""
    return MAX_DISTANCE_M / check_duration(duration_s)


def check_distance(speed_m_s: float, duration_s: float) -> float:
    """The road driven, speed × duration [m], if it is at most :data:`MAX_DISTANCE_M`.

    Raises
    ------
    LimitError
        Naming the speed (m/s and km/h), the duration and the longest duration at that speed.
    """
    v = _positive(speed_m_s, "speed", "m/s")
    d = check_duration(duration_s)
    distance = v * d
    if distance > MAX_DISTANCE_M * (1 + 1e-12):
        raise LimitError(
            f"speed {speed_text(v)} × duration {d:g} s = {distance:.4g} m of road is out of "
            f"range: allowed ≤ {MAX_DISTANCE_M:g} m, i.e. at this speed a duration ≤ "
            f"{MAX_DISTANCE_M / v:.4g} s, or for this duration a speed ≤ "
            f"{speed_text(MAX_DISTANCE_M / d)}"
        )
    return distance


def check_road_samples(n_samples: int, what: str) -> None:
    """Refuse a road of more than :data:`MAX_ROAD_SAMPLES` samples before it is allocated.

    Parameters
    ----------
    n_samples : int
        Samples the road would have.
    what : str
        What the road is and why it has that many (the start of the message).

    Raises
    ------
    LimitError
    """
    if n_samples > MAX_ROAD_SAMPLES:
        raise LimitError(
            f"{what}: {n_samples:.3g} road samples are out of range: allowed ≤ "
            f"{MAX_ROAD_SAMPLES:.3g}"
        )


@dataclass(frozen=True)
class RoadFeature:
    """The shortest length a road's input must resolve (docs/model.md §3).

    Attributes
    ----------
    size : float
        The length [m] of a distance feature, or its duration [s] on a time profile.
    axis : {"distance", "time"}
        Whether ``size`` is a length or a duration.
    what : str
        What it is, for messages (``"the bump's length"``).
    """

    size: float
    axis: Literal["distance", "time"]
    what: str

    def passing_time_s(self, speed_m_s: float) -> float:
        """Time [s] the feature takes to pass at ``speed_m_s`` [m/s]."""
        return self.size if self.axis == "time" else self.size / speed_m_s

    def text(self, speed_m_s: float) -> str:
        """E.g. ``"the bump's length 0.01 m passes in 0.0001 s at 100 m/s (360 km/h)"``."""
        if self.axis == "time":
            return f"{self.what} {self.size:.4g} s"
        return (
            f"{self.what} {self.size:.4g} m passes in {self.passing_time_s(speed_m_s):.3g} s at "
            f"{speed_text(speed_m_s)}"
        )


def resolving_step_s(feature: RoadFeature, speed_m_s: float) -> float:
    """Largest step [s] in which ``feature`` passes in :data:`MIN_STEPS_PER_FEATURE` steps."""
    return feature.passing_time_s(speed_m_s) / MIN_STEPS_PER_FEATURE


def check_resolvable(feature: RoadFeature | None, speed_m_s: float) -> None:
    """Refuse a road whose ``feature`` not even the smallest step resolves at ``speed_m_s``.

    Raises
    ------
    LimitError
        Naming the feature's length, the speed, and the highest speed (or shortest length)
        allowed.
    """
    if feature is None or resolving_step_s(feature, speed_m_s) >= MIN_TIME_STEP_S * (1 - 1e-9):
        return
    shortest = MIN_STEPS_PER_FEATURE * MIN_TIME_STEP_S
    if feature.axis == "time":
        allowed = f"allowed ≥ {shortest:g} s"
    else:
        allowed = (
            f"allowed at this speed a length ≥ {shortest * speed_m_s:.3g} m, or for this "
            f"length a speed ≤ {speed_text(feature.size / shortest)}"
        )
    raise LimitError(
        f"{feature.text(speed_m_s)}: fewer than {MIN_STEPS_PER_FEATURE} steps even at the "
        f"smallest time step {MIN_TIME_STEP_S:g} s, so the run cannot resolve it; {allowed}"
    )


@dataclass(frozen=True)
class TimeStep:
    """The integration step of a run and why.

    Attributes
    ----------
    time_step_s : float
        The step the run uses [s].
    default_step_s : float
        The controller's default step for the parameters [s]
        (:func:`model.timedomain.simulate.default_time_step`).
    note : str or None
        Why ``time_step_s`` is finer than the default (the resolution rule), or None.
    reason : str
        Why the run uses ``time_step_s``, whether refined or not: the note, or the law's
        default step with the road's finest feature and the steps it passes in.
    """

    time_step_s: float
    default_step_s: float
    note: str | None = None
    reason: str = ""


def choose_time_step(
    default_step_s: float, feature: RoadFeature | None, speed_m_s: float, law: str | None = None
) -> TimeStep:
    """The default step, refined so that ``feature`` passes in ≥ 20 steps (docs/model.md §3.4).

    Parameters
    ----------
    default_step_s : float
        The controller's default step [s].
    feature : RoadFeature or None
        The road's finest feature (None: nothing to resolve, e.g. a step).
    speed_m_s : float
        Vehicle speed [m/s].
    law : str, optional
        The controller's name, for the reason (``"the default step of the hybrid law"``;
        without it ``"the law's default step"``).

    Raises
    ------
    LimitError
        If not even :data:`MIN_TIME_STEP_S` resolves the feature (:func:`check_resolvable`).
    """
    check_resolvable(feature, speed_m_s)
    default = f"the default step of the {law} law" if law else "the law's default step"
    default += f", {default_step_s:.3g} s"
    if feature is None:
        reason = f"{default}: the road has no feature to resolve"
        return TimeStep(default_step_s, default_step_s, reason=reason)
    needed = resolving_step_s(feature, speed_m_s)
    if needed >= default_step_s:
        steps = feature.passing_time_s(speed_m_s) / default_step_s
        reason = (
            f"{default}: {feature.text(speed_m_s)}, in {steps:.3g} steps (at least "
            f"{MIN_STEPS_PER_FEATURE} needed)"
        )
        return TimeStep(default_step_s, default_step_s, reason=reason)
    step = max(needed, MIN_TIME_STEP_S)
    note = (
        f"time step {step:.3g} s instead of {default_step_s:.3g} s: {feature.text(speed_m_s)}, "
        f"resolved by {MIN_STEPS_PER_FEATURE} steps"
    )
    return TimeStep(step, default_step_s, note, note)


def check_time_step(time_step_s: float) -> float:
    """``time_step_s`` [s] as a float, if within [:data:`MIN_TIME_STEP_S`,
    :data:`MAX_TIME_STEP_S`].

    Raises
    ------
    LimitError
    """
    if isinstance(time_step_s, bool) or not isinstance(time_step_s, (int, float)):
        raise LimitError(f"time_step = {time_step_s!r} is not a number of seconds")
    h = float(time_step_s)
    if not (math.isfinite(h) and MIN_TIME_STEP_S <= h <= MAX_TIME_STEP_S):
        raise LimitError(
            f"time_step = {time_step_s!r} s is out of range: allowed {MIN_TIME_STEP_S:g} … "
            f"{MAX_TIME_STEP_S:g} s"
        )
    return h


def steps_of(duration_s: float, time_step_s: float) -> int:
    """Integration steps of a run of ``duration_s`` [s] at ``time_step_s`` [s]."""
    return max(round(duration_s / time_step_s), 1)


def check_steps(duration_s: float, time_step_s: float) -> int:
    """The run's number of steps, if at most :data:`MAX_STEPS` (the memory bound).

    Raises
    ------
    LimitError
        Naming the duration, the step, the steps and the longest duration at that step.
    """
    n = steps_of(duration_s, time_step_s)
    if n > MAX_STEPS:
        raise LimitError(
            f"duration {duration_s:g} s at a time step of {time_step_s:.3g} s is {n:.3g} steps: "
            f"allowed ≤ {MAX_STEPS:.3g} steps ({RESULT_BYTES_PER_STEP} bytes each, "
            f"{MAX_RUN_ARRAY_BYTES / 1e6:.0f} MB for the run's arrays), i.e. a duration ≤ "
            f"{MAX_STEPS * time_step_s:.4g} s at this step"
        )
    return n


def estimate_peak_bytes(n_steps: int, n_road_samples: int) -> int:
    """Estimated peak memory [B] of a whole ``emd-lab sim --out`` run.

    :data:`BASE_PEAK_BYTES` + :data:`PEAK_BYTES_PER_STEP` · steps +
    :data:`PEAK_BYTES_PER_ROAD_SAMPLE` · road samples (coefficients measured with the RSS
    high-water mark of such runs; tests/test_limits.py checks them).
    """
    per_step = PEAK_BYTES_PER_STEP * n_steps
    return int(BASE_PEAK_BYTES + per_step + PEAK_BYTES_PER_ROAD_SAMPLE * n_road_samples)


def short_run_message(duration_s: float, settle_s: float, default: bool, window_s: float) -> str:
    """The refusal of a run shorter than its settling time ``settle_s`` [s] (the road's default
    where ``default``) and the metrics' window ``window_s`` [s]: the duration is what is short."""
    after = f"the metrics need {window_s:g} s of record" + (
        f" after the settling time settle_s = {settle_s:g} s" if settle_s else ""
    )
    after += " (the default on this road)" if default and settle_s else ""
    shorter = f", or settle_s ≤ {duration_s - window_s:g} s" if duration_s >= window_s else ""
    return (
        f"duration_s = {duration_s:g} s is too short: {after}; allowed duration_s ≥ "
        f"{settle_s + window_s:g} s{shorter}"
    )
