"""``emd-lab freq`` (app/cli.py): JSON contract, options, values, and every kind of bad input."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from app.cli.main import build_parser, main
from model.frequency.performance import frequency_panel, psd_peaks, ride_index
from model.params import PARAM_UNITS, SuspensionParams
from model.roads.spectrum import road_spectrum
from tests.test_transfer import state_space_response

REPO = Path(__file__).resolve().parents[1]
JSON_KEYS = {
    "model",
    "ride_index_m_s2",
    "max_psd_suspension_travel",
    "max_psd_tyre_deflection",
    "freq_hz",
    "H1",
    "H2",
    "H3",
}


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    """Call ``main(argv)``; argparse errors raise SystemExit, which is folded into the code."""
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 1
    out, err = capsys.readouterr()
    return code, out, err


def run_json(argv: list[str], capsys: pytest.CaptureFixture[str]) -> dict:
    code, out, err = run(["freq", "--json", *argv], capsys)
    assert code == 0, err
    assert err == ""
    assert out.endswith("\n") and out.count("\n") == 1  # one line, one object
    data = json.loads(out)  # fails on any extra text
    assert isinstance(data, dict)
    return data


# --------------------------------------------------------------------------- JSON contract
def test_json_default_keys_and_grid(capsys: pytest.CaptureFixture[str]) -> None:
    data = run_json([], capsys)
    assert set(data) == JSON_KEYS
    assert data["model"] == "paper"  # the default is the paper's Section 2, unchanged
    f = np.array(data["freq_hz"])
    assert f.size == 500
    assert f[0] == pytest.approx(0.1, rel=1e-12) and f[-1] == pytest.approx(100.0, rel=1e-12)
    np.testing.assert_allclose(np.diff(np.log10(f)), 3.0 / 499, rtol=1e-9)  # log-spaced
    for key in ("H1", "H2", "H3"):
        assert set(data[key]) == {"mag", "phase_deg"}
        assert len(data[key]["mag"]) == f.size
        assert len(data[key]["phase_deg"]) == f.size
    for key in ("ride_index_m_s2", "max_psd_suspension_travel", "max_psd_tyre_deflection"):
        assert isinstance(data[key], float) and data[key] > 0


def test_json_values_agree_with_the_model(capsys: pytest.CaptureFixture[str]) -> None:
    data = run_json(["--freq-hz", "0.5,1.13,2,8.7,40"], capsys)
    f = np.array([0.5, 1.13, 2.0, 8.7, 40.0])
    np.testing.assert_array_equal(data["freq_hz"], f)
    h = state_space_response(SuspensionParams(), f)  # independent of model.frequency.paper_model
    for k, key in enumerate(("H1", "H2", "H3")):
        np.testing.assert_allclose(data[key]["mag"], np.abs(h[:, k]), rtol=1e-9)
        np.testing.assert_allclose(
            data[key]["phase_deg"], np.degrees(np.angle(h[:, k])), rtol=1e-9, atol=1e-9
        )
    p, road = SuspensionParams(), road_spectrum("smooth-highway")
    assert data["ride_index_m_s2"] == pytest.approx(ride_index(p, road, 20.0), rel=1e-12)
    peaks = psd_peaks(p, road, 20.0)
    assert data["max_psd_suspension_travel"] == pytest.approx(
        float(peaks["max_psd_suspension_travel"]), rel=1e-12
    )
    assert data["max_psd_tyre_deflection"] == pytest.approx(
        float(peaks["max_psd_tyre_deflection"]), rel=1e-12
    )


def test_options_reach_the_model(capsys: pytest.CaptureFixture[str]) -> None:
    data = run_json(
        ["--set", "R=30", "--set", "Li=0.01", "--speed", "35", "--road", "C", "--freq-hz", "3"],
        capsys,
    )
    p = SuspensionParams(R=30.0, Li=0.01, speed=35.0)
    panel = frequency_panel(p, road_spectrum("C"), freq_hz=[3.0])
    assert data["ride_index_m_s2"] == pytest.approx(panel.ride_index_m_s2, rel=1e-12)
    assert data["max_psd_tyre_deflection"] == pytest.approx(
        panel.max_psd_tyre_deflection, rel=1e-12
    )
    h = state_space_response(p, np.array([3.0]))
    assert data["H2"]["mag"][0] == pytest.approx(abs(h[0, 1]), rel=1e-9)
    # --set speed=... is the same as --speed; giving the same value twice is fine.
    same = run_json(
        [
            *("--set", "speed=35", "--speed", "35", "--set", "R=30", "--set", "Li=0.01"),
            *("--road", "c", "--freq-hz", "3"),
        ],
        capsys,
    )
    assert same == data


def test_laws_ranges_do_not_bind_the_frequency_models(capsys: pytest.CaptureFixture[str]) -> None:
    """The Section 2 models read R, not R_min, R_max or R_c: their coupled ranges (a law's,
    model.params.SuspensionParams.check_coupled) neither refuse nor change the answer."""
    base = run_json(["--freq-hz", "1,3"], capsys)
    for extra in (["--set", "R_c=9"], ["--set", "R_min=6"]):
        assert run_json([*extra, "--freq-hz", "1,3"], capsys) == base


def test_custom_road_equals_named_road(capsys: pytest.CaptureFixture[str]) -> None:
    named = run_json(["--road", "D", "--freq-hz", "1"], capsys)
    custom = run_json(["--csp", str(1024e-6 * 0.01), "--waviness", "2", "--freq-hz", "1"], capsys)
    default_n = run_json(["--csp", str(1024e-6 * 0.01), "--freq-hz", "1"], capsys)
    assert custom["ride_index_m_s2"] == pytest.approx(named["ride_index_m_s2"], rel=1e-12)
    assert default_n["ride_index_m_s2"] == pytest.approx(named["ride_index_m_s2"], rel=1e-12)
    smooth = run_json(["--csp", "4.8e-7", "--waviness", "2.1", "--freq-hz", "1"], capsys)
    assert smooth == run_json(["--freq-hz", "1"], capsys)


def test_text_output(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(["freq", "--set", "ms=300", "--speed", "30"], capsys)
    assert code == 0 and err == ""
    ri = ride_index(SuspensionParams(ms=300.0), road_spectrum("smooth-highway"), 30.0)
    assert f"ride index RI   {ri:.4g} m/s²" in out
    assert "30 m/s (108 km/h)" in out
    assert "ms" in out and "300 kg" in out
    assert "500 frequencies, 0.1–100 Hz" in out


# --------------------------------------------------------------------------- bad input
BAD_INPUTS = [
    (["--set", "Rx=1"], "unknown parameter 'Rx'"),
    (["--set", "R"], "--set expects NAME=VALUE"),
    (["--set", "=5"], "--set expects NAME=VALUE"),
    (["--set", "R=abc"], "R: 'abc' is not a number"),
    (["--set", "R=nan"], "R must be finite"),
    (["--set", "ms=inf"], "ms must be finite"),
    (["--set", "R=-1"], "R = -1 Ω is out of range"),
    (["--set", "Li=0"], "Li = 0 H is out of range"),
    (["--set", "ce=-3"], "ce = -3 N s/m is out of range"),
    (["--set", "alpha=1.5"], "alpha = 1.5 is out of range"),
    (["--speed", "0"], "speed = 0 m/s is out of range"),
    (["--speed", "-5"], "speed = -5 m/s is out of range"),
    (["--speed", "abc"], "argument --speed: 'abc' is not a number"),
    (["--speed", "nan"], "--speed must be finite"),
    (["--speed", "20", "--set", "speed=30"], "speed given twice"),
    (["--road", "cobblestones"], "unknown road 'cobblestones'; allowed: smooth-highway, A"),
    (["--waviness", "2"], "--waviness needs --csp"),
    (["--road", "A", "--csp", "1e-6"], "either --road or --csp"),
    (["--csp=-1e-6"], "csp = -1e-06 is out of range"),
    # argparse takes "-1e-6" (exponent form) for an option, so the value goes missing:
    (["--csp", "-1e-6"], "argument --csp: expected one argument"),
    (["--csp", "abc"], "argument --csp: 'abc' is not a number"),
    (["--csp", "inf"], "--csp must be finite"),
    (["--csp", "1e-6", "--waviness", "9"], "waviness = 9.0 is out of range"),
    (["--csp", "1e-6", "--waviness", "nan"], "--waviness must be finite"),
    (["--freq-hz", "a,b"], "--freq-hz: 'a' is not a number"),
    (["--freq-hz", ","], "--freq-hz needs at least one frequency"),
    (["--freq-hz", "1,-2"], "frequencies must be > 0 Hz"),
    (["--freq-hz", "0"], "frequencies must be > 0 Hz"),
    (["--freq-hz", "1,nan"], "--freq-hz must be finite"),
    (["--freq-hz"], "argument --freq-hz: expected one argument"),
    (["--bogus"], "unrecognized arguments: --bogus"),
    (["--model", "section3"], "unknown model 'section3'; allowed: paper, modified"),
    (["--road", "bump:height=0.05"], "is an event road, which has no PSD"),
]


@pytest.mark.parametrize(("argv", "needle"), BAD_INPUTS, ids=[" ".join(a) for a, _ in BAD_INPUTS])
@pytest.mark.parametrize("as_json", [False, True])
def test_bad_input_exit_2_one_line(
    argv: list[str], needle: str, as_json: bool, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = run(["freq", *(["--json"] if as_json else []), *argv], capsys)
    assert code == 2
    assert out == ""
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert "Traceback" not in err
    # "unrecognized arguments" comes from the top-level parser ("emd-lab: error: ...").
    prefix = "emd-lab: error: " if "unrecognized" in needle else "emd-lab freq: error: "
    assert err.startswith(prefix)
    assert needle in err


@pytest.mark.parametrize(
    "argv", [["--freq-hz", "1e100"], ["--speed", "1e300"], ["--set", "ms=1e300"]]
)
def test_overflowing_input_is_reported_not_raised(
    argv: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = run(["freq", "--json", *argv], capsys)
    assert code in (0, 2)
    if code == 2:
        assert err.count("\n") == 1 and "non-finite" in err and "Traceback" not in err
    else:
        assert "NaN" not in out and "Infinity" not in out


# --------------------------------------------------------------------------- help
def _freq_parser():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    return parser, sub


def test_top_level_help_mentions_every_option_and_command(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out, _ = run(["--help"], capsys)
    assert code == 0
    parser, sub = _freq_parser()
    for action in parser._actions:
        for opt in action.option_strings:
            assert opt in out
    for name in sub.choices:
        assert name in out
    assert "freq" in out and "serve" in out


def test_freq_help_mentions_every_option(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["freq", "--help"], capsys)
    assert code == 0
    expected = ["-h", "--help", "--set", "--speed", "--json", "--road"]
    expected += ["--csp", "--waviness", "--freq-hz"]
    for opt in expected:
        assert opt in out, opt
    _, sub = _freq_parser()
    for action in sub.choices["freq"]._actions:
        for opt in action.option_strings:
            assert opt in out, opt
    flat = " ".join(out.split())
    for name in PARAM_UNITS:  # every parameter name for --set
        assert f"{name} [" in flat, name
    for road in ("smooth-highway", "A", "H"):
        assert road in flat


# --------------------------------------------------------------------------- subprocess
def _command() -> list[str]:
    script = Path(sys.executable).parent / "emd-lab"
    return [str(script)] if script.exists() else [sys.executable, "-m", "app.cli"]


def test_subprocess_console_script() -> None:
    env = {**os.environ, "PYTHONWARNINGS": "error"}
    ok = subprocess.run(
        [*_command(), "freq", "--json", "--freq-hz", "1,10", "--set", "R=8"],
        capture_output=True,
        text=True,
        cwd=REPO,
        env=env,
        timeout=60,
    )
    assert ok.returncode == 0, ok.stderr
    assert ok.stderr == ""
    data = json.loads(ok.stdout)
    assert set(data) == JSON_KEYS
    assert data["freq_hz"] == [1.0, 10.0]
    ri = ride_index(SuspensionParams(R=8.0), road_spectrum("smooth-highway"), 20.0)
    assert math.isclose(data["ride_index_m_s2"], ri, rel_tol=1e-12)

    bad = subprocess.run(
        [*_command(), "freq", "--set", "R=-1"],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=60,
    )
    assert bad.returncode == 2
    assert bad.stdout == ""
    assert bad.stderr.count("\n") == 1 and "Traceback" not in bad.stderr
    assert "R = -1 Ω is out of range" in bad.stderr


def test_module_entry_point() -> None:
    res = subprocess.run(
        [sys.executable, "-m", "app.cli", "freq", "--speed", "x"],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=60,
    )
    assert res.returncode == 2
    assert res.stderr.count("\n") == 1 and "'x' is not a number" in res.stderr


def test_model_modified_is_the_section_2b_model(capsys: pytest.CaptureFixture[str]) -> None:
    """``--model modified``: the same keys, the values of the modified model (k_a and m_EMD
    matter, unlike Section 2), and the paper's model untouched by the option."""
    argv = ["--set", "ka=80000", "--set", "R=3", "--road", "C", "--freq-hz", "1,5,15"]
    modified = run_json(["--model", "modified", *argv], capsys)
    paper = run_json(argv, capsys)
    assert set(modified) == set(paper) == JSON_KEYS
    assert (modified["model"], paper["model"]) == ("modified", "paper")
    p = SuspensionParams(ka=80000.0, R=3.0)
    expected = frequency_panel(p, road_spectrum("C"), freq_hz=[1.0, 5.0, 15.0], model="modified")
    assert modified["ride_index_m_s2"] == pytest.approx(expected.ride_index_m_s2, rel=1e-12)
    np.testing.assert_allclose(modified["H1"]["mag"], np.abs(expected.response.h1), rtol=1e-12)
    assert paper["ride_index_m_s2"] == pytest.approx(
        ride_index(p, road_spectrum("C"), p.speed), rel=1e-12
    )
    assert modified["ride_index_m_s2"] != pytest.approx(paper["ride_index_m_s2"], rel=1e-3)
    soft = run_json(["--model", "modified", *argv[2:], "--set", "ka=20000", "--set", "R=3"], capsys)
    assert soft["H1"]["mag"] != modified["H1"]["mag"], "k_a moves the modified model"
