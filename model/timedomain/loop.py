"""Compiled integration loop of the time-domain model (see :mod:`model.timedomain.simulate`).

ETDRK4 steps (:mod:`model.timedomain.step`) on a fixed grid, each restarted at every switch of the
controller or of the rectified circuit located inside it (:mod:`model.timedomain.switching`).

Besides the outputs, :func:`run` counts (:data:`COUNT_NAMES`): the switches located inside a
step (restarts at a located zero, split by what changed — the law's branch, the circuit — a
switch may change both), the *step-end fallbacks* (the discrete state changed over a step but
no zero was located, so the switch is taken at the step's end; not the first step's: from
rest every switching function is zero, and the switch is at t = 0) and the *held steps* (the
bound on located switches per step was reached with a switch still pending, or the circuit
chattered and dissipation was held; the switch is then taken at the step's end).

numba's on-disk cache of a function is invalidated only when *its own* source file changes,
while the helpers of the other modules are compiled into :func:`run`: a hash of their
sources is therefore a closure variable of ``run``, which numba's cache key includes — edit a
helper and ``run`` is compiled afresh. For the same reason the helpers that use another
module's code (those of :mod:`model.timedomain.switching`, :mod:`model.timedomain.sliding` and
the right-hand side in :mod:`model.timedomain.step`) are not cached on disk themselves: a
cached ``locate_switch`` would keep the code of a ``sliding`` function it was compiled with.
The helpers of every step are inlined by numba (``inline="always"``), and the loop passes
them tuples and rows of 2-D arrays rather than 1-D arrays: each array handed to a compiled
function or swapped costs an atomic reference count, which made up half the loop's time.

The loop is compiled once per law (:func:`law_run`, on the law's first run): the law's kind is
a closure constant, so every ``kind == …`` test of the inlined helpers is decided at compile
time and the compiled loop holds that law's switching functions, branches and surfaces only.
With the kind an argument, the one loop of every law took 1.4–1.8 times as long per step
(passive, hybrid, Eq. 19; benchmarks/bench_sim.py). Each law's loop is cached on disk apart
(its kind is part of the closure numba keys the cache to).
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from model.timedomain import controllers, hermite, rates, sliding, step, switching
from model.timedomain.hermite import hermite_point
from model.timedomain.laws.registry import LAWS
from model.timedomain.step import (
    N_COEF,
    N_COLUMNS,
    N_STATE,
    N_WORK,
    derivatives,
    etd_coefficients,
    etd_step,
    full_step_coefficients,
    road_at,
    road_slope,
    smooth_resistance,
    state_resistance,
)
from model.timedomain.switching import (
    N_SWITCH_VARS,
    ZG,
    decode_state,
    discrete_state,
    locate_switch,
    may_switch,
    n_switching_functions,
    row_state,
    sliding_entry,
    sliding_exit_shift,
    state_code,
    switch_variables,
    switching_at,
    work_state,
)

__all__ = ["COUNT_NAMES", "N_OUT", "OUT_COLUMNS", "law_run", "run"]

N_OUT = 15
OUT_COLUMNS: tuple[str, ...] = ("zs", "ze", "zu", "vs", "ve", "vu", "i", "e", "wm", "wr", "wf")
OUT_COLUMNS += ("acc_s", "r", "mode", "zg")
COUNT_NAMES: tuple[str, ...] = (
    "located_switches",
    "located_controller_switches",
    "located_circuit_switches",
    "step_end_fallbacks",
    "held_steps",
)
"""The integer counts :func:`run` returns beside its outputs, in this order."""
_ACC, _R, _MODE, _ZG = 11, 12, 13, 14
_CACHE = 6  # full-step coefficient sets kept (one per resistance value met)
# Where R follows the state, R_lin (the exactly integrated part) is renewed when R drifts
# more than this fraction away from it; the rest, (R − R_lin) i / L_i, is explicit.
_R_LIN_DRIFT = 0.1
_TAU_MIN = 1e-6  # sub-steps shorter than this fraction of h are not taken


def _helpers_stamp() -> str:
    """SHA-256 of the sources compiled into :func:`run` besides this module's, and of the
    laws' kinds (constants of the compiled branches, set in :mod:`model.timedomain.laws`)."""
    digest = hashlib.sha256()
    for module in (step, switching, hermite, controllers, rates, sliding):
        digest.update(Path(str(module.__file__)).read_bytes())
    digest.update(repr([(law.name, law.kind) for law in LAWS]).encode())
    return digest.hexdigest()


def _make_run(helpers: str, kind: int) -> Any:
    """The compiled loop of the law ``kind``; ``helpers`` and ``kind`` (closure variables,
    constants to numba) key numba's cache to the helpers and the law."""

    def run(
        h: float,
        n_steps: int,
        road: NDArray[np.float64],
        frame: NDArray[np.float64],
        c: NDArray[np.float64],
        coeffs: NDArray[np.float64],
        max_events: int,
    ) -> tuple[NDArray[np.float64], tuple[int, int, int, int, int]]:
        """Integrate ``n_steps`` steps of size h [s] from rest: outputs (N_OUT, n_steps + 1)
        and the counts of :data:`COUNT_NAMES`.

        ``road``, ``frame``: the road input z_g(t) (:func:`road_at`); ``c`` from
        :func:`kernel_constants`. Each step is restarted at every located switch, at most
        ``max_events`` times; after that the state is held to the step's end.
        """
        # a tuple: arrays passed around cost refcounts
        law = (coeffs[0], coeffs[1], coeffs[2], coeffs[3], coeffs[4], coeffs[5], coeffs[6],
               coeffs[7], coeffs[8], coeffs[9], coeffs[10], coeffs[11])  # fmt: skip
        road_frame = (frame[0], frame[1], frame[2])
        assert len(helpers) == 64  # the SHA-256 of the helpers: numba's cache key includes it
        out = np.zeros((N_OUT, n_steps + 1))
        w = np.zeros((N_WORK, N_COLUMNS))
        iy, iy1, ik, ik1 = 0, 1, 2, 3  # state and derivative at a step's start, at its end
        # x (N_SWITCH_VARS) and ẋ at a step's start and end, scratch (filled to locate a
        # switch); the switching functions and their derivatives at the start and end (rows
        # exchanged by index)
        sv = np.zeros((5, N_SWITCH_VARS))
        gv = np.zeros((4, n_switching_functions(kind, law)))
        sw, sw1 = (0, 1, 2, 3), (2, 3, 0, 1)
        table = np.zeros((_CACHE + 1, N_COEF))  # full-step coefficients; the last row: sub-steps
        keys = np.full(_CACHE, -1.0)
        phi, inv_li = c[6], c[15]
        slot = row = j_road = 0
        located = located_law = located_circuit = fallbacks = held_steps = 0
        code, mode = discrete_state(kind, law, phi, work_state(w, iy))
        q, r, smooth, slide = decode_state(kind, law, code)
        held = (q, r, smooth, r, slide)
        zg_start = 0.0
        w[ik, ZG] = road_slope(0.0, road, road_frame, j_road)
        derivatives(w, iy, zg_start, held, kind, law, c, ik)
        fresh = True  # the switching functions at the step's start are to be computed
        for n in range(n_steps + 1):
            t_n = n * h
            if smooth:  # renew the exactly integrated part of R where R has drifted from it
                r_now = state_resistance(kind, law, c, held, work_state(w, iy))
                if abs(r_now - held[3]) > _R_LIN_DRIFT * held[3]:
                    w[ik, 6] += (r_now - held[3]) * w[iy, 6] * inv_li  # the explicit share of R i
                    held = (q, r, smooth, r_now, slide)
            for j in range(N_STATE):
                out[j, n] = w[iy, j]
            out[_ACC, n] = w[ik, 3]
            # R as the law gives it at the sample
            out[_R, n] = smooth_resistance(kind, law, c, held, work_state(w, iy)) if smooth else r
            out[_MODE, n] = mode
            out[_ZG, n] = zg_start
            if n == n_steps:
                break
            zg_half, j_road = road_at(t_n + 0.5 * h, road, road_frame, j_road)
            zg_end, j_road = road_at(t_n + h, road, road_frame, j_road)
            slope_end = road_slope(t_n + h, road, road_frame, j_road)
            s = 0.0  # position inside the step [s]
            events = 0
            held_off = capped = False
            if fresh:
                switching_at(kind, law, phi, c, (q, slide), w, (iy, ik, sw[0], sw[1]),
                             held[3] * inv_li, gv)  # fmt: skip
            while True:
                hs = h - s
                rate = held[3] * inv_li
                if s == 0.0:
                    if rate != keys[row]:
                        row, slot = full_step_coefficients(rate, h, keys, table, slot)
                    ic = row
                    zg_mid = zg_half
                else:
                    ic = _CACHE
                    etd_coefficients(rate, hs, table, ic)
                    zg_mid, j_road = road_at(t_n + s + 0.5 * hs, road, road_frame, j_road)
                etd_step(w, iy, ik, hs, zg_mid, zg_end, table, ic, held, kind, law, c, iy1)
                w[iy1, ZG], w[ik1, ZG] = zg_end, slope_end
                derivatives(w, iy1, zg_end, held, kind, law, c, ik1)
                code1, mode = state_code(kind, law, phi, c, work_state(w, iy1), code)
                switching_at(kind, law, phi, c, (q, slide), w, (iy1, ik1, sw[2], sw[3]), rate, gv)
                stiff = rate * hs > 1.0
                chattering = events > 0 and events >= max_events
                if chattering and code1 != code and code % 3 != 1 and not held_off:
                    # Chattering between regeneration and dissipation (E sliding along Φ|ż_sE|):
                    # hold dissipation to the step's end, so that E does not overshoot Φ|ż_sE|.
                    held_off = capped = True
                    code = code - code % 3 + 1
                    q, r, smooth, slide = decode_state(kind, law, code)
                    held = (q, r, smooth, held[3], slide)
                    zg_s, j_road = road_at(t_n + s, road, road_frame, j_road)
                    derivatives(w, iy, zg_s, held, kind, law, c, ik)
                    continue
                if events >= max_events or not (code1 != code or may_switch(hs, gv, sw, stiff)):
                    capped |= code1 != code  # (then events ≥ max_events)
                    break
                switch_variables(w, iy, ik, rate, sv, 0, 1)
                switch_variables(w, iy1, ik1, rate, sv, 2, 3)
                theta, code_new, row_new = locate_switch(
                    hs, sv, gv, sw, kind, law, phi, c, code, 4, stiff
                )
                if code_new < 0 and code1 != code and events > 0:
                    # No zero since the restart, yet the state changed: at the restart the state
                    # was still on the other side (the interpolated switch came early, or the
                    # motion slides along a switching surface). Retake it in the law's state there.
                    code_here = state_code(kind, law, phi, c, work_state(w, iy), code)[0]
                    if code_here != code:
                        theta, code_new, row_new = 0.0, code_here, -1
                tau = theta * hs
                if code_new < 0 or hs - tau < _TAU_MIN * h:
                    # none found (a switch falls back to the step's end), or at the step's end
                    if code1 != code and code_new < 0:
                        fallbacks += int(n > 0)  # (the first step's switch is at t = 0)
                    elif code1 != code:
                        located += 1
                        located_law += int(code1 // 3 != code // 3)
                        located_circuit += int(code1 % 3 != code % 3)
                    break
                if tau >= _TAU_MIN * h:
                    etd_coefficients(rate, tau, table, _CACHE)
                    zg_mid, j_road = road_at(t_n + s + 0.5 * tau, road, road_frame, j_road)
                    zg_s, j_road = road_at(t_n + s + tau, road, road_frame, j_road)
                    etd_step(w, iy, ik, tau, zg_mid, zg_s, table, _CACHE, held, kind, law, c, iy1)
                    iy, iy1 = iy1, iy
                    s += tau
                else:
                    zg_s, j_road = road_at(t_n + s, road, road_frame, j_road)
                w[iy, ZG] = zg_s
                w[ik, ZG] = road_slope(t_n + s, road, road_frame, j_road)
                x_s = work_state(w, iy)
                code_new = sliding_entry(kind, law, c, x_s, code, code_new, row_new)
                if tau < _TAU_MIN * h and code_new % 3 != 1 and phi * abs(x_s[3] - x_s[4]) < x_s[7]:
                    # regeneration found on the interpolant right at the restart, where the state
                    # has E > Φ|ż_sE| (on the surface): E would pass the EMF; dissipate instead
                    code_new += 1 - code_new % 3
                if code_new // 3 != code // 3:  # (leaving a sliding state: as decided at θ)
                    hermite_point(theta, hs, sv, (0, 1, 2, 3), 4)
                    x_theta = row_state(sv, 4)
                    w[iy, 6] += sliding_exit_shift(kind, law, x_theta, x_s, code, code_new)
                    x_s = work_state(w, iy)
                located += 1
                located_law += int(code_new // 3 != code // 3)
                located_circuit += int(code_new % 3 != code % 3)
                code = code_new
                q, r, smooth, slide = decode_state(kind, law, code)
                held = (q, r, smooth, r, slide)
                r_lin = state_resistance(kind, law, c, held, x_s) if smooth else r
                held = (q, r, smooth, r_lin, slide)
                derivatives(w, iy, zg_s, held, kind, law, c, ik)
                switching_at(kind, law, phi, c, (q, slide), w, (iy, ik, sw[0], sw[1]),
                             held[3] * inv_li, gv)  # fmt: skip
                events += 1
            held_steps += int(capped)
            # the step's end is the next one's start, with its derivative in the held state
            iy, iy1, ik, ik1 = iy1, iy, ik1, ik
            sw, sw1 = sw1, sw
            zg_start = zg_end
            fresh = code1 != code
            if fresh:
                x_end = work_state(w, iy)
                w[iy, 6] += sliding_exit_shift(kind, law, x_end, x_end, code, code1)
                code = code1
                q, r, smooth, slide = decode_state(kind, law, code)
                held = (q, r, smooth, r, slide)
                r_lin = state_resistance(kind, law, c, held, work_state(w, iy)) if smooth else r
                held = (q, r, smooth, r_lin, slide)
                derivatives(w, iy, zg_start, held, kind, law, c, ik)
        return out, (located, located_law, located_circuit, fallbacks, held_steps)

    # A name of its own per law: numba names the cache files and the compiled symbols after
    # it, and two laws' loops of one name, loaded from the cache into one process, collided.
    run.__name__ = run.__qualname__ = f"run_law_{kind}"
    return njit(cache=True, nogil=True, error_model="numpy")(run)


_RUNS: dict[int, Any] = {}


def law_run(kind: int) -> Any:
    """The compiled loop of the law ``kind`` (model.timedomain.controllers' kinds), compiled or
    loaded from numba's cache on first use."""
    loop = _RUNS.get(kind)
    if loop is None:
        loop = _RUNS[kind] = _make_run(_helpers_stamp(), kind)
    return loop


def run(
    h: float,
    n_steps: int,
    road: NDArray[np.float64],
    frame: NDArray[np.float64],
    c: NDArray[np.float64],
    kind: int,
    coeffs: NDArray[np.float64],
    max_events: int,
) -> tuple[NDArray[np.float64], tuple[int, int, int, int, int]]:
    """Integrate ``n_steps`` steps of size h [s] of the law ``kind`` (with the law's constants
    ``coeffs``) from rest, in the law's compiled loop (:func:`law_run`): outputs
    (N_OUT, n_steps + 1) and the counts of :data:`COUNT_NAMES`."""
    return law_run(kind)(h, n_steps, road, frame, c, coeffs, max_events)
