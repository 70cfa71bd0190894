"""A study's run equals ``emd-lab sim`` with the same parameters, road and seed (in-process,
no cluster): model/studies/runs.py."""

from __future__ import annotations

import json
import re

import pytest

from app.cli.main import main
from model.studies.definition import Study
from model.studies.inputs import parse_range
from model.studies.runs import (
    RunOutcome,
    RunSetup,
    batches,
    plan_runs,
    road_batches,
    run_batch,
    run_one,
)
from model.timedomain.metrics import METRIC_KEYS


def sim_json(capsys: pytest.CaptureFixture[str], *args: str) -> dict[str, float]:
    assert main(["sim", *args, "--json"]) == 0
    out, _ = capsys.readouterr()
    return json.loads(out)


def sim_args(study: Study, spec) -> list[str]:
    varied = [f"{n}={getattr(spec.params, n)!r}" for n in study.names]
    args = ["--controller", study.strategy, "--road", study.road, "--seed", str(spec.seed)]
    args += ["--duration", repr(study.duration_s)]
    for item in varied:
        args += ["--set", item]
    return args


@pytest.mark.parametrize("strategy", ["passive", "hybrid", "skyhook"])
def test_a_run_equals_emd_lab_sim(capsys: pytest.CaptureFixture[str], strategy: str) -> None:
    varied = {"passive": "R=1:10", "hybrid": "alpha=0:1", "skyhook": "R_c=1.2:5"}[strategy]
    study = Study(
        (parse_range(varied), parse_range("ka=5e4:2e6:log")),
        strategy=strategy,
        road="D",
        duration_s=3.0,
        n_seeds=2,
        samples=3,
        root_seed=11,
    )
    runs = plan_runs(study.designs(), study.road_seeds())
    setup = RunSetup(study.duration_s)
    outcomes = run_batch(setup, runs)
    assert [o.run for o in outcomes] == [r.run for r in runs]
    for spec, outcome in list(zip(runs, outcomes, strict=True))[::2]:
        assert outcome.ok, outcome.error
        reference = sim_json(capsys, *sim_args(study, spec))
        # the metrics, then why the step was used (emd-lab sim's JSON, docs/cli.md)
        assert list(reference) == [*METRIC_KEYS, "default_time_step_s", "time_step_reason"]
        for key, value in zip(METRIC_KEYS, outcome.metrics, strict=True):
            assert value == pytest.approx(reference[key], rel=1e-12, abs=1e-300), key


def test_a_batch_is_its_runs_run_alone() -> None:
    study = Study((parse_range("alpha=0:1"),), duration_s=2.0, n_seeds=2, samples=3)
    runs = plan_runs(study.designs(), study.road_seeds())
    setup = RunSetup(study.duration_s)
    together = [o for batch in batches(runs, 4) for o in run_batch(setup, batch)]
    assert together == [run_one(setup, spec) for spec in reversed(runs)][::-1]


def test_a_run_the_model_cannot_simulate_is_an_outcome_with_its_error() -> None:
    study = Study((parse_range("alpha=0:1"),), duration_s=2.0, n_seeds=1, samples=1)
    (spec,) = plan_runs(study.designs(), study.road_seeds())
    outcome = run_one(RunSetup(1000.0), spec)  # over the 600 s limit
    assert outcome == RunOutcome(spec.run, (), outcome.error)
    assert re.match(r"(Scenario|Value)Error: .*1000 s is out of range.*600 s", outcome.error)


def test_road_batches_hold_one_road_each_and_complete_the_first_designs_first() -> None:
    study = Study(
        (parse_range("alpha=0:1"),),
        roads=("C", "D"),
        duration_s=2.0,
        n_seeds=3,
        samples=7,
    )
    runs = plan_runs(study.designs(), study.road_seeds())
    out = road_batches(runs, 4)
    assert sorted(r.run for b in out for r in b) == [r.run for r in runs]  # each run once
    assert all(len({(r.road, r.seed) for r in b}) == 1 and 1 <= len(b) <= 4 for b in out)
    for batch in out:  # a road's runs in their order
        assert [r.run for r in batch] == sorted(r.run for r in batch)
    roads = {(r.road, r.seed) for r in runs}
    first = out[: len(roads)]  # one batch of every road first: designs 0-3 of each road done
    assert {(b[0].road, b[0].seed) for b in first} == roads
    assert all([r.design for r in b] == [b[0].design + k for k in range(len(b))] for b in first)
    assert road_batches([], 4) == []
