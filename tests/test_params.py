"""SuspensionParams: defaults (paper Table 1 / docs/model.md §1; the laws beyond the paper,
docs/model.md §3c, from docs/experiments/) and validation messages."""

from __future__ import annotations

import dataclasses
import math

import pytest

from model.params import LAW_PARAM_RANGES, PARAM_DESCRIPTIONS, PARAM_UNITS, SuspensionParams
from model.timedomain.controllers import CONTROLLER_NAMES, IGNORED_PARAMS, controller_from_name

# docs/model.md §1, typed in from the table (not read from the code).
TABLE_DEFAULTS = {
    "ms": 344.0,
    "mu": 40.0,
    "ks": 20053.0,
    "kt": 182087.0,
    "phi": 66.0,
    "Ie": 18.0,
    "ce": 20.0,
    "R": 5.5,
    "Li": 0.002,
    "m_emd": 10.0,
    "ka": 200000.0,
    "c_cap": 10.0,
    "R_min": 1.16,
    "R_max": 5.5,
    "R_c": 1.5,
    "alpha": 0.2,
    "speed": 20.0,
}

STRICTLY_POSITIVE = [
    "ms",
    "mu",
    "ks",
    "kt",
    "phi",
    "Ie",
    "R",
    "Li",
    "m_emd",
    "ka",
    "c_cap",
    "R_min",
    "R_max",
    "speed",
]


# The parameters of the laws beyond the paper (docs/model.md §3c), with their units
LAW_PARAMS = {"f_cross": "Hz", "lqr_q_tyre": "1/s⁴", "lqr_q_travel": "1/s⁴", "lqr_r_force": "1/kg²"}


def test_defaults_are_the_table() -> None:
    p = SuspensionParams()
    table = {k: v for k, v in p.as_dict().items() if k not in LAW_PARAMS}
    assert table == TABLE_DEFAULTS
    assert p.unsprung_mass_passive == 50.0
    assert set(PARAM_UNITS) == set(TABLE_DEFAULTS) | set(LAW_PARAMS) == set(PARAM_DESCRIPTIONS)
    assert {k: PARAM_UNITS[k] for k in LAW_PARAMS} == LAW_PARAMS
    assert set(LAW_PARAM_RANGES) == set(LAW_PARAMS)


# name → (a value just inside each end of its range, a value just outside each)
LAW_RANGE_CASES = {
    "f_cross": ((0.1, 50.0), (0.099, 50.5, 0.0, -1.0)),
    "lqr_q_tyre": ((0.0, 1e12), (-1.0, 2e12)),
    "lqr_q_travel": ((0.0, 1e12), (-1e-9, 2e12)),
    "lqr_r_force": ((1e-15, 1.0), (0.0, -1e-6, 1.5)),
}


@pytest.mark.parametrize("name", list(LAW_RANGE_CASES))
def test_law_parameter_ranges(name: str) -> None:
    inside, outside = LAW_RANGE_CASES[name]
    for value in inside:
        assert getattr(SuspensionParams(**{name: value}), name) == value
    for value in outside:
        with pytest.raises(ValueError) as info:
            SuspensionParams(**{name: value})
        msg = str(info.value)
        assert msg.startswith(f"{name} = {value:g} {PARAM_UNITS[name]} is out of range")
        assert "allowed" in msg and f"{name} ≤" in msg


def test_values_are_stored_as_float_and_frozen() -> None:
    p = SuspensionParams(ms=300, speed=25)
    assert type(p.ms) is float and p.ms == 300.0
    assert type(p.speed) is float
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.ms = 1.0  # type: ignore[misc]


@pytest.mark.parametrize("name", [*TABLE_DEFAULTS, *LAW_PARAMS])
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_rejected(name: str, bad: float) -> None:
    with pytest.raises(ValueError) as info:
        SuspensionParams(**{name: bad})
    msg = str(info.value)
    assert msg.startswith(name + " ")
    assert str(bad) in msg  # "nan", "inf", "-inf"
    assert "finite" in msg  # the allowed range: finite numbers


@pytest.mark.parametrize("name", [*TABLE_DEFAULTS, *LAW_PARAMS])
@pytest.mark.parametrize("bad", ["5", None, True, [1.0], 1j])
def test_non_numbers_rejected(name: str, bad: object) -> None:
    with pytest.raises(ValueError) as info:
        SuspensionParams(**{name: bad})
    msg = str(info.value)
    assert msg.startswith(name + " ")
    assert repr(bad) in msg
    assert "must be a number" in msg


@pytest.mark.parametrize("name", STRICTLY_POSITIVE)
@pytest.mark.parametrize("bad", [0.0, -2.5])
def test_non_positive_rejected(name: str, bad: float) -> None:
    changes: dict[str, float] = {name: bad}
    with pytest.raises(ValueError) as info:
        SuspensionParams(**changes)
    msg = str(info.value)
    assert msg.startswith(f"{name} = {bad:g} {PARAM_UNITS[name]}")
    assert "allowed > 0" in msg


def test_small_positive_values_accepted() -> None:
    # Only the sign matters for the strictly positive ones (R_min/R_max/R_c kept ordered).
    small = {n: 1e-9 for n in STRICTLY_POSITIVE if n not in ("R_min", "R_max")}
    p = SuspensionParams(**small, ce=0.0)
    assert p.ce == 0.0 and p.R == 1e-9


def test_negative_ce_rejected_zero_allowed() -> None:
    assert SuspensionParams(ce=0.0).ce == 0.0
    with pytest.raises(ValueError) as info:
        SuspensionParams(ce=-0.1)
    msg = str(info.value)
    assert msg.startswith("ce = -0.1 N s/m")
    assert "allowed ≥ 0" in msg


@pytest.mark.parametrize(("r_min", "r_max"), [(5.5, 5.5), (6.0, 5.5), (1.16, 1.0)])
def test_r_min_must_be_below_r_max_for_a_law_reading_them(r_min: float, r_max: float) -> None:
    p = SuspensionParams(R_min=r_min, R_max=r_max, R_c=0.5 * (r_min + r_max))
    with pytest.raises(ValueError) as info:
        p.check_coupled({"R_min", "R_max"}, "hybrid")
    msg = str(info.value)
    assert msg.startswith(f"R_min = {r_min:g} Ω")
    assert f"R_min < R_max = {r_max:g} Ω" in msg and "hybrid law reads R_min and R_max" in msg
    p.check_coupled({"R", "alpha"}, "passive")  # a law reading neither is not held to it


@pytest.mark.parametrize("r_c", [1.16, 1.0, 5.5, 7.0])
def test_r_c_must_lie_strictly_inside_for_a_law_reading_it(r_c: float) -> None:
    p = SuspensionParams(R_c=r_c)  # constructed: only the laws that read R_c refuse it
    with pytest.raises(ValueError) as info:
        p.check_coupled({"R_c", "R_min", "R_max"}, "skyhook")
    msg = str(info.value)
    assert msg.startswith(f"R_c = {r_c:g} Ω")
    assert "1.16 Ω < R_c < 5.5 Ω" in msg and "skyhook law reads R_c" in msg
    p.check_coupled({"R_min", "R_max", "alpha"}, "hybrid")


def test_r_c_range_follows_r_min_r_max() -> None:
    SuspensionParams(R_min=0.5, R_max=10.0, R_c=8.0).check_coupled({"R_c"}, "skyhook")
    with pytest.raises(ValueError, match=r"2 Ω < R_c < 3 Ω"):
        SuspensionParams(R_min=2.0, R_max=3.0, R_c=1.5).check_coupled({"R_c"}, "skyhook")


def test_each_law_is_held_to_the_ranges_of_the_parameters_it_reads() -> None:
    """R_min = 2 Ω beside R_c = 1.5 Ω: refused by the laws reading R_c only (IGNORED_PARAMS)."""
    p = SuspensionParams(R_min=2.0)
    for name in CONTROLLER_NAMES:
        if "R_c" in IGNORED_PARAMS[name]:
            assert controller_from_name(name, p).name == name
        else:
            with pytest.raises(ValueError, match=r"R_c = 1.5 Ω is out of range: allowed 2 Ω <"):
                controller_from_name(name, p)
    assert {n for n in CONTROLLER_NAMES if "R_c" not in IGNORED_PARAMS[n]} == {
        "skyhook",
        "skyhook-physical",
    }
    inverted = SuspensionParams(R_min=6.0, R_c=5.0, R=5.5)  # R_min above R_max = 5.5 Ω
    assert controller_from_name("passive", inverted).name == "passive"
    with pytest.raises(ValueError, match="R_min = 6 Ω is out of range"):
        controller_from_name("hybrid", inverted)


@pytest.mark.parametrize("alpha", [-0.01, 1.01, 5.0])
def test_alpha_outside_unit_interval(alpha: float) -> None:
    with pytest.raises(ValueError) as info:
        SuspensionParams(alpha=alpha)
    msg = str(info.value)
    assert msg.startswith(f"alpha = {alpha:g}")
    assert "0 ≤ alpha ≤ 1" in msg


@pytest.mark.parametrize("alpha", [0.0, 1.0, 0.5])
def test_alpha_bounds_inclusive(alpha: float) -> None:
    assert SuspensionParams(alpha=alpha).alpha == alpha


def test_replace_revalidates_and_keeps_others() -> None:
    p = SuspensionParams()
    q = p.replace(R=30, Li=0.05)
    assert (q.R, q.Li, q.ms) == (30.0, 0.05, 344.0)
    assert p.R == 5.5  # original untouched
    with pytest.raises(ValueError, match=r"^R = -1 Ω is out of range"):
        p.replace(R=-1.0)


def test_replace_unknown_name_raises() -> None:
    with pytest.raises(ValueError) as info:
        SuspensionParams().replace(Rx=1.0, mass=3.0)
    msg = str(info.value)
    assert "unknown parameter" in msg
    assert "Rx" in msg and "mass" in msg
    assert "allowed: ms, mu" in msg


def test_unknown_keyword_in_constructor_raises() -> None:
    with pytest.raises(TypeError):
        SuspensionParams(Rx=1.0)  # type: ignore[call-arg]
