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
another module would stay stale in the cache after an edit there. The helpers of the loop's
every step are inlined by numba (``inline="always"``), and the loop passes them tuples and
rows of 2-D arrays rather than 1-D arrays: each array handed to a compiled function or
swapped costs an atomic reference count, which made up half the loop's time.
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
    "n_switching_functions",
    "road_table",
    "run",
    "switching_values",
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
_R_LIN_DRIFT = 0.1
_TAU_MIN = 1e-6  # sub-steps shorter than this fraction of h are not taken
# x = (ż_s, ż_EMD, ż_u, i, E): the variables the switching functions depend on.
N_SWITCH_VARS = 5
# Skyhook branch between the clips, where R = R_c ż_s/ż_su varies with the state.
SMOOTH = 1
_ROOT_TOL = 1e-10  # bracket width, as a fraction of the step
_ROOT_ITERATIONS = 60
_ROW_I = 3  # the switching function i
_INV_FACTORIAL = tuple(1.0 / math.factorial(n) for n in range(16))
# The constants of a law (Controller.coeff_array as a tuple): passive (R,); hybrid
# (α, R_min, R_max); skyhook (R_c, R_min, R_max).
Law = tuple[float, float, float]


@njit(cache=True, error_model="numpy", inline="always")
def circuit_mode(v: float, i: float, e: float, phi: float) -> tuple[float, float]:
    """(m, sgn v): m = 1 in regeneration (Φ|v| ≥ E and i·sgn v ≥ 0, Eq. 15), else 0 (Eq. 16).

    v = ż_sE [m/s], i [A], E [V], Φ [V s/m]. The rectifier's diodes block a current that
    still flows against sgn v, so such a current circulates through R as in dissipation.
    """
    sgn = 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)
    mode = 1.0 if (phi * abs(v) >= e and i * sgn >= 0.0) else 0.0
    return mode, sgn


@njit(cache=True, error_model="numpy", inline="always")
def discrete_state(
    kind: int,
    law: Law,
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
        code += 6 * int((law[0] > 0.0) & (vs * zsu >= 0.0))
        code += 3 * int((law[0] < 1.0) & (-vu * zsu >= 0.0))
    elif kind == SKYHOOK:
        ratio = law[0] * vs / zsu
        inside = (zsu != 0.0) & (vs * zsu >= 0.0)
        clip_low = int(ratio <= law[1])
        between = int((ratio > law[1]) & (ratio < law[2]))
        code += 6 - 3 * int(inside) * (2 * clip_low + between)
    return code, float(regen)


@njit(cache=True, error_model="numpy", inline="always")
def decode_state(kind: int, law: Law, code: int) -> tuple[float, float, bool]:
    """(q, R [Ω], smooth) of a code; R is meaningless where ``smooth`` (R follows the state)."""
    q = float(code % 3 - 1)
    branch = code // 3  # SMOOTH is branch 1
    if kind == HYBRID:  # the arithmetic of model.controllers.hybrid_resistance
        alpha, r_min, r_max = law[0], law[1], law[2]
        r_sky = r_min if branch >= 2 else r_max
        r_ground = r_min if branch % 2 == 1 else r_max
        return q, alpha * r_sky + (1.0 - alpha) * r_ground, False
    if kind == SKYHOOK:
        if branch == SMOOTH:
            return q, 0.0, True
        return q, law[1] if branch == 0 else law[2], False
    return q, law[0], False


@njit(cache=True, error_model="numpy")
def n_switching_functions(kind: int, law: Law) -> int:
    """How many switching functions :func:`switching_values` writes for the law ``kind``."""
    if kind == HYBRID:
        return 5 + int(law[0] > 0.0) + int(law[0] < 1.0)
    return 7 if kind == SKYHOOK else 4


@njit(cache=True, error_model="numpy", inline="always")
def _switching_row(
    kind: int,
    law: Law,
    phi: float,
    x: tuple[float, float, float, float, float],
    gv: NDArray[np.float64],
    ig: int,
) -> None:
    """The switching functions at x = (ż_s, ż_EMD, ż_u, i, E) into gv[ig] (module docstring).

    All are linear in x, so the same map takes ẋ to their time derivatives.
    """
    vs, ve, vu, i, e = x
    v = vs - ve
    zsu = vs - vu
    gv[ig, 0] = v
    gv[ig, 1] = phi * v - e
    gv[ig, 2] = phi * v + e
    gv[ig, _ROW_I] = i
    if kind == HYBRID:
        gv[ig, 4] = zsu
        row = 5
        if law[0] > 0.0:  # the skyhook part has a weight
            gv[ig, row] = vs
            row += 1
        if law[0] < 1.0:  # the groundhook part has a weight
            gv[ig, row] = vu
    elif kind == SKYHOOK:
        gv[ig, 4] = vs
        gv[ig, 5] = law[0] * vs - law[1] * zsu  # R_c ż_s/ż_su = R_min
        gv[ig, 6] = law[0] * vs - law[2] * zsu  # R_c ż_s/ż_su = R_max


@njit(cache=True, error_model="numpy")
def switching_values(
    kind: int,
    law: Law,
    phi: float,
    sv: NDArray[np.float64],
    ix: int,
    gv: NDArray[np.float64],
    ig: int,
) -> None:
    """The switching functions at x = sv[ix] = (ż_s, ż_EMD, ż_u, i, E) into gv[ig].

    (Rows of 2-D arrays rather than 1-D arrays: views and array swaps in the loop cost atomic
    reference counts.)
    """
    _switching_row(kind, law, phi, (sv[ix, 0], sv[ix, 1], sv[ix, 2], sv[ix, 3], sv[ix, 4]), gv, ig)


@njit(cache=True, error_model="numpy", inline="always")
def _switching_at(
    kind: int,
    law: Law,
    phi: float,
    w: NDArray[np.float64],
    iy: int,
    ik: int,
    rate: float,
    gv: NDArray[np.float64],
    rows: tuple[int, int],
) -> None:
    """Switching functions at the state w[iy], and their derivatives from w[ik] (the right-
    hand side without the linear term −rate·i), into gv[rows[0]], gv[rows[1]]."""
    x = (w[iy, 3], w[iy, 4], w[iy, 5], w[iy, 6], w[iy, 7])
    _switching_row(kind, law, phi, x, gv, rows[0])
    xd = (w[ik, 3], w[ik, 4], w[ik, 5], w[ik, 6] - rate * w[iy, 6], w[ik, 7])
    _switching_row(kind, law, phi, xd, gv, rows[1])


@njit(cache=True, error_model="numpy")
def hermite_point(
    theta: float, hs: float, sv: NDArray[np.float64], rows: tuple[int, int, int, int], iw: int
) -> None:
    """Cubic Hermite interpolant at θ ∈ [0, 1] of a step hs [s] into sv[iw].

    ``rows``: the rows of sv holding x and ẋ at the step's start, x and ẋ at its end.
    """
    i0, id0, i1, id1 = rows
    t2 = theta * theta
    b01 = t2 * (3.0 - 2.0 * theta)
    b00 = 1.0 - b01
    b10 = theta * (1.0 - theta) * (1.0 - theta) * hs
    b11 = t2 * (theta - 1.0) * hs
    for j in range(sv.shape[1]):
        sv[iw, j] = b00 * sv[i0, j] + b10 * sv[id0, j] + b01 * sv[i1, j] + b11 * sv[id1, j]


@njit(cache=True, error_model="numpy", inline="always")
def _opposite(a: float, b: float) -> bool:
    """a and b of opposite signs, neither zero (chained comparisons compile to slow code)."""
    return (a < 0.0 and b > 0.0) or (a > 0.0 and b < 0.0)


@njit(cache=True, error_model="numpy", inline="always")
def _may_dip(g0: float, s0: float, g1: float, s1: float) -> bool:
    """Whether the Hermite cubic (ends g0, g1 of one sign; slopes × step s0, s1) may dip
    across zero: it heads towards zero at the start and away at the end (an S-shaped dip would
    be motion the step does not resolve), and Hermite's basis, which bounds |cubic − linear
    part| by 4/27 (|s0| + |s1|), lets it reach zero.
    """
    above = g0 > 0.0 and g1 > 0.0 and s0 < 0.0 and s1 > 0.0
    below = g0 < 0.0 and g1 < 0.0 and s0 > 0.0 and s1 < 0.0
    return (above or below) and min(abs(g0), abs(g1)) <= (4.0 / 27.0) * (abs(s0) + abs(s1))


@njit(cache=True, error_model="numpy")
def _first_bracket(g0: float, s0: float, g1: float, s1: float, dips: bool) -> tuple[float, float]:
    """(θ_lo, θ_hi) around the first zero in (0, 1) of the Hermite cubic; θ_hi < 0 if none.

    g0, g1: values at θ = 0, 1; s0, s1: slopes times the step. A zero at an end is no
    crossing (symmetric under g → −g). Where both ends have the same sign, the cubic may still
    dip across zero and back inside the step (a brief switch, see :func:`_may_dip`): the
    bracket then ends at its extremum. ``dips``: whether to look for such a dip at all.
    """
    if _opposite(g0, g1):
        return 0.0, 1.0
    if not (dips and _may_dip(g0, s0, g1, s1)):
        return 0.0, -1.0
    a3 = 2.0 * (g0 - g1) + s0 + s1
    a2 = 3.0 * (g1 - g0) - 2.0 * s0 - s1
    disc = a2 * a2 - 3.0 * a3 * s0  # of the derivative s0 + 2 a2 θ + 3 a3 θ²
    if disc <= 0.0:
        return 0.0, -1.0
    q = -(a2 + math.copysign(math.sqrt(disc), a2))
    best = -1.0
    for theta in (q / (3.0 * a3), s0 / q):  # the derivative's zeros (stable form)
        if not (theta > 0.0 and theta < 1.0 and (best < 0.0 or theta < best)):
            continue
        if (((a3 * theta + a2) * theta + s0) * theta + g0 > 0.0) != (g0 > 0.0):
            best = theta  # the cubic is across zero there
    return 0.0, best


@njit(cache=True, error_model="numpy")
def _cubic_root(g0: float, s0: float, g1: float, s1: float, lo: float, hi: float) -> float:
    """θ just past (by _ROOT_TOL) a zero of the Hermite cubic in the bracket [lo, hi].

    g0, g1: values at θ = 0, 1; s0, s1: slopes times the step; the cubic has opposite signs
    at lo and hi. Illinois (modified regula falsi). The margin puts the state at θ clearly on
    the far side, also when it is evaluated through another arithmetic route (the codes of
    :func:`discrete_state`).
    """
    a3 = 2.0 * (g0 - g1) + s0 + s1
    a2 = 3.0 * (g1 - g0) - 2.0 * s0 - s1
    f_lo = ((a3 * lo + a2) * lo + s0) * lo + g0
    f_hi = ((a3 * hi + a2) * hi + s0) * hi + g0
    last = 0
    for _ in range(_ROOT_ITERATIONS):
        if hi - lo <= _ROOT_TOL:
            break
        c = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        if not (c > lo and c < hi):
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
    hs: float,
    sv: NDArray[np.float64],
    gv: NDArray[np.float64],
    g_rows: tuple[int, int, int, int],
    kind: int,
    law: Law,
    phi: float,
    code0: int,
    iw: int,
    stiff: bool,
) -> tuple[float, int]:
    """Earliest switch on the Hermite interpolant of a step hs [s]: (θ ∈ (0, 1], code after).

    ``sv`` rows 0–3: the switching variables x = (ż_s, ż_EMD, ż_u, i, E) and ẋ at the step's
    start, x and ẋ at its end; sv[iw] is scratch. ``g_rows`` index the same four in ``gv``,
    the switching functions (:func:`switching_values`) and their derivatives. ``code0``
    is the state held over the step. ``stiff``: the coil relaxes within the step (R_lin h/L_i
    > 1), where the cubic does not follow i between the ends: no dip of i is looked for.
    Returns (1.0, −1) if no zero of a switching function changes the code.
    """
    i0, id0, i1, id1 = g_rows
    best, best_code = 1.0, -1
    for row in range(gv.shape[1]):
        g0, s0, g1, s1 = gv[i0, row], hs * gv[id0, row], gv[i1, row], hs * gv[id1, row]
        lo, hi = _first_bracket(g0, s0, g1, s1, not (stiff and row == _ROW_I))
        if hi < 0.0 or lo >= best:
            continue
        theta = _cubic_root(g0, s0, g1, s1, lo, hi)
        if theta >= best:
            continue
        hermite_point(theta, hs, sv, (0, 1, 2, 3), iw)
        x = (sv[iw, 0], sv[iw, 1], sv[iw, 2], sv[iw, 3], sv[iw, 4])
        code = discrete_state(kind, law, phi, x[0], x[1], x[2], x[3], x[4])[0]
        if code != code0:
            best, best_code = theta, code
    return best, best_code


@njit(cache=True, error_model="numpy", inline="always")
def _may_switch(
    hs: float, gv: NDArray[np.float64], rows: tuple[int, int, int, int], stiff: bool
) -> bool:
    """Whether a switching function may have a zero inside the step: a cheap superset of
    the cases :func:`locate_switch` examines (run at every step, so without branches)."""
    i0, id0, i1, id1 = rows
    bound = (4.0 / 27.0) * hs
    found = False
    for row in range(gv.shape[1]):
        a, b = gv[i0, row], gv[i1, row]
        near = min(abs(a), abs(b)) <= bound * (abs(gv[id0, row]) + abs(gv[id1, row]))
        found |= ((a < 0.0) != (b < 0.0)) | (near & ((not stiff) | (row != _ROW_I)))
    return found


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
def _etd_coefficients(rate: float, hs: float, table: NDArray[np.float64], row: int) -> None:
    """ETDRK4 coefficients of the linear term −rate·i [1/s] over a step hs [s] → table[row]."""
    z = -rate * hs
    e_half = math.exp(0.5 * z)
    table[row, 0] = e_half
    table[row, 1] = e_half * e_half
    table[row, 2] = 0.5 * hs * _phi_functions(0.5 * z)[0]
    p1, p2, p3 = _phi_functions(z)
    table[row, 3] = hs * (p1 - 3.0 * p2 + 4.0 * p3)
    table[row, 4] = hs * (2.0 * p2 - 4.0 * p3)
    table[row, 5] = hs * (4.0 * p3 - p2)


@njit(cache=True, error_model="numpy", inline="always")
def _state_resistance(w: NDArray[np.float64], iy: int, law: Law) -> float:
    """R = R_c ż_s/ż_su [Ω] at the state w[iy] (the skyhook law between its clips).

    Continued a little beyond the clips (stages of a step may go there), and bounded far
    beyond them as a guard only.
    """
    r = law[0] * w[iy, 3] / (w[iy, 3] - w[iy, 5])
    if not r >= 0.5 * law[1]:  # (also NaN)
        r = 0.5 * law[1]
    return min(r, 2.0 * law[2])


@njit(cache=True, error_model="numpy", inline="always")
def _derivatives(
    w: NDArray[np.float64],
    iy: int,
    zg: float,
    held: tuple[float, float, bool, float],
    law: Law,
    c: NDArray[np.float64],
    idy: int,
) -> None:
    """Right-hand side at the state w[iy] into w[idy], without the linear term −(R_lin/L_i) i.

    ``held`` = (q, R, smooth, R_lin): q = m·sgn(ż_sE) of the held circuit state; R [Ω] is
    held, or follows the state where ``smooth``; R_lin [Ω] is integrated exactly.
    """
    q, r_held, smooth, r_lin = held
    ks, ka, kt, phi, ce = c[3], c[4], c[5], c[6], c[8]
    zs, ze, zu, vs, ve, vu = w[iy, 0], w[iy, 1], w[iy, 2], w[iy, 3], w[iy, 4], w[iy, 5]
    i, e = w[iy, 6], w[iy, 7]
    r = _state_resistance(w, iy, law) if smooth else r_held
    v = vs - ve
    fs = -ks * (zs - zu) - phi * i - ce * v
    fe = -ka * (ze - zu) + phi * i + ce * v
    w[idy, 0] = vs
    w[idy, 1] = ve
    w[idy, 2] = vu
    w[idy, 3] = c[11] * fs + c[12] * fe
    w[idy, 4] = c[12] * fs + c[13] * fe
    w[idy, 5] = (ka * (ze - zu) + ks * (zs - zu) - kt * (zu - zg)) * c[14]
    w[idy, 6] = (phi * v - q * e - (r - r_lin) * i) * c[15]
    w[idy, 7] = q * i * c[16]
    w[idy, 8] = phi * i * v
    w[idy, 9] = r * i * i
    w[idy, 10] = ce * v * v


# Rows of the work array of run(): two states and two derivatives (a step's start and end,
# exchanged by index), and the stages of the step.
_TMP, _K2, _K3, _K4, _N_WORK = 4, 5, 6, 7, 8


@njit(cache=True, error_model="numpy", inline="always")
def _etd_step(
    w: NDArray[np.float64],
    iy: int,
    ik1: int,
    hs: float,
    zg_mid: float,
    zg_end: float,
    table: NDArray[np.float64],
    ic: int,
    held: tuple[float, float, bool, float],
    law: Law,
    c: NDArray[np.float64],
    iy1: int,
) -> None:
    """One ETDRK4 step of size hs [s] from w[iy] (derivative w[ik1] given) into w[iy1].

    Coefficients table[ic] (:func:`_etd_coefficients`), state ``held``. E is kept from
    falling: the rectifier never discharges the capacitor, whatever the stage values of i.
    """
    i0 = w[iy, 6]
    for j in range(N_STATE):
        w[_TMP, j] = w[iy, j] + 0.5 * hs * w[ik1, j]
    w[_TMP, 6] = table[ic, 0] * i0 + table[ic, 2] * w[ik1, 6]
    ia = w[_TMP, 6]
    _derivatives(w, _TMP, zg_mid, held, law, c, _K2)
    for j in range(N_STATE):
        w[_TMP, j] = w[iy, j] + 0.5 * hs * w[_K2, j]
    w[_TMP, 6] = table[ic, 0] * i0 + table[ic, 2] * w[_K2, 6]
    _derivatives(w, _TMP, zg_mid, held, law, c, _K3)
    for j in range(N_STATE):
        w[_TMP, j] = w[iy, j] + hs * w[_K3, j]
    w[_TMP, 6] = table[ic, 0] * ia + table[ic, 2] * (2.0 * w[_K3, 6] - w[ik1, 6])
    _derivatives(w, _TMP, zg_end, held, law, c, _K4)
    for j in range(N_STATE):
        w[iy1, j] = w[iy, j] + hs / 6.0 * (w[ik1, j] + 2.0 * (w[_K2, j] + w[_K3, j]) + w[_K4, j])
    w[iy1, 6] = (
        table[ic, 1] * i0
        + table[ic, 3] * w[ik1, 6]
        + table[ic, 4] * (w[_K2, 6] + w[_K3, 6])
        + table[ic, 5] * w[_K4, 6]
    )
    w[iy1, 7] = max(w[iy1, 7], w[iy, 7])


@njit(cache=True, error_model="numpy", inline="always")
def _road_at(
    t: float, road: NDArray[np.float64], frame: tuple[float, float, float], j: int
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


@njit(cache=True, error_model="numpy", inline="always")
def _switch_variables(
    w: NDArray[np.float64],
    iy: int,
    idy: int,
    rate: float,
    sv: NDArray[np.float64],
    ix: int,
    ixd: int,
) -> None:
    """sv[ix] = (ż_s, ż_EMD, ż_u, i, E) of w[iy]; sv[ixd] its derivative: w[idy] − rate·i."""
    for j in range(N_SWITCH_VARS):
        sv[ix, j] = w[iy, 3 + j]
        sv[ixd, j] = w[idy, 3 + j]
    sv[ixd, 3] -= rate * w[iy, 6]


@njit(cache=True, error_model="numpy")
def _full_step_coefficients(
    rate: float, h: float, keys: NDArray[np.float64], table: NDArray[np.float64], slot: int
) -> tuple[int, int]:
    """(row of ``table`` holding the coefficients of ``rate`` over h, next slot to fill)."""
    for row in range(keys.size):
        if keys[row] == rate:
            return row, slot
    keys[slot] = rate
    _etd_coefficients(rate, h, table, slot)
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
    max_events: int,
) -> NDArray[np.float64]:
    """Integrate ``n_steps`` steps of size h [s] from rest; outputs (N_OUT, n_steps + 1).

    ``road``, ``frame``: the road input z_g(t) (:func:`_road_at`); ``c`` from
    :func:`kernel_constants`. Each step is restarted at every located switch, at most
    ``max_events`` times; after that the state is held to the step's end.
    """
    law = (coeffs[0], coeffs[1], coeffs[2])  # a tuple: arrays passed around cost refcounts
    road_frame = (frame[0], frame[1], frame[2])
    out = np.zeros((N_OUT, n_steps + 1))
    w = np.zeros((_N_WORK, N_STATE))
    iy, iy1, ik, ik1 = 0, 1, 2, 3  # state and derivative at a step's start, at its end
    # x = (ż_s, ż_EMD, ż_u, i, E) and ẋ at a step's start and end, scratch (filled to locate
    # a switch); the switching functions and their derivatives at the start and end (rows
    # exchanged by index)
    sv = np.zeros((5, N_SWITCH_VARS))
    gv = np.zeros((4, n_switching_functions(kind, law)))
    sw, sw1 = (0, 1, 2, 3), (2, 3, 0, 1)
    table = np.zeros((_CACHE + 1, _N_COEF))  # full-step coefficients; the last row: sub-steps
    keys = np.full(_CACHE, -1.0)
    phi, inv_li = c[6], c[15]
    slot = row = j_road = 0
    code, mode = discrete_state(kind, law, phi, 0.0, 0.0, 0.0, 0.0, 0.0)
    q, r, smooth = decode_state(kind, law, code)
    held = (q, r, smooth, r)
    zg_start = 0.0
    _derivatives(w, iy, zg_start, held, law, c, ik)
    fresh = True  # the switching functions at the step's start are to be computed
    for n in range(n_steps + 1):
        t_n = n * h
        if smooth:  # renew the exactly integrated part of R where R has drifted from it
            r_now = _state_resistance(w, iy, law)
            if abs(r_now - held[3]) > _R_LIN_DRIFT * held[3]:
                w[ik, 6] += (r_now - held[3]) * w[iy, 6] * inv_li  # the explicit share of R i
                held = (q, r, smooth, r_now)
        for j in range(N_STATE):
            out[j, n] = w[iy, j]
        out[_ACC, n] = w[ik, 3]
        out[_R, n] = law[0] * w[iy, 3] / (w[iy, 3] - w[iy, 5]) if smooth else r  # the law's
        out[_MODE, n] = mode
        out[_ZG, n] = zg_start
        if n == n_steps:
            break
        zg_half, j_road = _road_at(t_n + 0.5 * h, road, road_frame, j_road)
        zg_end, j_road = _road_at(t_n + h, road, road_frame, j_road)
        s = 0.0  # position inside the step [s]
        events = 0
        held_off = False
        if fresh:
            _switching_at(kind, law, phi, w, iy, ik, held[3] * inv_li, gv, (sw[0], sw[1]))
        while True:
            hs = h - s
            rate = held[3] * inv_li
            if s == 0.0:
                if rate != keys[row]:
                    row, slot = _full_step_coefficients(rate, h, keys, table, slot)
                ic = row
                zg_mid = zg_half
            else:
                ic = _CACHE
                _etd_coefficients(rate, hs, table, ic)
                zg_mid, j_road = _road_at(t_n + s + 0.5 * hs, road, road_frame, j_road)
            _etd_step(w, iy, ik, hs, zg_mid, zg_end, table, ic, held, law, c, iy1)
            _derivatives(w, iy1, zg_end, held, law, c, ik1)
            code1, mode = discrete_state(
                kind, law, phi, w[iy1, 3], w[iy1, 4], w[iy1, 5], w[iy1, 6], w[iy1, 7]
            )
            _switching_at(kind, law, phi, w, iy1, ik1, rate, gv, (sw[2], sw[3]))
            stiff = rate * hs > 1.0
            chattering = events > 0 and events >= max_events
            if chattering and code1 != code and code % 3 != 1 and not held_off:
                # Chattering between regeneration and dissipation (E sliding along Φ|ż_sE|):
                # hold dissipation to the step's end, so that E does not overshoot Φ|ż_sE|.
                held_off = True
                code = code - code % 3 + 1
                q, r, smooth = decode_state(kind, law, code)
                held = (q, r, smooth, held[3])
                zg_s, j_road = _road_at(t_n + s, road, road_frame, j_road)
                _derivatives(w, iy, zg_s, held, law, c, ik)
                continue
            if events >= max_events or not (code1 != code or _may_switch(hs, gv, sw, stiff)):
                break
            _switch_variables(w, iy, ik, rate, sv, 0, 1)
            _switch_variables(w, iy1, ik1, rate, sv, 2, 3)
            theta, code_new = locate_switch(hs, sv, gv, sw, kind, law, phi, code, 4, stiff)
            if code_new < 0 and code1 != code and events > 0:
                # No zero since the restart, yet the state changed: at the restart the state
                # was still on the other side (the interpolated switch came early, or the
                # motion slides along a switching surface). Retake it in the law's state there.
                x = (w[iy, 3], w[iy, 4], w[iy, 5], w[iy, 6], w[iy, 7])
                code_here = discrete_state(kind, law, phi, x[0], x[1], x[2], x[3], x[4])[0]
                if code_here != code:
                    theta, code_new = 0.0, code_here
            tau = theta * hs
            if code_new < 0 or hs - tau < _TAU_MIN * h:
                break  # none found, or at the step's end: switch there
            if tau >= _TAU_MIN * h:
                _etd_coefficients(rate, tau, table, _CACHE)
                zg_mid, j_road = _road_at(t_n + s + 0.5 * tau, road, road_frame, j_road)
                zg_s, j_road = _road_at(t_n + s + tau, road, road_frame, j_road)
                _etd_step(w, iy, ik, tau, zg_mid, zg_s, table, _CACHE, held, law, c, iy1)
                iy, iy1 = iy1, iy
                s += tau
            else:
                zg_s, j_road = _road_at(t_n + s, road, road_frame, j_road)
            code = code_new
            q, r, smooth = decode_state(kind, law, code)
            held = (q, r, smooth, _state_resistance(w, iy, law) if smooth else r)
            _derivatives(w, iy, zg_s, held, law, c, ik)
            _switching_at(kind, law, phi, w, iy, ik, held[3] * inv_li, gv, (sw[0], sw[1]))
            events += 1
        # the step's end is the next one's start, with its derivative in the held state
        iy, iy1, ik, ik1 = iy1, iy, ik1, ik
        sw, sw1 = sw1, sw
        zg_start = zg_end
        fresh = code1 != code
        if fresh:
            code = code1
            q, r, smooth = decode_state(kind, law, code)
            held = (q, r, smooth, _state_resistance(w, iy, law) if smooth else r)
            _derivatives(w, iy, zg_start, held, law, c, ik)
    return out
