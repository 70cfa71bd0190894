"""Time-domain simulation of the semi-active modified EMD suspension (SAEMSS), paper Section 3,
with the resistance laws of the paper and those of docs/model.md §3c.

Equations (Eq. 12–16, docs/model.md §3), with z_sE = z_s − z_EMD and v = ż_sE:

    m_s   z̈_s = −k_s (z_s − z_u) + f
    m_EMD z̈_E = −k_a (z_E − z_u) − f
    m_u   z̈_u =  k_a (z_E − z_u) + k_s (z_s − z_u) − k_t (z_u − z_g)
    f = −Φ i − c_e v − I_e (z̈_s − z̈_E)        (Eq. 2 with z_sE; 2×2 mass matrix)
    L_i di/dt = Φ v − R i − m E sgn(v),   c_cap dE/dt = m i sgn(v)

where m = 1 in regeneration mode and 0 in dissipation mode. Regeneration needs Φ|v| ≥ E
(Eq. 15) and, because the rectifier's diodes block reverse current, i·sgn(v) ≥ 0: a current
that still flows against the rectified polarity (it lags v by about L_i/R) circulates through
R alone, as in dissipation mode. Without that condition E would fall below zero whenever
L_i/R is long compared with a velocity half-period (e.g. L_i = 50 mH, R = 0.5 Ω).

Integration scheme (compiled loop in :mod:`model.timedomain.loop`, :mod:`model.timedomain.step`,
:mod:`model.timedomain.switching`) — exponential time differencing
RK4 (Cox & Matthews 2002) on a fixed output grid t = k·h, restarted at every switch:

* the coil current has the stiff linear term −(R/L_i) i (R/L_i reaches 6·10⁴ s⁻¹ over the
  dashboard's slider range); ETDRK4 integrates it exactly, so the step is not bound by L_i/R and
  the quasi-static limit i → (Φ v − E)/R is reproduced for any R/L_i·h; every other state has
  no stiff linear part and ETDRK4 reduces to the classical RK4 there;
* the controller's branch and the circuit mode are held only up to the next switch: at each
  step's end the switching functions (ż_sE, Φ ż_sE ∓ E and i of the circuit; the law's, e.g.
  ż_s, ż_u, ż_su, the clips of R_c ż_s/ż_su, z̈_s — all linear in the state and z_g, see
  :mod:`model.timedomain.switching`) are evaluated with their derivatives; where one changed
  sign, or its cubic Hermite interpolant over the step dips across zero and back, the earliest
  zero after which the discrete state differs is found on that interpolant (Illinois), the
  step is retaken up to that instant and continued from there in the new state. Between the
  clips of the skyhook laws and of the clipped LQR, R (e.g. R_c ż_s/ż_su) is evaluated at every
  stage (the exactly integrated part uses R at the step start, renewed when R drifts 10 % from
  it), so the right-hand side is smooth inside every (sub-)step. ADD and SH-ADD slide along
  their surfaces (σ = z̈_s, …): there R is the equivalent resistance that holds the state on the
  surface (Filippov; :mod:`model.timedomain.sliding`), a discrete state of its own, entered and
  left at located switches. Where the state slides along a circuit's surface (E along
  Φ|ż_sE| with small capacitors) the switches pile up: after ``MAX_SWITCHES_PER_STEP`` in one
  step the state is held to the step's end — dissipation if the circuit was chattering, so
  that E never passes Φ|ż_sE|. E is never allowed to fall (the rectifier never discharges the
  capacitor). ``integrate(..., max_switches_per_step=0)`` is the former scheme, R and mode
  sampled at each step's start and held over it;
* the step, 2·10⁻⁴ s, resolves the fastest mechanical mode of the slider range (EMD mass on
  k_a = 2·10⁶ N/m, ~70 Hz) and road content up to 2.83 cycles/m at 150 km/h (118 Hz) with
  ≥ 40 steps per period. For the switching controllers it is shortened to at most the coil
  time constant L_i/R_max: after each switch of R the current relaxes at R/L_i, and with
  R·h/L_i ≫ 1 that transient would fall inside one step, where the stage quadrature of the
  energies cannot resolve it (the balance error reached 5 % at R_max = 30 Ω, L_i = 0.5 mH).
  ADD and SH-ADD switch (and slide) on z̈_s, which contains i itself: their step is half the
  coil time constant (not below the 10 µs floor). On the washboard (a 5 mm, 1 m sine at
  12 m/s) with R 0.6–20 Ω their metrics converge at fourth order but with a large constant,
  in a slow mode of the body: at L_i/R_max the other metrics were within 0.07 % while the
  maximum suspension travel was 0.57 % (SH-ADD) and 0.28 % (ADD) off the converged value; at
  half of it 0.07 % and 0.02 %. With L_i = 4 mH the capacitor energy was 0.99 % and 0.63 %
  off at L_i/R_max, 0.02 % and 0.08 % at half.
* the energies ∫Φ i v dt, ∫R i² dt and ∫c_e v² dt are integrated as extra states with the
  same stages, so the balance Φ∫iv = ½L_i i² + ∫R i² + ½c_cap E² checks the integrator.

The loop is compiled with numba (``cache=True``: compiled once, then loaded from the cache).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from model.limits import (
    MAX_DURATION_S,
    MIN_TIME_STEP_S,
    check_duration,
    check_steps,
    check_time_step,
)
from model.params import SuspensionParams
from model.roads.profiles import RoadProfile, RoadProfileError
from model.timedomain import loop, step
from model.timedomain.controllers import CONTROLLER_NAMES, Controller, controller_from_name
from model.timedomain.laws.add import ACCELERATION_LAW_COIL_FRACTION
from model.timedomain.laws.registry import LAWS

__all__ = [
    "IntegratorCounts",
    "SimulationResult",
    "simulate",
    "integrate",
    "road_input",
    "DEFAULT_TIME_STEP_S",
    "ACCELERATION_LAW_COIL_FRACTION",
    "default_time_step",
    "MAX_DURATION_S",
    "warm_up",
]

DEFAULT_TIME_STEP_S = 2e-4
# Switches located per step at most; past that (sliding, chattering) the state is held.
MAX_SWITCHES_PER_STEP = 8


@dataclass(frozen=True)
class IntegratorCounts:
    """What the integrator did over a run (counts, see :mod:`model.timedomain.loop`).

    Attributes
    ----------
    located_switches : int
        Switches located inside a step (the step restarted at the zero of a switching
        function, or the zero fell on the step's end).
    located_controller_switches, located_circuit_switches : int
        Of those, the ones that changed the resistance law's branch, and the circuit's state
        q = m·sgn(ż_sE) (a switch may change both).
    step_end_fallbacks : int
        Steps over which the discrete state changed but no zero was located: the switch was
        taken at the step's end.
    held_steps : int
        Steps where the bound on located switches per step was reached with a switch still
        pending, including those where the circuit chattered and dissipation was held.
    """

    located_switches: int
    located_controller_switches: int
    located_circuit_switches: int
    step_end_fallbacks: int
    held_steps: int

    def as_dict(self) -> dict[str, int]:
        """The counts as a plain ``{name: count}`` dict."""
        return {name: int(getattr(self, name)) for name in loop.COUNT_NAMES}


@dataclass(frozen=True)
class SimulationResult:
    """Time histories of one simulation, sampled every ``time_step_s`` (SI units).

    Attributes
    ----------
    time_s : ndarray
        Time t [s].
    zg_m, zs_m, zemd_m, zu_m : ndarray
        Road, body, EMD-mass and wheel displacements [m].
    vs_m_s, vemd_m_s, vu_m_s : ndarray
        Body, EMD-mass and wheel velocities [m/s].
    body_acc_m_s2 : ndarray
        Body acceleration z̈_s [m/s²].
    current_a : ndarray
        Coil current i [A].
    capacitor_v : ndarray
        Capacitor voltage E [V].
    resistance_ohm : ndarray
        Circuit resistance R [Ω] the controller's law gives at each sample (between samples
        R switches at the located instants).
    regenerating : ndarray of bool
        True where the circuit is in regeneration mode (Eq. 15), False in dissipation (Eq. 16).
    energy_mechanical_in_j : ndarray
        ∫Φ i ż_sE dt, mechanical power into the circuit, cumulative [J].
    energy_resistor_j, energy_friction_j : ndarray
        ∫R i² dt and ∫c_e ż_sE² dt, cumulative [J].
    controller : str
        Name of the resistance law.
    params : SuspensionParams
    time_step_s : float
        Integration (and sampling) step h [s].
    integrator : IntegratorCounts or None
        What the integrator did (switches located, fallbacks, held steps); None for a result
        not made by :func:`integrate`.
    """

    time_s: NDArray[np.float64]
    zg_m: NDArray[np.float64]
    zs_m: NDArray[np.float64]
    zemd_m: NDArray[np.float64]
    zu_m: NDArray[np.float64]
    vs_m_s: NDArray[np.float64]
    vemd_m_s: NDArray[np.float64]
    vu_m_s: NDArray[np.float64]
    body_acc_m_s2: NDArray[np.float64]
    current_a: NDArray[np.float64]
    capacitor_v: NDArray[np.float64]
    resistance_ohm: NDArray[np.float64]
    regenerating: NDArray[np.bool_]
    energy_mechanical_in_j: NDArray[np.float64]
    energy_resistor_j: NDArray[np.float64]
    energy_friction_j: NDArray[np.float64]
    controller: str
    params: SuspensionParams
    time_step_s: float
    integrator: IntegratorCounts | None = None

    @property
    def energy_capacitor_j(self) -> NDArray[np.float64]:
        """Energy stored in the capacitor, ½ c_cap E² [J]."""
        return 0.5 * self.params.c_cap * self.capacitor_v**2

    @property
    def energy_coil_j(self) -> NDArray[np.float64]:
        """Magnetic energy of the coil, ½ L_i i² [J]."""
        return 0.5 * self.params.Li * self.current_a**2

    @property
    def energy_balance_error(self) -> float:
        """Relative closing error of the circuit's energy balance at the end (docs/model.md §3).

        (∫Φ i v − ½L i² − ∫R i² − ½c E²) / ∫Φ i v; 0 for an exact integrator.
        """
        w_in = float(self.energy_mechanical_in_j[-1])
        w_out = float(
            self.energy_coil_j[-1] + self.energy_resistor_j[-1] + self.energy_capacitor_j[-1]
        )
        return (w_in - w_out) / w_in if w_in > 0 else 0.0

    @property
    def suspension_travel_m(self) -> NDArray[np.float64]:
        """z_s − z_u [m]."""
        return self.zs_m - self.zu_m

    @property
    def tyre_deflection_m(self) -> NDArray[np.float64]:
        """z_u − z_g [m]."""
        return self.zu_m - self.zg_m


def road_input(profile: RoadProfile, speed_m_s: float) -> Callable[[NDArray], NDArray]:
    """z_g(t) [m] fed to the model: the profile at ``speed_m_s``, shifted so z_g(0) = 0.

    The model starts at rest in static equilibrium (all states zero); removing the profile's
    initial elevation avoids a spurious step at t = 0 (a constant offset has no other effect).
    """
    z0 = float(profile.elevation_at(0.0, speed_m_s))

    def zg(t: NDArray) -> NDArray:
        return profile.elevation_at(t, speed_m_s) - z0

    return zg


def _fastest_rates(params: SuspensionParams, r_low: float) -> tuple[float, float]:
    """(ω [rad/s], λ [1/s]): fastest oscillation and damping rate of the explicit part.

    ω covers the wheel on k_t + k_s + k_a, the EMD mass on k_a, the body on k_s, the
    coil–mass exchange Φ/√(L_i m) and the coil–capacitor exchange 1/√(L_i c_cap) while
    regenerating; λ the damping (c_e + Φ²/R) of the relative EMD motion (its current reaches
    the mechanics one stage late, so it counts as explicit) and the capacitor's charging rate
    1/(R c_cap) (E is explicit: only the coil's −R i/L_i is integrated exactly). The circuit's
    rates matter below c_cap ≈ 10⁻³ F; with 1 µF they made the run diverge at the 0.2 ms step.
    """
    p = params
    det = p.ms * p.m_emd + p.Ie * (p.ms + p.m_emd)  # of the 2×2 mass matrix
    m_rel = det / (p.ms + p.m_emd)  # effective mass of z_sE = z_s − z_EMD
    omega = max(
        math.sqrt((p.kt + p.ks + p.ka) / p.mu),
        math.sqrt(p.ka * (p.ms + p.Ie) / det),
        math.sqrt(p.ks * (p.m_emd + p.Ie) / det),
        p.phi / math.sqrt(p.Li * m_rel),
        1.0 / math.sqrt(p.Li * p.c_cap),
    )
    return omega, max((p.ce + p.phi**2 / r_low) / m_rel, 1.0 / (r_low * p.c_cap))


def default_time_step(params: SuspensionParams, controller: Controller) -> float:
    """Integration step h [s] for ``params`` and ``controller``.

    2e-4 s, shortened where the parameters are stiffer than the paper's: to 1/ω and 1.5/λ of
    the fastest oscillation and damping rate (accuracy and stability of the RK4 part), and, for
    switching controllers, to the coil time constant L_i/R_max times the law's
    :attr:`~model.timedomain.laws.spec.LawSpec.coil_fraction` (ADD and SH-ADD:
    :data:`ACCELERATION_LAW_COIL_FRACTION`), not below :data:`MIN_TIME_STEP_S` (see the
    module docstring).

    Raises
    ------
    ValueError
        If that step would be below :data:`MIN_TIME_STEP_S` (parameters too stiff to simulate).
    """
    law = LAWS[controller.kind]
    omega, damping = _fastest_rates(params, params.R_min if law.switches else params.R)
    h = min(DEFAULT_TIME_STEP_S, 1.0 / omega, 1.5 / damping)
    if law.switches:
        coil = params.Li / params.R_max
        h = min(h, coil)
        if law.coil_fraction < 1.0:
            h = min(h, max(law.coil_fraction * coil, MIN_TIME_STEP_S))
    if h < MIN_TIME_STEP_S:
        raise ValueError(
            f"these parameters are too stiff to simulate: they need a time step of {h:.2g} s, "
            f"below the {MIN_TIME_STEP_S:g} s allowed (fastest rates ω = {omega:.3g} rad/s, "
            f"λ = {damping:.3g} 1/s); lower phi or ce, or raise m_emd, Ie, Li or c_cap"
        )
    return h


def simulate(
    params: SuspensionParams,
    controller: Controller,
    profile: RoadProfile,
    duration_s: float | None = None,
    time_step_s: float | None = None,
) -> SimulationResult:
    """Simulate the modified EMD suspension over ``profile`` at ``params.speed`` (Eq. 12–19).

    Parameters
    ----------
    params : SuspensionParams
        Model parameters (k_a, m_EMD, c_cap, … and the vehicle speed).
    controller : Controller
        Resistance law (see :func:`model.timedomain.controllers.controller_from_name`).
    profile : RoadProfile
        Road; passed at ``params.speed`` (time profiles are used as they are).
    duration_s : float, optional
        Simulated time [s]; default the whole profile. At most the profile's length.
    time_step_s : float, optional
        Integration step h [s], 1e-5 ≤ h ≤ 1e-3; default :func:`default_time_step`.

    Returns
    -------
    SimulationResult

    Raises
    ------
    ValueError
        For a duration longer than the road (RoadProfileError), non-positive or over
        :data:`model.limits.MAX_DURATION_S`, a step out of range, or more steps than
        :data:`model.limits.MAX_STEPS` (:class:`model.limits.LimitError`).
    """
    available = profile.max_duration_s(params.speed)
    duration = check_duration(available if duration_s is None else duration_s)
    if duration > available * (1 + 1e-9):
        raise RoadProfileError(
            f"road {profile.name!r} is too short: it covers {available:.3g} s at "
            f"{params.speed:g} m/s, {duration:g} s requested"
        )
    if time_step_s is None:
        time_step_s = default_time_step(params, controller)
    check_steps(duration, check_time_step(time_step_s))
    return integrate(params, controller, profile, duration, time_step_s)


_TABLE_CHUNK = 1 << 18


def _road_table(x: NDArray[np.float64], z: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`model.timedomain.step.road_table`, filled in place by chunks: no temporary of the
    road's size (a road of 3.2·10⁶ samples would need four of 26 MB, freed into the heap just
    before the loop allocates its record)."""
    n = x.size
    table = np.empty((3, n))
    table[0] = x
    table[1] = z
    slopes = table[2]
    slopes[-1] = 0.0
    dx = np.empty(min(_TABLE_CHUNK, max(n - 1, 1)))
    for i in range(0, n - 1, _TABLE_CHUNK):
        j = min(i + _TABLE_CHUNK, n - 1)
        np.subtract(z[i + 1 : j + 1], z[i:j], out=slopes[i:j])
        np.subtract(x[i + 1 : j + 1], x[i:j], out=dx[: j - i])
        slopes[i:j] /= dx[: j - i]  # np.diff(z) / np.diff(x), as np.interp computes it
    return table


def integrate(
    params: SuspensionParams,
    controller: Controller,
    profile: RoadProfile,
    duration_s: float,
    time_step_s: float,
    max_switches_per_step: int = MAX_SWITCHES_PER_STEP,
) -> SimulationResult:
    """:func:`simulate` without its checks of the inputs: any step h > 0 [s].

    For convergence studies below the smallest step :func:`simulate` accepts. The step is
    adjusted to divide ``duration_s`` [s] evenly; ``max_switches_per_step`` bounds the
    switches located per step (0: R and the circuit mode held over each step; the result's
    ``integrator`` counts what happened).
    """
    n_steps = max(round(duration_s / time_step_s), 1)
    h = duration_s / n_steps
    coeffs = controller.coeff_array()
    x_rate = 1.0 if profile.axis == "time" else params.speed  # as RoadProfile.elevation_at
    frame = np.array([profile.x[0], x_rate, profile.elevation_m[0]])
    out, counts = loop.run(
        h,
        n_steps,
        _road_table(profile.x, profile.elevation_m),
        frame,
        step.kernel_constants(params),
        controller.kind,
        coeffs,
        max_switches_per_step,
    )
    if not np.all(np.isfinite(out[:, -1])):
        raise FloatingPointError("the simulation diverged (non-finite state)")
    col = dict(zip(loop.OUT_COLUMNS, out, strict=True))
    return SimulationResult(
        time_s=np.arange(n_steps + 1, dtype=np.float64) * h,
        zg_m=col["zg"],
        zs_m=col["zs"],
        zemd_m=col["ze"],
        zu_m=col["zu"],
        vs_m_s=col["vs"],
        vemd_m_s=col["ve"],
        vu_m_s=col["vu"],
        body_acc_m_s2=col["acc_s"],
        current_a=col["i"],
        capacitor_v=col["e"],
        resistance_ohm=col["r"],
        regenerating=col["mode"] > 0.5,
        energy_mechanical_in_j=col["wm"],
        energy_resistor_j=col["wr"],
        energy_friction_j=col["wf"],
        controller=controller.name,
        params=params,
        time_step_s=h,
        integrator=IntegratorCounts(*(int(k) for k in counts)),
    )


def warm_up(names: Sequence[str] = CONTROLLER_NAMES) -> None:
    """Compile (or load from numba's cache) the simulation loop of each law of ``names``
    (default every law; each law has a loop of its own, :func:`model.timedomain.loop.law_run`,
    ~0.5 s to load from the cache)."""
    params = SuspensionParams()
    profile = RoadProfile(axis="time", x=np.array([0.0, 0.1]), elevation_m=np.array([0.0, 0.01]))
    for name in names:
        simulate(params, controller_from_name(name, params), profile, 0.01)
