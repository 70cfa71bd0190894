"""Switches located inside the integration step (model/timedomain/switching.py, loop.py;
issues 11, 18, 20).

* The compiled discrete state (branch of the resistance law, circuit mode) agrees with the laws
  of model/timedomain/controllers.py (the paper's and those of docs/model.md §3c) and the circuit
  rule v2; every boundary between two discrete states is a zero of one of the switching
  functions.
* :func:`model.timedomain.switching.locate_switch` on interpolants with known zeros, also a dip
  across zero and back inside the step.
* Accuracy matrix: roads (ISO C at 10, 20, 30 m/s × 3 seeds, a bump, a pothole, a washboard)
  × parameter sets × controllers — every metric at the default step within 0.5 % of a
  converged reference: the same code at h/16, where it agrees with h/32 to 0.05 % (where not,
  the case is skipped: the reason names the metric).
* Agreement with the independent solve_ivp reference (tests/reference/integrator.py, its switches
  located as events) on 1 s records for the same parameter sets.
* The on-off hybrid road of the notes, MST 2.4 % off with switches held to the step; the
  closed loop the notes found not to converge; sliding along E = Φ|ż_sE| with a tiny
  capacitor; any step in [1e-5, 1e-3] s.
"""

from __future__ import annotations

import hashlib
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from model.params import SuspensionParams
from model.roads.profiles import RoadProfile
from model.roads.spectrum import road_spectrum
from model.roads.synthesis import iso_profile_for_run
from model.timedomain import loop, sliding, switching
from model.timedomain.controllers import (
    ADD,
    CONTROLLER_NAMES,
    HYBRID,
    LQR,
    PASSIVE,
    SH_ADD,
    SKYHOOK,
    SKYHOOK_PHYSICAL,
    controller_from_name,
    controller_resistance,
)
from model.timedomain.laws.registry import LAWS as REGISTERED_LAWS
from model.timedomain.metrics import SimulationMetrics, simulation_metrics
from model.timedomain.simulate import default_time_step, integrate, simulate
from model.timedomain.step import kernel_constants
from model.timedomain.switching import (
    SMOOTH,
    circuit_mode,
    decode_state,
    discrete_state,
    locate_switch,
    n_switching_functions,
    switching_values,
)
from tests.reference.integrator import reference_simulate, relative_error

P = SuspensionParams(R=4.0, R_min=0.9, R_max=7.0, R_c=2.2)
PHI = P.phi
C = kernel_constants(P)
NOT_SLIDING = (0.0, -1)  # (q, sliding surface) of the switching functions: none

# ---------------------------------------------------------------------------------------------
# The discrete state and the switching functions


def _law(name: str, **changes: float) -> tuple[int, tuple[float, ...]]:
    ctrl = controller_from_name(name, P.replace(**changes))
    return ctrl.kind, tuple(ctrl.coeff_array())


# kind → law constants (Controller.coeff_array): passive (R, …); hybrid (α, R_min, R_max, …);
# the skyhook laws (R_c, R_min, R_max, …); ADD, SH-ADD, LQR with their signal rows.
LAWS = [
    _law("passive"),
    *[_law("hybrid", alpha=alpha) for alpha in (0.0, 0.35, 0.5, 1.0)],
    _law("skyhook"),
    _law("skyhook-physical"),
    _law("add"),
    _law("sh-add", f_cross=2.0),
    _law("lqr"),
]
LAW_IDS = ["passive", "hybrid-0", "hybrid-0.35", "hybrid-0.5", "hybrid-1", "skyhook"]
LAW_IDS += ["skyhook-physical", "add", "sh-add", "lqr"]


def _states(n: int, seed: int) -> np.ndarray:
    """Random x = (z_s, z_EMD, z_u, ż_s, ż_EMD, ż_u, i, E, z_g), with exact zeros and equal
    velocities mixed in."""
    rng = np.random.default_rng(seed)
    x = rng.normal(size=(n, 9)) * [0.01, 0.01, 0.01, 0.3, 0.3, 0.3, 5.0, 1.0, 0.01]
    x[:, 7] = np.abs(x[:, 7]) * 10.0
    x[::7, 3] = 0.0
    x[1::7, 5] = x[1::7, 3]  # ż_su = 0
    x[2::7, 4] = x[2::7, 3]  # ż_sE = 0
    x[3::7, 6] = 0.0
    x[4::7, 7] = 0.0
    return x


def _smooth_r(kind: int, law: tuple, x: np.ndarray) -> float:
    """R between the clips, from the laws' formulas (docs/model.md §3, §3c)."""
    vs, ve, vu = x[3], x[4], x[5]
    if kind == SKYHOOK:
        return law[0] * vs / (vs - vu)
    if kind == SKYHOOK_PHYSICAL:
        return law[0] * (vs - vu) / vs
    assert kind == LQR
    return PHI**2 * abs(vs - ve) / abs(float(np.dot(law[3:], x)))


@pytest.mark.parametrize(("kind", "law"), LAWS, ids=LAW_IDS)
def test_discrete_state_is_the_law_and_the_circuit_rule(kind: int, law: tuple) -> None:
    """decode(code) gives R of model.timedomain.controllers and q = m·sgn(ż_sE) of the rule v2."""
    coeffs = np.array(law)
    smooth_seen = 0
    for x in _states(2000, seed=kind):
        code, mode = discrete_state(kind, law, PHI, tuple(x))
        q, r, smooth, slide = decode_state(kind, law, code)
        assert slide == -1  # the static state never slides (that needs a located zero)
        want_r = controller_resistance(kind, coeffs, x)
        if smooth:  # between the clips: R follows the state
            assert code // 3 == SMOOTH and kind in (SKYHOOK, SKYHOOK_PHYSICAL, LQR)
            r = _smooth_r(kind, law, x)
            assert law[1] < r < law[2]
            smooth_seen += 1
        assert r == want_r
        vs, ve = x[3], x[4]
        m, sgn = circuit_mode(vs - ve, x[6], x[7], PHI)
        assert mode == m
        # regeneration (Φ|v| ≥ E and i·sgn v ≥ 0) — an independent restatement
        assert m == float(PHI * abs(vs - ve) >= x[7] and x[6] * np.sign(vs - ve) >= 0)
        assert q == m * sgn
    assert smooth_seen > 20 or kind not in (SKYHOOK, SKYHOOK_PHYSICAL, LQR)


def _switching(kind: int, law: tuple, x: np.ndarray) -> np.ndarray:
    sv = np.ascontiguousarray(x, dtype=float).reshape(1, 9)
    gv = np.zeros((1, n_switching_functions(kind, law)))
    switching_values(kind, law, PHI, C, NOT_SLIDING, sv, 0, gv, 0)
    return gv[0]


@pytest.mark.parametrize(("kind", "law"), LAWS, ids=LAW_IDS)
def test_every_boundary_of_the_discrete_state_is_a_switching_zero(kind: int, law: tuple) -> None:
    """Between two states of different codes some switching function changes sign.

    The functions are linear in x, so along the segment between the two states a sign change
    shows at its ends. The pairs are close: most differ in one condition only.
    """
    rng = np.random.default_rng(kind + 10)
    x0 = _states(3000, seed=kind + 20)
    x1 = x0 + rng.normal(size=x0.shape) * [2e-4, 2e-4, 2e-4, 0.02, 0.02, 0.02, 0.3, 0.1, 2e-4]
    differing = 0
    for a, b in zip(x0, x1, strict=True):
        if (
            discrete_state(kind, law, PHI, tuple(a))[0]
            == discrete_state(kind, law, PHI, tuple(b))[0]
        ):
            continue
        differing += 1
        ga, gb = _switching(kind, law, a), _switching(kind, law, b)
        assert np.any(ga * gb <= 0.0), (a, b)
    assert differing > 100  # the test is not vacuous


def _segment(x0: list[float], x1: list[float], hs: float, bend: list[float] | None = None):
    """Rows (x0, ẋ0, x1, ẋ1) of a path x(θ) = x0 + θ (x1 − x0) + bend θ (θ − 1) over hs, in the
    velocities, current and E (ż_s, ż_EMD, ż_u, i, E); positions and z_g zero."""
    a = np.zeros(9)
    b = np.zeros(9)
    a[3:8], b[3:8] = x0, x1
    k = np.zeros(9)
    if bend is not None:
        k[3:8] = bend
    sv = np.zeros((5, 9))
    sv[0], sv[2] = a, b
    sv[1] = (b - a - k) / hs  # dx/dθ at θ = 0, 1 (the Hermite cubic is this quadratic)
    sv[3] = (b - a + k) / hs
    return sv


def _locate(kind: int, law: tuple, sv: np.ndarray, hs: float, stiff: bool = False):
    gv = np.zeros((4, n_switching_functions(kind, law)))
    for row in range(4):
        switching_values(kind, law, PHI, C, NOT_SLIDING, sv, row, gv, row)
    code0 = discrete_state(kind, law, PHI, tuple(sv[0]))[0]
    theta, code, _ = locate_switch(hs, sv, gv, (0, 1, 2, 3), kind, law, PHI, C, code0, 4, stiff)
    return (theta, code), code0


GROUNDHOOK = _law("hybrid", alpha=0.0)
PASSIVE_LAW = _law("passive")
assert GROUNDHOOK[0] == HYBRID and PASSIVE_LAW[0] == PASSIVE and LAWS[7][0] == ADD
assert LAWS[8][0] == SH_ADD


def test_locate_a_zero_on_a_straight_path() -> None:
    """ż_u goes from −0.03 to 0.07 m/s: the groundhook part switches at θ = 0.3."""
    hs = 2e-4
    sv = _segment([0.1, 0.05, -0.03, 1.0, 0.5], [0.1, 0.05, 0.07, 1.0, 0.5], hs)
    (theta, code), code0 = _locate(*GROUNDHOOK, sv, hs)
    assert theta == pytest.approx(0.3, abs=1e-9)
    assert theta > 0.3  # just past the zero: the state there is on the far side
    assert code != code0
    assert code == discrete_state(*GROUNDHOOK, PHI, tuple(sv[2]))[0]


def test_locate_the_earliest_of_two_zeros() -> None:
    """ż_sE crosses zero at θ = 0.6 (the circuit dissipates), ż_u at θ = 0.25: 0.25 first."""
    hs = 1e-4
    sv = _segment([0.1, 0.04, -0.01, 1.0, 0.5], [0.1, 0.14, 0.03, 1.0, 0.5], hs)
    (theta, _), _ = _locate(*GROUNDHOOK, sv, hs)
    assert theta == pytest.approx(0.25, abs=1e-9)


def test_a_zero_that_changes_nothing_is_passed_over() -> None:
    """E > Φ|ż_sE| throughout: ż_sE and i crossing zero leave the circuit dissipating."""
    hs = 1e-4
    sv = _segment([0.1, 0.11, 0.2, 0.4, 5.0], [0.1, 0.09, 0.2, -0.4, 5.0], hs)
    (theta, code), _ = _locate(*PASSIVE_LAW, sv, hs)
    assert (theta, code) == (1.0, -1)


def test_locate_a_dip_across_zero_and_back() -> None:
    """ż_u = 0.01 − 0.08 θ(1 − θ) m/s is positive at both ends and below zero in between."""
    hs = 2e-4
    bend = [0.0, 0.0, 0.08, 0.0, 0.0]
    sv = _segment([0.1, 0.05, 0.01, 1.0, 0.5], [0.1, 0.05, 0.01, 1.0, 0.5], hs, bend)
    (theta, code), code0 = _locate(*GROUNDHOOK, sv, hs)
    assert theta == pytest.approx((1 - math.sqrt(0.5)) / 2, abs=1e-9)
    assert code != code0
    # a dip that stays above zero is no switch
    sv = _segment([0.1, 0.05, 0.03, 1.0, 0.5], [0.1, 0.05, 0.03, 1.0, 0.5], hs, bend)
    assert _locate(*GROUNDHOOK, sv, hs)[0] == (1.0, -1)


def test_no_dip_of_the_current_is_looked_for_where_the_coil_is_stiff() -> None:
    """Where R_lin h/L_i > 1 the cubic does not follow i between the step's ends."""
    hs = 2e-4
    bend = [0.0, 0.0, 0.0, 0.8, 0.0]
    sv = _segment([0.1, 0.05, 0.01, 0.1, 0.5], [0.1, 0.05, 0.01, 0.1, 0.5], hs, bend)
    (theta, _), _ = _locate(*PASSIVE_LAW, sv, hs)
    assert 0.0 < theta < 0.5  # i dips below zero: regeneration stops
    assert _locate(*PASSIVE_LAW, sv, hs, stiff=True)[0] == (1.0, -1)


def test_locate_the_zero_of_the_body_acceleration() -> None:
    """ADD: z̈_s (a row on the state: here, at rest with ż_sE = 0, −(m_EMD/det)·Φ i) crosses
    zero with i at θ = 0.4; v_su > 0 throughout, so R goes from R_min to R_max there."""
    kind, law = LAWS[7]
    hs = 2e-4
    sv = _segment([0.3, 0.3, 0.1, -0.4, 0.5], [0.3, 0.3, 0.1, 0.6, 0.5], hs)
    (theta, code), code0 = _locate(kind, law, sv, hs)
    assert theta == pytest.approx(0.4, abs=1e-9)
    assert decode_state(kind, law, code0)[1] == P.R_min
    assert decode_state(kind, law, code)[1] == P.R_max


# ---------------------------------------------------------------------------------------------
# Accuracy matrix against the converged reference


def event_road(height_m: float, length_m: float = 12.0) -> RoadProfile:
    """docs/model.md §3 (c): half-cosine bump (pothole for height < 0) of 0.5 m at x0 = 2 m."""
    x = np.arange(0.0, length_m + 1e-9, 2e-3)
    inside = (x >= 2.0) & (x <= 2.5)
    z = np.where(inside, 0.5 * height_m * (1.0 - np.cos(2.0 * np.pi * (x - 2.0) / 0.5)), 0.0)
    return RoadProfile(axis="distance", x=x, elevation_m=z, name="bump")


def washboard_road(length_m: float = 40.0) -> RoadProfile:
    """A sine road a = 5 mm, λ = 1 m (§3 (c) ``sine``): at 12 m/s near the wheel-hop mode."""
    x = np.arange(0.0, length_m + 1e-9, 2e-3)
    return RoadProfile(axis="distance", x=x, elevation_m=5e-3 * np.sin(2 * np.pi * x), name="sine")


# name → (speed [m/s], duration [s], settle [s], road maker)
ROADS = {
    f"C{v:.0f}-{seed}": (v, 3.0, 1.0, ("iso", seed))
    for v in (10.0, 20.0, 30.0)
    for seed in (1, 2, 3)
}
ROADS["bump"] = (10.0, 1.2, 0.0, ("bump", 0.05))
ROADS["pothole"] = (10.0, 1.2, 0.0, ("bump", -0.05))
ROADS["washboard"] = (12.0, 3.0, 1.0, ("washboard", 0))
PARAM_SETS = {
    "paper": {},
    "c_cap-0.05": {"c_cap": 0.05},
    "Li-20mH": {"Li": 0.02},
    "R-0.6-20": {"R_min": 0.6, "R_max": 20.0, "R_c": 1.5},
    "ka-2e6": {"ka": 2e6},
}
# name → (law, extra parameters)
CONTROLLERS = {
    "passive": ("passive", {}),
    "hybrid": ("hybrid", {}),
    "hybrid-a0": ("hybrid", {"alpha": 0.0}),
    "skyhook": ("skyhook", {}),
    "skyhook-physical": ("skyhook-physical", {}),
    "add": ("add", {}),
    "sh-add": ("sh-add", {}),
    "lqr": ("lqr", {}),
}
METRICS = (
    "ride_index_m_s2",
    "max_suspension_travel_m",
    "max_tyre_deflection_m",
    "capacitor_voltage_final_v",
    "energy_mechanical_in_j",
    "energy_resistor_j",
    "energy_friction_j",
    "energy_capacitor_j",
)
BOUND = 5e-3  # the bound
CONVERGED = 5e-4  # h/16 against h/32
# Known to miss the bound at the default step (R 0.6–20 Ω, R_max/R_min = 33): the two-state laws
# chatter along ż_s = 0, where the law's surface has relative degree 2 in R (R acts on di/dt, the
# current on z̈_s), so no Filippov sliding applies and the chatter is resolved only below h/4
# (hybrid: 1.3 % in MTD at h, h/2 and h/4, 6e-6 at h/8). Strict: a fix makes these cases pass.
KNOWN_OVER_BOUND = {
    "C30-1/R-0.6-20/skyhook": "energy_friction_j 0.89 % at h (0.66 % at h/2)",
    "C30-3/R-0.6-20/hybrid": "MTD 1.3 % at h, h/2, h/4: chattering along ż_s = 0",
}
MATRIX = [
    pytest.param(r, p, c, id="/".join((r, p, c)), marks=[pytest.mark.xfail(
        strict=True, reason=KNOWN_OVER_BOUND["/".join((r, p, c))])]
        if "/".join((r, p, c)) in KNOWN_OVER_BOUND else [])
    for r in ROADS for p in PARAM_SETS for c in CONTROLLERS
]  # fmt: skip


def _road(kind: tuple, speed: float, duration: float) -> RoadProfile:
    if kind[0] == "iso":
        return iso_profile_for_run(road_spectrum("C"), speed, duration, kind[1])
    return event_road(kind[1]) if kind[0] == "bump" else washboard_road()


def _case(road: str, param_set: str, controller: str):
    speed, duration, settle, kind = ROADS[road]
    law, extra = CONTROLLERS[controller]
    params = SuspensionParams(speed=speed, **PARAM_SETS[param_set], **extra)
    return params, controller_from_name(law, params), _road(kind, speed, duration), duration, settle


def _errors(a: SimulationMetrics, b: SimulationMetrics) -> dict[str, float]:
    return {k: relative_error(getattr(a, k), getattr(b, k)) for k in METRICS}


@pytest.mark.slow
@pytest.mark.parametrize(("road", "param_set", "controller"), MATRIX)
def test_metrics_within_bound_of_converged_reference(road, param_set, controller) -> None:
    params, ctrl, profile, duration, settle = _case(road, param_set, controller)
    h = default_time_step(params, ctrl)
    runs = [integrate(params, ctrl, profile, duration, h / k) for k in (1, 16, 32)]
    fast, ref, finer = (simulation_metrics(r, settle) for r in runs)
    unconverged = {k: e for k, e in _errors(ref, finer).items() if e > CONVERGED}
    if unconverged:
        pytest.skip(
            f"{road}/{param_set}/{controller}: no converged reference, h/16 vs h/32 {unconverged}"
        )
    bad = {k: f"{e:.2e}" for k, e in _errors(fast, ref).items() if not e <= BOUND}
    assert not bad, f"relative errors at h = {h:g} s over {BOUND:g}: {bad}"
    assert ref.energy_mechanical_in_j > 0 and ref.capacitor_voltage_final_v > 0


# ---------------------------------------------------------------------------------------------
# Agreement with the solve_ivp reference (switches as events) on 1 s records

REFERENCE_CASES = [(p, c) for p in PARAM_SETS for c in CONTROLLERS]


@pytest.mark.slow
@pytest.mark.parametrize(
    ("param_set", "controller"), REFERENCE_CASES, ids=["/".join(c) for c in REFERENCE_CASES]
)
def test_metrics_agree_with_solve_ivp_events(param_set: str, controller: str) -> None:
    law, extra = CONTROLLERS[controller]
    params = SuspensionParams(**PARAM_SETS[param_set], **extra)
    profile = iso_profile_for_run(road_spectrum("C"), params.speed, 1.0, seed=1)
    fast = simulate(params, controller_from_name(law, params), profile, 1.0)
    ref = reference_simulate(params, law, profile, 1.0, t_eval=fast.time_s, max_step=5e-5)
    errors = _errors(simulation_metrics(fast, 0.5), simulation_metrics(ref, 0.5))
    bad = {k: f"{e:.2e}" for k, e in errors.items() if not e <= BOUND}
    assert not bad, f"relative errors over {BOUND:g}: {bad}"
    assert abs(ref.energy_balance_error) < 1e-6


# ---------------------------------------------------------------------------------------------
# The cases of the notes (dask-and-studies.md, "Convergence of switching runs")


@pytest.mark.parametrize("seed", [1, 27])
def test_switches_held_to_the_step_were_the_error(seed: int) -> None:
    """ISO C, 10 m/s, α = 0, 6 s: with R and the mode held per step the metrics are off by up to
    1.3 % (MST, seed 27 of the v3 roads; the notes' 2.4 % was seed 1 of the former synthesis,
    0.2 % now), ten times and more what located switches leave (< 0.1 %)."""
    p = SuspensionParams(speed=10.0, alpha=0.0)
    ctrl = controller_from_name("hybrid", p)
    profile = iso_profile_for_run(road_spectrum("C"), p.speed, 6.0, seed=seed)
    h = default_time_step(p, ctrl)
    ref = simulation_metrics(integrate(p, ctrl, profile, 6.0, h / 16), 1.0)
    located = simulation_metrics(simulate(p, ctrl, profile, 6.0), 1.0)
    held = simulation_metrics(integrate(p, ctrl, profile, 6.0, h, max_switches_per_step=0), 1.0)
    assert max(_errors(located, ref).values()) < 1e-3
    assert max(_errors(held, ref).values()) > 10 * max(_errors(located, ref).values())
    if seed == 27:
        mst = "max_suspension_travel_m"
        assert relative_error(getattr(held, mst), getattr(ref, mst)) > 1e-2


NOT_CONVERGING = SuspensionParams(alpha=0.6, R_min=0.6, R_max=20.0, Li=0.02, R_c=1.5, speed=30.0)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_formerly_non_converging_loop_converges(seed: int) -> None:
    """Hybrid α = 0.6, R 0.6–20 Ω, L_i = 20 mH, ISO C at 30 m/s (MTD moved 12 % between 10 and
    5 µs with held or continuously evaluated switches): with the switches located, MTD at the
    default step and at half of it agree to 0.1 %, so a --verify rerun would not flag it."""
    p = NOT_CONVERGING
    ctrl = controller_from_name("hybrid", p)
    profile = iso_profile_for_run(road_spectrum("C"), p.speed, 10.0, seed=seed)
    h = default_time_step(p, ctrl)
    runs = [simulate(p, ctrl, profile, 10.0, time_step_s=step) for step in (h, h / 2)]
    for res in runs:
        assert all(np.all(np.isfinite(getattr(res, n))) for n in ("zs_m", "zu_m", "current_a"))
        assert abs(res.energy_balance_error) < 1e-3
    a, b = (simulation_metrics(r, 1.0) for r in runs)
    assert relative_error(a.max_tyre_deflection_m, b.max_tyre_deflection_m) < 1e-3


# ---------------------------------------------------------------------------------------------
# Sliding, and the range of steps


@pytest.mark.parametrize("controller", CONTROLLER_NAMES)
def test_sliding_along_the_emf_stays_bounded(controller: str) -> None:
    """c_cap = 1 mF (below the sliders): while ż_sE grows E follows Φ|ż_sE|, the circuit
    chattering between its modes. The run ends, stays finite, E never passes the EMF and the
    energy balance closes; the chattering shows in the integrator's held steps, which a
    capacitor of the paper's size (10 F) does not have on the same road."""
    p = SuspensionParams(c_cap=1e-3, R_min=0.5, R_c=1.0)
    profile = iso_profile_for_run(road_spectrum("C"), p.speed, 4.0, seed=0)
    res = simulate(p, controller_from_name(controller, p), profile, 4.0)
    for name in ("zs_m", "current_a", "capacitor_v", "energy_mechanical_in_j"):
        assert np.all(np.isfinite(getattr(res, name))), name
    emf = p.phi * np.abs(res.vs_m_s - res.vemd_m_s)
    e = res.capacitor_v
    assert np.all(np.diff(e) >= 0.0)
    assert np.all(e <= np.maximum.accumulate(emf) * (1 + 1e-3) + 1e-12)
    assert abs(res.energy_balance_error) < 1e-3
    assert res.integrator is not None and res.integrator.held_steps > 0
    if controller in ("passive", "hybrid", "skyhook"):
        big = p.replace(c_cap=10.0)
        counts = simulate(big, controller_from_name(controller, big), profile, 4.0).integrator
        assert counts is not None and counts.held_steps == 0
    if controller == "passive":
        # sliding did happen: E within 1 % of the EMF, regenerating, over ≥ 20 samples in a row
        close = (np.abs(emf - e) < 1e-2 * e) & res.regenerating
        runs = np.diff(np.flatnonzero(np.diff(np.r_[0, close.astype(int), 0])))[::2]
        assert runs.size and runs.max() >= 20


@pytest.mark.parametrize("controller", CONTROLLER_NAMES)
@pytest.mark.parametrize("param_set", ["paper", "R-0.6-20"])
def test_any_step_in_range(param_set: str, controller: str) -> None:
    """simulate() runs for h = 10 µs … 1 ms; at 10 µs it is converged (vs 5 µs)."""
    law, extra = CONTROLLERS[controller]
    p = SuspensionParams(speed=30.0, **PARAM_SETS[param_set], **extra)
    ctrl = controller_from_name(law, p)
    profile = iso_profile_for_run(road_spectrum("C"), p.speed, 2.0, seed=4)
    for h in (1e-5, 1e-3):
        res = simulate(p, ctrl, profile, 2.0, time_step_s=h)
        assert res.time_step_s == pytest.approx(h)
        for name in ("zs_m", "zu_m", "current_a", "capacitor_v", "energy_resistor_j"):
            assert np.all(np.isfinite(getattr(res, name))), name
        assert np.all(np.diff(res.capacitor_v) >= 0.0)
        if h == 1e-5:
            fine = simulation_metrics(integrate(p, ctrl, profile, 2.0, 5e-6), 1.0)
            assert max(_errors(simulation_metrics(res, 1.0), fine).values()) < 1e-4


def test_cache_of_the_loop_follows_the_helpers_sources() -> None:
    """numba keys run's on-disk cache to its closure: the hash of the helper modules' sources."""
    cells = [cell.cell_contents for cell in loop.law_run(PASSIVE).py_func.__closure__ or ()]
    assert loop._helpers_stamp() in cells


def test_each_law_has_its_own_compiled_loop_keyed_to_its_kind() -> None:
    """The loop is compiled per law with the kind a closure constant (numba's cache key)."""
    kinds = (PASSIVE, HYBRID, SKYHOOK)
    loops = [loop.law_run(kind) for kind in kinds]
    assert len({id(f) for f in loops}) == len(kinds)
    for kind, f in zip(kinds, loops, strict=True):
        cells = [cell.cell_contents for cell in f.py_func.__closure__ or ()]
        assert kind in cells and loop.law_run(kind) is f


def test_every_laws_loop_loads_from_the_cache_beside_the_others() -> None:
    """A fresh process loads every law's loop from numba's cache and runs each (two loops of
    one name once collided there: 'NRT_adapt_ndarray_to_python', 'descr' is NULL)."""
    code = "from model.timedomain.simulate import warm_up; warm_up(); print('every law ran')"
    root = Path(loop.__file__).resolve().parents[2]
    proc = subprocess.run(
        [sys.executable, "-c", code], cwd=root, capture_output=True, text=True, timeout=1800
    )
    assert proc.returncode == 0 and proc.stdout.strip() == "every law ran", proc.stderr[-3000:]


def test_helpers_that_inline_other_modules_are_not_cached_on_disk() -> None:
    """numba keys a function's disk cache to its own file: a cached helper that inlines another
    module's code (switching → sliding, controllers, rates) would keep that code's old version."""
    for module in (switching, sliding):
        assert "cache=True" not in Path(str(module.__file__)).read_text(), module.__name__
    cells = [cell.cell_contents for cell in loop.law_run(PASSIVE).py_func.__closure__ or ()]
    digest = hashlib.sha256()
    for module in (loop.step, switching, loop.hermite, loop.controllers, loop.rates, sliding):
        digest.update(Path(str(module.__file__)).read_bytes())
    digest.update(repr([(law.name, law.kind) for law in REGISTERED_LAWS]).encode())  # the kinds
    assert digest.hexdigest() in cells
