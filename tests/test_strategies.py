"""The strategy table in model/ (model/studies/strategy_table.py) and its figure
(app/explore/strategy_figure.py): the entries and their settings, the passive curve's R grid,
the road seeds, means and t-intervals (against scipy), the JSON document, bad input, the size
limit, the traces. No simulation: fake outcomes."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy import stats

from app.dashboard.panels.specs import SLIDERS
from app.explore.strategy_figure import strategy_table_spec
from model.limits import MAX_STUDY_SIMULATED_S
from model.params import SuspensionParams
from model.studies.inputs import PASSIVE_CURVE_R_OHM, StudyError
from model.studies.results import summarise
from model.studies.runs import RunOutcome
from model.studies.sampling import road_seeds
from model.studies.strategy_table import (
    PASSIVE_CURVE,
    STRATEGY,
    StrategyTable,
    entries_table,
    table_document,
    table_runs,
)
from model.timedomain.controllers import CONTROLLER_NAMES
from model.timedomain.metrics import METRIC_KEYS

FAST = {"duration_s": 2.0, "n_seeds": 3}


def fake_outcomes(table: StrategyTable, seed: int = 0) -> dict[int, RunOutcome]:
    rng = np.random.default_rng(seed)
    return {
        r.run: RunOutcome(r.run, tuple(float(v) for v in rng.uniform(0.5, 2.0, len(METRIC_KEYS))))
        for r in table.runs()
    }


# ----------------------------------------------------------------------------- entries
def test_entries_are_every_law_the_hybrid_alphas_and_the_passive_curve() -> None:
    table = StrategyTable(**FAST)
    entries = table.entries()
    strategies = [e for e in entries if e.kind == STRATEGY]
    others = [n for n in CONTROLLER_NAMES if n not in ("passive", "hybrid")]
    assert [e.name for e in strategies] == [
        *("passive", "hybrid:alpha=0", "hybrid:alpha=0.2", "hybrid:alpha=0.5", "hybrid:alpha=1"),
        *others,
    ]
    assert {"skyhook", "skyhook-physical", "add", "sh-add", "lqr"} <= set(others)
    assert len(strategies) >= 8
    assert [e.index for e in entries] == list(range(len(entries)))
    base = SuspensionParams()
    passive = strategies[0]
    assert (passive.controller, passive.params) == ("passive", base.replace(R=5.5))
    for e, alpha in zip(strategies[1:5], (0.0, 0.2, 0.5, 1.0), strict=True):
        assert (e.controller, e.params) == ("hybrid", base.replace(alpha=alpha))
        assert e.sim_args() == ["--controller", "hybrid", "--set", f"alpha={alpha!r}"]
    for e in strategies[5:]:
        assert (e.controller, e.params, e.settings) == (e.name, base, ())
    in_paper = {"passive", "hybrid", "skyhook"}  # docs/model.md §3; the others are §3c
    assert all(e.in_paper == (e.controller in in_paper) for e in entries)


def test_the_paper_pemss_is_at_5_5_ohm_whatever_the_base_resistance() -> None:
    table = StrategyTable(base=SuspensionParams(R=2.0, speed=30.0), **FAST)
    passive = table.entries()[0]
    assert passive.params.R == 5.5 and passive.params.speed == 30.0


@pytest.mark.parametrize("points", [10, 12, 17])
def test_the_passive_curve_is_log_spaced_over_the_dashboard_slider(points: int) -> None:
    table = StrategyTable(passive_points=points, **FAST)
    curve = [e for e in table.entries() if e.kind == PASSIVE_CURVE]
    r = np.array([e.params.R for e in curve])
    assert len(r) == points and all(e.controller == "passive" for e in curve)
    slider = next(s for s in SLIDERS if s.name == "R")
    assert (slider.lo * slider.to_si, slider.hi * slider.to_si) == PASSIVE_CURVE_R_OHM
    assert r[0] == pytest.approx(0.5, rel=1e-12) and r[-1] == pytest.approx(30.0, rel=1e-12)
    ratios = r[1:] / r[:-1]
    assert ratios == pytest.approx(np.full(points - 1, 60.0 ** (1.0 / (points - 1))), rel=1e-12)
    assert StrategyTable(**FAST).passive_points == 12  # the default


def test_runs_are_every_entry_on_the_same_seeds_derived_like_studies() -> None:
    table = StrategyTable(root_seed=5, road="d", **FAST)
    runs = table.runs()
    seeds = road_seeds(5, 3)
    assert table.road_seeds() == seeds and table.road == "D"
    assert [r.run for r in runs] == list(range(len(table.entries()) * 3))
    for entry in table.entries():
        mine = [r for r in runs if r.design == entry.index]
        assert [r.seed for r in mine] == list(seeds)
        assert all((r.strategy, r.road, r.params) == (entry.controller, "D", entry.params)
                   for r in mine)  # fmt: skip


# ----------------------------------------------------------------------------- summary
def test_means_and_intervals_are_scipys_t_interval_over_the_seeds() -> None:
    table = StrategyTable(**FAST)
    outcomes = fake_outcomes(table)
    result = summarise(table, table.designs(), table.runs(), outcomes)
    assert result.complete
    for entry in table.entries():
        x = np.array([outcomes[r.run].metrics for r in table.runs() if r.design == entry.index])
        for m in range(len(METRIC_KEYS)):
            lo, hi = stats.t.interval(0.95, 2, loc=x[:, m].mean(), scale=stats.sem(x[:, m]))
            assert result.mean[entry.index, m] == pytest.approx(x[:, m].mean(), rel=1e-14)
            assert result.lo[entry.index, m] == pytest.approx(lo, rel=1e-12)
            assert result.hi[entry.index, m] == pytest.approx(hi, rel=1e-12)


def test_document_structure_with_a_failed_and_a_pending_entry() -> None:
    table = StrategyTable(**FAST)
    runs = table.runs()
    outcomes = fake_outcomes(table)
    outcomes[runs[1].run] = RunOutcome(runs[1].run, (), "FloatingPointError: diverged")
    del outcomes[runs[-1].run]
    result = summarise(table, table.designs(), runs, outcomes)
    doc = json.loads(json.dumps(table_document(result), allow_nan=False))
    names = [e.name for e in table.entries()]
    assert [s["name"] for s in doc["strategies"]] + [p["name"] for p in doc["passive_curve"]] == (
        names
    )
    assert doc["road_seeds"] == list(table.road_seeds()) and doc["n_seeds"] == 3
    assert (doc["road"], doc["speed_m_s"], doc["duration_s"]) == ("C", 20.0, 2.0)
    headline = ("ri_m_s2", "rms_tyre_deflection_m", "energy_capacitor_j", "mean_power_w")
    for entry in [*doc["strategies"], *doc["passive_curve"]]:
        for key in headline:
            assert set(entry[key]) == {"mean", "ci95"}
    first, last = doc["strategies"][0], doc["passive_curve"][-1]
    assert "road seed" in first["error"] and "diverged" in first["error"]
    assert first["ri_m_s2"] == {"mean": None, "ci95": None}
    assert last["error"].startswith("pending") and last["R_ohm"] == pytest.approx(30.0)
    ok = doc["strategies"][1]
    m = METRIC_KEYS.index("ride_index_m_s2")
    assert ok["ri_m_s2"]["mean"] == result.mean[1, m]
    assert ok["ri_m_s2"]["ci95"] == [result.lo[1, m], result.hi[1, m]]
    assert ok["set"] == {"alpha": 0.0} and ok["error"] is None
    rows = entries_table(result)
    assert rows["name"] == names and rows["valid"][:3] == [False, True, True]
    assert math.isnan(result.mean[0, 0]) and rows["ride_index_m_s2_mean"][0] is None
    runs_rows = table_runs(result)
    assert len(runs_rows["entry"]) == len(runs) - 1  # the pending run is not a row
    assert runs_rows["name"][0] == "passive" and runs_rows["strategy"][0] == "passive"


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"road": "Z"}, "a study runs on a synthesised road"),
        ({"road": "bump"}, "a study runs on a synthesised road"),
        ({"duration_s": 1.0}, "duration = 1 s is out of range: allowed ≥ 1.5 s"),
        ({"duration_s": math.nan}, "duration must be finite"),
        ({"n_seeds": 1}, "seeds = 1 is out of range: allowed an integer 2 … 1000"),
        ({"passive_points": 9}, "passive points = 9 is out of range: allowed an integer 10 … 200"),
        ({"root_seed": -1}, "root seed = -1 is out of range"),
        ({"base": SuspensionParams(speed=200.0), "duration_s": 600.0}, "m of road is out of range"),
    ],
)
def test_bad_tables_are_refused_with_the_reason(kwargs: dict, message: str) -> None:
    with pytest.raises(StudyError) as info:
        StrategyTable(**{**FAST, **kwargs})
    assert message in str(info.value)


def test_a_table_above_the_size_limit_is_refused_naming_its_size() -> None:
    n_entries = len(StrategyTable(**FAST).entries())
    seeds = math.ceil(MAX_STUDY_SIMULATED_S / (n_entries * 600.0)) + 1
    with pytest.raises(StudyError) as info:
        StrategyTable(n_seeds=seeds, duration_s=600.0)
    text = str(info.value)
    assert f"{n_entries} designs × {seeds} road seeds × 600 s" in text
    assert f"allowed at most {MAX_STUDY_SIMULATED_S:,.0f} s simulated" in text


# ----------------------------------------------------------------------------- figure
def test_the_figure_is_comfort_against_road_holding_with_interval_bars_and_energy() -> None:
    table = StrategyTable(**FAST)
    outcomes = fake_outcomes(table, seed=7)
    runs = table.runs()
    outcomes[runs[-1].run] = RunOutcome(runs[-1].run, (), "FloatingPointError: diverged")
    result = summarise(table, table.designs(), runs, outcomes)
    spec = strategy_table_spec(result)
    curve, *points = spec["data"]
    assert all(t["name"].startswith("simulation: ") for t in spec["data"])
    assert "passive EMD" in curve["name"] and "0.5–30 Ω" in curve["name"]
    rows = [k for k, e in enumerate(table.entries()) if e.kind == PASSIVE_CURVE][:-1]  # one failed
    ri, td = METRIC_KEYS.index("ride_index_m_s2"), METRIC_KEYS.index("rms_tyre_deflection_m")
    energy = METRIC_KEYS.index("energy_capacitor_j")
    assert curve["y"] == pytest.approx(list(result.mean[rows, ri]))
    assert curve["x"] == pytest.approx(list(result.mean[rows, td] * 1e3))  # mm
    strategies = [k for k, e in enumerate(table.entries()) if e.kind == STRATEGY]
    assert len(points) == len(strategies)
    for trace, k in zip(points, strategies, strict=True):
        assert trace["name"] == f"simulation: {table.entries()[k].label}"
        assert trace["error_y"]["array"] == pytest.approx([result.hi[k, ri] - result.mean[k, ri]])
        assert trace["error_y"]["arrayminus"] == pytest.approx(
            [result.mean[k, ri] - result.lo[k, ri]]
        )
        assert trace["marker"]["color"] == pytest.approx([result.mean[k, energy]])
        assert trace["marker"]["coloraxis"] == "coloraxis"
    assert len({t["marker"]["symbol"] for t in points}) == len(points)
    assert "road holding" in spec["layout"]["xaxis"]["title"]["text"]
    assert "comfort" in spec["layout"]["yaxis"]["title"]["text"]
    assert "no results: passive:R=30" in spec["layout"]["title"]["text"]
    assert spec["layout"]["meta"]["entries"] == [e.name for e in table.entries()]
