"""``emd-lab explore`` (app/cli/explore.py on app/explore/): files, agreement with
``emd-lab sim``, the same files on 1 and 2 workers and on an external cluster, bad input."""

from __future__ import annotations

import csv
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from distributed import Client

from app.cli.main import main
from app.explore.engine import Engine, runs_per_task
from model.studies.runs import RunOutcome, RunSetup, RunSpec
from model.timedomain.metrics import METRIC_KEYS
from tests.server_harness import REPO, free_port
from tests.test_study_pareto import brute_force

STUDY = ["--strategy", "hybrid", "--param", "alpha=0:1", "--param", "ka=5e4:2e6:log"]
SMALL = [*STUDY, "--samples", "6", "--seeds", "2", "--duration", "2", "--road", "D"]
FILES = ("designs.csv", "designs.parquet", "runs.csv", "runs.parquet", "pareto.html", "study.json")


def explore(capsys: pytest.CaptureFixture[str], out: Path, *args: str) -> dict:
    assert main(["explore", *args, "--out", str(out), "--json"]) == 0
    stdout, _ = capsys.readouterr()
    return json.loads(stdout)


def read_csv(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def cell(text: str) -> float:
    return float(text) if text else math.nan


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--param", "foo=1:2"], "unknown parameter 'foo'"),
        (["--param", "alpha=0:2"], "alpha = 2 is out of range"),
        (["--param", "alpha=1:0"], "is empty"),
        (["--strategy", "skyhook", "--param", "R_c=1:5"], "R_c = 1 Ω is out of range"),
        (["--strategy", "hybrid,skyhook", "--param", "R_min=1:3"], "the skyhook law reads R_c"),
        (["--param", "alpha"], "a range is NAME=LO:HI"),
        ([*STUDY, "--samples", "0"], "samples = 0 is out of range"),
        ([*STUDY, "--seeds", "0"], "seeds = 0 is out of range"),
        ([*STUDY, "--objectives", "ri,comfort"], "unknown objective 'comfort'"),
        ([*STUDY, "--sampler", "halton"], "unknown sampler 'halton'"),
        ([*STUDY, "--road", "Z"], "a study runs on a synthesised road"),
        ([*STUDY, "--strategy", "bang"], "unknown controller 'bang'"),
        ([*STUDY, "--duration", "1"], "duration = 1 s is out of range"),
        ([*STUDY, "--duration", "1e5"], "duration = 100000 s is out of range: allowed 1.5 … 600 s"),
        ([*STUDY, "--generations", "3"], "--generations needs --optimize"),
        ([*STUDY, "--optimize", "--generations", "0"], "--generations = 0 is out of range"),
        ([*STUDY, "--workers", "0"], "--workers = 0 is out of range"),
        ([*STUDY, "--set", "R_min=9"], "R_min = 9 Ω is out of range"),
        ([*STUDY, "--scheduler", "no-port"], "missing port number"),
        (["--strategy", "hybrid"], "give at least one --param"),
    ],
)
def test_bad_input_exits_2_with_one_line(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, args: list[str], message: str
) -> None:
    assert main(["explore", *args, "--out", str(tmp_path / "out")]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    lines = err.strip().splitlines()
    assert lines[-1].startswith("emd-lab explore: error: "), err
    assert message in lines[-1]
    assert "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_argparse_errors_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    for args in (STUDY, [*STUDY, "--out", "x", "--samples", "many"]):  # --out missing; not int
        with pytest.raises(SystemExit) as info:
            main(["explore", *args])
        assert info.value.code == 2
        assert "Traceback" not in capsys.readouterr().err


@pytest.mark.slow
def test_an_unreachable_scheduler_exits_2_after_a_few_seconds(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    t0 = time.monotonic()
    args = [*SMALL, "--scheduler", f"tcp://127.0.0.1:{free_port()}", "--out", str(tmp_path)]
    assert main(["explore", *args]) == 2
    assert time.monotonic() - t0 < 15
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("emd-lab explore: error: cannot use the scheduler at tcp://"), err
    assert "Traceback" not in "".join(err)


# ----------------------------------------------------------------------------- results
@pytest.mark.slow
def test_study_files_and_agreement_with_emd_lab_sim(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    summary = explore(capsys, tmp_path, *SMALL, "--workers", "1", "--seed", "4")
    assert {p.name for p in tmp_path.iterdir()} >= set(FILES)
    assert summary["n_designs"] == 6 and summary["n_runs"] == 12 and summary["workers"] == 1
    assert summary["runs_per_s"] > 0 and summary["wall_s"] > 0
    designs, runs = read_csv(tmp_path / "designs.csv"), read_csv(tmp_path / "runs.csv")
    assert [int(r["design"]) for r in designs] == list(range(6))
    assert summary["pareto"] == [int(r["design"]) for r in designs if r["pareto"] == "true"]
    assert len(runs) == 12 and {int(r["seed"]) for r in runs} == set(summary["road_seeds"])
    study = json.loads((tmp_path / "study.json").read_text())
    assert (study["strategies"], study["roads"], study["duration_s"]) == (["hybrid"], ["D"], 2.0)
    assert {r["strategy"] for r in runs} == {"hybrid"} and {r["road"] for r in runs} == {"D"}
    assert study["road_seeds"] == summary["road_seeds"]
    assert [r["name"] for r in study["ranges"]] == ["alpha", "ka"]
    for row in runs[::5]:  # the run, redone by `emd-lab sim` from study.json and its row
        sets = [f"--set={r['name']}={row[r['name']]}" for r in study["ranges"]]
        args = ["--controller", row["strategy"], "--road", row["road"], *sets]
        args += ["--duration", repr(study["duration_s"]), "--seed", row["seed"], "--json"]
        assert main(["sim", *args]) == 0
        reference = json.loads(capsys.readouterr().out)
        for key in METRIC_KEYS:
            assert float(row[key]) == pytest.approx(reference[key], rel=1e-12, abs=1e-300), key
    for d in designs:  # the per-design means are the means of its runs
        mine = [r for r in runs if r["design"] == d["design"]]
        for key in ("ride_index_m_s2", "energy_capacitor_j"):
            mean = np.mean([float(r[key]) for r in mine])
            assert float(d[f"{key}_mean"]) == pytest.approx(mean, rel=1e-12)
            assert float(d[f"{key}_lo"]) <= mean <= float(d[f"{key}_hi"])
    table = pq.read_table(tmp_path / "designs.parquet").to_pylist()
    assert [r["pareto"] for r in table] == [d["pareto"] == "true" for d in designs]
    assert "plotly" in (tmp_path / "pareto.html").read_text()[:20000].lower()


@pytest.mark.slow
def test_pareto_flags_in_the_file_equal_brute_force(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    objectives = "mst,-energy,ri"
    explore(capsys, tmp_path, *SMALL, "--samples", "12", "--objectives", objectives)
    designs = read_csv(tmp_path / "designs.csv")
    keys = ["max_suspension_travel_m", "energy_capacitor_j", "ride_index_m_s2"]
    values = np.array([[cell(d[f"{k}_mean"]) for k in keys] for d in designs])
    flags = [d["pareto"] == "true" for d in designs]
    assert flags == brute_force(values, [False, True, False])


@pytest.mark.slow
@pytest.mark.parametrize(
    "search", [[], ["--optimize", "--generations", "2"]], ids=["sample", "nsga2"]
)
def test_one_and_two_workers_write_the_same_files(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, search: list[str]
) -> None:
    # R_min < R_c binds the skyhook law: some designs invalid
    args = [*SMALL, "--strategy", "skyhook", "--param", "R_min=1:4", "--param", "R_c=1.2:5"]
    args += search
    one = explore(capsys, tmp_path / "one", *args, "--workers", "1")
    two = explore(capsys, tmp_path / "two", *args, "--workers", "2")
    assert (one["workers"], two["workers"]) == (1, 2)
    assert one["pareto"] == two["pareto"] and one["n_runs"] == two["n_runs"]
    for name in ("designs.csv", "runs.csv", "study.json"):
        assert (tmp_path / "one" / name).read_bytes() == (tmp_path / "two" / name).read_bytes()
    for name in ("designs.parquet", "runs.parquet"):
        assert pq.read_table(tmp_path / "one" / name).equals(pq.read_table(tmp_path / "two" / name))
    designs = read_csv(tmp_path / "one" / "designs.csv")
    invalid = [d for d in designs if d["valid"] == "false"]
    assert invalid and all("R_c" in d["reason"] or "R_min" in d["reason"] for d in invalid)
    if search:
        generations = {int(d["generation"]) for d in designs}
        assert generations == {0, 1} and len(designs) > 6


@pytest.mark.slow
def test_a_study_over_r_min_runs_for_the_laws_that_do_not_read_r_c(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """R_min up to 3 Ω beside R_c = 1.5 Ω: the hybrid and ADD laws read R_min, not R_c."""
    args = ["--strategy", "hybrid,add", "--param", "R_min=1:3", "--samples", "4"]
    summary = explore(capsys, tmp_path / "s", *args, "--seeds", "2", "--duration", "2")
    designs = read_csv(tmp_path / "s" / "designs.csv")
    assert designs and all(d["valid"] == "true" for d in designs)
    assert {d["strategy"] for d in designs} == {"hybrid", "add"}
    assert max(float(d["R_min"]) for d in designs) > 1.5
    assert summary["n_runs"] == 2 * len(designs)


# ----------------------------------------------------------------------------- external cluster
def _start(args: list[str], log: Path) -> subprocess.Popen[bytes]:
    env = {**os.environ, "PYTHONPATH": str(REPO)}  # the worker imports this checkout
    with open(log, "wb") as fh:
        return subprocess.Popen(args, cwd=REPO, stdout=fh, stderr=subprocess.STDOUT, env=env)


@pytest.mark.slow
def test_an_external_scheduler_and_worker_give_the_embedded_result(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    dask = str(Path(sys.executable).with_name("dask"))
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    procs = [
        _start(
            [dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
            tmp_path / "scheduler.log",
        )
    ]
    try:
        procs.append(
            _start(
                [dask, "worker", address, "--nworkers", "1", "--nthreads", "1", "--no-dashboard"],
                tmp_path / "worker.log",
            )
        )
        with Client(address, timeout=30) as client:
            client.wait_for_workers(1, timeout=60)
        monkeypatch.setenv("DASK_SCHEDULER_ADDRESS", address)  # the environment names it
        external = explore(capsys, tmp_path / "external", *SMALL)
        monkeypatch.delenv("DASK_SCHEDULER_ADDRESS")
        embedded = explore(capsys, tmp_path / "embedded", *SMALL, "--workers", "2")
    finally:
        for proc in reversed(procs):  # the worker, then the scheduler, by their ids
            proc.terminate()
            proc.wait(timeout=30)
    assert external["workers"] == 1 and external["pareto"] == embedded["pareto"]
    for name in ("designs.csv", "runs.csv"):
        ext = (tmp_path / "external" / name).read_bytes()
        assert ext == (tmp_path / "embedded" / name).read_bytes()


# ----------------------------------------------------------------------------- categories
CATEGORIES = ["--strategy", "hybrid,skyhook,add", "--road", "C,E", "--param", "ka=5e4:2e6:log"]
CATEGORY_STUDY = [*CATEGORIES, "--samples", "3", "--seeds", "2", "--duration", "2"]


def _sim_row(capsys: pytest.CaptureFixture[str], study: dict, row: dict[str, str]) -> dict:
    """``emd-lab sim`` of a runs.csv row: its strategy, road, seed and varied parameters."""
    sets = [f"--set={r['name']}={row[r['name']]}" for r in study["ranges"]]
    args = ["--controller", row["strategy"], "--road", row["road"], "--seed", row["seed"], *sets]
    assert main(["sim", *args, "--duration", repr(study["duration_s"]), "--json"]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.slow
def test_strategy_and_road_are_categories_with_one_pareto_set_across_them(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    summary = explore(capsys, tmp_path, *CATEGORY_STUDY, "--objectives", "ri,-energy")
    designs, runs = read_csv(tmp_path / "designs.csv"), read_csv(tmp_path / "runs.csv")
    assert summary["n_designs"] == 3 * 3 * 2 == len(designs) and len(runs) == 36
    study = json.loads((tmp_path / "study.json").read_text())
    assert (study["strategies"], study["roads"]) == (["hybrid", "skyhook", "add"], ["C", "E"])
    categories = [(d["strategy"], d["road"]) for d in designs]
    expected = [(s, r) for s in ("hybrid", "skyhook", "add") for r in ("C", "E") for _ in range(3)]
    assert categories == expected
    points = [d["ka"] for d in designs[:3]]
    assert all([d["ka"] for d in designs[3 * c : 3 * c + 3]] == points for c in range(6))
    assert {r["seed"] for r in runs} == {str(s) for s in summary["road_seeds"]}  # the same roads
    for row in runs[::5]:
        assert (row["strategy"], row["road"]) == categories[int(row["design"])]
        reference = _sim_row(capsys, study, row)
        for key in METRIC_KEYS:
            assert float(row[key]) == pytest.approx(reference[key], rel=1e-12, abs=1e-300), key
    keys = ["ride_index_m_s2", "energy_capacitor_j"]
    values = np.array([[cell(d[f"{k}_mean"]) for k in keys] for d in designs])
    assert [d["pareto"] == "true" for d in designs] == brute_force(values, [False, True])
    html = (tmp_path / "pareto.html").read_text()
    assert html.count("Pareto set: ") == 6  # a trace per category in the legend


@pytest.mark.slow
def test_nsga2_searches_over_the_strategy_too(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    args = ["--strategy", "hybrid,add", "--param", "alpha=0:1", "--samples", "4", "--seeds", "1"]
    args += ["--duration", "2", "--optimize", "--generations", "3", "--objectives", "ri,-energy"]
    explore(capsys, tmp_path, *args)
    designs, runs = read_csv(tmp_path / "designs.csv"), read_csv(tmp_path / "runs.csv")
    first = [d for d in designs if d["generation"] == "0"]
    assert [d["strategy"] for d in first] == ["hybrid"] * 4 + ["add"] * 4
    later = [d for d in designs if d["generation"] != "0"]
    assert later and {d["strategy"] for d in later} <= {"hybrid", "add"}
    study = json.loads((tmp_path / "study.json").read_text())
    assert "variables of the search" in study["categories"]
    row = next(r for r in runs if int(r["design"]) >= len(first))  # a run NSGA-II proposed
    reference = _sim_row(capsys, study, row)
    assert float(row["ride_index_m_s2"]) == pytest.approx(reference["ride_index_m_s2"], rel=1e-12)


# ----------------------------------------------------------------------------- size
def test_a_study_above_the_limit_is_refused_naming_its_size(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    args = [*STUDY, "--samples", "20000", "--seeds", "100", "--duration", "10"]
    assert main(["explore", *args, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert "the study is too large: 20000 designs × 100 road seeds × 10 s" in err
    assert "allowed at most 10,000,000 s simulated and 500000 runs" in err
    optimise = [*STUDY, "--samples", "1000", "--seeds", "10", "--optimize", "--generations", "200"]
    assert main(["explore", *optimise, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert "too large: 200000 designs × 10 road seeds × 10 s" in err  # every generation counts
    assert not (tmp_path / "out").exists()


def test_a_large_study_needs_yes_and_says_how_long(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    args = [*STUDY, "--samples", "4000", "--seeds", "10", "--duration", "30"]
    assert main(["explore", *args, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert "the study is large: 4000 designs × 10 road seeds × 30 s = 1,200,000 s simulated" in err
    assert re.search(r"estimated about \d+ (s|min|h) on \d+ workers?; add --yes to run it$", err)
    on_cluster = [*args, "--scheduler", "tcp://127.0.0.1:1"]
    assert main(["explore", *on_cluster, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert "of one worker's time on tcp://127.0.0.1:1; add --yes" in err
    assert not (tmp_path / "out").exists()


# ----------------------------------------------------------------------------- a killed worker
@pytest.mark.slow
def test_a_killed_worker_leaves_the_same_files(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``emd-lab explore --workers 2`` with one worker process killed (SIGKILL) after the first
    batch: the study completes and writes the files of an undisturbed one-worker run."""
    args = [*STUDY, "--samples", "200", "--seeds", "3", "--duration", "2", "--road", "D"]
    reference = explore(capsys, tmp_path / "reference", *args, "--workers", "1")
    evaluate = Engine.evaluate
    killed: list[int] = []

    def evaluate_and_kill(
        self: Engine,
        setup: RunSetup,
        runs: Sequence[RunSpec],
        on_batch: Callable[[tuple[RunOutcome, ...]], None] | None = None,
    ) -> dict[int, RunOutcome]:
        pids = sorted(self.client.run(os.getpid).values())
        assert len(pids) == 2

        def batch_done(batch: tuple[RunOutcome, ...]) -> None:
            if not killed:
                os.kill(pids[0], signal.SIGKILL)
                killed.append(pids[0])
            if on_batch is not None:
                on_batch(batch)

        return evaluate(self, setup, runs, batch_done)

    monkeypatch.setattr(Engine, "evaluate", evaluate_and_kill)
    disturbed = explore(capsys, tmp_path / "killed", *args, "--workers", "2")
    assert killed and disturbed["n_runs"] == reference["n_runs"] == 600
    assert runs_per_task(2.0) < 200  # several batches per road: some were out at the kill
    assert disturbed["pareto"] == reference["pareto"]
    for name in ("designs.csv", "runs.csv", "study.json"):
        ref = (tmp_path / "reference" / name).read_bytes()
        assert (tmp_path / "killed" / name).read_bytes() == ref, name
