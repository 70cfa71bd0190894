"""``emd-lab sim`` (app/cli/sim.py): JSON summary, CSV series, CSV roads, every resistance law,
``--verify``'s integrator counts, bad input → exit 2."""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from app.cli.main import main
from model.params import SuspensionParams
from model.roads.spectrum import road_spectrum
from model.roads.synthesis import iso_profile_for_run
from model.timedomain.controllers import CONTROLLER_NAMES, controller_from_name
from model.timedomain.metrics import simulation_metrics
from model.timedomain.simulate import simulate

JSON_KEYS = {
    "ride_index_m_s2",
    "max_suspension_travel_m",
    "max_tyre_deflection_m",
    "rms_suspension_travel_m",
    "rms_tyre_deflection_m",
    "mean_power_w",
    "capacitor_voltage_final_v",
    "energy_mechanical_in_j",
    "energy_resistor_j",
    "energy_friction_j",
    "energy_capacitor_j",
    "energy_balance_error",
    "settle_s",
    "duration_s",
    "time_step_s",
    "default_time_step_s",
    "time_step_reason",
}
CSV_COLUMNS = [
    "time_s",
    "zg_m",
    "zs_m",
    "zemd_m",
    "zu_m",
    "body_acc_m_s2",
    "current_a",
    "capacitor_v",
    "resistance_ohm",
]


def run_json(capsys, *args: str) -> dict:
    assert main(["sim", *args, "--json"]) == 0
    out, err = capsys.readouterr()
    lines = out.strip().splitlines()
    assert len(lines) == 1, out
    assert err == ""
    return json.loads(lines[0])


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], np.array(rows[1:], dtype=float)


@pytest.mark.parametrize("controller", ["passive", "hybrid", "skyhook"])
def test_json_summary(capsys, controller: str) -> None:
    data = run_json(capsys, "--controller", controller, "--duration", "2", "--road", "D")
    assert set(data) == JSON_KEYS
    reason = data.pop("time_step_reason")
    assert all(isinstance(v, float) and math.isfinite(v) for v in data.values())
    assert reason.startswith(f"the default step of the {controller} law, 0.0002 s: ")
    assert data["default_time_step_s"] == data["time_step_s"]
    assert data["duration_s"] == pytest.approx(2.0)
    assert data["settle_s"] == pytest.approx(1.0)  # the default on a synthesised road
    assert data["time_step_s"] == pytest.approx(2e-4)
    assert abs(data["energy_balance_error"]) < 1e-3
    # Same numbers as the library run of the same case (road D, seed 0, settle 1 s).
    p = SuspensionParams()
    prof = iso_profile_for_run(road_spectrum("D"), p.speed, 2.0, 0)
    m = simulation_metrics(simulate(p, controller_from_name(controller, p), prof, 2.0), 1.0)
    assert data["ride_index_m_s2"] == pytest.approx(m.ride_index_m_s2, rel=1e-12)
    assert data["max_suspension_travel_m"] == pytest.approx(m.max_suspension_travel_m, rel=1e-12)
    assert data["capacitor_voltage_final_v"] == pytest.approx(m.capacitor_voltage_final_v)


@pytest.mark.parametrize("controller", CONTROLLER_NAMES)
def test_every_law_runs_and_verify_reports_the_integrator(capsys, controller: str) -> None:
    """--controller NAME for every law; --verify adds "integrator": {name: count} (integers) —
    the counts of the library run of the same case."""
    data = run_json(capsys, "--controller", controller, "--duration", "2", "--verify")
    counts = data["integrator"]
    names = {"located_switches", "located_controller_switches", "located_circuit_switches"}
    names |= {"step_end_fallbacks", "held_steps"}
    assert set(counts) == names
    assert all(type(v) is int and v >= 0 for v in counts.values())
    p = SuspensionParams()
    prof = iso_profile_for_run(road_spectrum("C"), p.speed, 2.0, 0)
    res = simulate(p, controller_from_name(controller, p), prof, 2.0)
    assert res.integrator is not None and counts == res.integrator.as_dict()
    assert counts["located_circuit_switches"] > 0
    assert (counts["located_controller_switches"] > 0) == (controller != "passive")
    assert "integrator" not in run_json(capsys, "--controller", controller, "--duration", "2")
    assert main(["sim", "--controller", controller, "--duration", "2", "--verify"]) == 0
    text = capsys.readouterr().out
    line = next(ln for ln in text.splitlines() if ln.strip().startswith("integrator"))
    assert f"{counts['located_switches']} switches located" in line
    assert f"{counts['held_steps']} held steps" in line


@pytest.mark.parametrize("controller", ["hybrid", "add"])
def test_r_min_above_r_c_runs_for_the_laws_that_do_not_read_r_c(capsys, controller: str) -> None:
    """R_min = 2 Ω beside the default R_c = 1.5 Ω: only the skyhook laws read R_c."""
    base = run_json(capsys, "--duration", "2", "--controller", controller)
    raised = run_json(capsys, "--duration", "2", "--controller", controller, "--set", "R_min=2")
    assert raised["max_suspension_travel_m"] != base["max_suspension_travel_m"]  # R_min is read


def test_options_change_the_result(capsys) -> None:
    base = run_json(capsys, "--duration", "2")
    assert run_json(capsys, "--duration", "2", "--seed", "3") != base
    assert run_json(capsys, "--duration", "2", "--speed", "30") != base
    assert run_json(capsys, "--duration", "2", "--set", "R=2") != base
    assert run_json(capsys, "--duration", "2", "--road", "E") != base
    # The defaults are the paper's passive case on a class C road.
    assert run_json(capsys, "--duration", "2", "--controller", "passive", "--road", "C") == base
    # A longer settling time can only lower (or keep) MST.
    later = run_json(capsys, "--duration", "2", "--settle", "1.5")
    assert later["max_suspension_travel_m"] <= base["max_suspension_travel_m"]


def test_out_csv_agrees_with_json(capsys, tmp_path) -> None:
    out = tmp_path / "series.csv"
    data = run_json(
        capsys, "--controller", "hybrid", "--duration", "2.5", "--settle", "0.5", "--out", str(out)
    )
    header, table = read_csv(out)
    assert header == CSV_COLUMNS
    col = {name: table[:, k] for k, name in enumerate(header)}
    n = round(2.5 / 2e-4) + 1
    assert table.shape == (n, len(CSV_COLUMNS))
    np.testing.assert_allclose(np.diff(col["time_s"]), 2e-4, rtol=1e-6)
    assert col["time_s"][-1] == pytest.approx(data["duration_s"])
    after = col["time_s"] >= 0.5 - 1e-9
    mst = np.max(np.abs(col["zs_m"] - col["zu_m"])[after])
    mtd = np.max(np.abs(col["zu_m"] - col["zg_m"])[after])
    # The CSV keeps 9 significant digits; differences of near-equal columns lose a little.
    assert mst == pytest.approx(data["max_suspension_travel_m"], rel=1e-6)
    assert mtd == pytest.approx(data["max_tyre_deflection_m"], rel=1e-6)
    assert col["capacitor_v"][-1] == pytest.approx(data["capacitor_voltage_final_v"], rel=1e-8)
    p = SuspensionParams()
    assert data["energy_capacitor_j"] == pytest.approx(0.5 * p.c_cap * col["capacitor_v"][-1] ** 2)
    assert col["zg_m"][0] == 0.0 and col["zs_m"][0] == 0.0
    # The on-off hybrid law (α = 0.2) takes three values (R_max would need α ∈ {0, 1}).
    levels = np.array([p.R_min, 0.2 * p.R_min + 0.8 * p.R_max, 0.2 * p.R_max + 0.8 * p.R_min])
    gaps = np.min(np.abs(col["resistance_ohm"][:, None] - levels[None, :]), axis=1)
    assert np.max(gaps) < 1e-6
    assert np.all(np.diff(col["capacitor_v"]) >= 0)


def test_text_output(capsys, tmp_path) -> None:
    out = tmp_path / "s.csv"
    assert main(["sim", "--duration", "2", "--controller", "skyhook", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    for needle in ("SAEMSS-B", "ride index RI", "MST", "MTD", "capacitor voltage", str(out)):
        assert needle in text
    assert out.exists()


def test_csv_road_distance_and_time(capsys, tmp_path) -> None:
    x = np.arange(0, 60.0 + 1e-9, 0.05)  # 60 m = 3 s at 20 m/s
    z = 0.01 * np.sin(2 * np.pi * x / 7.0)
    dist = tmp_path / "dist.csv"
    dist.write_text(
        "distance_m,elevation_m\n" + "".join(f"{a},{b}\n" for a, b in zip(x, z, strict=True))
    )
    data = run_json(capsys, "--road", str(dist))
    assert data["duration_s"] == pytest.approx(3.0)  # defaults to the profile's length
    assert data["max_suspension_travel_m"] > 0
    slow = run_json(capsys, "--road", str(dist), "--speed", "10")
    assert slow["duration_s"] == pytest.approx(6.0)
    part = run_json(capsys, "--road", str(dist), "--duration", "2")
    assert part["duration_s"] == pytest.approx(2.0)
    t = np.arange(0, 2.0 + 1e-9, 0.001)
    tim = tmp_path / "time.csv"
    tim.write_text("time_s,elevation_m\n" + "".join(f"{a},{0.005 * np.sin(9 * a)}\n" for a in t))
    for speed in ("10", "30"):  # a time profile does not depend on the speed
        data = run_json(capsys, "--road", str(tim), "--speed", speed)
        assert data["duration_s"] == pytest.approx(2.0)


def _iso_csv(path: Path, kind: str, duration_s: float = 2.0) -> Path:
    """ISO C (seed 0) at 20 m/s, interpolated onto 1 mm or 20 kHz (``kind``), as a CSV."""
    iso = iso_profile_for_run(road_spectrum("C"), 20.0, duration_s + 0.5, 0)
    if kind == "20 kHz":
        x = np.arange(0.0, duration_s + 2.5e-5, 5e-5)
        head, z = "time_s,elevation_m", np.interp(20.0 * x, iso.x, iso.elevation_m)
    else:
        x = np.arange(0.0, 20.0 * duration_s + 5e-4, 0.001)
        head, z = "distance_m,elevation_m", np.interp(x, iso.x, iso.elevation_m)
    path.write_text(
        head + "\n" + "".join(f"{a:.10g},{b:.10g}\n" for a, b in zip(x, z, strict=True))
    )
    return path


@pytest.mark.parametrize("kind", ["1 mm", "20 kHz"])
def test_a_finely_sampled_csv_road_runs_at_the_default_step_and_says_why(
    capsys, tmp_path, kind: str
) -> None:
    """The step used and why: in the report's "step chosen" line and in the JSON — the law's
    default, the road's finest content (ISO C's 0.353 m band edge, 17.7 ms at 20 m/s)."""
    path = _iso_csv(tmp_path / "road.csv", kind)
    data = run_json(capsys, "--road", str(path), "--controller", "hybrid")
    assert data["duration_s"] == pytest.approx(2.0)
    assert data["time_step_s"] == data["default_time_step_s"] == pytest.approx(2e-4)
    assert "resolution_note" not in data
    reason = data["time_step_reason"]
    length = "wavelength" if kind == "1 mm" else "period"
    assert reason.startswith(
        f"the default step of the hybrid law, 0.0002 s: the finest {length} of 'road.csv' "
        "(the shortest still carrying 99 % of its "
    )
    assert "steps (at least 20 needed)" in reason
    assert main(["sim", "--road", str(path), "--controller", "hybrid"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [ln.split(None, 2)[2] for ln in lines if ln.strip().startswith("step chosen")] == [
        reason
    ]
    assert any(ln.strip().startswith("duration, step        2 s, 0.0002 s") for ln in lines)


def _fine_csv(tmp_path: Path) -> str:
    """White noise every 1 mm: content up to 2 mm, which 20 steps of 10 µs at 20 m/s miss."""
    x = np.arange(0.0, 30.0, 0.001)
    z = 1e-5 * np.random.default_rng(0).standard_normal(x.size)
    path = tmp_path / "fine.csv"
    path.write_text(
        "distance_m,elevation_m\n"
        + "".join(f"{a:.6f},{b:.4e}\n" for a, b in zip(x, z, strict=True))
    )
    return str(path)


def _bad_csv(tmp_path: Path) -> str:
    path = tmp_path / "bad.csv"
    path.write_text("distance_m,height_m\n0,0\n1,0\n")
    return str(path)


def _short_csv(tmp_path: Path) -> str:
    path = tmp_path / "short.csv"
    path.write_text("time_s,elevation_m\n0,0\n3,0.01\n")
    return str(path)


BAD_ARGS = {
    "unknown controller": (["--controller", "groundhook"], "unknown controller"),
    "unknown road": (["--road", "Z"], "unknown road"),
    "bad csv": (["--road", "{bad}"], "header"),
    "missing csv": (["--road", "{missing}"], "cannot read"),
    "negative duration": (["--duration", "-1"], "duration"),
    "zero duration": (["--duration", "0"], "duration"),
    "negative duration csv": (["--road", "{short}", "--duration", "-2"], "duration"),
    "csv too short": (["--road", "{short}", "--duration", "5"], "too short"),
    "csv too fine": (["--road", "{fine}"], "fewer than 20 steps even at the smallest time step"),
    "duration not a number": (["--duration", "abc"], "not a number"),
    "settle too long": (["--duration", "2", "--settle", "1.8"], "settle"),
    "negative settle": (["--duration", "2", "--settle", "-1"], "settle"),
    "set unknown": (["--set", "foo=1"], "unknown parameter"),
    "set not a number": (["--set", "R=abc"], "not a number"),
    "set out of range": (["--set", "R=-3"], "out of range"),
    "set R_c outside": (["--controller", "skyhook", "--set", "R_c=9"], "R_c = 9 Ω is out of range"),
    "R_min above R_c, skyhook": (
        ["--controller", "skyhook", "--set", "R_min=2"],
        "R_c = 1.5 Ω is out of range: allowed 2 Ω < R_c < 5.5 Ω",
    ),
    "set no equals": (["--set", "R"], "NAME=VALUE"),
    "negative seed": (["--seed", "-4"], "seed"),
    "speed zero": (["--speed", "0"], "speed"),
}


@pytest.mark.parametrize("case", list(BAD_ARGS))
def test_bad_input_exits_2_with_one_line(capsys, tmp_path, case: str) -> None:
    args, needle = BAD_ARGS[case]
    fill = {
        "bad": _bad_csv(tmp_path),
        "short": _short_csv(tmp_path),
        "fine": _fine_csv(tmp_path),
        "missing": str(tmp_path / "none.csv"),
    }
    args = [a.format(**fill) for a in args]
    try:
        code = main(["sim", *args, "--json"])
    except SystemExit as exc:  # argparse's own errors
        code = exc.code
    out, err = capsys.readouterr()
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert needle in lines[0], lines[0]


def test_console_script_bad_input_no_traceback(tmp_path) -> None:
    """The installed ``emd-lab`` entry point: exit status 2, one line on stderr."""
    exe = Path(sys.executable).with_name("emd-lab")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "app.cli"]
    proc = subprocess.run(
        [*cmd, "sim", "--road", _bad_csv(tmp_path), "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert len(proc.stderr.strip().splitlines()) == 1
    assert "Traceback" not in proc.stderr
