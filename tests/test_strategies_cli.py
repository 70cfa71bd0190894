"""``emd-lab strategies`` (app/cli/strategies.py on app/cli/studies.py): the JSON's
structure, each entry's mean and interval recomputed independently through ``Scenario`` and
scipy, rows redone by ``emd-lab sim``, the passive curve's R grid, the files, bad input."""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from scipy import stats

from app.cli.main import main
from model.params import SuspensionParams
from model.scenario import Scenario
from model.studies.sampling import road_seeds
from model.timedomain.controllers import CONTROLLER_NAMES
from model.timedomain.metrics import METRIC_KEYS
from tests.waiting import wait_until

SEEDS, DURATION, SPEED, ROAD = 3, 2.0, 25.0, "D"
ARGS = ["--road", ROAD, "--speed", str(SPEED), "--seeds", str(SEEDS), "--duration", str(DURATION)]
HEADLINE = ("ri_m_s2", "rms_tyre_deflection_m", "energy_capacitor_j", "mean_power_w")
FILES = (
    *("strategies.csv", "strategies.parquet", "runs.csv", "runs.parquet"),
    *("strategies.html", "strategies.json"),
)


def read_csv(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def table(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict, Path]:
    """One table: 10-point passive curve, root seed 3, two workers."""
    out = tmp_path_factory.mktemp("strategies")
    args = ["strategies", *ARGS, "--points", "10", "--seed", "3", "--workers", "2"]
    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer):
        assert main([*args, "--out", str(out), "--json"]) == 0
    return json.loads(buffer.getvalue()), out


def _independent(name: str, settings: dict[str, float], seeds: list[int]) -> np.ndarray:
    """The entry's metrics on every seed, simulated here through Scenario (rows = seeds)."""
    controller = name.partition(":")[0]
    params = SuspensionParams(speed=SPEED).replace(**settings)
    rows = []
    for seed in seeds:
        scenario = Scenario(params, controller, ROAD, seed, DURATION)
        metrics = scenario.metrics(scenario.simulate()).as_dict()
        rows.append([metrics[k] for k in METRIC_KEYS])
    return np.array(rows)


@pytest.mark.slow
def test_the_json_names_every_entry_with_means_and_intervals(table: tuple[dict, Path]) -> None:
    doc, _ = table
    others = [n for n in CONTROLLER_NAMES if n not in ("passive", "hybrid")]
    names = [s["name"] for s in doc["strategies"]]
    assert names == ["passive", *(f"hybrid:alpha={a}" for a in ("0", "0.2", "0.5", "1")), *others]
    assert {"skyhook", "skyhook-physical", "add", "sh-add", "lqr"} <= set(others)
    assert doc["road_seeds"] == list(road_seeds(3, SEEDS))
    assert (doc["road"], doc["speed_m_s"], doc["duration_s"], doc["n_seeds"]) == (
        ROAD,
        SPEED,
        DURATION,
        SEEDS,
    )
    assert doc["n_runs"] == (len(names) + 10) * SEEDS and doc["workers"] == 2
    assert doc["wall_s"] > 0 and doc["runs_per_s"] > 0
    for entry in [*doc["strategies"], *doc["passive_curve"]]:
        assert entry["error"] is None
        for key in HEADLINE:
            mean, (lo, hi) = entry[key]["mean"], entry[key]["ci95"]
            assert lo <= mean <= hi and all(math.isfinite(v) for v in (lo, mean, hi))
    r = [p["R_ohm"] for p in doc["passive_curve"]]
    assert r == pytest.approx(list(np.geomspace(0.5, 30.0, 10)), rel=1e-12)
    assert [p["name"] for p in doc["passive_curve"]] == [f"passive:R={v:.4g}" for v in r]


@pytest.mark.slow
def test_each_mean_and_interval_is_that_of_its_runs_redone_here(table: tuple[dict, Path]) -> None:
    doc, _ = table
    seeds = doc["road_seeds"]
    for entry in [*doc["strategies"], *doc["passive_curve"]]:
        x = _independent(entry["name"], entry["set"], seeds)
        for key in HEADLINE:
            column = x[:, METRIC_KEYS.index("ride_index_m_s2" if key == "ri_m_s2" else key)]
            lo, hi = stats.t.interval(0.95, SEEDS - 1, loc=column.mean(), scale=stats.sem(column))
            got = entry[key]
            assert got["mean"] == pytest.approx(column.mean(), rel=1e-12), (entry["name"], key)
            assert got["ci95"] == pytest.approx([lo, hi], rel=1e-9), (entry["name"], key)
    paper = doc["strategies"][0]
    assert paper["set"] == {"R": 5.5}  # the PEMSS at the paper's R


@pytest.mark.slow
def test_files_rows_redone_by_emd_lab_sim_and_the_html_names_every_entry(
    table: tuple[dict, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    doc, out = table
    assert {p.name for p in out.iterdir()} >= set(FILES)
    names = [e["name"] for e in [*doc["strategies"], *doc["passive_curve"]]]
    rows = read_csv(out / "strategies.csv")
    assert [r["name"] for r in rows] == names
    assert pq.read_table(out / "strategies.parquet").column("name").to_pylist() == names
    runs = read_csv(out / "runs.csv")
    assert len(runs) == len(names) * SEEDS
    assert json.loads((out / "strategies.json").read_text())["strategies"] == doc["strategies"]
    for row in runs[1::7]:  # e.g. hybrid:alpha=0 on its first seed: the row's emd-lab sim
        entry = next(
            e for e in [*doc["strategies"], *doc["passive_curve"]] if e["name"] == row["name"]
        )
        args = [*entry["sim_args"], "--road", row["road"], "--seed", row["seed"]]
        args += ["--speed", row["speed"], "--duration", repr(DURATION), "--json"]
        assert row["strategy"] == entry["controller"]
        assert main(["sim", *args]) == 0
        reference = json.loads(capsys.readouterr().out)
        for key in METRIC_KEYS:
            assert float(row[key]) == pytest.approx(reference[key], rel=1e-12, abs=1e-300), key
    html = (out / "strategies.html").read_text()
    for name in names:
        assert f'"{name}"' in html, name
    assert "simulation: passive EMD" in html and "simulation: SAEMSS-A on-off hybrid" in html


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--seeds", "1"], "seeds = 1 is out of range: allowed an integer 2 … 1000"),
        (["--points", "9"], "passive points = 9 is out of range: allowed an integer 10 … 200"),
        (["--road", "Z"], "a study runs on a synthesised road"),
        (["--road", "bump"], "a study runs on a synthesised road"),
        (["--duration", "1"], "duration = 1 s is out of range"),
        (["--duration", "1e5"], "duration = 100000 s is out of range: allowed 1.5 … 600 s"),
        (["--set", "R_min=9"], "R_min = 9 Ω is out of range"),
        (["--workers", "0"], "--workers = 0 is out of range"),
        (["--seeds", "1000", "--duration", "600"], "the study is too large: "),
        (["--seeds", "1000", "--duration", "60"], "add --yes to run it"),
    ],
)
def test_bad_input_exits_2_with_one_line(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, args: list[str], message: str
) -> None:
    assert main(["strategies", *args, "--out", str(tmp_path / "out")]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    lines = err.strip().splitlines()
    assert lines[-1].startswith("emd-lab strategies: error: "), err
    assert message in lines[-1] and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_a_large_table_names_its_size_and_estimated_time(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    assert main(["strategies", "--seeds", "1000", "--duration", "60", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    n_entries = 5 + (len(CONTROLLER_NAMES) - 2) + 12
    assert f"{n_entries} designs × 1000 road seeds × 60 s" in err
    assert re.search(r"estimated about \d+ (s|min|h) on \d+ workers?; add --yes to run it$", err)


@pytest.mark.slow
def test_ctrl_c_cancels_the_table_and_exits_130_without_a_traceback(tmp_path: Path) -> None:
    script = str(Path(sys.executable).with_name("emd-lab"))
    args = [script, "strategies", "--seeds", "20", "--duration", "60", "--yes", "--workers", "2"]
    err_path = tmp_path / "err.txt"
    with open(err_path, "wb") as err:  # a terminal's Ctrl-C reaches the whole process group
        proc = subprocess.Popen(
            [*args, "--out", str(tmp_path / "out")], stderr=err, start_new_session=True
        )
        try:
            wait_until(
                lambda: re.search(r"\d+/\d+", err_path.read_text()),
                300,
                "the progress bar to show the runs",
                interval_s=0.2,
            )
        except AssertionError as exc:  # never leave the table running
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=60)
            raise AssertionError(f"{exc}\n{err_path.read_text()}") from None
        os.killpg(proc.pid, signal.SIGINT)
        t0 = time.monotonic()
        code = proc.wait(timeout=60)
    text = err_path.read_text()
    assert code == 130 and time.monotonic() - t0 < 30, text
    assert "Traceback" not in text and not (tmp_path / "out").exists()
