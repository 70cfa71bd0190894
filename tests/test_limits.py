"""The limits of a run (model/limits.py, docs/model.md §3) and their messages.

Each limit is tested at its boundary (accepted just inside, refused just outside), and each
message for the user's quantity and the allowed range. The memory bound is checked against the
real peak: the RSS high-water mark of ``emd-lab sim`` subprocesses at the largest runs allowed.
"""

from __future__ import annotations

import json
import math
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from app.cli.main import main
from model import limits
from model.limits import LimitError, RoadFeature
from model.params import SuspensionParams
from model.roads.events import (
    MIN_SAMPLES_PER_PERIOD,
    event_profile,
    event_sample_count,
    parse_event_road,
    sine_interpolation_error,
    sine_samples_per_period,
)
from model.roads.profiles import RoadProfile
from model.roads.synthesis import FINEST_WAVELENGTH_M, SYNTHESIS_PERIOD_M
from model.scenario import PROFILE_ROAD, Scenario, ScenarioError

REPO = Path(__file__).resolve().parents[1]


def test_the_stated_bounds_follow_from_each_other() -> None:
    assert limits.MAX_DISTANCE_M == limits.MAX_DURATION_S * 100.0  # 600 s at 100 m/s
    assert pytest.approx(limits.MAX_DURATION_S) == limits.MAX_STEPS * 1.5e-4
    assert pytest.approx(40.0) == limits.MAX_STEPS * limits.MIN_TIME_STEP_S
    assert limits.RESULT_BYTES_PER_STEP == 15 * 8 + 8 + 1
    assert pytest.approx(516e6, rel=1e-3) == limits.MAX_RUN_ARRAY_BYTES
    assert limits.estimate_peak_bytes(limits.MAX_STEPS, limits.MAX_ROAD_SAMPLES) == pytest.approx(
        1.09e9, rel=0.01
    )
    # The longest road allowed is 2.9 periods of a synthesised road, and fits the samples.
    assert 2.8 < limits.MAX_DISTANCE_M / SYNTHESIS_PERIOD_M < 2.9
    assert limits.MAX_DISTANCE_M / 0.02 + 2 <= limits.MAX_ROAD_SAMPLES


def test_a_result_stores_129_bytes_per_step() -> None:
    result = Scenario(road="bump", duration_s=1.0).simulate()
    n = result.time_s.size
    rows = result.zs_m.base  # the loop's output, one row per stored series
    assert rows is not None and rows.shape == (15, n) and rows.dtype == np.float64
    stored = rows.nbytes + result.time_s.nbytes + result.regenerating.nbytes
    assert stored == limits.RESULT_BYTES_PER_STEP * n


# ---------------------------------------------------------------------------------------------
# Duration, distance, samples


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf, 600.001, 1e5])
def test_duration_out_of_range(bad: float) -> None:
    with pytest.raises(LimitError, match=r"^duration = .* s is out of range: allowed 0 < dura"):
        limits.check_duration(bad)
    assert limits.check_duration(600.0) == 600.0
    with pytest.raises(LimitError, match="is not a number"):
        limits.check_duration("5")  # type: ignore[arg-type]


def test_distance_names_speed_duration_and_what_is_allowed() -> None:
    assert limits.check_distance(100.0, 600.0) == 60_000.0
    with pytest.raises(LimitError) as exc:
        limits.check_distance(1e9, 10.0)
    msg = str(exc.value)
    for needle in ("speed 1e+09 m/s (3.6e+09 km/h)", "duration 10 s", "1e+10 m", "≤ 60000 m",
                   "a duration ≤ 6e-05 s", "a speed ≤ 6000 m/s (2.16e+04 km/h)"):  # fmt: skip
        assert needle in msg, msg
    assert "length_m" not in msg
    assert limits.max_duration_s(20.0) == 600.0
    assert limits.max_duration_s(200.0) == 300.0
    assert limits.max_speed_m_s(10.0) == 6000.0


def test_road_samples() -> None:
    limits.check_road_samples(limits.MAX_ROAD_SAMPLES, "road")
    with pytest.raises(LimitError, match=r"^road: 3\.2e\+06 road samples .* allowed ≤ 3\.2e\+06"):
        limits.check_road_samples(limits.MAX_ROAD_SAMPLES + 1, "road")


def test_a_long_sine_gets_fewer_samples_per_period_within_the_stated_error() -> None:
    """2000 samples per period while the budget allows; fewer, never below 100, on long sines;
    the largest deviation from the formula (measured here on a dense grid) within
    (π/n)²/2 of the amplitude."""
    short = parse_event_road("sine:wavelength=2,amplitude=0.01,start=0")
    assert sine_samples_per_period(short, 100.0) == 2000
    long_ = parse_event_road("sine:wavelength=0.5,amplitude=0.01,start=0")  # 24 000 periods
    per_period = sine_samples_per_period(long_, 12_000.0)
    assert MIN_SAMPLES_PER_PERIOD <= per_period == math.floor((limits.MAX_ROAD_SAMPLES - 2) / 24e3)
    count = event_sample_count(long_, 12_000.0)
    profile = event_profile(long_, 12_000.0)
    assert profile.x.size <= count <= limits.MAX_ROAD_SAMPLES
    x = np.linspace(5000.0, 5010.0, 200_001)
    error = np.max(np.abs(profile.elevation_at(x, 1.0) - 0.01 * np.sin(2 * np.pi * x / 0.5)))
    bound = sine_interpolation_error(per_period) * 0.01
    assert 0.5 * bound < error <= bound * (1 + 1e-6)
    assert sine_interpolation_error(100) == pytest.approx(4.93e-4, rel=1e-3)
    assert sine_interpolation_error(2000) < 1.3e-6


def test_a_sine_too_long_to_sample_is_refused_before_allocation() -> None:
    road = parse_event_road("sine:wavelength=0.05,amplitude=0.01")
    start = time.perf_counter()
    with pytest.raises(ValueError) as exc:
        event_profile(road, 12_001.0)
    assert time.perf_counter() - start < 0.05
    msg = str(exc.value)
    assert "wavelength 0.05 m" in msg and "allowed ≤ 3.2e+06" in msg and "1600 m" in msg


# ---------------------------------------------------------------------------------------------
# Resolution rule


def test_the_step_is_refined_for_a_short_feature_and_says_so() -> None:
    sine = RoadFeature(0.05, "distance", "the sine's wavelength")
    step = limits.choose_time_step(2e-4, sine, 20.0)  # 2.5 ms per wavelength → 125 µs
    assert step.time_step_s == pytest.approx(0.05 / 20.0 / 20, rel=1e-12)
    assert step.default_step_s == 2e-4
    assert step.note is not None
    for needle in ("0.000125 s instead of 0.0002 s", "0.05 m", "20 m/s (72 km/h)", "20 steps"):
        assert needle in step.note, step.note
    iso = RoadFeature(FINEST_WAVELENGTH_M, "distance", "the ISO road's finest wavelength")
    assert limits.choose_time_step(2e-4, iso, 30.0).note is None  # 0.353 m in 59 steps
    assert limits.choose_time_step(2e-4, None, 1e3).time_step_s == 2e-4
    # At the boundary: exactly the smallest step.
    assert limits.choose_time_step(2e-4, RoadFeature(0.01, "distance", "x"), 50.0).time_step_s == (
        pytest.approx(1e-5, rel=1e-9)
    )


def test_a_feature_not_even_the_smallest_step_resolves_is_refused() -> None:
    bump = RoadFeature(0.01, "distance", "the bump's length")
    with pytest.raises(LimitError) as exc:
        limits.check_resolvable(bump, 60.0)
    msg = str(exc.value)
    for needle in ("the bump's length 0.01 m", "60 m/s (216 km/h)", "1e-05 s",
                   "a length ≥ 0.012 m", "a speed ≤ 50 m/s (180 km/h)"):  # fmt: skip
        assert needle in msg, msg
    with pytest.raises(LimitError, match=r"allowed ≥ 0\.0002 s"):
        limits.check_resolvable(RoadFeature(1e-4, "time", "twice the spacing"), 1.0)


@pytest.mark.parametrize(
    ("spacing_m", "speed", "accepted"),
    [
        (0.001, 20.0, False),
        (0.0021, 20.0, True),
        (0.01, 100.0, True),
        (0.0099, 100.0, False),
        (0.25, 20.0, True),
    ],
)
def test_white_noise_content_is_refused_only_for_spacings_under_1e4_s_times_v(
    spacing_m: float, speed: float, accepted: bool
) -> None:
    """White noise sampled every Δx has content up to its samples' Nyquist wavelength 2 Δx
    (model/roads/content.py): it must pass in ≥ 20 steps, so it is refused for
    Δx < 10⁻⁴ s · v (2 mm at 20 m/s, 1 cm at 100 m/s) with the message of the resolution rule,
    and run at a step of Δx/(10 v) where that is under the default (a spectrum's estimate of
    2 Δx: within 2 %, the width of a frequency bin of the shortest record here, 96 samples)."""
    x = np.arange(0.0, speed * 1.2, spacing_m)
    z = 1e-5 * spacing_m * np.random.default_rng(3).standard_normal(x.size)
    profile = RoadProfile("distance", x, z, name="noise")
    feature = profile.content_feature
    assert feature is not None
    assert feature.size == pytest.approx(2 * spacing_m, rel=0.02)
    params = SuspensionParams(speed=speed)
    build = lambda: Scenario(params, road=PROFILE_ROAD, profile=profile, duration_s=1.0)  # noqa: E731
    if not accepted:
        with pytest.raises(ScenarioError) as exc:
            build()
        for needle in ("the finest wavelength of 'noise'", "fewer than 20 steps even at the "
                       "smallest time step 1e-05 s, so the run cannot resolve it"):  # fmt: skip
            assert needle in str(exc.value)
        return
    step = build().time_step()
    assert step.time_step_s == pytest.approx(min(2e-4, spacing_m / (10 * speed)), rel=0.02)
    assert (step.note is None) == (step.time_step_s == step.default_step_s)


def test_smooth_content_runs_at_the_default_step_however_finely_sampled() -> None:
    """The same 1 m sine sampled every 0.25 m, 5 mm or 1 mm: one finest feature (its
    wavelength), the default step at 20 m/s — the spacing no longer counts."""
    for spacing in (0.25, 0.005, 0.001):
        x = np.arange(0.0, 30.0 + spacing / 2, spacing)
        profile = RoadProfile("distance", x, 0.002 * np.sin(2 * np.pi * x), name="sine")
        assert profile.content_feature is not None
        assert 0.9 < profile.content_feature.size <= 1.0
        step = Scenario(road=PROFILE_ROAD, profile=profile, duration_s=1.0).time_step()
        assert step.time_step_s == step.default_step_s == 2e-4 and step.note is None
        assert step.reason.startswith("the default step of the passive law, 0.0002 s: ")
        assert "the finest wavelength of 'sine'" in step.reason


def test_the_reason_names_the_default_step_and_the_feature() -> None:
    iso = RoadFeature(FINEST_WAVELENGTH_M, "distance", "the ISO road's finest wavelength")
    step = limits.choose_time_step(2e-4, iso, 20.0, "hybrid")
    assert step.reason == (
        "the default step of the hybrid law, 0.0002 s: the ISO road's finest wavelength "
        "0.3534 m passes in 0.0177 s at 20 m/s (72 km/h), in 88.3 steps (at least 20 needed)"
    )
    assert limits.choose_time_step(2e-4, None, 20.0).reason == (
        "the law's default step, 0.0002 s: the road has no feature to resolve"
    )
    sine = RoadFeature(0.05, "distance", "the sine's wavelength")
    refined = limits.choose_time_step(2e-4, sine, 20.0)
    assert refined.reason == refined.note


# ---------------------------------------------------------------------------------------------
# Steps


def test_steps_budget() -> None:
    assert limits.check_steps(600.0, 1.5e-4) == limits.MAX_STEPS
    with pytest.raises(LimitError) as exc:
        limits.check_steps(600.0, 1e-5)
    msg = str(exc.value)
    for needle in ("duration 600 s", "1e-05 s", "6e+07 steps", "allowed ≤ 4e+06 steps",
                   "129 bytes each", "a duration ≤ 40 s"):  # fmt: skip
        assert needle in msg, msg


@pytest.mark.parametrize("bad", [1e-6, 2e-3, math.inf, math.nan])
def test_time_step_range(bad: float) -> None:
    with pytest.raises(LimitError, match=r"^time_step = .* allowed 1e-05 … 0.001 s"):
        limits.check_time_step(bad)


# ---------------------------------------------------------------------------------------------
# Through the scenario (and so the CLI, the scenario loader and the dashboard)


@pytest.mark.parametrize(
    ("changes", "needles"),
    [
        ({"duration_s": 1e5}, ("duration_s = 100000 s", "≤ 600 s")),
        ({"params": SuspensionParams(speed=1e9)}, ("speed 1e+09 m/s", "duration 10 s")),
        (
            {"road": "sine:wavelength=0.05", "duration_s": 600.0},
            ("wavelength 0.05 m", "2.4e+07 road samples", "a run of 600 s at 20 m/s (72 km/h)"),
        ),
        (
            {"road": "bump:length=0.01", "params": SuspensionParams(speed=60.0)},
            ("the bump's length 0.01 m", "60 m/s", "a speed ≤ 50 m/s"),
        ),
    ],
)
def test_scenario_refuses_before_building_the_road(changes: dict, needles: tuple) -> None:
    start = time.perf_counter()
    with pytest.raises(ScenarioError) as exc:
        Scenario(**changes)
    assert time.perf_counter() - start < 0.05
    for needle in needles:
        assert needle in str(exc.value), str(exc.value)


def test_scenario_runs_a_short_sine_at_a_finer_step_and_says_so() -> None:
    s = Scenario(road="sine:wavelength=0.05,amplitude=0.001", duration_s=1.0)
    assert s.resolution_note is not None and "0.05 m" in s.resolution_note
    result = s.simulate()
    assert result.time_step_s == pytest.approx(1.25e-4, rel=1e-9)
    assert Scenario(road="C").resolution_note is None
    assert Scenario(road="step").finest_feature is None


def test_scenario_checks_the_steps_budget_before_building_the_road(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    s = Scenario(road="bump:length=0.1", params=SuspensionParams(speed=100.0), duration_s=600.0)
    assert s.time_step().time_step_s == pytest.approx(5e-5, rel=1e-9)

    def no_road(self: Scenario) -> RoadProfile:
        raise AssertionError("the road was built")

    monkeypatch.setattr(Scenario, "road_profile", no_road)
    with pytest.raises(LimitError, match=r"1\.2e\+07 steps.*a duration ≤ 200 s"):
        s.simulate()
    with pytest.raises(LimitError, match=r"6e\+07 steps"):
        s.simulate(time_step_s=1e-5)


def _cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    code = main(argv)
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "Traceback" not in err
    return code, err


@pytest.mark.parametrize(
    ("argv", "needles"),
    [
        (
            ["--road", "sine:wavelength=0.05,amplitude=0.01", "--duration", "3000"],
            ("--duration = 3000 s is out of range: allowed 0 < --duration ≤ 600 s",),
        ),
        (["--speed", "1e9"], ("speed 1e+09 m/s (3.6e+09 km/h) × duration 10 s",)),
        (["--duration", "1e5"], ("--duration = 100000 s", "≤ 600 s")),
        (  # too short for the metrics after the ISO road's settling time (not "settle_s = 1.0")
            ["--speed", "1e9", "--duration", "1e-5"],
            (
                "duration_s = 1e-05 s is too short",
                "settling time settle_s = 1 s",
                "allowed duration_s ≥ 1.5 s",
            ),
        ),
        (
            ["--road", "step", "--duration", "0.3"],
            ("duration_s = 0.3 s is too short: the metrics need 0.5 s", "≥ 0.5 s"),
        ),
        (
            ["--road", "sine:wavelength=0.05,amplitude=0.01", "--duration", "600"],
            ("2.4e+07 road samples", "allowed ≤ 3.2e+06"),
        ),
        (
            ["--road", "bump:length=0.1", "--speed", "100", "--duration", "600"],
            ("1.2e+07 steps", "a duration ≤ 200 s"),
        ),
    ],
)
def test_cli_refuses_fast_with_one_line(
    argv: list[str], needles: tuple[str, ...], capsys: pytest.CaptureFixture[str]
) -> None:
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    start = time.perf_counter()
    code, err = _cli(["sim", *argv], capsys)
    assert code == 2
    assert time.perf_counter() - start < 1.0
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 50_000  # KiB
    for needle in needles:
        assert needle in err, err


def test_cli_sim_prints_the_refined_step_as_a_line_and_a_json_field(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Where the resolution rule refines the step, ``emd-lab sim`` says so: one line of its
    report, ``"resolution_note"`` in ``--json`` (absent where the default step is kept)."""
    sine = ["sim", "--road", "sine:wavelength=0.05,amplitude=0.001", "--duration", "1"]
    note = Scenario(road="sine:wavelength=0.05,amplitude=0.001", duration_s=1.0).resolution_note
    assert note is not None
    assert main(sine) == 0
    lines = capsys.readouterr().out.splitlines()
    refined = [ln for ln in lines if ln.strip().startswith("step refined")]
    assert len(refined) == 1 and refined[0].endswith(note), lines
    assert "time step 0.000125 s instead of 0.0002 s" in note and "0.05 m" in note
    assert main([*sine, "--json"]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert len(out) == 1
    summary = json.loads(out[0])
    assert summary["resolution_note"] == note
    assert summary["time_step_s"] == pytest.approx(1.25e-4, rel=1e-9)
    assert main(["sim", "--duration", "1", "--settle", "0", "--json"]) == 0
    assert "resolution_note" not in json.loads(capsys.readouterr().out)
    assert main(["sim", "--duration", "1", "--settle", "0"]) == 0
    assert "step refined" not in capsys.readouterr().out


# ---------------------------------------------------------------------------------------------
# Peak memory of the largest runs allowed


FINE_SINE = ["--road", "sine:wavelength=0.05,amplitude=0.01", "--duration", "79.9", "--json"]
"""The finest sine of issue 21 for as long as its road samples allow (≤ 1600 m: 80 s)."""


def _peak_rss_bytes(argv: list[str]) -> int:
    """Run ``emd-lab sim ARGV`` in a fresh interpreter; its RSS high-water mark [B].

    Read from the child's own ``VmHWM`` (/proc/self/status): on Linux ``getrusage``'s
    ``ru_maxrss`` of a child started by fork and exec also counts the parent's RSS at the fork
    (a long pytest session's), so it is only an upper bound; the test checks both.
    """
    code = (
        "import resource, sys\n"
        "from app.cli.main import main\n"
        f"status = main({argv!r})\n"
        "hwm = next(ln for ln in open('/proc/self/status') if ln.startswith('VmHWM:'))\n"
        "print(int(hwm.split()[1]), resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,\n"
        "      file=sys.stderr)\n"
        "sys.exit(status)\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, timeout=900
    )
    assert proc.returncode == 0, proc.stderr
    hwm_kib, maxrss_kib = (int(v) for v in proc.stderr.strip().splitlines()[-1].split())
    assert hwm_kib <= maxrss_kib
    return hwm_kib * 1024


@pytest.mark.slow
def test_peak_memory_of_the_largest_runs_is_within_the_estimate(tmp_path: Path) -> None:
    """The RSS high-water mark of ``emd-lab sim`` at the extremes the limits allow — the longest
    ISO run (3·10⁶ steps), the most steps (4·10⁶), a sine road of ~3.2·10⁶ samples, a run that
    writes its time series — lies below :func:`model.limits.estimate_peak_bytes` and within
    40 % of it, and below 1.5 GB. The loop is compiled (or loaded) first in its own process."""
    subprocess.run(
        [sys.executable, "-c", "from model.timedomain.simulate import warm_up; warm_up()"],
        cwd=REPO, check=True, timeout=1800,
    )  # fmt: skip
    out = str(tmp_path / "run.csv")
    cases = [
        (["--duration", "600", "--json"], 3_000_000, 600 * 20 / 0.02),
        (["--road", "bump:length=0.06", "--duration", "600", "--json"], 4_000_000, 2010),
        (["--road", "sine:wavelength=0.4", "--duration", "600", "--json"], 3_000_000, 3.18e6),
        (["--duration", "150", "--out", out, "--json"], 750_000, 150 * 20 / 0.02),
        (FINE_SINE, 639_200, 3.2e6),
    ]
    for argv, steps, samples in cases:
        measured = _peak_rss_bytes(["sim", *argv])
        estimate = limits.estimate_peak_bytes(steps, int(samples))
        assert measured <= estimate <= 1.4 * measured, (argv, measured, estimate)
        assert measured < 1.5e9, argv
