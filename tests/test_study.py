"""Design studies in model/: definition and validation, categories (strategy, road), size
limits, sampling, road seeds, intervals, aggregation and tables (model/studies/definition.py,
inputs.py, size.py, sampling.py, runs.py, results.py, objectives.py)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy import stats

from model.limits import LARGE_STUDY_RUNS, LARGE_STUDY_SIMULATED_S, MAX_STUDY_RUNS
from model.params import PARAM_UNITS, SuspensionParams
from model.studies.definition import Study
from model.studies.inputs import ParamRange, StudyError, parse_range
from model.studies.intervals import interval_note, t_interval
from model.studies.objectives import DEFAULT_OBJECTIVES, Objective, ObjectiveError, parse_objectives
from model.studies.results import (
    PENDING,
    design_table,
    run_table,
    summarise,
)
from model.studies.runs import RunOutcome, plan_runs
from model.studies.sampling import ROAD_SEED_LIMIT, grid_points_per_axis, road_seeds
from model.studies.size import StudySize
from model.timedomain.metrics import METRIC_KEYS

ALPHA = ParamRange("alpha", 0.0, 1.0)
KA = ParamRange("ka", 5e4, 2e6, "log")


def study(*ranges: ParamRange, **kwargs) -> Study:
    kwargs.setdefault("duration_s", 2.0)
    return Study(ranges or (ALPHA, KA), **kwargs)


# ----------------------------------------------------------------------------- definition
@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("foo=1:2", "unknown parameter 'foo'; allowed: ms"),
        ("alpha=1:0", "alpha range 1 … 0 is empty"),
        ("alpha=0.5:0.5", "is empty: allowed start < end"),
        ("ka=0:5e5:log", "a log range must start above 0"),
        ("alpha=0:1:cubic", "unknown scale 'cubic'; allowed: linear, log"),
        ("alpha=0", "a range is NAME=LO:HI"),
        ("alpha=a:1", "'a' is not a number"),
        ("alpha=0:inf", "must be finite"),
        ("=0:1", "a range is NAME=LO:HI"),
    ],
)
def test_bad_ranges_are_refused_with_the_reason(text: str, message: str) -> None:
    with pytest.raises(StudyError) as info:
        parse_range(text)
    assert message in str(info.value)


def test_range_text_round_trips() -> None:
    for r in (ALPHA, KA, ParamRange("R_c", 1.2, 5.0)):
        assert parse_range(r.text) == r


@pytest.mark.parametrize(
    ("ranges", "message"),
    [
        (("alpha=0:2",), "alpha = 2 is out of range: allowed 0 ≤ alpha ≤ 1"),
        (("ms=-10:100",), "ms = -10 kg is out of range: allowed > 0"),
        (("ce=-1:5",), "ce = -1 N s/m is out of range"),
        (("R_min=0:3", "R_c=2:4"), "R_min = 0 Ω is out of range: allowed > 0"),
        (("alpha=0:1", "alpha=0:0.5"), "alpha has two ranges"),
    ],
)
def test_ranges_outside_the_allowed_range_are_refused(ranges: tuple[str, ...], message: str):
    with pytest.raises(StudyError) as info:
        study(*(parse_range(t) for t in ranges))
    assert message in str(info.value)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("R_c=1:5", "R_c = 1 Ω is out of range"),  # R_c must stay above R_min = 1.16 Ω
        ("R_c=1.2:5.5", "R_c = 5.5 Ω is out of range"),
        ("R_min=1:3", "R_c = 1.5 Ω is out of range: allowed 3 Ω < R_c"),  # R_c stays 1.5 Ω
    ],
)
def test_coupled_ranges_bind_the_strategies_that_read_them(text: str, message: str) -> None:
    """R_min < R_c < R_max holds for the skyhook laws (they read R_c), not for hybrid or ADD."""
    for strategies in (("skyhook",), ("hybrid", "skyhook-physical")):
        with pytest.raises(StudyError) as info:
            study(parse_range(text), strategies=strategies)
        assert message in str(info.value) and "law reads R_c" in str(info.value)
    s = study(parse_range(text), strategies=("hybrid", "add"))
    designs = s.designs_at(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]))
    assert all(d.valid for d in designs)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"strategy": "bang-bang"}, "unknown controller 'bang-bang'"),
        ({"road": "Z"}, "a study runs on a synthesised road"),
        ({"road": "profile"}, "a study runs on a synthesised road"),
        ({"road": "bump"}, "a study runs on a synthesised road"),
        ({"duration_s": 1.0}, "duration = 1 s is out of range: allowed ≥ 1.5 s"),
        ({"n_seeds": 0}, "seeds = 0 is out of range"),
        ({"samples": 0}, "samples = 0 is out of range: allowed an integer 1 … 100000"),
        ({"samples": 2.5}, "samples = 2.5 is out of range"),
        ({"root_seed": -1}, "root seed = -1 is out of range"),
        ({"sampler": "halton"}, "unknown sampler 'halton'; allowed: sobol, lhs, grid"),
        ({"objectives": ()}, "at least one objective"),
    ],
)
def test_bad_study_entries_are_refused(kwargs: dict, message: str) -> None:
    with pytest.raises(StudyError) as info:
        study(**kwargs)
    assert message in str(info.value)


def test_no_range_is_refused() -> None:
    with pytest.raises(StudyError, match="at least one parameter range"):
        Study(())


def test_coupled_ranges_give_invalid_designs_with_their_reason_never_dropped() -> None:
    # R_min and R_c sampled independently: some combinations break R_min < R_c, which binds
    # the skyhook law (it reads R_c) and not the hybrid law.
    ranges = (parse_range("R_min=0.5:3"), parse_range("R_c=1.2:5"))
    assert all(d.valid for d in study(*ranges, samples=64).designs())
    s = study(*ranges, samples=64, strategy="skyhook")
    designs = s.designs()
    assert [d.index for d in designs] == list(range(64))
    invalid = [d for d in designs if not d.valid]
    assert invalid and len(invalid) < 64
    for d in designs:
        r_min, r_c = d.values
        assert d.valid == (r_min < r_c), d
        if not d.valid:
            assert d.params is None and "R_c" in d.reason and "allowed" in d.reason
    assert len(plan_runs(designs, s.road_seeds())) == (64 - len(invalid)) * s.n_seeds


def test_ignored_parameters_are_named() -> None:
    assert study(ALPHA, parse_range("R_c=1.2:5")).ignored == ("R_c",)
    assert study(ALPHA, KA, strategy="skyhook").ignored == ("alpha",)


# ----------------------------------------------------------------------------- sampling
@pytest.mark.parametrize("sampler", ["sobol", "lhs", "grid"])
def test_samples_lie_in_their_ranges_and_are_reproducible(sampler: str) -> None:
    s = study(ALPHA, KA, samples=50, sampler=sampler)
    designs = s.designs()
    values = np.array([d.values for d in designs])
    assert np.all((values[:, 0] >= 0.0) & (values[:, 0] <= 1.0))
    assert np.all((values[:, 1] >= 5e4) & (values[:, 1] <= 2e6))
    for d in designs:
        assert d.params == SuspensionParams().replace(alpha=d.values[0], ka=d.values[1])
    assert s.designs() == designs
    if sampler != "grid":
        assert len(designs) == 50
        assert study(ALPHA, KA, samples=50, sampler=sampler, root_seed=1).designs() != designs


def test_latin_hypercube_fills_every_stratum_in_log_and_linear_axes() -> None:
    n = 40
    values = np.array([d.values for d in study(ALPHA, KA, samples=n, sampler="lhs").designs()])
    unit_alpha = values[:, 0]
    unit_ka = (np.log(values[:, 1]) - math.log(5e4)) / (math.log(2e6) - math.log(5e4))
    for unit in (unit_alpha, unit_ka):
        strata = np.floor(np.clip(unit, 0, 1 - 1e-12) * n).astype(int)
        assert sorted(strata) == list(range(n))


def test_grid_has_the_end_points_and_at_most_samples_points() -> None:
    assert grid_points_per_axis(256, 2) == 16
    assert grid_points_per_axis(255, 2) == 15
    assert grid_points_per_axis(3, 2) == 1
    designs = study(ALPHA, KA, samples=10, sampler="grid").designs()
    assert len(designs) == 9
    alphas = sorted({d.values[0] for d in designs})
    assert alphas == [0.0, 0.5, 1.0]
    kas = sorted({d.values[1] for d in designs})
    assert kas[0] == pytest.approx(5e4) and kas[-1] == pytest.approx(2e6)
    assert kas[1] == pytest.approx(math.sqrt(5e4 * 2e6))  # log axis: geometric middle
    middle = study(ALPHA, samples=1, sampler="grid").designs()
    assert [d.values for d in middle] == [(0.5,)]


# ----------------------------------------------------------------------------- road seeds
def test_road_seeds_follow_the_documented_seed_sequence() -> None:
    for root in (0, 7, 123456789):
        seeds = road_seeds(root, 20)
        assert len(set(seeds)) == 20
        assert all(isinstance(s, int) and 0 <= s < ROAD_SEED_LIMIT for s in seeds)
        expected = [
            int(np.random.SeedSequence(root, spawn_key=(1, j)).generate_state(16)[0])
            % ROAD_SEED_LIMIT
            for j in range(20)
        ]
        assert list(seeds) == expected  # no collision among these: the first word each
        assert road_seeds(root, 5) == seeds[:5]  # seed j does not depend on N
    assert road_seeds(0, 5) != road_seeds(1, 5)


def test_a_colliding_road_seed_takes_the_next_word(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("model.studies.sampling.ROAD_SEED_LIMIT", 3)
    seeds = road_seeds(0, 3)
    assert sorted(seeds) == [0, 1, 2]


# ----------------------------------------------------------------------------- intervals
def test_t_interval_matches_scipy() -> None:
    rng = np.random.default_rng(3)
    for n in (2, 3, 10):
        x = rng.normal(size=(n, 4)) * [1.0, 10.0, 0.1, 0.0] + 5.0
        mean, lo, hi = t_interval(x)
        for j in range(4):
            if np.std(x[:, j]) == 0:
                assert lo[j] == hi[j] == mean[j]
                continue
            ref = stats.t.interval(0.95, n - 1, loc=x[:, j].mean(), scale=stats.sem(x[:, j]))
            assert lo[j] == pytest.approx(ref[0], rel=1e-12)
            assert hi[j] == pytest.approx(ref[1], rel=1e-12)


def test_one_seed_has_no_interval_and_says_so() -> None:
    mean, lo, hi = t_interval(np.array([[1.0, 2.0]]))
    assert list(mean) == list(lo) == list(hi) == [1.0, 2.0]
    assert "lo = hi = mean" in interval_note(1)
    assert "95 %" in interval_note(10)


# ----------------------------------------------------------------------------- aggregation
def _fake_outcomes(runs, rng) -> dict[int, RunOutcome]:
    return {
        r.run: RunOutcome(r.run, tuple(float(v) for v in rng.uniform(1, 2, len(METRIC_KEYS))))
        for r in runs
    }


def test_summary_means_intervals_reasons_and_pareto() -> None:
    s = study(parse_range("R_min=0.5:3"), parse_range("R_c=1.2:5"), samples=16, n_seeds=3)
    designs = s.designs()
    runs = plan_runs(designs, s.road_seeds())
    outcomes = _fake_outcomes(runs, np.random.default_rng(0))
    failed = runs[4]
    outcomes[failed.run] = RunOutcome(failed.run, (), "FloatingPointError: diverged")
    pending = runs[-1]
    del outcomes[pending.run]
    result = summarise(s, designs, runs, outcomes)
    assert not result.complete and result.n_done == len(runs) - 1
    for k, d in enumerate(designs):
        mine = [r for r in runs if r.design == d.index]
        if not d.valid:
            assert result.reasons[k] == d.reason and np.all(np.isnan(result.mean[k]))
        elif d.index == failed.design:
            assert f"road seed {failed.seed} failed: FloatingPointError" in result.reasons[k]
        elif d.index == pending.design:
            assert result.reasons[k] == PENDING
        else:
            x = np.array([outcomes[r.run].metrics for r in mine])
            assert result.reasons[k] == ""
            np.testing.assert_allclose(result.mean[k], x.mean(axis=0), rtol=1e-14)
            assert np.all(result.lo[k] <= result.mean[k]) and np.all(result.mean[k] <= result.hi[k])
    assert not np.any(result.pareto & ~result.has_result)
    assert result.pareto.any()


def test_tables_have_the_documented_columns_in_order() -> None:
    s = study(ALPHA, KA, samples=4, n_seeds=2)
    designs = s.designs()
    runs = plan_runs(designs, s.road_seeds())
    result = summarise(s, designs, runs, _fake_outcomes(runs, np.random.default_rng(1)))
    table = design_table(result)
    metric_columns = [f"{k}_{x}" for k in METRIC_KEYS for x in ("mean", "lo", "hi")]
    assert list(table) == [
        *("design", "strategy", "road", "alpha", "ka", "valid", "reason"),
        *metric_columns,
        "pareto",
    ]
    assert table["design"] == [0, 1, 2, 3]
    assert table["pareto"] == [bool(p) for p in result.pareto]
    assert "generation" in design_table(result, generations=True)
    runs_table = run_table(result)
    columns = ["design", "strategy", "road", "seed", *PARAM_UNITS, "error", *METRIC_KEYS]
    assert list(runs_table) == columns
    assert set(runs_table["strategy"]) == {"hybrid"} and set(runs_table["road"]) == {"C"}
    assert runs_table["design"] == [0, 0, 1, 1, 2, 2, 3, 3]
    assert runs_table["seed"] == list(s.road_seeds()) * 4


# ----------------------------------------------------------------------------- objectives
def test_objectives_parse_and_refuse_bad_lists() -> None:
    default = (Objective("ri"), Objective("mst"), Objective("mtd"), Objective("energy", True))
    assert default == DEFAULT_OBJECTIVES
    assert parse_objectives(" mst , -ri ") == (Objective("mst"), Objective("ri", True))
    for bad, message in (
        ("", "no objective given"),
        ("ri,,mtd", "empty name"),
        ("ri,comfort", "unknown objective 'comfort'; allowed: ri, mst, mtd, rms_mst, rms_mtd"),
        ("ri,-ri", "ri given twice"),
    ):
        with pytest.raises(ObjectiveError) as info:
            parse_objectives(bad)
        assert message in str(info.value)
    every = "ri,mst,mtd,rms_mst,rms_mtd,energy,power"
    assert all(o.key in METRIC_KEYS for o in parse_objectives(every))


# ----------------------------------------------------------------------------- categories
def test_every_point_runs_under_every_category_in_category_order() -> None:
    s = study(ALPHA, KA, samples=5, strategies=("hybrid", "skyhook", "add"), roads=("C", "d"))
    assert s.strategies == ("hybrid", "skyhook", "add") and s.roads == ("C", "D")
    assert s.strategy == "hybrid" and s.road == "C"
    again = dataclasses.replace(s, strategies=("add", "hybrid"))  # its strategy is one of them
    assert (again.strategies, again.strategy) == (("add", "hybrid"), "add")
    assert s.categories == tuple((a, r) for a in s.strategies for r in ("C", "D"))
    designs = s.designs()
    assert [d.index for d in designs] == list(range(30))
    one = study(ALPHA, KA, samples=5).designs()  # the same points as a one-law study
    for c, (strategy, road) in enumerate(s.categories):
        block = designs[5 * c : 5 * c + 5]
        assert {(d.strategy, d.road) for d in block} == {(strategy, road)}
        assert [d.values for d in block] == [d.values for d in one]
    runs = plan_runs(designs, s.road_seeds())
    assert len(runs) == 30 * s.n_seeds
    assert all((r.strategy, r.road) == (designs[r.design].strategy, designs[r.design].road)
               for r in runs)  # fmt: skip
    assert s.size().designs == 30 and s.size(generations=4).runs == 4 * 30 * s.n_seeds


def test_a_search_point_maps_its_category_coordinates_onto_equal_bins() -> None:
    s = study(ALPHA, samples=4, strategies=("hybrid", "skyhook", "add"), roads=("C", "D"))
    assert s.n_variables == 3 and study(ALPHA).n_variables == 1
    points = s.search_points()
    assert points.shape == (24, 3)
    assert s.designs_at(points) == s.designs()
    cases = [(0.0, 0.0, "hybrid", "C"), (0.333, 0.49, "hybrid", "C"), (0.334, 0.5, "skyhook", "D")]
    cases += [(0.6667, 1.0, "add", "D"), (1.0, 0.0, "add", "C")]
    for u_law, u_road, law, road in cases:
        (d,) = s.designs_at(np.array([[0.5, u_law, u_road]]))
        assert (d.strategy, d.road, d.values) == (law, road, (0.5,))
    with pytest.raises(StudyError, match="points have 1 coordinates for 3"):
        s.designs_at(np.array([[0.5]]))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"strategies": ("hybrid", "hybrid")}, "strategy hybrid given twice"),
        ({"strategies": ("hybrid", "bang")}, "unknown controller 'bang'"),
        ({"roads": ("C", "c")}, "a road class is given twice"),
        ({"roads": ("C", "bump")}, "a study runs on a synthesised road"),
        ({"strategy": "skyhook", "strategies": ("hybrid", "add")}, "'skyhook' is not one of"),
    ],
)
def test_bad_category_lists_are_refused(kwargs: dict, message: str) -> None:
    with pytest.raises(StudyError) as info:
        study(**kwargs)
    assert message in str(info.value)


def test_ignored_parameters_are_named_per_strategy() -> None:
    s = study(ALPHA, parse_range("R_c=1.2:5"), strategies=("hybrid", "skyhook", "passive"))
    assert s.ignored_by("hybrid") == ("R_c",)
    assert s.ignored_by("skyhook") == ("alpha",)
    assert s.ignored_by("passive") == ("alpha", "R_c")
    assert s.ignored == ("alpha", "R_c")


def test_tables_carry_each_designs_strategy_and_road() -> None:
    s = study(ALPHA, samples=2, n_seeds=2, strategies=("passive", "lqr"), roads=("B", "E"))
    designs = s.designs()
    runs = plan_runs(designs, s.road_seeds())
    result = summarise(s, designs, runs, _fake_outcomes(runs, np.random.default_rng(4)))
    table = design_table(result)
    assert table["strategy"] == ["passive"] * 4 + ["lqr"] * 4
    assert table["road"] == ["B", "B", "E", "E"] * 2
    rows = run_table(result)
    assert rows["strategy"] == [designs[d].strategy for d in rows["design"]]
    assert rows["road"] == [designs[d].road for d in rows["design"]]


# ----------------------------------------------------------------------------- size
def test_study_size_is_designs_seeds_duration_and_the_limits_apply() -> None:
    s = study(ALPHA, KA, samples=100, n_seeds=5, duration_s=4.0, strategies=("hybrid", "add"))
    size = s.size()
    assert (size.designs, size.seeds, size.duration_s) == (200, 5, 4.0)
    assert (size.runs, size.simulated_s) == (1000, 4000.0) and not size.large
    assert size.refusal == ""
    large = StudySize(LARGE_STUDY_RUNS // 10 + 1, 10, 1.5)
    assert large.large and not large.refusal  # over the run count, under the time limit
    slow = StudySize(1, 10, LARGE_STUDY_SIMULATED_S / 10 + 1)
    assert slow.large and not slow.refusal
    over = StudySize(MAX_STUDY_RUNS // 100 + 1, 100, 1.5)
    assert over.refusal.startswith("the study is too large: ")
    assert f"{over.designs} designs × 100 road seeds × 1.5 s" in over.refusal
    assert f"{MAX_STUDY_RUNS} runs" in over.refusal
    assert StudySize(10, 10, 1e5 + 1).refusal  # the simulated time
    with pytest.raises(StudyError, match=r"too large: 100000 designs × 1000 road seeds × 10 s"):
        study(ALPHA, samples=100_000, n_seeds=1000, duration_s=10.0)
