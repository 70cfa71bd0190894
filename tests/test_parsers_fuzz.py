"""Every parser of outside input raises only its documented error, whatever it is given.

Property-based (hypothesis): random bytes, random JSON and random CSV text into the road CSV
parser, the scenario JSON parser and the dashboard's upload readers; random values into the
CLI's options (exit status 0 or 2 with one line, never a traceback); and whole scenarios
(every law and road, its parameters in range or not, NaN, inf) through the Scenario, its JSON
loader and ``emd-lab sim`` to a short run: finite metrics, or a refusal naming the entry.
Plus the two inputs that used to escape as crashes: a scenario of 100 000 nested brackets and
a road at ±1e300 m.
"""

from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, event, example, given, settings
from hypothesis import strategies as st

from app.cli.main import main
from app.dashboard.panels.files import read_road_upload, read_scenario_upload
from model import limits
from model.params import PARAM_UNITS, SuspensionParams
from model.roads.events import EVENT_KINDS
from model.roads.profiles import RoadProfileError, load_profile_csv
from model.roads.spectrum import ROAD_NAMES
from model.scenario import Scenario, ScenarioError, scenario_from_json, scenario_to_json
from model.timedomain.convergence import CAUTION_LIMIT
from model.timedomain.laws.registry import CONTROLLER_NAMES

REPO = Path(__file__).resolve().parents[1]
FUZZ = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])

json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(min_value=-(10**30), max_value=10**30)
    | st.floats(allow_nan=False)
    | st.text(max_size=12),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=20,
)
numbers_as_text = st.one_of(
    st.floats().map(repr),
    st.integers().map(str),
    st.sampled_from(["", " ", "nan", "-inf", "1e999", "1e300", "-1e300", "0x10", "1_0", "١", "5,"]),
    st.text(max_size=6),
)


def _csv_text(header: str, rows: list[tuple[str, str]]) -> bytes:
    return (header + "\n" + "\n".join(f"{a},{b}" for a, b in rows)).encode()


csv_files = st.builds(
    _csv_text,
    st.sampled_from(["distance_m,elevation_m", "time_s,elevation_m", "x,y", "", "distance_m"]),
    st.lists(st.tuples(numbers_as_text, numbers_as_text), max_size=12),
)
monotone_csv = st.builds(
    lambda header, xs, zs: _csv_text(
        header, [(repr(x), repr(z)) for x, z in zip(sorted(set(xs)), zs, strict=False)]
    ),
    st.sampled_from(["distance_m,elevation_m", "time_s,elevation_m"]),
    st.lists(st.floats(allow_nan=False, allow_infinity=False), min_size=2, max_size=12),
    st.lists(st.floats(allow_nan=False, allow_infinity=False), min_size=2, max_size=12),
)


@FUZZ
@given(st.binary(max_size=400) | csv_files | monotone_csv)
@example(b"distance_m,elevation_m\n0,0\n1,1e300\n")
@example(b"distance_m,elevation_m\n-1e308,0\n1e308,0\n")
@example(b"\xff\xfe\x00")
def test_road_csv_raises_only_road_profile_error(data: bytes) -> None:
    try:
        profile = load_profile_csv(data)
    except RoadProfileError as exc:
        assert str(exc)
        return
    assert profile.x.size >= 2  # accepted: a usable profile
    read_road_upload(data, "upload.csv")  # the page's reader agrees


def _valid_doc() -> dict[str, Any]:
    return json.loads(scenario_to_json(Scenario()))


@st.composite
def mutated_scenarios(draw: st.DrawFn) -> str:
    doc = _valid_doc()
    key = draw(st.sampled_from([*doc, "params", "profile", "extra"]))
    if key == "params" and draw(st.booleans()):
        doc["params"][draw(st.sampled_from([*doc["params"], "Q"]))] = draw(json_values)
    else:
        doc[key] = draw(json_values)
    return json.dumps(doc)


@FUZZ
@given(st.binary(max_size=300) | json_values.map(json.dumps) | mutated_scenarios())
@example("[" * 100_000)
@example('{"format": "emd-suspension-lab/scenario", "version": 1, "seed": ' + "9" * 5000 + "}")
@example(json.dumps({**_valid_doc(), "params": {"R": 10**400}}))
@example(
    json.dumps(
        {
            **_valid_doc(),
            "road": "profile",
            "profile": {"axis": "time", "x": [0, 1], "elevation_m": [0, 1e300]},
        }
    )
)
def test_scenario_json_raises_only_scenario_error(text: str | bytes) -> None:
    try:
        scenario = scenario_from_json(text)
    except ScenarioError as exc:
        assert str(exc)
        return
    assert isinstance(scenario, Scenario)


@FUZZ
@given(
    st.binary(max_size=300)
    | json_values.map(lambda v: json.dumps(v).encode())
    | mutated_scenarios().map(str.encode)
)
def test_scenario_upload_raises_only_value_errors_with_a_message(data: bytes) -> None:
    try:
        read_scenario_upload(data)
    except ScenarioError as exc:
        assert str(exc)


lengths = st.floats(min_value=0.01, max_value=1e3)
roads = st.one_of(
    st.sampled_from(["C", "smooth-highway", "step", "bump", "sine"]),
    st.builds("bump:length={}".format, lengths),
    st.builds("pothole:length={}".format, lengths),
    st.builds("sine:wavelength={}".format, lengths),
)


@FUZZ
@given(
    st.floats(min_value=1e-3, max_value=1e12),
    st.floats(min_value=1e-3, max_value=1e7) | st.sampled_from([600.0, 600.0001]),
    roads,
)
@example(1e9, 10.0, "C")
@example(20.0, 600.0, "sine:wavelength=0.05")
@example(100.0, 600.0, "bump:length=0.1")
def test_scenario_limits_refuse_before_allocating(speed: float, duration: float, road: str) -> None:
    """Any speed, duration and road: the Scenario is refused with a ScenarioError at once, or
    its road and its run fit the limits (the steps checked by simulate())."""
    start = time.perf_counter()
    try:
        scenario = Scenario(SuspensionParams(speed=speed), road=road, duration_s=duration)
    except ScenarioError as exc:
        assert str(exc)
        assert time.perf_counter() - start < 0.1
        return
    assert duration <= limits.MAX_DURATION_S and speed * duration <= limits.MAX_DISTANCE_M
    step = scenario.time_step().time_step_s
    assert step >= limits.MIN_TIME_STEP_S * (1 - 1e-9)
    if limits.steps_of(duration, step) <= limits.MAX_STEPS:
        assert scenario.road_profile().x.size <= limits.MAX_ROAD_SAMPLES


def _run_cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors
        code = int(exc.code or 0)
    return code, capsys.readouterr().err


def _assert_clean(code: int, err: str) -> None:
    assert code in (0, 2), (code, err)
    assert "Traceback" not in err
    if code == 2:
        assert err.count("\n") == 1, err


option_values = st.sampled_from(["--speed", "--csp", "--waviness", "--freq-hz", "--set"])


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(option_values, numbers_as_text, st.sampled_from(["R", "Li", "ms", "alpha", "speed", "x"]))
def test_cli_freq_values_exit_0_or_2_with_one_line(
    capsys: pytest.CaptureFixture[str], option: str, value: str, name: str
) -> None:
    extra = ["--csp", "1e-6"] if option == "--waviness" else []
    arg = f"{name}={value}" if option == "--set" else value
    code, err = _run_cli(["freq", "--json", *extra, f"{option}={arg}"], capsys)
    _assert_clean(code, err)


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    st.sampled_from(
        ["--duration", "--settle", "--seed", "--speed", "--controller", "--road", "--set"]
    ),
    numbers_as_text,
)
def test_cli_sim_values_exit_0_or_2_with_one_line(
    capsys: pytest.CaptureFixture[str], option: str, value: str
) -> None:
    arg = f"alpha={value}" if option == "--set" else value
    base = [] if option == "--duration" else ["--duration", "1.5", "--settle", "0.5"]
    code, err = _run_cli(["sim", "--json", *base, f"{option}={arg}"], capsys)
    _assert_clean(code, err)


def _subprocess(argv: list[str]) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "app.cli", *argv], cwd=REPO, capture_output=True, text=True,
        timeout=120,
    )  # fmt: skip


def test_deeply_nested_scenario_is_a_clear_error(tmp_path: Path) -> None:
    path = tmp_path / "deep.json"
    path.write_text("[" * 100_000)
    proc = _subprocess(["sim", "--scenario", str(path)])
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert "nested too deeply" in proc.stderr


def test_implausible_road_is_rejected_naming_the_row(tmp_path: Path) -> None:
    path = tmp_path / "huge.csv"
    path.write_text("distance_m,elevation_m\n0,0\n1,0.01\n2,1e300\n3,-1e300\n")
    proc = _subprocess(["sim", "--road", str(path)])
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert "line 4" in proc.stderr and "implausible" in proc.stderr


@pytest.mark.parametrize(
    ("rows", "needle"),
    [
        ("0,0\n0.01,0.02\n", "line 3: a slope of 2"),  # steeper than 1:1
        ("0,9000\n10,9000.01\n", None),  # absolute altitude is fine
        ("0,0\n1e8,0\n", "line 3: distance 1e+08 m is implausible"),
    ],
)
def test_profile_bounds(rows: str, needle: str | None) -> None:
    data = ("distance_m,elevation_m\n" + rows).encode()
    if needle is None:
        assert load_profile_csv(data).elevation_m[0] == 9000.0
        return
    with pytest.raises(RoadProfileError, match=re.escape(needle)):
        load_profile_csv(data)


# ---------------------------------------------------------------------------------------------
# The whole path: a drawn scenario → validation (Scenario, its JSON loader, `emd-lab sim` in
# this process, by options or by --scenario FILE) → a short simulation

FUZZ_MAX_DURATION_S = 0.8
"""Longest run the whole-path fuzz simulates [s] (MIN_METRIC_WINDOW_S = 0.5 s is the least)."""
_DEFAULTS = SuspensionParams().as_dict()
_SPECIAL = [0.0, -1.0, math.nan, math.inf, -math.inf, 1e300, -1e300, 1e-300, 5e-324]
_LAW_VALUES: dict[str, tuple[st.SearchStrategy[float], st.SearchStrategy[float]]] = {
    # name: (in range, out of range)
    "alpha": (st.floats(0.0, 1.0), st.floats(-0.5, -1e-9) | st.floats(1.000001, 2.0)),
    "f_cross": (st.floats(0.1, 50.0), st.floats(0.0, 0.0999) | st.floats(50.001, 1e4)),
    "lqr_q_tyre": (st.sampled_from([0.0, 1.0, 1e4, 1e8, 1e12]), st.sampled_from([-1.0, 2e12])),
    "lqr_q_travel": (st.sampled_from([0.0, 1e2, 1e6, 1e12]), st.sampled_from([-1e-3, 1e13])),
    "lqr_r_force": (st.sampled_from([1e-12, 1e-6, 1e-3, 1.0]), st.sampled_from([0.0, 1.5])),
}


def _mostly(valid: st.SearchStrategy[Any], bad: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
    """``valid`` three times in four, else ``bad``."""
    return st.integers(0, 3).flatmap(lambda k: bad if k == 0 else valid)


Choices = tuple[st.SearchStrategy[Any], st.SearchStrategy[Any]]
"""(valid values, bad values) of an entry."""


def _param_value(name: str) -> Choices:
    """Near the default (× 10^±1) or a law's own range; else negative, out of the law's range,
    or a special value (0, ±inf, NaN, ±1e300, subnormal)."""
    default = _DEFAULTS[name] or 1.0
    scaled = st.floats(-1.0, 1.0).map(lambda e: default * 10.0**e)
    valid, out = _LAW_VALUES.get(name, (scaled, scaled.map(lambda v: -v)))
    return valid, out | st.sampled_from(_SPECIAL)


_EVENT_VALUES: Choices = (
    st.floats(1e-3, 20.0),
    st.sampled_from([0.0, -0.1, math.nan, math.inf, 1e-9, 1e9]),
)


@st.composite
def fuzz_runs(draw: st.DrawFn) -> dict[str, Any]:
    """Entries of a run: any law, road and parameters; half the examples valid entries only
    (which may still make an invalid whole, e.g. R_min ≥ R_max or too stiff), the others with
    a bad value one entry in four. A short duration."""
    clean = draw(st.booleans())

    def pick(choices: Choices) -> Any:
        return draw(choices[0] if clean else _mostly(*choices))

    names = draw(st.lists(st.sampled_from(sorted(set(PARAM_UNITS) - {"speed"})), max_size=4,
                          unique=True))  # fmt: skip
    kind = pick((st.sampled_from([*ROAD_NAMES, "c", *EVENT_KINDS]), st.just("gravel")))
    road = kind
    if kind in EVENT_KINDS:
        keys = draw(st.lists(st.sampled_from(list(EVENT_KINDS[kind])), unique=True, max_size=3))
        keys += pick((st.just([]), st.just(["width"])))
        if keys:
            road = f"{kind}:" + ",".join(f"{k}={pick(_EVENT_VALUES)!r}" for k in keys)
    durations = [0.0, 0.3, -1.0, math.nan, math.inf, 600.0001, 1e5]
    return {
        "params": {n: pick(_param_value(n)) for n in names},
        "speed": pick((st.floats(0.5, 60.0), st.sampled_from([0.0, -5.0, math.nan, 1e9]))),
        "controller": pick((st.sampled_from(CONTROLLER_NAMES), st.sampled_from(["x", ""]))),
        "road": road,
        "seed": pick((st.integers(0, 2**32), st.just(-1))),
        "duration": pick((st.floats(0.5, FUZZ_MAX_DURATION_S), st.sampled_from(durations))),
        "settle": pick((st.just(0.0), st.sampled_from([None, 0.2, -0.5, math.nan]))),
        "verify": draw(st.booleans()),
        "by_file": draw(st.booleans()),
    }


FINE_SINE_RUN = {
    "params": {}, "speed": 20.0, "controller": "passive", "seed": 0, "settle": None,
    "road": "sine:wavelength=0.05,amplitude=0.01", "duration": 3000.0, "verify": False,
    "by_file": False,
}  # fmt: skip
"""Issue 21's fine sine for 3000 s: refused, naming the duration."""
STIFF_LQR_RUN = {
    "params": {"lqr_q_tyre": 1e12, "lqr_q_travel": 1e12, "lqr_r_force": 1.0}, "speed": 60.0,
    "controller": "lqr", "seed": 0, "settle": None, "road": "sine:wavelength=0.05",
    "duration": 0.8, "verify": True, "by_file": True,
}  # fmt: skip
"""A sine resolved at a refined step, every LQR weight at its bound, checked at half the step."""


_NAMED = (*PARAM_UNITS, "duration", "settle", "seed", "controller", "road", *EVENT_KINDS)


def _assert_names_an_entry(message: str) -> None:
    assert message and "\n" not in message.strip(), message
    assert any(name in message for name in _NAMED), f"names no entry: {message}"


def _scenario_doc(run: dict[str, Any]) -> str:
    doc: dict[str, Any] = {
        "format": "emd-suspension-lab/scenario",
        "version": 1,
        "params": {**run["params"], "speed": run["speed"]},
        "controller": run["controller"],
        "road": run["road"],
        "seed": run["seed"],
        "duration_s": run["duration"],
    }
    if run["settle"] is not None:
        doc["settle_s"] = run["settle"]
    return json.dumps(doc)  # NaN and Infinity as Python's json writes them


def _cli_argv(run: dict[str, Any], scenario_file: Path) -> list[str]:
    argv = ["sim", "--json", *(["--verify"] if run["verify"] else [])]
    if run["by_file"]:
        scenario_file.write_text(_scenario_doc(run))
        return [*argv, "--scenario", str(scenario_file)]
    argv += [f"--controller={run['controller']}", f"--road={run['road']}"]
    argv += [f"--speed={run['speed']!r}", f"--seed={run['seed']}"]
    argv += [f"--duration={run['duration']!r}"]
    argv += [f"--set={n}={v!r}" for n, v in run["params"].items()]
    if run["settle"] is not None:
        argv.append(f"--settle={run['settle']!r}")
    return argv


@settings(  # ~2 s; EMD_LAB_FUZZ_EXAMPLES=1500 runs 1500 in ~15 s
    max_examples=int(os.environ.get("EMD_LAB_FUZZ_EXAMPLES", "60")), deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)  # fmt: skip
@given(fuzz_runs())
@example(FINE_SINE_RUN)
@example(STIFF_LQR_RUN)
def test_any_scenario_gives_a_result_or_a_clear_refusal(
    capsys: pytest.CaptureFixture[str], tmp_path_factory: pytest.TempPathFactory,
    run: dict[str, Any],
) -> None:  # fmt: skip
    """A drawn scenario (any law, road and parameters, in range or not, NaN, inf) through every
    front door: the Scenario (a ScenarioError or ValueError naming an entry, or a short run
    with finite metrics), its JSON file (the same verdict, the same scenario), and
    ``emd-lab sim`` by options or by ``--scenario FILE`` (exit 0 with finite metrics, possibly
    a caution from --verify; or exit 2 with one line; never a traceback)."""
    # the Scenario itself
    direct: Any
    stage = "entries"  # where the Scenario path refused: the entries, the run, or not at all
    try:
        params = SuspensionParams(**{**run["params"], "speed": run["speed"]})
        scenario = Scenario(
            params, run["controller"], run["road"], run["seed"], run["duration"], run["settle"]
        )
    except ValueError as exc:  # ScenarioError is one
        _assert_names_an_entry(str(exc))
        direct = exc
        event("refused by the Scenario")
    else:
        stage = "run"
        assert scenario.duration_s <= FUZZ_MAX_DURATION_S
        try:
            metrics = scenario.metrics(scenario.simulate())
        except (ValueError, FloatingPointError) as exc:
            _assert_names_an_entry(str(exc))
            direct = exc
            event("refused at the run")
        else:
            values = metrics.as_dict()
            assert all(math.isfinite(v) for v in values.values()), values
            direct = values
            stage = "simulated"
            event("simulated")
    # its JSON file: the same verdict
    try:
        loaded = scenario_from_json(_scenario_doc(run))
    except ScenarioError as exc:
        _assert_names_an_entry(str(exc))
        assert stage == "entries", (exc, direct)
    else:
        assert stage != "entries", (loaded, direct)
        assert loaded == scenario
    # emd-lab sim, in this process
    argv = _cli_argv(run, tmp_path_factory.mktemp("fuzz") / "scenario.json")
    code, out, err = _run_cli_all(argv, capsys)
    assert "Traceback" not in err, err
    if code == 2:
        assert out == "" and err.count("\n") == 1 and err.startswith("emd-lab sim: error: "), err
        refused_by_cli = err.removeprefix("emd-lab sim: error: ")
        _assert_names_an_entry(refused_by_cli)
        if not isinstance(direct, Exception):  # only --verify's half step may refuse more
            assert run["verify"] and "time step" in refused_by_cli, err
        event("emd-lab sim: exit 2")
        return
    assert code == 0, (code, err)
    summary = json.loads(out)
    assert isinstance(direct, dict), (direct, summary)
    assert {k: summary[k] for k in direct} == direct  # the same run
    if run["verify"]:
        caution = max(summary["convergence"].values()) > CAUTION_LIMIT
        event("emd-lab sim: a result with a caution" if caution else "emd-lab sim: converged")
    else:
        event("emd-lab sim: a result")


def _run_cli_all(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err
