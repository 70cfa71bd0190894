"""Compiled integration loop of the time-domain model (see :mod:`model.simulation`).

State y = (z_s, z_EMD, z_u, ż_s, ż_EMD, ż_u, i, E, ∫Φiv, ∫Ri², ∫c_e v²). The coil's stiff
linear term −(R_lin/L_i) i is integrated exactly by ETDRK4 (Cox & Matthews 2002); everything
else, including −(R − R_lin) i/L_i where R follows the state, is the explicit part.

Switches of the controller and of the rectified circuit are located inside each step and the
step is restarted there. The right-hand side is smooth between switches; its *discrete state*
is an integer code:

* the branch of the resistance law — hybrid (Eq. 17–18): one bit per on-off part that has a
  weight (ż_s ż_su ≥ 0 for the skyhook part, −ż_u ż_su ≥ 0 for the groundhook part); skyhook
  (Eq. 19): R clipped at R_min, R varying with the state between the clips (``SMOOTH``), or
  R_max (ż_s ż_su < 0, ż_su = 0, or clipped at R_max); passive: one branch;
* the circuit, q = m·sgn(ż_sE) ∈ {−1, 0, 1}, with m = 1 in regeneration (Φ|ż_sE| ≥ E and
  i·sgn(ż_sE) ≥ 0, rule v2) and 0 in dissipation — the right-hand side depends on q alone.

Every switch is a zero of one of a few *switching functions*, all linear in
x = (ż_s, ż_EMD, ż_u, i, E): ż_s, ż_u, ż_su (hybrid); ż_s and the clips R_c ż_s − R_min ż_su,
R_c ż_s − R_max ż_su of R_c ż_s/ż_su (skyhook); ż_sE, Φż_sE ∓ E and i (circuit). After each
step the code is evaluated at its end; where it changed, :func:`locate_switch` finds the
earliest zero after which the code differs on the step's cubic Hermite interpolant.

Nothing here has a scale: codes depend on signs and ratios only, and the root finder on values
of the (linear) switching functions, so the model stays positively homogeneous in the road.

All compiled code is in this one module on purpose: numba's on-disk cache of a function is
invalidated only when *its own* source file changes, so a helper compiled into the loop from
another module would stay stale in the cache after an edit there.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from model.controllers import HYBRID, SKYHOOK
from model.params import SuspensionParams

__all__ = [
    "N_OUT",
    "OUT_COLUMNS",
    "circuit_mode",
    "decode_state",
    "discrete_state",
    "kernel_constants",
    "locate_switch",
    "road_table",
    "run",
    "switching_functions",
]

N_STATE = 11
N_OUT = 15
OUT_COLUMNS: tuple[str, ...] = ("zs", "ze", "zu", "vs", "ve", "vu", "i", "e", "wm", "wr", "wf")
OUT_COLUMNS += ("acc_s", "r", "mode", "zg")
_ACC, _R, _MODE, _ZG = 11, 12, 13, 14
_N_COEF = 6  # exp(z/2), exp(z), h/2·φ1(z/2), and the three ETDRK4 weights of the last stage
_CACHE = 6  # full-step coefficient sets kept (one per resistance value met)
# Where R follows the state, R_lin (the exactly integrated part) is renewed when R drifts
# more than this fraction away from it; the rest, (R − R_lin) i / L_i, is explicit.
_R_LIN_DRIFT = 0.02
_TAU_MIN = 1e-6  # sub-steps shorter than this fraction of h are not taken
# x = (ż_s, ż_EMD, ż_u, i, E): the variables the switching functions depend on.
N_SWITCH_VARS = 5
# Skyhook branch between the clips, where R = R_c ż_s/ż_su varies with the state.
SMOOTH = 1
_ROOT_TOL = 1e-10  # bracket width, as a fraction of the step
_ROOT_ITERATIONS = 60
_INV_FACTORIAL = tuple(1.0 / math.factorial(n) for n in range(16))


@njit(cache=True, error_model="numpy")
def circuit_mode(v: float, i: float, e: float, phi: float) -> tuple[float, float]:
    """(m, sgn v): m = 1 in regeneration (Φ|v| ≥ E and i·sgn v ≥ 0, Eq. 15), else 0 (Eq. 16).

    v = ż_sE [m/s], i [A], E [V], Φ [V s/m]. The rectifier's diodes block a current that
    still flows against sgn v, so such a current circulates through R as in dissipation.
    """
    sgn = 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)
    mode = 1.0 if (phi * abs(v) >= e and i * sgn >= 0.0) else 0.0
    return mode, sgn


@njit(cache=True, error_model="numpy")
def discrete_state(
    kind: int,
    coeffs: NDArray[np.float64],
    phi: float,
    vs: float,
    ve: float,
    vu: float,
    i: float,
    e: float,
) -> tuple[int, float]:
    """(code, m) at ż_s, ż_EMD, ż_u [m/s], i [A], E [V]: code = 3·branch + q + 1, m the mode.

    The conditions of :func:`circuit_mode` and of model.controllers' laws, written with
    bitwise operators: evaluated at every step, branches on signs would be mispredicted.
    """
    v = vs - ve
    sgn = int(v > 0.0) - int(v < 0.0)
    regen = int((phi * abs(v) >= e) & (i * sgn >= 0.0))
    code = 1 + regen * sgn
    zsu = vs - vu
    if kind == HYBRID:
        code += 6 * int((coeffs[0] > 0.0) & (vs * zsu >= 0.0))
        code += 3 * int((coeffs[0] < 1.0) & (-vu * zsu >= 0.0))
    elif kind == SKYHOOK:
        ratio = coeffs[0] * vs / zsu
        inside = (zsu != 0.0) & (vs * zsu >= 0.0)
        clip_low = int(ratio <= coeffs[1])
        between = int((ratio > coeffs[1]) & (ratio < coeffs[2]))
        code += 6 - 3 * int(inside) * (2 * clip_low + between)
    return code, float(regen)


@njit(cache=True, error_model="numpy")
def decode_state(kind: int, coeffs: NDArray[np.float64], code: int) -> tuple[float, float, bool]:
    """(q, R [Ω], smooth) of a code; R is meaningless where ``smooth`` (R follows the state)."""
    q = float(code % 3 - 1)
    branch = code // 3  # SMOOTH is branch 1
    if kind == HYBRID:  # the arithmetic of model.controllers.hybrid_resistance
        alpha, r_min, r_max = coeffs[0], coeffs[1], coeffs[2]
        r_sky = r_min if branch >= 2 else r_max
        r_ground = r_min if branch % 2 == 1 else r_max
        return q, alpha * r_sky + (1.0 - alpha) * r_ground, False
    if kind == SKYHOOK:
        if branch == SMOOTH:
            return q, 0.0, True
        return q, coeffs[1] if branch == 0 else coeffs[2], False
    return q, coeffs[0], False


def switching_functions(kind: int, coeffs: NDArray[np.float64], phi: float) -> NDArray[np.float64]:
    """Rows g with g·x = a switching function of x = (ż_s, ż_EMD, ż_u, i, E) (module docstring)."""
    rows = [[1.0, -1.0, 0.0, 0.0, 0.0], [phi, -phi, 0.0, 0.0, -1.0]]
    rows += [[phi, -phi, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 1.0, 0.0]]
    if kind == HYBRID:
        if coeffs[0] > 0.0:
            rows.append([1.0, 0.0, 0.0, 0.0, 0.0])
        if coeffs[0] < 1.0:
            rows.append([0.0, 0.0, 1.0, 0.0, 0.0])
        rows.append([1.0, 0.0, -1.0, 0.0, 0.0])
    elif kind == SKYHOOK:
        rows.append([1.0, 0.0, 0.0, 0.0, 0.0])
        for r_clip in (coeffs[1], coeffs[2]):
            rows.append([coeffs[0] - r_clip, 0.0, r_clip, 0.0, 0.0])
    return np.array(rows, dtype=np.float64)


@njit(cache=True, error_model="numpy")
def hermite_point(
    theta: float,
    x0: NDArray[np.float64],
    d0: NDArray[np.float64],
    x1: NDArray[np.float64],
    d1: NDArray[np.float64],
    out: NDArray[np.float64],
) -> None:
    """Cubic Hermite interpolant at θ ∈ [0, 1] from values x and step-scaled slopes d = h·ẋ."""
    t2 = theta * theta
    b01 = t2 * (3.0 - 2.0 * theta)
    b00 = 1.0 - b01
    b10 = theta * (1.0 - theta) * (1.0 - theta)
    b11 = t2 * (theta - 1.0)
    for j in range(out.size):
        out[j] = b00 * x0[j] + b10 * d0[j] + b01 * x1[j] + b11 * d1[j]


@njit(cache=True, error_model="numpy")
def _cubic_root(g0: float, s0: float, g1: float, s1: float) -> float:
    """θ just past (by _ROOT_TOL) the zero of the Hermite cubic on a step, found by Illinois.

    g0, g1: values at θ = 0, 1 of opposite signs (neither 0); s0, s1: step-scaled
    slopes. The margin puts the state at θ clearly on g1's side, also when it is evaluated
    through another arithmetic route (the codes of :func:`discrete_state`).
    """
    a3 = 2.0 * (g0 - g1) + s0 + s1
    a2 = 3.0 * (g1 - g0) - 2.0 * s0 - s1
    lo, hi = 0.0, 1.0
    f_lo, f_hi = g0, g1
    last = 0
    for _ in range(_ROOT_ITERATIONS):
        if hi - lo <= _ROOT_TOL:
            break
        c = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        if not lo < c < hi:
            c = 0.5 * (lo + hi)
        f_c = ((a3 * c + a2) * c + s0) * c + g0
        if f_c == 0.0:
            hi = c
            break
        if (f_c > 0.0) == (f_hi > 0.0):
            hi, f_hi = c, f_c
            if last == 1:
                f_lo *= 0.5
            last = 1
        else:
            lo, f_lo = c, f_c
            if last == -1:
                f_hi *= 0.5
            last = -1
    return min(hi + _ROOT_TOL, 1.0)


@njit(cache=True, error_model="numpy")
def locate_switch(
    x0: NDArray[np.float64],
    d0: NDArray[np.float64],
    x1: NDArray[np.float64],
    d1: NDArray[np.float64],
    gmat: NDArray[np.float64],
    kind: int,
    coeffs: NDArray[np.float64],
    phi: float,
    code0: int,
    work: NDArray[np.float64],
) -> tuple[float, int]:
    """Earliest switch on a step's Hermite interpolant: (θ ∈ (0, 1], code after it).

    x0, x1: switching variables at the step ends; d0, d1: their derivatives times the step;
    ``gmat`` from :func:`switching_functions`; ``code0`` the state held over the step. Returns
    (1.0, −1) if no zero of a switching function changes the code.
    """
    best, best_code = 1.0, -1
    for row in range(gmat.shape[0]):
        g0 = s0 = g1 = s1 = 0.0
        for j in range(N_SWITCH_VARS):
            w = gmat[row, j]
            g0 += w * x0[j]
            s0 += w * d0[j]
            g1 += w * x1[j]
            s1 += w * d1[j]
        if not ((g0 < 0.0 < g1) or (g1 < 0.0 < g0)):
            continue  # (a zero at an end is no crossing: symmetric under x → −x)
        theta = _cubic_root(g0, s0, g1, s1)
        if theta >= best:
            continue
        hermite_point(theta, x0, d0, x1, d1, work)
        code = discrete_state(kind, coeffs, phi, work[0], work[1], work[2], work[3], work[4])[0]
        if code != code0:
            best, best_code = theta, code
    return best, best_code


def road_table(x: NDArray[np.float64], z: NDArray[np.float64]) -> NDArray[np.float64]:
    """Road array of :func:`run`: rows x (the profile's axis), z [m] and the slopes dz/dx."""
    slopes = np.zeros_like(z)
    slopes[:-1] = np.diff(z) / np.diff(x)  # np.interp's arithmetic
    return np.stack([x, z, slopes])


def kernel_constants(params: SuspensionParams) -> NDArray[np.float64]:
    """Constants array of :func:`run`: the parameters and the inverse 2×2 mass matrix."""
    p = params
    det = p.ms * p.m_emd + p.Ie * (p.ms + p.m_emd)
    masses = [(p.m_emd + p.Ie) / det, p.Ie / det, (p.ms + p.Ie) / det]
    values = [p.ms, p.m_emd, p.mu, p.ks, p.ka, p.kt, p.phi, p.Ie, p.ce, p.Li, p.c_cap]
    return np.array(
        [*values, *masses, 1.0 / p.mu, 1.0 / p.Li, 1.0 / p.c_cap],
        dtype=np.float64,
    )


@njit(cache=True, error_model="numpy")
def _phi_functions(z: float) -> tuple[float, float, float]:
    """φ1(z), φ2(z), φ3(z) of exponential integrators, accurate also for small |z|."""
    if abs(z) < 0.2:  # Taylor series φk(z) = Σ_j z^j / (j + k)!, 12 terms, by Horner
        p1 = p2 = p3 = 0.0
        for j in range(11, -1, -1):
            p1 = p1 * z + _INV_FACTORIAL[j + 1]
            p2 = p2 * z + _INV_FACTORIAL[j + 2]
            p3 = p3 * z + _INV_FACTORIAL[j + 3]
        return p1, p2, p3
    ez = math.exp(z)
    p1 = (ez - 1.0) / z
    p2 = (ez - 1.0 - z) / (z * z)
    p3 = (ez - 1.0 - z - 0.5 * z * z) / (z * z * z)
    return p1, p2, p3


@njit(cache=True, error_model="numpy")
def _etd_coefficients(rate: float, hs: float, out: NDArray[np.float64]) -> None:
    """ETDRK4 coefficients of the linear term −rate·i [1/s] over a step hs [s]."""
    z = -rate * hs
    out[0] = math.exp(0.5 * z)
    out[1] = out[0] * out[0]
    out[2] = 0.5 * hs * _phi_functions(0.5 * z)[0]
    p1, p2, p3 = _phi_functions(z)
    out[3] = hs * (p1 - 3.0 * p2 + 4.0 * p3)
    out[4] = hs * (2.0 * p2 - 4.0 * p3)
    out[5] = hs * (4.0 * p3 - p2)


@njit(cache=True, error_model="numpy")
def _state_resistance(y: NDArray[np.float64], coeffs: NDArray[np.float64]) -> float:
    """R = R_c ż_s/ż_su [Ω] of the skyhook law between its clips, continued a little beyond."""
    r = coeffs[0] * y[3] / (y[3] - y[5])
    if not r >= 0.5 * coeffs[1]:  # (also NaN) far outside the branch: a guard only
        r = 0.5 * coeffs[1]
    return min(r, 2.0 * coeffs[2])


@njit(cache=True, error_model="numpy")
def _derivatives(
    y: NDArray[np.float64],
    zg: float,
    q: float,
    r_held: float,
    smooth: bool,
    coeffs: NDArray[np.float64],
    r_lin: float,
    c: NDArray[np.float64],
    dy: NDArray[np.float64],
) -> float:
    """Right-hand side without the coil's linear term −(R_lin/L_i) i; returns z̈_s [m/s²].

    q = m·sgn(ż_sE) of the held circuit state; R is ``r_held``, or follows the state where
    ``smooth``.
    """
    ks, ka, kt, phi, ce = c[3], c[4], c[5], c[6], c[8]
    zs, ze, zu, vs, ve, vu, i, e = y[0], y[1], y[2], y[3], y[4], y[5], y[6], y[7]
    r = _state_resistance(y, coeffs) if smooth else r_held
    v = vs - ve
    fs = -ks * (zs - zu) - phi * i - ce * v
    fe = -ka * (ze - zu) + phi * i + ce * v
    acc_s = c[11] * fs + c[12] * fe
    dy[0] = vs
    dy[1] = ve
    dy[2] = vu
    dy[3] = acc_s
    dy[4] = c[12] * fs + c[13] * fe
    dy[5] = (ka * (ze - zu) + ks * (zs - zu) - kt * (zu - zg)) * c[14]
    dy[6] = (phi * v - q * e - (r - r_lin) * i) * c[15]
    dy[7] = q * i * c[16]
    dy[8] = phi * i * v
    dy[9] = r * i * i
    dy[10] = ce * v * v
    return acc_s


@njit(cache=True, error_model="numpy")
def _etd_step(
    y: NDArray[np.float64],
    k1: NDArray[np.float64],
    hs: float,
    zg_mid: float,
    zg_end: float,
    coef: NDArray[np.float64],
    q: float,
    r_held: float,
    smooth: bool,
    coeffs: NDArray[np.float64],
    r_lin: float,
    c: NDArray[np.float64],
    work: NDArray[np.float64],
    y1: NDArray[np.float64],
) -> None:
    """One ETDRK4 step of size hs [s] from y (derivative k1 given) into y1, state held.

    ``work`` is a (4, N_STATE) scratch array. E is kept from falling: the rectifier never
    discharges the capacitor, whatever the stage values of i.
    """
    tmp, k2, k3, k4 = work[0], work[1], work[2], work[3]
    i0 = y[6]
    for j in range(N_STATE):
        tmp[j] = y[j] + 0.5 * hs * k1[j]
    tmp[6] = coef[0] * i0 + coef[2] * k1[6]
    ia = tmp[6]
    _derivatives(tmp, zg_mid, q, r_held, smooth, coeffs, r_lin, c, k2)
    for j in range(N_STATE):
        tmp[j] = y[j] + 0.5 * hs * k2[j]
    tmp[6] = coef[0] * i0 + coef[2] * k2[6]
    _derivatives(tmp, zg_mid, q, r_held, smooth, coeffs, r_lin, c, k3)
    for j in range(N_STATE):
        tmp[j] = y[j] + hs * k3[j]
    tmp[6] = coef[0] * ia + coef[2] * (2.0 * k3[6] - k1[6])
    _derivatives(tmp, zg_end, q, r_held, smooth, coeffs, r_lin, c, k4)
    for j in range(N_STATE):
        y1[j] = y[j] + hs / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j])
    y1[6] = coef[1] * i0 + coef[3] * k1[6] + coef[4] * (k2[6] + k3[6]) + coef[5] * k4[6]
    y1[7] = max(y1[7], y[7])


@njit(cache=True, error_model="numpy")
def _road_at(
    t: float, road: NDArray[np.float64], frame: NDArray[np.float64], j: int
) -> tuple[float, int]:
    """z_g(t) [m] as model.simulation.road_input computes it (np.interp's arithmetic).

    ``road`` from :func:`road_table`; ``frame`` = (x_0, dx/dt, z_0): the position is
    x_0 + (dx/dt)·t and z_0 is subtracted. j: index hint, returned updated.
    """
    pos = frame[0] + frame[1] * t
    last = road.shape[1] - 1
    if pos >= road[0, last]:
        return road[1, last] - frame[2], j
    while j > 0 and pos < road[0, j]:
        j -= 1
    while pos >= road[0, j + 1]:
        j += 1
    return (road[2, j] * (pos - road[0, j]) + road[1, j]) - frame[2], j


@njit(cache=True, error_model="numpy")
def _switch_variables(
    y: NDArray[np.float64],
    dy: NDArray[np.float64],
    hs: float,
    rate: float,
    x: NDArray[np.float64],
    d: NDArray[np.float64],
) -> None:
    """x = (ż_s, ż_EMD, ż_u, i, E) of y and d = hs·ẋ (dy plus the linear term −rate·i)."""
    for j in range(N_SWITCH_VARS):
        x[j] = y[3 + j]
        d[j] = hs * dy[3 + j]
    d[3] -= hs * rate * y[6]


@njit(cache=True, error_model="numpy")
def _full_step_coefficients(
    rate: float, h: float, keys: NDArray[np.float64], table: NDArray[np.float64], slot: int
) -> tuple[int, int]:
    """(row of ``table`` holding the coefficients of ``rate`` over h, next slot to fill)."""
    for row in range(keys.size):
        if keys[row] == rate:
            return row, slot
    keys[slot] = rate
    _etd_coefficients(rate, h, table[slot])
    return slot, (slot + 1) % keys.size


@njit(cache=True, nogil=True, error_model="numpy")
def run(
    h: float,
    n_steps: int,
    road: NDArray[np.float64],
    frame: NDArray[np.float64],
    c: NDArray[np.float64],
    kind: int,
    coeffs: NDArray[np.float64],
    gmat: NDArray[np.float64],
    max_events: int,
) -> NDArray[np.float64]:
    """Integrate ``n_steps`` steps of size h [s] from rest; outputs (N_OUT, n_steps + 1).

    ``road``, ``frame``: the road input z_g(t) (:func:`_road_at`); ``c`` from
    :func:`kernel_constants`; ``gmat`` from :func:`model.switching.switching_functions`. Each
    step is restarted at every located switch, at most ``max_events`` times; after that the
    state is held to the step's end.
    """
    out = np.zeros((N_OUT, n_steps + 1))
    y = np.zeros(N_STATE)
    y1 = np.zeros(N_STATE)
    k1 = np.zeros(N_STATE)
    f1 = np.zeros(N_STATE)
    work = np.zeros((4, N_STATE))
    sv = np.zeros((5, N_SWITCH_VARS))  # x0, d0, x1, d1 and scratch of locate_switch
    keys = np.full(_CACHE, -1.0)
    table = np.zeros((_CACHE, _N_COEF))
    sub = np.zeros(_N_COEF)
    phi, inv_li = c[6], c[15]
    slot = row = j_road = 0
    code, mode = discrete_state(kind, coeffs, phi, 0.0, 0.0, 0.0, 0.0, 0.0)
    q, r, smooth = decode_state(kind, coeffs, code)
    r_lin = r
    zg_start = 0.0
    for n in range(n_steps + 1):
        t_n = n * h
        if smooth:
            r_now = _state_resistance(y, coeffs)
            if abs(r_now - r_lin) > _R_LIN_DRIFT * r_lin:
                r_lin = r_now
        else:
            r_lin = r
        acc_s = _derivatives(y, zg_start, q, r, smooth, coeffs, r_lin, c, k1)
        for j in range(N_STATE):
            out[j, n] = y[j]
        out[_ACC, n] = acc_s
        out[_R, n] = coeffs[0] * y[3] / (y[3] - y[5]) if smooth else r  # the law's value
        out[_MODE, n] = mode
        out[_ZG, n] = zg_start
        if n == n_steps:
            break
        zg_half, j_road = _road_at(t_n + 0.5 * h, road, frame, j_road)
        zg_end, j_road = _road_at(t_n + h, road, frame, j_road)
        s = 0.0  # position inside the step [s]
        events = 0
        while True:
            hs = h - s
            if s == 0.0:
                if r_lin * inv_li != keys[row]:
                    row, slot = _full_step_coefficients(r_lin * inv_li, h, keys, table, slot)
                coef = table[row]
                zg_mid = zg_half
            else:
                _etd_coefficients(r_lin * inv_li, hs, sub)
                coef = sub
                zg_mid, j_road = _road_at(t_n + s + 0.5 * hs, road, frame, j_road)
            _etd_step(y, k1, hs, zg_mid, zg_end, coef, q, r, smooth, coeffs, r_lin, c, work, y1)
            code1, mode = discrete_state(kind, coeffs, phi, y1[3], y1[4], y1[5], y1[6], y1[7])
            if code1 == code or events >= max_events:
                break
            # A switch inside the step: find it on the step's Hermite interpolant.
            _derivatives(y1, zg_end, q, r, smooth, coeffs, r_lin, c, f1)
            _switch_variables(y, k1, hs, r_lin * inv_li, sv[0], sv[1])
            _switch_variables(y1, f1, hs, r_lin * inv_li, sv[2], sv[3])
            theta, code_new = locate_switch(
                sv[0], sv[1], sv[2], sv[3], gmat, kind, coeffs, phi, code, sv[4]
            )
            tau = theta * hs
            if code_new < 0 or hs - tau < _TAU_MIN * h:
                break  # none found, or at the step's end: switch there
            if tau >= _TAU_MIN * h:
                _etd_coefficients(r_lin * inv_li, tau, sub)
                zg_mid, j_road = _road_at(t_n + s + 0.5 * tau, road, frame, j_road)
                zg_s, j_road = _road_at(t_n + s + tau, road, frame, j_road)
                _etd_step(y, k1, tau, zg_mid, zg_s, sub, q, r, smooth, coeffs, r_lin, c, work, y1)
                y, y1 = y1, y
                s += tau
            else:
                zg_s, j_road = _road_at(t_n + s, road, frame, j_road)
            code = code_new
            q, r, smooth = decode_state(kind, coeffs, code)
            r_lin = _state_resistance(y, coeffs) if smooth else r
            _derivatives(y, zg_s, q, r, smooth, coeffs, r_lin, c, k1)
            events += 1
        y, y1 = y1, y
        zg_start = zg_end
        if code1 != code:
            code = code1
            q, r, smooth = decode_state(kind, coeffs, code)
    return out
