"""Figures of a study (app/explore/figures.py) and the pareto.html file (app/explore/output.py):
units on every axis, the Pareto set highlighted, plotly.js embedded (opens offline)."""

from __future__ import annotations

import csv
import json
import re
from pathlib import Path

import numpy as np
import pytest

from app.explore.figures import pareto_matrix_spec, pareto_scatter_spec
from app.explore.output import csv_cell, write_study
from app.plots import PrebuiltFigure
from model.studies.definition import Study
from model.studies.inputs import parse_range
from model.studies.objectives import parse_objectives
from model.studies.results import StudyResult, summarise
from model.studies.runs import RunOutcome, plan_runs
from model.timedomain.metrics import METRIC_KEYS


@pytest.fixture(scope="module")
def result() -> StudyResult:
    """A study with fake metrics (no simulation): 12 designs, some invalid."""
    study = Study(
        (parse_range("R_min=1:4"), parse_range("R_c=1.2:5")),
        strategy="skyhook",
        duration_s=2.0,
        n_seeds=2,
        samples=12,
        objectives=parse_objectives("ri,mtd,-energy"),
    )
    designs = study.designs()
    runs = plan_runs(designs, study.road_seeds())
    rng = np.random.default_rng(2)
    outcomes = {
        r.run: RunOutcome(r.run, tuple(float(v) for v in rng.uniform(0.01, 2, len(METRIC_KEYS))))
        for r in runs
    }
    out = summarise(study, designs, runs, outcomes)
    assert 0 < out.has_result.sum() < 12  # the fixture has invalid designs
    return out


def test_scatter_matrix_has_units_and_highlights_the_pareto_set(result: StudyResult) -> None:
    spec = pareto_matrix_spec(result)
    rest, front = spec["data"]
    labels = [d["label"] for d in front["dimensions"]]
    assert labels == ["RI [m/s²]", "MTD [mm]", "harvested energy [J]"]
    assert len(front["dimensions"][0]["values"]) == int(result.pareto.sum())
    assert len(rest["dimensions"][0]["values"]) == int((result.has_result & ~result.pareto).sum())
    mtd = result.metric("max_tyre_deflection_m")[result.pareto] * 1e3
    assert front["dimensions"][1]["values"] == pytest.approx(list(mtd))
    assert "SAEMSS-B" in spec["layout"]["title"]["text"]


def test_dashboard_scatter_is_ri_against_mtd_coloured_by_energy(result: StudyResult) -> None:
    meta = {"kind": "explore", "gen": 3}
    spec = pareto_scatter_spec(result, meta)
    points, ringed = spec["data"]
    assert spec["layout"]["xaxis"]["title"]["text"] == "MTD [mm]"
    assert spec["layout"]["yaxis"]["title"]["text"] == "RI [m/s²]"
    assert points["marker"]["colorbar"]["title"]["text"] == "harvested energy [J]"
    assert len(points["x"]) == int(result.has_result.sum())
    assert len(ringed["x"]) == int(result.pareto.sum())
    assert all(re.match(r"design \d+<br>R_min = ", t) for t in points["text"])
    assert "Simulations of SAEMSS-B" in spec["layout"]["title"]["text"]
    figure = json.loads(PrebuiltFigure(spec).to_json())
    assert figure["layout"]["meta"] == meta


def test_files_are_written_and_the_html_opens_offline(result: StudyResult, tmp_path: Path) -> None:
    files = write_study(tmp_path, result)
    assert files.names == (
        "designs.csv, designs.parquet, runs.csv, runs.parquet, pareto.html, study.json"
    )
    assert all(p.parent == tmp_path and p.is_file() for p in files.paths)
    html = files.path("pareto.html").read_text()
    assert not re.search(r"<script[^>]+src=", html)  # plotly.js is inside, not fetched
    assert r'"label":"RI [m\u002fs\u00b2]"' in html and '"label":"MTD [mm]"' in html
    with open(files.path("designs.csv"), newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["valid"] for r in rows] == ["true" if ok else "false" for ok in result.has_result]
    for row, mean in zip(rows, result.mean[:, 0], strict=True):
        cell = row["ride_index_m_s2_mean"]
        assert (cell == "") if np.isnan(mean) else (float(cell) == mean)  # exact round trip


def test_csv_cells() -> None:
    assert [csv_cell(v) for v in (None, True, False, 0.1, 3, "a")] == [
        "",
        "true",
        "false",
        "0.1",
        "3",
        "a",
    ]
