"""Dashboard data without a browser: the Paper tab's shared data, figure conditions, the
time-series CSV of a reduced run."""

from __future__ import annotations

import csv
import io
import threading
import time

import numpy as np
import pytest

from app.dashboard.compute.pipeline import compute_time
from app.dashboard.panels.controls import InputError, check_control_ranges
from app.dashboard.panels.files import series_file
from app.dashboard.sidetabs.paper import FIGURE_BUTTONS, FIGURE_SCENARIOS
from app.paper.data import PaperData, PaperResults
from app.paper.figures import FIGURE_TITLES
from model.paper.experiments import plan
from model.params import SuspensionParams
from model.scenario import DEFAULT_DURATION_S, Scenario
from model.timedomain.timeseries import OUT_COLUMNS


def _fake(delay_s: float = 0.0, fail: bool = False):
    def compute(quick: bool) -> PaperResults:
        time.sleep(delay_s)
        if fail:
            raise RuntimeError("boom")
        return PaperResults(figures={}, claims=(), claims_markdown="table", elapsed_s=0.0)

    return compute


def test_paper_data_never_blocks_and_notifies_once_ready() -> None:
    after = threading.Event()
    data = PaperData(after=after, compute=_fake(0.05))
    data.start()
    calls: list[str] = []
    data.subscribe(lambda: calls.append("a"))
    cancel_b = data.subscribe(lambda: calls.append("b"))
    cancel_b()
    assert data.get() is None and not data.ready  # waits for the warm-up event
    after.set()
    assert data.wait(5.0) is not None
    assert calls == ["a"]
    data.subscribe(lambda: calls.append("c"))  # already ready: called at once
    assert calls == ["a", "c"]
    assert data.error is None


def test_paper_data_failure_is_reported_not_raised(caplog: pytest.LogCaptureFixture) -> None:
    data = PaperData(compute=_fake(fail=True))
    data.start()
    assert data.wait(5.0) is None
    assert data.ready and "boom" in (data.error or "")
    assert "computing the paper's figures failed" in caplog.text


def test_every_button_has_a_figure_and_conditions_that_fit_the_controls() -> None:
    assert set(FIGURE_BUTTONS.values()) == set(FIGURE_TITLES) == set(FIGURE_SCENARIOS)
    for label, key in FIGURE_BUTTONS.items():
        assert FIGURE_TITLES[key].startswith(label + " "), (label, key)
        cond = FIGURE_SCENARIOS[key].scenario
        check_control_ranges(cond.params)
        assert cond.params.speed == pytest.approx(72 / 3.6)
    assert FIGURE_SCENARIOS["fig07"].scenario.params.R == 5.5
    assert FIGURE_SCENARIOS["fig04"].scenario.params.Li == 0.002
    assert FIGURE_SCENARIOS["fig13"].scenario.params.alpha == 0.2
    assert FIGURE_SCENARIOS["fig17"].scenario.params.alpha == 1.0
    assert {FIGURE_SCENARIOS[k].scenario.road for k in ("fig13", "fig16", "fig18")} == {"C"}


def test_control_ranges_reject_values_outside_the_sliders() -> None:
    with pytest.raises(InputError, match=r"R \[Ω\] = 40 is out of range"):
        check_control_ranges(SuspensionParams(R=40.0))
    with pytest.raises(InputError, match="R_c"):
        check_control_ranges(SuspensionParams(R_c=1.165))


def test_paper_results_come_from_the_computed_data(quick_paper: PaperResults) -> None:
    results = quick_paper  # compute_paper_results(quick=True), once per session
    assert set(results.figures) == set(FIGURE_TITLES)
    for key, fig in results.figures.items():
        spec = fig.spec
        assert spec["layout"]["meta"] == {"kind": "paper", "key": key}
        assert spec["layout"]["title"]["text"] == FIGURE_TITLES[key]
        assert spec["data"], key
    assert [c.key for c in results.claims] == [f"C{k}" for k in range(1, 11)]
    for claim in results.claims:  # the table shows the verdicts and numbers of evaluate_claims
        assert f"| {claim.key} |" in results.claims_markdown
        assert claim.evidence.replace("|", "\\|") in results.claims_markdown
    parts = [p for c in results.claims for p in c.parts]
    for p in parts:  # and the verdict of every part at every speed it is judged at
        evidence = p.evidence.replace("|", "\\|")
        row = f"| **{p.verdict}** | {p.per_speed or '—'} | {evidence} |"
        assert row in results.claims_markdown, (p.key, p.part)
    timed = [p for p in parts if p.statistic]
    assert len(timed) >= 10 and all(len(p.strata) == 4 for p in timed)
    assert "v3" in results.claims_markdown.split("Verdict rule", 1)[1][:40]
    runs = results.tables["runs"]  # the tables the figures and claims were built from
    assert len(runs["config"]) == plan(True).n_time_runs


def test_reduced_run_keeps_the_final_sample_and_writes_the_cli_columns() -> None:
    out = compute_time(Scenario(controller="hybrid", road="C", seed=0))
    assert out is not None
    run = out.run.series
    assert run.time_s[-1] == pytest.approx(DEFAULT_DURATION_S)
    assert run.capacitor_v[-1] == out.run.metrics.capacitor_voltage_final_v
    assert np.all(np.diff(run.time_s) > 0)
    name, data = series_file(out.run)  # what "Download time series (CSV)" sends
    assert name == "emd-lab-SAEMSS-A-time-series.csv"
    rows = list(csv.reader(io.StringIO(data.decode())))
    assert rows[0] == list(OUT_COLUMNS)
    assert len(rows) == run.time_s.size + 1
    assert float(rows[-1][OUT_COLUMNS.index("capacitor_v")]) == pytest.approx(
        run.capacitor_v[-1], rel=1e-8
    )
