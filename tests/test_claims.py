"""The verdict rule of the claims (model/paper/) on data whose answer is known, and the
agreement of the quick and the full reproduction.

* the intervals against independent routes (Wilson bounds as the roots of their quadratic,
  the t-interval from the textbook formula with tabulated quantiles, Spearman's ρ from average
  ranks written out here);
* the rule's truth tables (case sides, a part at a speed, "least among", speeds combined);
* frequency claims on synthetic sweeps with a known turning point and a known L_i spread;
* time claims on synthetic runs with known effects per speed (each speed its own stratum);
* ``plan(quick=True)`` reaches the same verdict on every part as ``plan(quick=False)``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from model.paper.cases import Case, fact_case, least_favourable, paired_case
from model.paper.claims import claim_parts, evaluate_claims
from model.paper.claims_frequency import frequency_claims
from model.paper.claims_time import time_claims
from model.paper.configurations import (
    ALPHA_CONFIGS,
    CONFIGS,
    CONFIGURATIONS,
    PAPER_CONFIGS,
    PHYSICAL_SKYHOOK,
    SKYHOOK_CONFIGS,
)
from model.paper.experiments import RUN_COLUMNS, Table, paper_tables, plan
from model.paper.statistics import (
    Interval,
    log_ratios,
    ratio_interval,
    spearman_per_road,
    t_interval,
    wilson_interval,
)
from model.paper.verdicts import (
    CLAIM_SIDE,
    FAILS,
    HOLDS,
    OPEN,
    OTHER_SIDE,
    PARTLY,
    UNDECIDED,
    Claim,
    ClaimPart,
    combine,
    combine_least,
    combine_verdicts,
    make_part,
)
from model.timedomain.laws.registry import CONTROLLER_NAMES

Z = 1.959963984540054
T975 = {9: 2.262157163, 11: 2.200985160, 24: 2.063898562, 36: 2.028094001, 39: 2.022690901}
"""Student-t 97.5 % quantiles by degrees of freedom (printed tables)."""


@pytest.mark.parametrize(("k", "n"), [(0, 10), (5, 10), (81, 263), (160, 160), (1, 40)])
def test_wilson_interval_solves_its_quadratic(k: int, n: int) -> None:
    share = wilson_interval(k, n)
    p = k / n
    roots = np.sort(np.roots([1 + Z * Z / n, -(2 * p + Z * Z / n), p * p]).real)
    assert share.estimate == pytest.approx(p)
    assert share.low == pytest.approx(max(roots[0], 0.0), abs=1e-12)
    assert share.high == pytest.approx(min(roots[1], 1.0), abs=1e-12)
    assert share.low <= p <= share.high


def test_wilson_interval_textbook_value_and_bad_counts() -> None:
    share = wilson_interval(5, 10)  # p = 0.5, n = 10: 0.2366 … 0.7634
    assert (share.low, share.high) == pytest.approx((0.2366, 0.7634), abs=1e-4)
    with pytest.raises(ValueError, match="0 ≤ k ≤ n"):
        wilson_interval(11, 10)


@pytest.mark.parametrize("n", [10, 12, 25, 37, 40])
def test_t_interval_is_the_textbook_formula(n: int) -> None:
    x = np.random.default_rng(n).normal(0.3, 2.0, n)
    mean = sum(x) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in x) / (n - 1))
    half = T975[n - 1] * sd / math.sqrt(n)
    got = t_interval(x)
    assert (got.low, got.high) == pytest.approx((mean - half, mean + half), rel=1e-8)
    assert got.estimate == pytest.approx(mean) and got.n == n


def test_t_interval_edge_cases() -> None:
    assert t_interval([1.0]).low == -math.inf  # one value decides nothing
    flat = t_interval([0.5] * 6)
    assert (flat.estimate, flat.low, flat.high) == (0.5, 0.5, 0.5)  # no spread: the point
    with pytest.raises(ValueError, match="finite"):
        t_interval([1.0, math.nan, 2.0])


def test_log_ratio_is_symmetric_and_reported_as_a_ratio() -> None:
    rng = np.random.default_rng(3)
    x, y = rng.uniform(1, 2, 25), rng.uniform(1, 2, 25)
    d = log_ratios(x, y)
    np.testing.assert_allclose(d, -log_ratios(y, x), rtol=0, atol=1e-15)
    forward, back = ratio_interval(t_interval(d)), ratio_interval(t_interval(-d))
    geometric = math.exp(sum(math.log(a / b) for a, b in zip(x, y, strict=True)) / 25) - 1
    assert forward.estimate == pytest.approx(geometric, rel=1e-12)
    # the ratio y/x − 1 is 1/(1 + r) − 1 of the ratio x/y − 1, bounds swapped
    assert back.estimate == pytest.approx(1 / (1 + forward.estimate) - 1, rel=1e-12)
    assert back.low == pytest.approx(1 / (1 + forward.high) - 1, rel=1e-12)
    with pytest.raises(ValueError, match="positive finite"):
        log_ratios([1.0, 0.0], [1.0, 1.0])
    with pytest.raises(ValueError, match="differ in number"):
        log_ratios([1.0, 2.0], [1.0])


def _average_ranks(v: list[float]) -> list[float]:
    """Ranks 1 … n, tied values sharing the mean of their positions."""
    order = sorted(range(len(v)), key=lambda i: v[i])
    ranks = [0.0] * len(v)
    i = 0
    while i < len(v):
        j = i
        while j + 1 < len(v) and v[order[j + 1]] == v[order[i]]:
            j += 1
        for k in range(i, j + 1):
            ranks[order[k]] = (i + j) / 2 + 1
        i = j + 1
    return ranks


def _pearson(a: list[float], b: list[float]) -> float:
    ma, mb = sum(a) / len(a), sum(b) / len(b)
    num = sum((p - ma) * (q - mb) for p, q in zip(a, b, strict=True))
    return num / math.sqrt(sum((p - ma) ** 2 for p in a) * sum((q - mb) ** 2 for q in b))


def test_spearman_averages_ties() -> None:
    current = np.array([[1.0, 2.0], [2.0, 2.0], [2.0, 1.0], [3.0, 4.0], [5.0, 3.0]])
    ri = np.array([[4.0, 1.0], [3.0, 1.0], [3.0, 2.0], [1.0, 2.0], [0.5, 5.0]])
    got = spearman_per_road(current, ri)
    for k in range(2):
        a, b = _average_ranks(current[:, k].tolist()), _average_ranks(ri[:, k].tolist())
        assert got[k] == pytest.approx(_pearson(a, b), abs=1e-12)
    assert got[0] < -0.9  # ties averaged: −1 would need strict ranks
    with pytest.raises(ValueError, match="undefined on road 1"):
        spearman_per_road(current, np.array([[float(k), 2.0] for k in range(5)]))


def test_interval_sides() -> None:
    below, above, across = Interval(-2, -3, -1, 9), Interval(2, 1, 3, 9), Interval(0, -1, 1, 9)
    assert below.side(claim_below=True) == CLAIM_SIDE
    assert below.side(claim_below=False) == OTHER_SIDE
    assert above.side(claim_below=False) == CLAIM_SIDE
    assert above.side(claim_below=True) == OTHER_SIDE
    assert across.side(claim_below=True) == across.side(claim_below=False) == OPEN


def test_verdict_rule_truth_tables() -> None:
    c, o, u = CLAIM_SIDE, OTHER_SIDE, OPEN
    assert combine([c, c, c]) == HOLDS
    assert combine([o, o]) == FAILS
    assert combine([c, o]) == combine([c, u]) == combine([c, o, u]) == PARTLY
    assert combine([o, u]) == combine([u]) == UNDECIDED
    # "least among": one other α decidedly lower is enough to fail
    assert combine_least([c, c, c]) == HOLDS
    assert combine_least([c, c, o]) == combine_least([u, o]) == FAILS
    assert combine_least([c, u]) == combine_least([u]) == UNDECIDED
    # speeds (or parts) combined
    assert combine_verdicts([HOLDS] * 4) == HOLDS
    assert combine_verdicts([FAILS] * 4) == FAILS
    assert combine_verdicts([HOLDS, FAILS]) == combine_verdicts([PARTLY, FAILS]) == PARTLY
    assert combine_verdicts([FAILS, UNDECIDED]) == combine_verdicts([UNDECIDED]) == UNDECIDED
    part = {
        v: make_part("C0", v, "s", [fact_case("x", v == HOLDS, "t")], "b") for v in (HOLDS, FAILS)
    }
    assert part[HOLDS].verdict == HOLDS and part[FAILS].verdict == FAILS
    assert Claim("C0", "t", (part[HOLDS], part[HOLDS])).verdict == HOLDS
    assert Claim("C0", "t", (part[FAILS], part[FAILS])).verdict == FAILS
    assert Claim("C0", "t", (part[HOLDS], part[FAILS])).verdict == PARTLY


def _case(label: str, low: float, high: float, claim_lower: bool) -> Case:
    effect = Interval((low + high) / 2, low, high, 10)
    return Case(label, effect.side(claim_lower), label, effect, None, claim_lower)


def test_least_favourable_case() -> None:
    # claim "lower": a decided case against it beats a wider open one
    cases = [_case("a", -3, -1, True), _case("b", -1, 4, True), _case("c", 0.5, 1.5, True)]
    assert least_favourable(cases).label == "c"
    # none against: the one reaching farthest up
    cases = [_case("a", -3, -1, True), _case("b", -2, -0.5, True), _case("c", -1, 0.5, True)]
    assert least_favourable(cases).label == "c"
    # claim "higher" (oriented): the case whose lower bound is lowest
    cases = [_case("a", 1, 3, False), _case("b", 0.2, 5, False), _case("c", 2, 2.5, False)]
    assert least_favourable(cases).label == "b"


# --------------------------------------------------------------------- frequency claims


def _sweep(x_col: str, x: np.ndarray, cols: dict[str, np.ndarray]) -> Table:
    speeds = np.array([10.0, 20.0, 30.0, 40.0])
    out: Table = {x_col: np.tile(x, speeds.size), "speed_m_s": np.repeat(speeds, x.size)}
    for name, y in cols.items():  # every output scales with v^1.1 like the Eq. 11 road
        out[name] = np.concatenate([y * (v / 10.0) ** 1.1 for v in speeds])
    return out


def _synthetic_sweeps(r_turn: float, li_pass: float) -> tuple[Table, Table]:
    r = np.geomspace(0.5, 30.0, 300)
    u = np.log(r / r_turn)
    sweep_r = _sweep("R_ohm", r, {
        "ride_index_m_s2": 1.0 + 0.1 * np.log(r / 5.5) ** 2,  # least RI at 5.5 Ω
        "max_psd_suspension_travel": r**2,  # rises with R everywhere
        "max_psd_tyre_deflection": 1.0 + u * u,  # falls below r_turn, rises above
    })  # fmt: skip
    li = np.geomspace(0.5e-3, 50e-3, 200)
    slope = 0.05 / math.log(li_pass / 0.5e-3)  # RI = 1 + slope·ln(L/0.5 mH): 5 % at li_pass
    sweep_li = _sweep("Li_h", li, {
        "ride_index_m_s2": 1.0 + slope * np.log(li / 0.5e-3),
        "max_psd_suspension_travel": np.ones_like(li),
        "max_psd_tyre_deflection": np.ones_like(li),
    })  # fmt: skip
    return sweep_r, sweep_li


def _parts(claims: list[Claim]) -> dict[tuple[str, str], ClaimPart]:
    return {(p.key, p.part): p for p in claim_parts(claims)}


@pytest.mark.parametrize(("r_turn", "li_pass"), [(1.25, 16.0e-3), (3.0, 7.0e-3)])
def test_frequency_claims_on_known_sweeps(r_turn: float, li_pass: float) -> None:
    parts = _parts(frequency_claims(*_synthetic_sweeps(r_turn, li_pass)))
    assert parts[("C1", "")].verdict == HOLDS
    assert "least RI at R = 5.5 Ω, RI(5.5 Ω) +0.00 % above it at every speed" in (
        parts[("C1", "")].evidence
    )
    assert parts[("C2", "G_Zsu with R")].verdict == HOLDS
    assert parts[("C2", "G_Zug with R")].verdict == FAILS  # falls over 1 Ω … r_turn
    assert [s.speed_m_s for s in parts[("C2", "G_Zug with R")].strata] == [10, 20, 30, 40]
    assert parts[("C2", "G_Zug with R")].per_speed.count("does not hold") == 4
    for key in (("C2", "G_Zsu with v"), ("C2", "G_Zug with v"), ("C3", "")):
        assert parts[key].verdict == HOLDS
        assert parts[key].strata == ()  # cases are speed steps, not speeds
    breaks = parts[("C2", "G_Zug with R")].breaks
    turn = float(breaks.split("below ")[1].split(" Ω")[0])
    assert turn == pytest.approx(r_turn, rel=0.01)
    passes = float(parts[("C4", "")].breaks.split("above ")[1].split(" mH")[0]) * 1e-3
    assert passes == pytest.approx(li_pass, rel=2e-3)
    # only RI depends on L_i here: below 10 mH it alone breaks the 5 % rule
    assert parts[("C4", "")].verdict == (HOLDS if li_pass > 10e-3 else PARTLY)


def test_a_turning_point_outside_the_range_keeps_the_claim() -> None:
    parts = _parts(frequency_claims(*_synthetic_sweeps(0.8, 16e-3)))
    assert parts[("C2", "G_Zug with R")].verdict == HOLDS  # falls only below 0.8 Ω < 1 Ω
    assert "below 0.8" in parts[("C2", "G_Zug with R")].breaks


# -------------------------------------------------------------------------- time claims

SPEEDS = (10.0, 20.0, 30.0, 40.0)
BASE = {"ride_index_m_s2": 1.0, "mst_m": 0.05, "mtd_m": 0.01, "capacitor_voltage_final_v": 5.0,
        "current_rms_a": 2.0, "energy_mechanical_in_j": 9.0, "energy_resistor_j": 6.0,
        "energy_capacitor_j": 3.0}  # fmt: skip


def _effect(effect: dict[str, float | dict[float, float]], config: str, speed: float) -> float:
    e = effect.get(config, 0.0)
    return e[speed] if isinstance(e, dict) else e


def _runs(
    effect: dict[str, float | dict[float, float]],
    seeds: dict[float, range] | None = None,
    current: dict[float, list[float]] | None = None,
) -> Table:
    """Every metric of config c on a road = PEMSS's × exp(effect[c] + w), with the wiggle
    w = ±0.01 (1 + 0.1 k) alternating over the seeds (mean exactly 0 over an even number), so
    the mean log ratio of two configurations is exactly the difference of their effects.
    ``effect[c]`` is a number or {speed: number}; ``seeds`` the seeds of each speed (12 by
    default); ``current`` the current r.m.s. of the configurations per speed (default rising
    with the configuration's index)."""
    rows: dict[str, list] = {k: [] for k in RUN_COLUMNS}
    for speed in SPEEDS:
        for j, seed in enumerate((seeds or {}).get(speed, range(12))):
            for k, config in enumerate(CONFIGS):
                wiggle = 0.0 if config == "PEMSS" else 0.01 * (1 + 0.1 * k) * (-1) ** j
                factor = math.exp(_effect(effect, config, speed) + wiggle) * (1 + 0.1 * j) * speed
                values = {"road": "C", "speed_m_s": speed, "seed": seed, "config": config,
                          "alpha": math.nan}  # fmt: skip
                values |= {m: v * factor for m, v in BASE.items()}
                cur = (current or {}).get(speed)
                values["current_rms_a"] = (
                    BASE["current_rms_a"] * (1 + 0.05 * k) if cur is None else cur[k]
                )
                for col in RUN_COLUMNS:
                    rows[col].append(values[col])
    return {k: np.asarray(v) for k, v in rows.items()}


def test_each_speed_is_its_own_stratum() -> None:
    """The semi-active laws lower RI by 10 % at 36–108 km/h and raise it by 10 % at 144:
    three speeds hold, one fails decidedly, the part is partly true and names them."""
    semi = {c: {10.0: -0.1, 20.0: -0.1, 30.0: -0.1, 40.0: 0.1} for c in CONFIGS if c != "PEMSS"}
    parts = _parts(time_claims(_runs(semi)))
    ri = parts[("C5", "RI")]
    assert [s.verdict for s in ri.strata] == [HOLDS, HOLDS, HOLDS, FAILS]
    assert ri.verdict == PARTLY
    assert ri.per_speed == "36 km/h holds · 72 km/h holds · 108 km/h holds · 144 km/h does not hold"
    assert ri.breaks == "at 144 km/h against the claim: every case"
    for s in ri.strata:  # n = the roads of that speed, the known ratio exactly
        assert s.n_roads == 12
        for case in s.cases:
            assert case.effect is not None and case.effect.n == 12
            assert case.effect.estimate == pytest.approx(
                math.expm1(-0.1 if s.speed_m_s < 40 else 0.1), rel=1e-9
            )


def test_n_is_the_number_of_roads_at_each_speed() -> None:
    """Different seeds (and numbers of them) at each speed: n follows the speed's roads."""
    seeds = {10.0: range(12), 20.0: range(100, 114), 30.0: range(200, 210), 40.0: range(12)}
    parts = _parts(time_claims(_runs({c: -0.1 for c in CONFIGS if c != "PEMSS"}, seeds)))
    for part in parts.values():
        assert [s.n_roads for s in part.strata] == [12, 14, 10, 12]
        assert all(
            c.effect is not None and c.effect.n == s.n_roads for s in part.strata for c in s.cases
        )
    assert parts[("C5", "MTD")].verdict == HOLDS


def test_an_interval_matches_the_textbook_at_one_speed() -> None:
    runs = _runs({"A alpha=0.0": 0.03})
    part = _parts(time_claims(runs))[("C5", "MST")]
    case = next(c for c in part.strata[1].cases if c.label == "α = 0")
    sel = runs["speed_m_s"] == 20.0
    x = runs["mst_m"][sel & (runs["config"] == "A alpha=0.0")]
    y = runs["mst_m"][sel & (runs["config"] == "PEMSS")]
    d = [math.log(a / b) for a, b in zip(x, y, strict=True)]
    mean = sum(d) / len(d)
    half = T975[11] * math.sqrt(sum((v - mean) ** 2 for v in d) / 11) / math.sqrt(12)
    assert case.effect is not None
    got = (case.effect.estimate, case.effect.low, case.effect.high)
    assert got == pytest.approx(
        tuple(math.expm1(v) for v in (mean, mean - half, mean + half)), rel=1e-9
    )
    assert case.decision == OTHER_SIDE  # +3 % MST against "lower"


def test_least_among_fails_as_soon_as_one_alpha_is_lower() -> None:
    """C8 MST at α = 0: lowest at 36 and 72 km/h; α = 1 decidedly lower at 108 km/h (the others
    higher); α = 1 equal to α = 0 at 144 km/h (open)."""
    effect: dict[str, float | dict[float, float]] = {a: 0.05 for a in ALPHA_CONFIGS}
    effect["A alpha=0.0"] = 0.0
    effect["A alpha=1.0"] = {10.0: 0.05, 20.0: 0.05, 30.0: -0.05, 40.0: 0.0}
    part = _parts(time_claims(_runs(effect)))[("C8", "least MST at α = 0")]
    assert [s.verdict for s in part.strata] == [HOLDS, HOLDS, FAILS, UNDECIDED]
    assert part.verdict == PARTLY
    assert part.strata[2].deciding is not None and part.strata[2].deciding.label == "vs α = 1"
    assert "at 108 km/h against the claim: vs α = 1" in part.breaks
    assert "at 144 km/h open: vs α = 1" in part.breaks
    # under v2's rule (some cases on the claim's side) 108 km/h would have been "partly"
    assert combine(c.decision for c in part.strata[2].cases) == PARTLY


def test_no_effect_is_undecided_and_a_sure_one_decided() -> None:
    none = _parts(time_claims(_runs({})))
    assert none[("C5", "MTD")].verdict == UNDECIDED
    assert all(c.decision == OPEN for c in none[("C5", "MTD")].cases)
    sure = _parts(time_claims(_runs({c: -0.3 for c in CONFIGS if c != "PEMSS"})))
    assert sure[("C5", "MTD")].verdict == HOLDS
    assert sure[("C6", "")].verdict == FAILS  # lower E than the PEMSS on every road
    assert sure[("C6", "")].per_speed.count("does not hold") == 4


def test_c10_per_speed_with_tied_ranks() -> None:
    """Current falls with the index at 36/72 km/h (ρ = −1 with RI rising), rises at 108/144;
    two configurations share a current value (an average rank)."""
    n = len(PAPER_CONFIGS)
    effect: dict[str, float | dict[float, float]] = {c: 0.05 * k for k, c in enumerate(CONFIGS)}
    falling = [float(n - k) for k in range(len(CONFIGS))]
    rising = [1.0, 1.0, *(float(k) for k in range(2, len(CONFIGS)))]  # a tie
    runs = _runs(effect, current={10.0: falling, 20.0: falling, 30.0: rising, 40.0: rising})
    part = _parts(time_claims(runs))[("C10", "")]
    assert [s.verdict for s in part.strata] == [HOLDS, HOLDS, FAILS, FAILS]
    ri_ranks = _average_ranks([0.05 * k for k in range(n)])  # RI rises with the index, per road
    expected = _pearson(_average_ranks(rising[:n]), ri_ranks)
    assert part.strata[2].cases[0].effect is not None
    assert part.strata[2].cases[0].effect.estimate == pytest.approx(expected, abs=1e-12)
    assert part.strata[0].cases[0].effect is not None
    assert part.strata[0].cases[0].effect.estimate == pytest.approx(-1.0, abs=1e-12)


def test_bad_runs_are_refused_with_a_message() -> None:
    runs = _runs({})
    runs["mtd_m"][3] = 0.0
    with pytest.raises(ValueError, match=r"C5 MTD at 36 km/h, column mtd_m: .*positive finite"):
        time_claims(runs)
    twice = {k: np.concatenate([v, v[:1]]) for k, v in _runs({}).items()}
    with pytest.raises(ValueError, match="more than once"):
        time_claims(twice)
    alone = {k: v[_runs({})["config"] == "PEMSS"] for k, v in _runs({}).items()}
    with pytest.raises(ValueError, match="no road has a run of every configuration"):
        time_claims(alone)


def test_c7_and_c9_are_judged_with_each_skyhook_law() -> None:
    assert {c.controller for c in CONFIGURATIONS} <= set(CONTROLLER_NAMES)
    assert PHYSICAL_SKYHOOK in {c.controller for c in CONFIGURATIONS}
    assert SKYHOOK_CONFIGS == ("B", "B physical") and "B physical" not in PAPER_CONFIGS
    parts = _parts(time_claims(_runs({})))
    for m in ("RI", "MST", "MTD"):
        assert "Eq. 19 as printed" in parts[("C7", m)].statement
        physical = parts[("C7", f"{m} (physical skyhook)")].statement
        assert "physical skyhook" in physical and "Eq. 19 as printed" in physical
    assert "physical skyhook" in parts[("C9", "physical skyhook")].statement
    assert "Eq. 19 as printed" in parts[("C9", "")].statement
    # the physical B is its own reference: 10 % lower RI than every A, only there
    parts = _parts(time_claims(_runs({"B physical": -0.1})))
    assert parts[("C7", "RI (physical skyhook)")].verdict == FAILS
    assert parts[("C7", "RI")].verdict == UNDECIDED
    # C10 ranks the paper's eight configurations only
    assert f"over the {len(PAPER_CONFIGS)} configurations" in parts[("C10", "")].statement


def test_paired_case_text_names_the_ratio() -> None:
    case = paired_case("α = 0", [2.0, 2.2, 1.9], [1.0, 1.1, 1.0], claim_lower=True)
    assert case.text.startswith("α = 0: +9")  # geometric mean of 2, 2, 1.9 = 1.966 → +96.6 %
    assert case.effect is not None
    assert case.effect.estimate == pytest.approx((2.0 * 2.0 * 1.9) ** (1 / 3) - 1, rel=1e-12)


# ----------------------------------------------------------------- quick against full


def _explain(key: tuple[str, str], quick: ClaimPart, full: ClaimPart) -> str:
    """Which part differs and why: its verdict per speed and deciding case in both plans."""
    lines = [f"{key}: quick {quick.verdict!r}, full {full.verdict!r}"]
    for name, p in (("quick", quick), ("full", full)):
        for s in p.strata:
            d = s.deciding
            lines.append(f"  {name} {s.speed_m_s:g} m/s ({s.n_roads} roads): {s.verdict}; "
                         f"{'—' if d is None else d.text}")  # fmt: skip
    return "\n".join(lines)


@pytest.mark.slow
def test_quick_and_full_reach_the_same_verdicts(quick_paper: object) -> None:
    """The quick plan (fewer seeds, coarser step) reaches every verdict of the full one."""
    tables = quick_paper.tables  # type: ignore[attr-defined]
    exp = {True: plan(True), False: plan(False)}
    assert len(exp[True].seeds) < len(exp[False].seeds)
    full = paper_tables(exp[False], workers=2)
    parts = {}
    for quick, t in ((True, tables), (False, full)):
        claims = evaluate_claims(t["sweep_R"], t["sweep_Li"], t["runs"], exp[quick])
        parts[quick] = _parts(claims)
    assert list(parts[True]) == list(parts[False])
    differ = [
        _explain(k, parts[True][k], parts[False][k])
        for k in parts[True]
        if parts[True][k].verdict != parts[False][k].verdict
    ]
    assert not differ, "\n".join(differ)
    for p in parts[True].values():  # every time part judged at every speed on its own roads
        if p.statistic:
            assert [s.n_roads for s in p.strata] == [len(exp[True].seeds)] * 4, p.key
