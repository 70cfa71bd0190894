"""The finest feature of a loaded profile from its content (model/roads/content.py,
docs/model.md §3.4), and runs of finely sampled CSV roads at the step it picks.

References: scipy's Welch estimate of the slope spectrum (an independent route to the share
point), closed forms (a sine's wavelength, white noise's Nyquist wavelength), and converged
runs — the same road by :func:`model.timedomain.simulate.integrate` at an eighth of the step.

The CSV roads are what a profiler or an accelerometer delivers: an ISO 8608 class C road (the
synthesis, every 0.02 m) interpolated linearly onto 1 mm and 5 mm, or onto 20 kHz in time at
20 m/s, written with 10 significant digits, and a sum of sines evaluated every 1 mm.
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest
from scipy import signal

from model import limits
from model.params import SuspensionParams
from model.roads import content, profiles
from model.roads.profiles import RoadProfile, load_profile_csv
from model.roads.spectrum import road_spectrum
from model.roads.synthesis import FINEST_WAVELENGTH_M, SYNTHESIS_DX_M, iso_profile_for_run
from model.scenario import PROFILE_ROAD, Scenario, ScenarioError
from model.timedomain.controllers import CONTROLLER_NAMES
from model.timedomain.convergence import CHECKED_METRICS, relative_differences
from model.timedomain.metrics import simulation_metrics
from model.timedomain.simulate import integrate

SPEED = 20.0
"""Speed [m/s] at which the time profile was recorded (and the distance ones are driven)."""
METRIC_TOLERANCE = 0.005
"""Largest relative change of a metric from the converged run at the step the rule picks."""
UNRESOLVED = {"share": 0.009, "wavelength_m": 0.02, "speed_m_s": 30.0}
"""The fine sine of the threshold's margin test: its share of the slope variance, its
wavelength and the speed (docs/model.md §3.4 quotes them)."""


def csv_bytes(axis: str, x: np.ndarray, z: np.ndarray) -> bytes:
    """The profile as a CSV file's content (10 significant digits, as a logger writes)."""
    head = "distance_m,elevation_m" if axis == "distance" else "time_s,elevation_m"
    rows = "\n".join(f"{a:.10g},{b:.10g}" for a, b in zip(x, z, strict=True))
    return f"{head}\n{rows}\n".encode()


@cache
def iso_csv(kind: str, duration_s: float) -> RoadProfile:
    """ISO C (seed 0) covering ``duration_s`` at :data:`SPEED`, resampled as ``kind`` says
    (``"1 mm"``, ``"5 mm"``, ``"20 kHz"``) and read back from its CSV."""
    iso = iso_profile_for_run(road_spectrum("C"), SPEED, duration_s + 0.5, 0)
    if kind == "20 kHz":
        t = np.arange(0.0, duration_s + 2.5e-5, 5e-5)
        data = csv_bytes("time", t, np.interp(SPEED * t, iso.x, iso.elevation_m))
    else:
        dx = {"1 mm": 0.001, "5 mm": 0.005}[kind]
        x = np.arange(0.0, SPEED * duration_s + dx / 2, dx)
        data = csv_bytes("distance", x, np.interp(x, iso.x, iso.elevation_m))
    return load_profile_csv(data, name=f"ISO C every {kind}")


@cache
def sines_csv(duration_s: float) -> RoadProfile:
    """Four sines (8, 2.5, 0.9 and 0.4 m) every 1 mm, read back from the CSV."""
    x = np.arange(0.0, SPEED * duration_s + 5e-4, 0.001)
    waves = ((8.0, 0.02), (2.5, 0.006), (0.9, 0.002), (0.4, 0.0008))
    z = sum(a * np.sin(2 * np.pi * x / lam + k) for k, (lam, a) in enumerate(waves))
    return load_profile_csv(csv_bytes("distance", x, z), name="sines every 1 mm")


def share_point_by_scipy(profile: RoadProfile, share: float, segment: int) -> float:
    """The frequency below which ``share`` of the slope power lies, from scipy's Welch
    estimate of the slope of a uniformly sampled profile (Hann, half overlap, no padding)."""
    d = float(np.mean(np.diff(profile.x)))
    slope = np.diff(profile.elevation_m) / d
    f, p = signal.welch(slope, fs=1 / d, window="hann", nperseg=segment)
    cumulative = np.cumsum(p) / np.sum(p)
    return float(f[np.searchsorted(cumulative, share)])


# ---------------------------------------------------------------------------------------------
# The feature of a profile's content


@pytest.mark.parametrize("wavelength", [0.05, 0.4, 5.0])
@pytest.mark.parametrize("spacing", [0.001, 0.005])
def test_a_sine_s_finest_feature_is_its_wavelength(wavelength: float, spacing: float) -> None:
    x = np.arange(0.0, 100.0, spacing)
    profile = RoadProfile("distance", x, 1e-3 * np.sin(2 * np.pi * x / wavelength), "sine")
    feature = profile.content_feature
    assert feature is not None and feature.axis == "distance"
    # The share point lies inside the sine's spectral line (Hann's main lobe: ±2 bins).
    spectrum = content.slope_spectrum(profile.x, profile.elevation_m)
    assert spectrum is not None
    bins = 2.0 * float(spectrum.frequency[1])
    assert 1 / (1 / wavelength + bins) <= feature.size <= wavelength * (1 + 1e-9)
    assert feature.what == (
        "the finest wavelength of 'sine' (the shortest still carrying 99 % of its slope variance)"
    )


def test_a_time_profile_s_feature_is_a_period() -> None:
    t = np.arange(0.0, 10.0, 5e-5)
    z = 0.01 * np.sin(2 * np.pi * 1.5 * t) + 0.001 * np.sin(2 * np.pi * 40.0 * t)
    profile = RoadProfile("time", t, z, "logger")
    feature = profile.content_feature
    assert feature is not None and feature.axis == "time"
    spectrum = content.slope_spectrum(profile.x, profile.elevation_m)
    assert spectrum is not None
    bins = 2.0 * float(spectrum.frequency[1])  # Hann's main lobe: ±2 bins of 0.31 Hz
    assert 1 / (40.0 + bins) <= feature.size <= 1 / 40.0 * (1 + 1e-9)
    assert "period of 'logger'" in feature.what and "elevation-rate variance" in feature.what


@pytest.mark.parametrize("kind", ["1 mm", "5 mm", "20 kHz"])
def test_the_share_point_agrees_with_scipy_s_welch(kind: str) -> None:
    """Within 1 % at 99 %, 2 % at 90 % (measured 0.4 % and 1.1 %): two estimators of 3–6
    segments of a 10 s record, ours with the ends reflected, scipy's without."""
    profile = iso_csv(kind, 10.0)
    spectrum = content.slope_spectrum(profile.x, profile.elevation_m)
    assert spectrum is not None
    segment = 2 * (spectrum.frequency.size - 1)
    for share, tolerance in ((0.9, 0.02), (0.99, 0.01)):
        ours = content.share_frequency(spectrum, share)
        assert ours == pytest.approx(share_point_by_scipy(profile, share, segment), rel=tolerance)


def test_an_iso_road_interpolated_finely_keeps_its_band_s_finest_wavelength() -> None:
    """Linear interpolation from the synthesis's 0.02 m adds kinks that carry 0.1–0.5 % of the
    slope variance, at wavelengths of the order of 0.02 m: 99 % (and 99.5 %) of it lies inside
    the ISO band, 99.9 % does not — a 99.9 % share would refine the step 4–8 times for those
    kinks (the metrics do not need it: test_csv_roads_run_at_the_default_step…)."""
    for kind in ("1 mm", "5 mm", "20 kHz"):
        profile = iso_csv(kind, 10.0)
        spectrum = content.slope_spectrum(profile.x, profile.elevation_m)
        assert spectrum is not None
        scale = SPEED if kind == "20 kHz" else 1.0  # a period [s] → a wavelength [m]
        size = {s: scale / content.share_frequency(spectrum, s) for s in (0.99, 0.995, 0.999)}
        # within 1 % of the band's edge (the window smears it by two bins)
        assert 0.99 <= size[0.995] / FINEST_WAVELENGTH_M <= size[0.99] / FINEST_WAVELENGTH_M
        assert size[0.99] <= 1.01 * FINEST_WAVELENGTH_M
        assert size[0.999] < SYNTHESIS_DX_M
        feature = profile.content_feature
        assert feature is not None and feature.size * scale == pytest.approx(size[0.99])


def test_no_slope_content_has_nothing_to_resolve() -> None:
    x = np.arange(0.0, 50.0, 0.001)
    for z in (np.full(x.size, 1234.5), 100.0 + 0.01 * x, np.zeros(x.size)):
        assert RoadProfile("distance", x, z, "flat").content_feature is None
    assert RoadProfile("time", np.array([0.0, 3.0]), np.array([0.0, 0.01])).content_feature is None
    flat = RoadProfile("distance", x, np.full(x.size, 1234.5), "flat")
    step = Scenario(road=PROFILE_ROAD, profile=flat, duration_s=2.0).time_step()
    assert step.time_step_s == step.default_step_s and step.note is None
    assert step.reason.endswith("the road has no feature to resolve")


def test_white_noise_is_as_fine_as_its_samples() -> None:
    rng = np.random.default_rng(7)
    x = np.arange(0.0, 30.0, 0.001)
    noise = RoadProfile("distance", x, 1e-5 * rng.standard_normal(x.size), "noise")
    assert noise.content_feature is not None
    assert noise.content_feature.size == pytest.approx(0.002, rel=0.005)
    # A measured road with sensor noise carrying a tenth of its slope variance is that noise:
    # refused at 20 m/s (20 steps of 10 µs need 4 mm), as its samples' spacing was before.
    road = iso_csv("1 mm", 1.5)
    slope_rms = float(np.std(np.diff(road.elevation_m) / 0.001))
    sigma = slope_rms * 0.001 * np.sqrt(0.1 / 0.9 / 2)
    z = road.elevation_m + sigma * rng.standard_normal(road.x.size)
    noisy = RoadProfile("distance", road.x, z, "noisy")
    assert noisy.content_feature is not None and noisy.content_feature.size < 0.0025
    with pytest.raises(ScenarioError, match="fewer than 20 steps even at the smallest"):
        Scenario(road=PROFILE_ROAD, profile=noisy, duration_s=1.5)


def test_irregular_short_and_clustered_samples() -> None:
    rng = np.random.default_rng(11)
    x = np.sort(rng.uniform(0.0, 50.0, 50_000))  # irregular, 1 mm on average
    feature = RoadProfile("distance", x, 0.01 * np.sin(2 * np.pi * x), "jittered").content_feature
    assert feature is not None and 0.9 <= feature.size <= 1.0
    x = np.linspace(0.0, 10.0, 50)  # short: 50 samples of a 5 m sine
    feature = RoadProfile("distance", x, 0.01 * np.sin(2 * np.pi * x / 5), "short").content_feature
    assert feature is not None and 0.4 * 5 <= feature.size <= 5  # coarse bins, conservative
    x = np.concatenate([np.linspace(0, 1e-3, 10_000, endpoint=False), np.linspace(1e-3, 50, 100)])
    feature = RoadProfile("distance", x, np.sin(x), "clustered").content_feature
    assert feature is not None
    assert feature.size == pytest.approx(2 * float(np.median(np.diff(x))))
    assert feature.what == (
        "twice the median sample spacing of 'clustered' (too irregular for a spectrum)"
    )


def test_the_share_point_of_a_known_spectrum() -> None:
    """share_frequency on a flat spectrum (power 2 per unit of frequency) of a grid of unit
    spacing: bins [0, 0.125], [0.125, 0.375], [0.375, 0.5 = Nyquist] hold 1/4, 1/2, 1/4."""
    frequency, power = np.array([0.0, 0.25, 0.5]), np.array([1.0, 2.0, 1.0])
    spectrum = content.SlopeSpectrum(frequency, power, 1.0, 1.0)
    for share, expected in ((0.25, 0.125), (0.5, 0.25), (0.99, 0.495), (1.0, 0.5)):
        assert content.share_frequency(spectrum, share) == pytest.approx(expected, rel=1e-12)


# ---------------------------------------------------------------------------------------------
# Runs on the CSV roads at the step the rule picks


def _worst_change(scenario: Scenario, profile: RoadProfile, duration: float) -> tuple[str, float]:
    """The metric that moves most between ``scenario``'s own run and a run at an eighth of its
    step (``integrate``: any step), and by how much."""
    h = scenario.time_step().time_step_s
    run = simulation_metrics(scenario.simulate(), scenario.settle)
    law = scenario.controller_obj()
    fine = simulation_metrics(integrate(scenario.params, law, profile, duration, h / 8), 0.0)
    changes = relative_differences(run, fine)
    key = max(CHECKED_METRICS, key=lambda k: changes[k])
    return key, changes[key]


@pytest.mark.parametrize("kind", ["1 mm", "5 mm", "20 kHz", "sines"])
def test_csv_roads_run_at_the_default_step_within_half_a_percent_of_a_converged_run(
    kind: str,
) -> None:
    """Each law on each CSV road: accepted, at the law's default step, and every metric
    within 0.5 % of the converged run (measured: ≤ 5·10⁻⁵ at 20 m/s, every law)."""
    duration = 3.0
    profile = sines_csv(duration) if kind == "sines" else iso_csv(kind, duration)
    for law in CONTROLLER_NAMES:
        scenario = Scenario(controller=law, road=PROFILE_ROAD, profile=profile, duration_s=duration)
        step = scenario.time_step()
        assert step.time_step_s == step.default_step_s and step.note is None, (law, step)
        assert "the finest" in step.reason and profile.name in step.reason
        key, change = _worst_change(scenario, profile, duration)
        assert change <= METRIC_TOLERANCE, (kind, law, key, change)


def test_the_threshold_s_margin_a_fine_component_left_unresolved() -> None:
    """ISO C every 1 mm with a 2 cm sine carrying 0.9 % of the slope variance, at 30 m/s:
    the rule at 99 % sees the sine only with the interpolation's kinks (together over 1 %);
    at the default step, i.e. with the sine left unresolved (3.3 steps a period), every
    metric is still within 0.5 % of the converged run (measured ≤ 10⁻⁴): the share may leave
    out far more than 1 % before the metrics notice."""
    duration, speed, share = 2.0, UNRESOLVED["speed_m_s"], UNRESOLVED["share"]
    road = iso_csv("1 mm", 3.0)  # 60 m: 2 s at 30 m/s
    slope_var = float(np.var(np.diff(road.elevation_m) / 0.001))
    wavelength = UNRESOLVED["wavelength_m"]
    amplitude = wavelength * np.sqrt(2 * share / (1 - share) * slope_var) / (2 * np.pi)
    z = road.elevation_m + amplitude * np.sin(2 * np.pi * road.x / wavelength)
    profile = RoadProfile("distance", road.x, z, "ISO C with a 2 cm sine")
    assert profile.content_feature is not None  # the sine with the kinks: over 1 %
    assert profile.content_feature.size == pytest.approx(wavelength, rel=0.01)
    params = SuspensionParams(speed=speed)
    for law in ("passive", "hybrid", "skyhook"):
        scenario = Scenario(params, law, PROFILE_ROAD, profile=profile, duration_s=duration)
        default = scenario.time_step().default_step_s
        run = simulation_metrics(scenario.simulate(time_step_s=default), 0.0)
        h = default / 8
        fine = simulation_metrics(
            integrate(params, scenario.controller_obj(), profile, duration, h), 0.0
        )
        changes = relative_differences(run, fine)
        assert max(changes[k] for k in CHECKED_METRICS) <= METRIC_TOLERANCE, (law, changes)


def test_genuinely_fine_content_is_still_refused_with_today_s_message() -> None:
    """A 5 mm sine at 30 m/s passes in 0.17 ms: 20 steps would need 8.3 µs, under the smallest
    step; refused naming the feature, the speed and what is allowed (as before). A 2 cm sine at
    30 m/s passes in 0.67 ms: it is resolvable, at 33 µs (the run says so)."""
    x = np.arange(0.0, 35.0, 0.0005)
    params = SuspensionParams(speed=30.0)
    fine = RoadProfile("distance", x, 1e-4 * np.sin(2 * np.pi * x / 0.005), "fine.csv")
    with pytest.raises(ScenarioError) as exc:
        Scenario(params, road=PROFILE_ROAD, profile=fine, duration_s=1.0)
    message = str(exc.value)
    for needle in (
        "the finest wavelength of 'fine.csv' (the shortest still carrying 99 % of its slope "
        "variance) 0.00499",  # the sine's 5 mm less a fraction of a frequency bin
        " m passes in 0.000167 s at 30 m/s (108 km/h): fewer than 20 steps even at the smallest "
        "time step 1e-05 s, so the run cannot resolve it; allowed at this speed a length ≥ "
        "0.006 m, or for this length a speed ≤ 24.9",
    ):
        assert needle in message, message
    coarser = RoadProfile("distance", x, 1e-4 * np.sin(2 * np.pi * x / 0.02), "2cm.csv")
    step = Scenario(params, road=PROFILE_ROAD, profile=coarser, duration_s=1.0).time_step()
    assert step.time_step_s == pytest.approx(0.02 / 30.0 / 20, rel=0.01)
    assert step.note is not None and "the finest wavelength of '2cm.csv'" in step.note
    t = np.arange(0.0, 2.0, 5e-5)  # white noise at 20 kHz: content up to 10 kHz
    noise = RoadProfile("time", t, 1e-6 * np.random.default_rng(2).standard_normal(t.size))
    with pytest.raises(
        ScenarioError, match=r"0\.0001\d* s: fewer than 20 steps .* allowed ≥ 0\.0002 s"
    ):
        Scenario(road=PROFILE_ROAD, profile=noise, duration_s=1.0)


def test_a_20_khz_road_costs_what_an_iso_road_of_its_length_costs() -> None:
    """10 s at 20 kHz: 200 001 samples, the steps of the ISO road of 10 s (50 000), and a peak
    memory estimate within 2 % of its."""
    profile = iso_csv("20 kHz", 10.0)
    assert profile.x.size == 200_001
    csv_run = Scenario(road=PROFILE_ROAD, profile=profile, duration_s=10.0)
    iso_run = Scenario(road="C", duration_s=10.0)
    steps = [limits.steps_of(s.duration_s, s.time_step().time_step_s) for s in (csv_run, iso_run)]
    assert steps == [50_000, 50_000]
    samples = [s.road_profile().x.size for s in (csv_run, iso_run)]
    estimates = [limits.estimate_peak_bytes(steps[0], n) for n in samples]
    assert estimates[0] <= 1.02 * estimates[1]


# ---------------------------------------------------------------------------------------------
# Reading a large CSV


def test_a_large_csv_is_read_by_numpy_and_as_the_row_parser_reads_it(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    t = np.arange(0.0, 10.0 + 2.5e-5, 5e-5)
    data = csv_bytes("time", t, 0.01 * np.sin(3 * t))
    data = data.replace(b"\n", b"\r\n", 5).replace(b"\n", b"\n\n", 3)  # CRLF, blank lines

    def no_row_parser(rows: list[str], label: str) -> np.ndarray:
        raise AssertionError("the row parser read a well-formed file")

    with monkeypatch.context() as m:
        m.setattr(profiles, "_parse_rows", no_row_parser)
        fast = load_profile_csv(data)
    monkeypatch.setattr(profiles, "_fast_rows", lambda text, skip: None)
    slow = load_profile_csv(data)
    assert fast.x.size == 200_001
    np.testing.assert_array_equal(fast.x, slow.x)
    np.testing.assert_array_equal(fast.elevation_m, slow.elevation_m)
