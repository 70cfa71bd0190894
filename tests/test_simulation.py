"""Time-domain model (model/timedomain/simulate.py, model/timedomain/metrics.py) against
independent routes.

* ``tests/reference/integrator.py``: docs/model.md §3 written again and integrated with solve_ivp
  (RK45, tight tolerances, max_step 5·10⁻⁵ s = h/4), the switches of controller and circuit mode
  located as solve_ivp events, ADD and SH-ADD sliding along their surfaces in Filippov's sense
  — agreement of MST, MTD, final capacitor voltage, RI and the energies for every law (the
  converged-reference matrix over roads and parameters is in tests/test_switching.py).
* the linear limit (huge capacitor: E ≈ 0, the circuit is linear): a numpy state-space model of
  the modified suspension written here, compared with ``scipy.signal.lsim`` histories, with the
  steady-state response to a sine road (RI = |H1(jω)| |W_k(f)| A/√2) and with Welch PSDs of a
  random road (∫|H1|² G_zg).
* invariants of the rectified circuit (E ≥ 0, non-decreasing, no charging in dissipation mode,
  never above the peak EMF) and of the equations (positive homogeneity, odd symmetry).
* what the integrator did (issue 18): located switches of the law and of the circuit against
  sign changes of the sampled switching functions, none located when switches are held per
  step, sliding of ADD and SH-ADD with R between its bounds where their surface holds.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

from model.frequency.weighting import wk_magnitude
from model.params import SuspensionParams
from model.roads.profiles import RoadProfile, RoadProfileError
from model.roads.spectrum import road_spectrum
from model.roads.synthesis import iso_profile_for_run
from model.timedomain.controllers import CONTROLLER_NAMES, controller_from_name
from model.timedomain.metrics import settle_index, simulation_metrics, welch_psds
from model.timedomain.simulate import (
    DEFAULT_TIME_STEP_S,
    MAX_DURATION_S,
    SimulationResult,
    integrate,
    road_input,
    simulate,
)
from tests.reference.integrator import reference_simulate, relative_error, road_knots

# ---------------------------------------------------------------------------------------------
# Agreement with the solve_ivp reference

REFERENCE_DURATION_S = 1.0
REFERENCE_MAX_STEP_S = 5e-5

# name → (parameters, road class, seed, controllers)
AGREEMENT_SETS: dict[str, tuple[SuspensionParams, str, int, tuple[str, ...]]] = {
    # The paper's values (Table 1, Section 3) on a class C road at 72 km/h.
    "paper": (SuspensionParams(), "C", 1, CONTROLLER_NAMES),
    # Small capacitor: E reaches Φ|ż_sE| and the circuit is mostly in dissipation mode;
    # other k_a, L_i and resistance range.
    "small-cap": (
        SuspensionParams(
            c_cap=0.05, Li=0.01, ka=5e5, R=3.0, R_min=0.8, R_max=8.0, R_c=2.0, alpha=0.6
        ),
        "D",
        3,
        CONTROLLER_NAMES,
    ),
    # Slow coil (L_i/R = 0.1 s): the current lags ż_sE and the rectifier blocks reverse current.
    "slow-coil": (
        SuspensionParams(
            Li=0.05, R=0.5, R_min=0.5, R_max=3.0, R_c=0.6, c_cap=0.5, ka=2e4, speed=30.0
        ),
        "E",
        5,
        ("passive",),
    ),
}
AGREEMENT_CASES = [(s, c) for s, (_, _, _, ctrls) in AGREEMENT_SETS.items() for c in ctrls]
AGREEMENT_IDS = [f"{s}-{c}" for s, c in AGREEMENT_CASES]


@pytest.fixture(scope="module")
def agreement():
    """(fast, reference) results per (set, controller), each computed once per module."""
    cache: dict[tuple[str, str], tuple[SimulationResult, object]] = {}

    def get(set_name: str, controller: str):
        key = (set_name, controller)
        if key not in cache:
            params, road, seed, _ = AGREEMENT_SETS[set_name]
            profile = iso_profile_for_run(
                road_spectrum(road), params.speed, REFERENCE_DURATION_S, seed
            )
            fast = simulate(
                params, controller_from_name(controller, params), profile, REFERENCE_DURATION_S
            )
            ref = reference_simulate(
                params,
                controller,
                profile,
                REFERENCE_DURATION_S,
                t_eval=fast.time_s,
                max_step=REFERENCE_MAX_STEP_S,
            )
            cache[key] = (fast, ref)
        return cache[key]

    return get


def _scalar_metrics(res) -> dict[str, float]:
    return {
        "MST": float(np.max(np.abs(res.suspension_travel_m))),
        "MTD": float(np.max(np.abs(res.tyre_deflection_m))),
        "E_final": float(res.capacitor_v[-1]),
        "RI": simulation_metrics(res, settle_s=0.5).ride_index_m_s2,
        "W_mech": float(res.energy_mechanical_in_j[-1]),
        "W_R": float(res.energy_resistor_j[-1]),
        "W_fric": float(res.energy_friction_j[-1]),
    }


# Every metric within 0.5 % (the bound). With the switches located inside the step
# the differences seen are ≤ 2·10⁻⁵ (skyhook and hybrid with c_cap = 0.05 F; ≤ 2·10⁻⁶ for
# the rest); with R and the mode held over each 0.2 ms step they were up to 1.5 % (RI) and
# 0.68 % (MTD, small-cap hybrid).
TOLERANCES = {"MST": 5e-3, "MTD": 5e-3, "E_final": 5e-3, "RI": 5e-3}
TOLERANCES.update({"W_mech": 5e-3, "W_R": 5e-3, "W_fric": 5e-3})


@pytest.mark.slow
@pytest.mark.parametrize(("set_name", "controller"), AGREEMENT_CASES, ids=AGREEMENT_IDS)
def test_metrics_agree_with_reference(agreement, set_name: str, controller: str) -> None:
    fast, ref = agreement(set_name, controller)
    mf, mr = _scalar_metrics(fast), _scalar_metrics(ref)
    errors = {k: relative_error(mf[k], mr[k]) for k in mf}
    bad = {k: f"{e:.2e}" for k, e in errors.items() if not e <= TOLERANCES[k]}
    assert not bad, f"relative errors over tolerance: {bad}"
    # The run is not trivial: the capacitor charged, and regeneration is not the only mode.
    assert mr["E_final"] > 0.1
    assert 0.0 < np.mean(ref.regenerating) < 1.0
    if controller in ("add", "sh-add"):  # the reference slid along the law's surfaces too
        assert ref.sliding_entries > 0


@pytest.mark.slow
def test_small_cap_hybrid_mtd(agreement) -> None:
    """Formerly a known excess (xfail): MTD of the on-off hybrid law with c_cap = 0.05 F.

    With R and the circuit mode held over each 0.2 ms step MTD was 0.68 % off the continuous
    reference; with the switches located inside the step it is within 0.5 % (2·10⁻⁹ seen).
    """
    fast, ref = agreement("small-cap", "hybrid")
    mf, mr = _scalar_metrics(fast), _scalar_metrics(ref)
    assert relative_error(mf["MTD"], mr["MTD"]) <= 5e-3


# Largest differences seen at h = 0.2 ms (max over the record / max of the reference), with
# the switches located: displacements 4·10⁻⁵, velocities 1.3·10⁻⁴, E 1.6·10⁻⁵, current
# r.m.s. 2.4·10⁻⁴ (hybrid and skyhook, small-cap). Held over the step they were 0.9 %, 3.9 %,
# 0.5 % and 4.9 %.
TRAJECTORY_TOLERANCES = {"zs_m": 1e-3, "zemd_m": 1e-3, "zu_m": 1e-3}
TRAJECTORY_TOLERANCES.update({"vs_m_s": 2e-3, "vemd_m_s": 2e-3, "vu_m_s": 2e-3})
TRAJECTORY_TOLERANCES["capacitor_v"] = 1e-3


@pytest.mark.slow
@pytest.mark.parametrize(("set_name", "controller"), AGREEMENT_CASES, ids=AGREEMENT_IDS)
def test_trajectories_agree_with_reference(agreement, set_name: str, controller: str) -> None:
    fast, ref = agreement(set_name, controller)
    for name, tol in TRAJECTORY_TOLERANCES.items():
        a, b = getattr(fast, name), getattr(ref, name)
        assert np.max(np.abs(a - b)) <= tol * np.max(np.abs(b)), name
    # The current of the on-off law jumps in slope at each switch; compare in r.m.s.
    di = fast.current_a - ref.current_a
    assert np.sqrt(np.mean(di**2)) <= 3e-3 * np.sqrt(np.mean(ref.current_a**2))
    # The circuit modes coincide except near switching instants.
    assert np.mean(fast.regenerating != ref.regenerating) < 1e-3
    np.testing.assert_allclose(fast.zg_m, ref.zg_m, rtol=0, atol=1e-15)


@pytest.mark.slow
@pytest.mark.parametrize(("set_name", "controller"), AGREEMENT_CASES, ids=AGREEMENT_IDS)
def test_energy_balance_closes(agreement, set_name: str, controller: str) -> None:
    """Φ∫i ż_sE dt = ½L_i i² + ∫R i² dt + ½c_cap E² within 0.1 %, for both integrators."""
    fast, ref = agreement(set_name, controller)
    assert abs(fast.energy_balance_error) < 1e-3
    assert abs(ref.energy_balance_error) < 1e-3
    # The balance is not vacuous: each term is a real share of the input.
    w_in = fast.energy_mechanical_in_j[-1]
    assert w_in > 0
    assert fast.energy_resistor_j[-1] > 1e-3 * w_in
    assert fast.energy_capacitor_j[-1] > 1e-3 * w_in
    # …and it closes along the way, not only at the end.
    for res in (fast, ref):
        gap = (
            res.energy_mechanical_in_j
            - res.energy_coil_j
            - res.energy_resistor_j
            - res.energy_capacitor_j
        )
        assert np.max(np.abs(gap)) < 1e-3 * w_in


def test_reference_road_is_road_input() -> None:
    """The reference's own road lookup equals model.timedomain.simulate.road_input (z_g(0) = 0)."""
    prof = iso_profile_for_run(road_spectrum("D"), 17.0, 1.0, seed=2)
    tk, zk = road_knots(prof, 17.0)
    t = np.linspace(0, 1.0, 777)
    np.testing.assert_allclose(np.interp(t, tk, zk), road_input(prof, 17.0)(t), atol=1e-15)


# ---------------------------------------------------------------------------------------------
# Linear limit: with a huge capacitor E ≈ 0 and the circuit is linear (regeneration and
# dissipation mode have the same equation when E = 0).


def modified_state_space(p: SuspensionParams) -> tuple[np.ndarray, np.ndarray]:
    """A, B of the modified passive suspension with E = 0; x = (z_s, z_E, z_u, ż_s, ż_E, ż_u, i)."""
    mass = np.array([[p.ms + p.Ie, -p.Ie], [-p.Ie, p.m_emd + p.Ie]])
    # Generalised forces on (z_s, z_E), linear in x: spring, EMD force Φi + c_e ż_sE.
    forces = np.array(
        [
            [-p.ks, 0.0, p.ks, -p.ce, p.ce, 0.0, -p.phi],
            [0.0, -p.ka, p.ka, p.ce, -p.ce, 0.0, p.phi],
        ]
    )
    a = np.zeros((7, 7))
    b = np.zeros(7)
    a[0:3, 3:6] = np.eye(3)
    a[3:5] = np.linalg.solve(mass, forces)
    a[5] = np.array([p.ks, p.ka, -(p.ks + p.ka + p.kt), 0, 0, 0, 0]) / p.mu
    b[5] = p.kt / p.mu
    a[6] = np.array([0, 0, 0, p.phi, -p.phi, 0, -p.R]) / p.Li
    return a, b


def body_acc_response(p: SuspensionParams, freq_hz: np.ndarray) -> np.ndarray:
    """H1(jω) = z̈_s / z_g of the modified passive suspension (E = 0)."""
    a, b = modified_state_space(p)
    out = []
    for f in np.atleast_1d(freq_hz):
        x = np.linalg.solve(2j * np.pi * f * np.eye(7) - a, b)
        out.append((a @ x + b)[3])
    return np.array(out)


LINEAR_PARAMS = SuspensionParams(c_cap=1e9)


def test_linear_limit_matches_lsim() -> None:
    p = LINEAR_PARAMS.replace(R=2.0, ka=4e5)
    rng = np.random.default_rng(0)
    t_knots = np.arange(0, 3.0 + 1e-9, 1e-3)
    z = np.cumsum(rng.normal(0, 2e-4, t_knots.size))
    profile = RoadProfile(axis="time", x=t_knots, elevation_m=z - z[0])
    res = simulate(p, controller_from_name("passive", p), profile)
    a, b = modified_state_space(p)
    c = np.vstack([np.eye(7), a[3]])
    d = np.zeros(8)
    d[7] = b[3]
    sys_ = signal.StateSpace(a, b[:, None], c, d[:, None])
    # lsim interpolates the input linearly between samples: exact for this piecewise-linear road.
    _, y, _ = signal.lsim(sys_, res.zg_m, res.time_s)
    names = ["zs_m", "zemd_m", "zu_m", "vs_m_s", "vemd_m_s", "vu_m_s", "current_a"]
    for k, name in enumerate([*names, "body_acc_m_s2"]):
        got = getattr(res, name)
        assert np.max(np.abs(got - y[:, k])) <= 2e-3 * np.max(np.abs(y[:, k])), name
    assert np.max(res.capacitor_v) < 1e-6


@pytest.mark.parametrize(("freq_hz", "amplitude_m"), [(1.5, 5e-3), (6.0, 2e-3), (20.0, 5e-4)])
def test_ride_index_of_sine_road(freq_hz: float, amplitude_m: float) -> None:
    """Steady state: RI = |H1(jω)| |W_k(f)| A / √2 (ISO 2631-1 weighted r.m.s.)."""
    t = np.arange(0, 20.0 + 1e-9, 1e-4)
    profile = RoadProfile(
        axis="time", x=t, elevation_m=amplitude_m * np.sin(2 * np.pi * freq_hz * t)
    )
    p = LINEAR_PARAMS
    res = simulate(p, controller_from_name("passive", p), profile)
    m = simulation_metrics(res, settle_s=10.0)  # transients (and W_k's own) have decayed
    expected = (
        abs(body_acc_response(p, np.array([freq_hz]))[0])
        * float(wk_magnitude(freq_hz))
        * amplitude_m
        / math.sqrt(2)
    )
    assert m.ride_index_m_s2 == pytest.approx(expected, rel=5e-3)


@pytest.fixture(scope="module")
def long_passive_run() -> SimulationResult:
    """120 s of the linear passive system on a class C road at 20 m/s."""
    p = LINEAR_PARAMS
    profile = iso_profile_for_run(road_spectrum("C"), p.speed, 120.0, seed=5)
    return simulate(p, controller_from_name("passive", p), profile, 120.0)


def test_welch_body_acceleration_matches_frequency_domain(long_passive_run) -> None:
    res = long_passive_run
    psd = welch_psds(res, settle_s=2.0, segment_s=8.0)
    f = psd.freq_hz[1:]
    # The input spectrum of this road realisation: a 2.4 km window of one seed's road scatters
    # around G_d(f/v)/v of Eq. 11 by ~1/√(1.5 Hz × 118 s) = 7.5 % at 0.5–2 Hz.
    g_zg_hz = psd.road_input[1:]
    g_acc = np.abs(body_acc_response(res.params, f)) ** 2 * g_zg_hz
    for lo, hi in ((0.5, 2.0), (2.0, 8.0), (8.0, 30.0), (0.3, 50.0)):
        sel = (f >= lo) & (f < hi)
        got = np.trapezoid(psd.body_acc[1:][sel], f[sel])
        want = np.trapezoid(g_acc[sel], f[sel])
        assert got == pytest.approx(want, rel=0.08), (lo, hi)


def test_welch_psds_shapes_and_parseval(long_passive_run) -> None:
    res = long_passive_run
    psd = welch_psds(res, settle_s=2.0, segment_s=4.0)
    n = psd.freq_hz.size
    # Decimated to 500 Hz: 0 … 250 Hz at 0.25 Hz spacing.
    assert psd.freq_hz[0] == 0.0
    assert psd.freq_hz[-1] == pytest.approx(250.0)
    assert psd.freq_hz[1] == pytest.approx(0.25)
    k = settle_index(res, 2.0)
    series = {
        "body_acc": res.body_acc_m_s2,
        "current": res.current_a,
        "suspension_travel": res.suspension_travel_m,
        "tyre_deflection": res.tyre_deflection_m,
        "road_input": res.zg_m,
    }
    for name, x in series.items():
        pxx = getattr(psd, name)
        assert pxx.shape == (n,)
        assert np.all(pxx >= 0) and np.all(np.isfinite(pxx))
        # Parseval: ∫ PSD df = variance (Hann-window Welch, mean removed per segment).
        assert np.trapezoid(pxx, psd.freq_hz) == pytest.approx(np.var(x[k:]), rel=0.05), name


def test_welch_segment_longer_than_record() -> None:
    p = SuspensionParams()
    prof = iso_profile_for_run(road_spectrum("C"), p.speed, 3.0, seed=0)
    res = simulate(p, controller_from_name("hybrid", p), prof, 3.0)
    psd = welch_psds(res, settle_s=1.0, segment_s=60.0)
    # One segment: the 2 s after settling decimated to 500 Hz, 1001 samples → 501 bins.
    assert psd.freq_hz.size == 501
    assert psd.freq_hz[1] == pytest.approx(500.0 / 1001)


# ---------------------------------------------------------------------------------------------
# Mode switching of the rectified circuit (Eq. 15–16)

MODE_SETS = {
    "paper": SuspensionParams(),
    "small-cap": SuspensionParams(c_cap=0.05, Li=0.01),
    "slow-coil": SuspensionParams(Li=0.05, R=0.5, R_min=0.5, R_c=0.6, c_cap=0.02),
}


@pytest.fixture(scope="module")
def mode_runs() -> dict[tuple[str, str], SimulationResult]:
    runs = {}
    for set_name, p in MODE_SETS.items():
        prof = iso_profile_for_run(road_spectrum("D"), p.speed, 8.0, seed=4)
        for c in CONTROLLER_NAMES:
            runs[set_name, c] = simulate(p, controller_from_name(c, p), prof, 8.0)
    return runs


MODE_CASES = [(s, c) for s in MODE_SETS for c in CONTROLLER_NAMES]


@pytest.mark.parametrize(("set_name", "controller"), MODE_CASES)
def test_capacitor_never_negative_and_never_discharges(mode_runs, set_name, controller) -> None:
    res = mode_runs[set_name, controller]
    e = res.capacitor_v
    assert e[0] == 0.0
    assert np.all(e >= 0.0)
    assert np.all(np.diff(e) >= 0.0)
    assert e[-1] > 0.0


@pytest.mark.parametrize(("set_name", "controller"), MODE_CASES)
def test_no_regeneration_below_capacitor_voltage(mode_runs, set_name, controller) -> None:
    res = mode_runs[set_name, controller]
    p = res.params
    v = res.vs_m_s - res.vemd_m_s
    e = res.capacitor_v
    emf = p.phi * np.abs(v)
    below = emf < e
    # Where Φ|ż_sE| < E: dissipation mode, and E does not rise over a step that stays there
    # (switches are located inside the step: one that starts below may regenerate later on).
    assert not np.any(res.regenerating[below])
    assert np.all(np.diff(e)[below[:-1] & below[1:]] == 0.0)
    # Regeneration only where Φ|ż_sE| ≥ E and the rectifier conducts forward.
    regen = res.regenerating
    assert np.all(emf[regen] >= e[regen])
    assert np.all(res.current_a[regen] * np.sign(v[regen]) >= 0.0)
    # E rises only over a step with a regenerating end…
    assert not np.any((np.diff(e) > 0) & ~regen[:-1] & ~regen[1:])
    # …and never above the peak EMF seen so far (it charges only while Φ|ż_sE| ≥ E).
    assert np.all(e <= np.maximum.accumulate(emf) * (1 + 1e-3) + 1e-12)
    # Both modes occur.
    assert regen.any() and (~regen).any()


def test_dissipation_mode_dominates_with_small_capacitor(mode_runs) -> None:
    """With c_cap = 0.05 F, E climbs to the EMF level and the circuit mostly dissipates."""
    assert np.mean(mode_runs["small-cap", "passive"].regenerating) < 0.5
    assert np.mean(mode_runs["paper", "passive"].regenerating) > 0.8


def test_rectifier_blocks_reverse_current(mode_runs) -> None:
    """Slow coil: the current lags ż_sE; where it flows backwards the circuit dissipates."""
    res = mode_runs["slow-coil", "passive"]
    v = res.vs_m_s - res.vemd_m_s
    reverse = res.current_a * np.sign(v) < 0
    emf_ok = res.params.phi * np.abs(v) >= res.capacitor_v
    assert np.any(reverse & emf_ok)  # the condition actually decides somewhere
    assert not np.any(res.regenerating[reverse])


@pytest.mark.slow
def test_reference_capacitor_monotone(agreement) -> None:
    for key in AGREEMENT_CASES:
        _, ref = agreement(*key)
        # (dense-output interpolation may wiggle by ~1e-8 relative where dE/dt jumps to 0)
        assert np.all(ref.capacitor_v >= -1e-12)
        assert np.all(np.diff(ref.capacitor_v) >= -1e-7 * np.max(ref.capacitor_v))


# ---------------------------------------------------------------------------------------------
# Symmetries of the equations


@pytest.mark.parametrize("controller", CONTROLLER_NAMES)
def test_positive_homogeneity(controller: str) -> None:
    """Every law and mode condition is scale-free: road × 4 ⇒ states × 4, energies × 16."""
    p = SuspensionParams(c_cap=0.1)
    base = iso_profile_for_run(road_spectrum("C"), p.speed, 2.0, seed=9)
    big = RoadProfile(axis=base.axis, x=base.x, elevation_m=4.0 * base.elevation_m)
    ctrl = controller_from_name(controller, p)
    a, b = simulate(p, ctrl, base, 2.0), simulate(p, ctrl, big, 2.0)
    for name in ("zs_m", "zu_m", "zemd_m", "current_a", "capacitor_v", "body_acc_m_s2"):
        np.testing.assert_allclose(getattr(b, name), 4.0 * getattr(a, name), rtol=1e-9, atol=0)
    np.testing.assert_allclose(b.energy_mechanical_in_j, 16.0 * a.energy_mechanical_in_j)
    np.testing.assert_array_equal(b.regenerating, a.regenerating)
    np.testing.assert_array_equal(b.resistance_ohm, a.resistance_ohm)


@pytest.mark.parametrize("controller", CONTROLLER_NAMES)
def test_mirrored_road(controller: str) -> None:
    """z_g → −z_g: displacements and current change sign; E, R and the modes do not."""
    p = SuspensionParams(c_cap=0.1)
    base = iso_profile_for_run(road_spectrum("C"), p.speed, 2.0, seed=9)
    mirror = RoadProfile(axis=base.axis, x=base.x, elevation_m=-base.elevation_m)
    ctrl = controller_from_name(controller, p)
    a, b = simulate(p, ctrl, base, 2.0), simulate(p, ctrl, mirror, 2.0)
    np.testing.assert_allclose(b.zs_m, -a.zs_m, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(b.current_a, -a.current_a, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(b.capacitor_v, a.capacitor_v, rtol=1e-9, atol=1e-15)
    np.testing.assert_array_equal(b.resistance_ohm, a.resistance_ohm)


# ---------------------------------------------------------------------------------------------
# simulate(): inputs, grid, initial state


def _flat_profile(z: float = 0.07) -> RoadProfile:
    return RoadProfile(axis="distance", x=np.array([0.0, 100.0]), elevation_m=np.array([z, z]))


def test_road_input_is_shifted_to_zero() -> None:
    z = np.array([0.05, 0.06, 0.02])
    prof = RoadProfile(axis="time", x=np.array([0.0, 1.0, 2.0]), elevation_m=z)
    zg = road_input(prof, 20.0)
    np.testing.assert_allclose(zg(np.array([0.0, 0.5, 1.0, 2.0])), [0, 0.005, 0.01, -0.03])
    dist = RoadProfile(axis="distance", x=np.array([3.0, 5.0]), elevation_m=np.array([1.0, 3.0]))
    np.testing.assert_allclose(road_input(dist, 2.0)(np.array([0.0, 0.5, 1.0])), [0, 1, 2])


@pytest.mark.parametrize("controller", CONTROLLER_NAMES)
def test_flat_road_stays_at_rest(controller: str) -> None:
    """Offset road, all-zero initial state: nothing moves (z_g is shifted to z_g(0) = 0)."""
    p = SuspensionParams()
    res = simulate(p, controller_from_name(controller, p), _flat_profile(), 1.0)
    for name in ("zg_m", "zs_m", "zemd_m", "zu_m", "vs_m_s", "body_acc_m_s2", "current_a"):
        assert np.all(getattr(res, name) == 0.0), name
    assert np.all(res.capacitor_v == 0.0)
    assert res.energy_balance_error == 0.0
    assert res.controller == controller


def test_initial_state_and_grid() -> None:
    p = SuspensionParams()
    prof = iso_profile_for_run(road_spectrum("C"), p.speed, 1.0, seed=0)
    res = simulate(p, controller_from_name("skyhook", p), prof, 0.73)
    n = round(0.73 / DEFAULT_TIME_STEP_S)
    assert res.time_s.shape == (n + 1,)
    assert res.time_step_s == pytest.approx(0.73 / n)
    np.testing.assert_allclose(np.diff(res.time_s), res.time_step_s)
    assert res.time_s[0] == 0.0 and res.time_s[-1] == pytest.approx(0.73)
    for name in ("zs_m", "zemd_m", "zu_m", "vs_m_s", "vemd_m_s", "vu_m_s", "current_a"):
        arr = getattr(res, name)
        assert arr.shape == res.time_s.shape
        assert arr[0] == 0.0, name
    assert res.capacitor_v[0] == 0.0 and res.energy_mechanical_in_j[0] == 0.0
    np.testing.assert_allclose(res.zg_m, road_input(prof, p.speed)(res.time_s))
    assert res.regenerating.dtype == np.bool_
    np.testing.assert_allclose(res.suspension_travel_m, res.zs_m - res.zu_m)
    np.testing.assert_allclose(res.tyre_deflection_m, res.zu_m - res.zg_m)
    np.testing.assert_allclose(res.energy_capacitor_j, 0.5 * p.c_cap * res.capacitor_v**2)
    np.testing.assert_allclose(res.energy_coil_j, 0.5 * p.Li * res.current_a**2)
    assert np.all((res.resistance_ohm >= p.R_min) & (res.resistance_ohm <= p.R_max))


def test_time_step_convergence() -> None:
    """Halving h changes MST, MTD and E by much less than the 0.5 % agreement bound."""
    p = SuspensionParams()
    prof = iso_profile_for_run(road_spectrum("D"), p.speed, 2.0, seed=8)
    ctrl = controller_from_name("passive", p)
    m = [_scalar_metrics(simulate(p, ctrl, prof, 2.0, time_step_s=h)) for h in (2e-4, 1e-4)]
    for key in ("MST", "MTD", "E_final", "RI"):
        assert relative_error(m[0][key], m[1][key]) < 1e-3, key


def test_energy_integrals_match_quadrature() -> None:
    """The cumulative energies equal trapezoidal integrals of the sampled powers."""
    p = SuspensionParams()
    prof = iso_profile_for_run(road_spectrum("D"), p.speed, 3.0, seed=1)
    res = simulate(p, controller_from_name("passive", p), prof, 3.0)
    v = res.vs_m_s - res.vemd_m_s
    t = res.time_s
    pairs = [
        (res.energy_mechanical_in_j, p.phi * res.current_a * v),
        (res.energy_resistor_j, p.R * res.current_a**2),
        (res.energy_friction_j, p.ce * v**2),
    ]
    for cumulative, power in pairs:
        assert cumulative[-1] == pytest.approx(np.trapezoid(power, t), rel=1e-3)


@pytest.mark.parametrize(
    ("duration", "step", "error", "match"),
    [
        (0.0, 2e-4, ValueError, "duration"),
        (-1.0, 2e-4, ValueError, "duration"),
        (float("nan"), 2e-4, ValueError, "duration"),
        (MAX_DURATION_S * 1.01, 2e-4, ValueError, "duration"),
        (6.0, 2e-4, RoadProfileError, "too short"),
        (1.0, 1e-6, ValueError, "time_step"),
        (1.0, 2e-3, ValueError, "time_step"),
        (1.0, float("inf"), ValueError, "time_step"),
    ],
)
def test_simulate_rejects_bad_input(duration, step, error, match) -> None:
    p = SuspensionParams()
    prof = _flat_profile()  # 100 m = 5 s at 20 m/s
    with pytest.raises(error, match=match):
        simulate(p, controller_from_name("passive", p), prof, duration, time_step_s=step)


def test_duration_defaults_to_profile_length() -> None:
    p = SuspensionParams(speed=25.0)
    res = simulate(p, controller_from_name("passive", p), _flat_profile())
    assert res.time_s[-1] == pytest.approx(4.0)


# ---------------------------------------------------------------------------------------------
# simulation_metrics


def test_simulation_metrics_fields() -> None:
    p = SuspensionParams()
    prof = iso_profile_for_run(road_spectrum("D"), p.speed, 3.0, seed=6)
    res = simulate(p, controller_from_name("hybrid", p), prof, 3.0)
    m = simulation_metrics(res, settle_s=1.25)
    k = int(np.argmax(res.time_s >= 1.25 - 1e-12))
    assert m.settle_s == pytest.approx(1.25)
    assert m.duration_s == pytest.approx(3.0)
    assert m.max_suspension_travel_m == np.max(np.abs(res.zs_m[k:] - res.zu_m[k:]))
    assert m.max_tyre_deflection_m == np.max(np.abs(res.zu_m[k:] - res.zg_m[k:]))
    assert m.capacitor_voltage_final_v == res.capacitor_v[-1]
    assert m.energy_mechanical_in_j == res.energy_mechanical_in_j[-1]
    assert m.energy_resistor_j == res.energy_resistor_j[-1]
    assert m.energy_friction_j == res.energy_friction_j[-1]
    assert m.energy_capacitor_j == pytest.approx(0.5 * p.c_cap * res.capacitor_v[-1] ** 2)
    assert m.energy_balance_error == res.energy_balance_error
    # Excluding the start-up changes MST (the metric really is taken after settling).
    m0 = simulation_metrics(res, settle_s=0.0)
    assert m0.max_suspension_travel_m >= m.max_suspension_travel_m
    assert m0.settle_s == 0.0


def test_metrics_exclude_the_settling_time() -> None:
    """A bump in the first 0.3 s, then a flat road: MST, MTD and RI after 1.5 s are tiny."""
    t = np.linspace(0.0, 4.0, 4001)
    z = np.where(t < 0.3, 0.03 * np.sin(np.pi * t / 0.3) ** 2, 0.0)
    p = SuspensionParams()
    res = simulate(p, controller_from_name("passive", p), RoadProfile("time", t, z))
    whole = simulation_metrics(res, settle_s=0.0)
    late = simulation_metrics(res, settle_s=1.5)
    k = settle_index(res, 1.5)
    assert late.max_suspension_travel_m == pytest.approx(
        np.max(np.abs(res.suspension_travel_m[k:]))
    )
    assert late.max_suspension_travel_m < 0.5 * whole.max_suspension_travel_m
    assert late.max_tyre_deflection_m < 0.2 * whole.max_tyre_deflection_m
    assert late.ride_index_m_s2 < 0.5 * whole.ride_index_m_s2
    # The capacitor and energy totals are end values, not windowed.
    assert late.capacitor_voltage_final_v == whole.capacitor_voltage_final_v > 0


@pytest.mark.parametrize("settle", [-0.1, 2.6, float("nan"), float("inf")])
def test_settle_out_of_range(settle: float) -> None:
    p = SuspensionParams()
    prof = iso_profile_for_run(road_spectrum("C"), p.speed, 3.0, seed=0)
    res = simulate(p, controller_from_name("passive", p), prof, 3.0)
    with pytest.raises(ValueError, match="settle"):
        simulation_metrics(res, settle)
    with pytest.raises(ValueError, match="settle"):
        welch_psds(res, settle)
    assert settle_index(res, 2.5) == round(2.5 / res.time_step_s)


def test_settle_at_the_limit_of_a_record_a_rounding_short() -> None:
    """ADD's step at the paper's values, 0.5 L_i/R_max = 1/5500 s: 5500 steps end a rounding
    short of 1 s, and a settle of duration − 0.5 s is still allowed (it was refused)."""
    p = SuspensionParams()
    ctrl = controller_from_name("add", p)
    prof = iso_profile_for_run(road_spectrum("C"), p.speed, 1.0, seed=0)
    res = simulate(p, ctrl, prof, 1.0)
    assert res.time_step_s == pytest.approx(0.5 * p.Li / p.R_max, rel=1e-3)
    assert res.time_s[-1] <= 1.0
    assert simulation_metrics(res, 0.5).ride_index_m_s2 > 0
    with pytest.raises(ValueError, match="settle"):
        simulation_metrics(res, 0.5 + 1e-6)


# ---------------------------------------------------------------------------------------------
# What the integrator did (issue 18): counts of located switches, fallbacks and held steps


def _two_sine_road(duration_s: float = 6.0) -> RoadProfile:
    """A smooth time road: 1 cm at 1.1 Hz and 4 mm at 3.7 Hz (no double zero within a step)."""
    t = np.arange(0.0, duration_s + 1e-9, 1e-3)
    z = 0.01 * np.sin(2 * np.pi * 1.1 * t) + 0.004 * np.sin(2 * np.pi * 3.7 * t + 1.0)
    return RoadProfile(axis="time", x=t, elevation_m=z)


def _sign_changes(x: np.ndarray) -> int:
    """Sign changes between samples after the first (the start from rest is all zeros)."""
    s = np.sign(x[1:])
    return int(np.count_nonzero(s[1:] != s[:-1]))


def test_a_passive_run_has_circuit_switches_only() -> None:
    p = SuspensionParams()
    res = simulate(p, controller_from_name("passive", p), _two_sine_road(), 6.0)
    n = res.integrator
    assert n is not None
    assert n.located_controller_switches == 0
    assert n.located_switches == n.located_circuit_switches
    # every reversal of ż_sE ends a regeneration stroke and, later, starts one: ≥ 1 switch each
    assert n.located_circuit_switches >= _sign_changes(res.vs_m_s - res.vemd_m_s) > 10
    # the first step's switch (from rest every switching function is zero) is at t = 0: not a
    # switch the integrator failed to locate
    assert n.step_end_fallbacks == 0 and n.held_steps == 0


def test_the_on_off_skyhook_switches_where_its_product_changes_sign() -> None:
    """Hybrid at α = 1 (two-state skyhook): R changes exactly where ż_s ż_su changes sign, so the
    located switches of the law are the sign changes of the sampled product (its zeros lie
    ≥ 39 samples apart on this road: none is missed between samples)."""
    p = SuspensionParams(alpha=1.0)
    res = simulate(p, controller_from_name("hybrid", p), _two_sine_road(), 6.0)
    on = (res.vs_m_s * (res.vs_m_s - res.vu_m_s) >= 0)[1:]
    flips = np.flatnonzero(on[1:] != on[:-1])
    assert flips.size > 20 and np.diff(flips).min() > 5
    assert res.integrator is not None
    assert res.integrator.located_controller_switches == flips.size
    assert res.integrator.held_steps == 0


def test_switches_held_per_step_are_not_located() -> None:
    """max_switches_per_step = 0: nothing is located, every switch waits for a step's end."""
    p = SuspensionParams(alpha=1.0)
    ctrl = controller_from_name("hybrid", p)
    located = simulate(p, ctrl, _two_sine_road(), 6.0).integrator
    held = integrate(p, ctrl, _two_sine_road(), 6.0, 2e-4, max_switches_per_step=0).integrator
    assert located is not None and held is not None
    assert held.located_switches == held.located_controller_switches == 0
    assert held.located_circuit_switches == held.step_end_fallbacks == 0
    # about one held step per switch the located run found (its own switches come a step late)
    assert abs(held.held_steps - located.located_switches) <= 0.05 * located.located_switches


@pytest.mark.parametrize("controller", ["add", "sh-add"])
def test_acceleration_driven_laws_slide_with_the_equivalent_resistance(controller: str) -> None:
    """ADD and SH-ADD slide along z̈_s = 0 (and SH-ADD along ż_s + a z̈_s = 0) with R strictly
    between R_min and R_max: there the surface holds (|σ| ≪ its r.m.s.), without held steps."""
    p = SuspensionParams()
    prof = iso_profile_for_run(road_spectrum("C"), p.speed, 4.0, seed=2)
    res = simulate(p, controller_from_name(controller, p), prof, 4.0)
    assert res.integrator is not None and res.integrator.held_steps == 0
    r, acc, vs = res.resistance_ohm, res.body_acc_m_s2, res.vs_m_s
    between = (r > p.R_min * (1 + 1e-9)) & (r < p.R_max * (1 - 1e-9))
    assert np.mean(between) > 0.01
    on_acc = np.abs(acc) / np.sqrt(np.mean(acc**2))
    if controller == "add":
        assert np.max(on_acc[between]) < 1e-3
    else:
        a = 1.0 / (2.0 * math.pi * p.f_cross)
        on_f2 = np.abs(vs + a * acc) / np.sqrt(np.mean(vs**2))
        assert np.max(np.minimum(on_acc, on_f2)[between]) < 1e-3
