"""The paper's numerical experiments: data of Figs. 4–9 (frequency domain) and 13–18 (time).

Results are plain tables (``dict`` of equal-length numpy columns) so that they can be written
as CSV, plotted, and judged by :mod:`model.claims` without any plotting library.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from model.params import SuspensionParams
from model.road import road_spectrum
from model.scenario import Scenario
from model.sim_metrics import welch_psds
from model.spectral import sweep

__all__ = [
    "Table",
    "ExperimentPlan",
    "plan",
    "frequency_sweeps",
    "time_comparison",
    "CONFIGS",
    "config_scenario",
]

Table = dict[str, np.ndarray]

CONFIGS: tuple[str, ...] = (
    "PEMSS",
    *(f"A alpha={a:.1f}" for a in (0.0, 0.2, 0.4, 0.6, 0.8, 1.0)),
    "B",
)
"""Configurations of Figs. 13–16: the passive EMD (R = 5.5 Ω), SAEMSS-A for α = 0 … 1,
SAEMSS-B."""


@dataclass(frozen=True)
class ExperimentPlan:
    """Conditions of a reproduction run.

    Attributes
    ----------
    sweep_speeds_m_s : tuple of float
        Speeds of Figs. 4–9 [m/s].
    r_values_ohm, li_values_h : ndarray
        Swept R [Ω] (Figs. 4–6, L_i = 2 mH) and L_i [H] (Figs. 7–9, R = 5.5 Ω).
    roads : tuple of str
        ISO 8608 classes of the time-domain stand-in roads.
    time_speeds_m_s : tuple of float
        Speeds of Figs. 13–18 [m/s].
    seeds : tuple of int
        Road seeds; every verdict rests on all of them.
    duration_s, settle_s : float
        Record length and settling time [s].
    """

    sweep_speeds_m_s: tuple[float, ...]
    r_values_ohm: np.ndarray
    li_values_h: np.ndarray
    roads: tuple[str, ...]
    time_speeds_m_s: tuple[float, ...]
    seeds: tuple[int, ...]
    duration_s: float
    settle_s: float

    @property
    def n_time_runs(self) -> int:
        """Number of simulations of the time-domain comparison."""
        return len(self.roads) * len(self.time_speeds_m_s) * len(self.seeds) * len(CONFIGS)


def plan(quick: bool = False) -> ExperimentPlan:
    """The reproduction plan: ISO B, C, D at 36 and 72 km/h with 3 seeds each.

    ``quick`` keeps every condition and seed but uses coarser sweeps and 6 s records.
    """
    n_r, n_li = (12, 8) if quick else (40, 25)
    return ExperimentPlan(
        sweep_speeds_m_s=(10.0, 20.0, 30.0, 40.0),
        r_values_ohm=np.geomspace(0.5, 30.0, n_r),
        li_values_h=np.geomspace(0.5e-3, 50e-3, n_li),
        roads=("B", "C", "D"),
        time_speeds_m_s=(10.0, 20.0),
        seeds=(0, 1, 2),
        duration_s=6.0 if quick else 20.0,
        settle_s=1.0 if quick else 2.0,
    )


def config_scenario(config: str, base: Scenario) -> tuple[Scenario, float]:
    """The run of configuration ``config`` of :data:`CONFIGS` on ``base``'s road, and its α.

    PEMSS is the passive law at R = 5.5 Ω, ``A alpha=…`` the on-off hybrid law with that α,
    B the continuous skyhook law; α is NaN where the law has none.

    Raises
    ------
    ValueError
        For a name not in :data:`CONFIGS`.
    """
    p = base.params
    if config == "PEMSS":
        return base.replace(controller="passive", params=p.replace(R=5.5)), float("nan")
    if config == "B":
        return base.replace(controller="skyhook"), float("nan")
    if config in CONFIGS and config.startswith("A alpha="):
        alpha = float(config.split("=", 1)[1])
        return base.replace(controller="hybrid", params=p.replace(alpha=alpha)), alpha
    raise ValueError(f"unknown configuration {config!r}; allowed: {', '.join(CONFIGS)}")


def frequency_sweeps(
    exp: ExperimentPlan, params: SuspensionParams | None = None
) -> dict[str, Table]:
    """Data of Figs. 4–9 on the paper's smooth highway (C_sp = 4.8e-7, N = 2.1).

    Returns
    -------
    dict
        ``"R"``: columns R_ohm, speed_m_s, ride_index_m_s2, max_psd_suspension_travel,
        max_psd_tyre_deflection (L_i = 2 mH); ``"Li"``: the same with Li_h (R = 5.5 Ω).
    """
    p = SuspensionParams() if params is None else params
    road = road_spectrum("smooth-highway")
    out: dict[str, Table] = {}
    for name, values, base in (
        ("R", exp.r_values_ohm, p.replace(Li=0.002)),
        ("Li", exp.li_values_h, p.replace(R=5.5)),
    ):
        res = sweep(base, road, name, values, exp.sweep_speeds_m_s)
        grid_v, grid_s = np.meshgrid(res.values, res.speeds_m_s, indexing="ij")
        out[name] = {
            ("R_ohm" if name == "R" else "Li_h"): grid_v.ravel(),
            "speed_m_s": grid_s.ravel(),
            "ride_index_m_s2": res.ride_index_m_s2.ravel(),
            "max_psd_suspension_travel": res.max_psd_suspension_travel.ravel(),
            "max_psd_tyre_deflection": res.max_psd_tyre_deflection.ravel(),
        }
    return out


def time_comparison(
    exp: ExperimentPlan,
    params: SuspensionParams | None = None,
    progress: Callable[[int], None] | None = None,
    psd_condition: tuple[str, float, int] = ("C", 20.0, 0),
) -> tuple[Table, Table, Table]:
    """Data of Figs. 13–18: every configuration on every stand-in road, speed and seed.

    Parameters
    ----------
    exp : ExperimentPlan
    params : SuspensionParams, optional
        Paper values by default (k_a = 200 kN/m, L_i = 2 mH, c_cap = 10 F, R_min = 1.16 Ω,
        R_max = 5.5 Ω, R_c = 1.5 Ω).
    progress : callable, optional
        Called with 1 after each simulation.
    psd_condition : (road, speed, seed)
        The run whose PSDs and E(t) are kept (Figs. 16–18).

    Returns
    -------
    runs : Table
        One row per simulation: road, speed_m_s, seed, config, alpha, ride_index_m_s2,
        mst_m, mtd_m, capacitor_voltage_final_v, current_rms_a, energy_mechanical_in_j,
        energy_resistor_j, energy_capacitor_j.
    psds : Table
        Welch PSDs of body acceleration and current for PEMSS, A (α = 1) and B (Figs. 17, 18):
        config, freq_hz, body_acc_psd, current_psd.
    voltage : Table
        E(t) of every configuration for ``psd_condition`` (Fig. 16): config, time_s,
        capacitor_v (decimated to 50 Hz).
    """
    p = SuspensionParams() if params is None else params
    rows: dict[str, list] = {
        k: []
        for k in (
            "road",
            "speed_m_s",
            "seed",
            "config",
            "alpha",
            "ride_index_m_s2",
            "mst_m",
            "mtd_m",
            "capacitor_voltage_final_v",
            "current_rms_a",
            "energy_mechanical_in_j",
            "energy_resistor_j",
            "energy_capacitor_j",
        )
    }
    psd_rows: dict[str, list] = {"config": [], "freq_hz": [], "body_acc_psd": [], "current_psd": []}
    volt_rows: dict[str, list] = {"config": [], "time_s": [], "capacitor_v": []}
    for road in exp.roads:
        for speed in exp.time_speeds_m_s:
            for seed in exp.seeds:
                base = Scenario(
                    params=p.replace(speed=speed),
                    road=road,
                    seed=seed,
                    duration_s=exp.duration_s,
                    settle_s=exp.settle_s,
                )
                for config in CONFIGS:
                    scenario, alpha = config_scenario(config, base)
                    result = scenario.simulate()
                    m = scenario.metrics(result)
                    k0 = int(np.searchsorted(result.time_s, exp.settle_s))
                    values = (
                        road,
                        speed,
                        seed,
                        config,
                        alpha,
                        m.ride_index_m_s2,
                        m.max_suspension_travel_m,
                        m.max_tyre_deflection_m,
                        m.capacitor_voltage_final_v,
                        float(np.sqrt(np.mean(result.current_a[k0:] ** 2))),
                        m.energy_mechanical_in_j,
                        m.energy_resistor_j,
                        m.energy_capacitor_j,
                    )
                    for key, value in zip(rows, values, strict=True):
                        rows[key].append(value)
                    if (road, speed, seed) == psd_condition:
                        step = max(round(0.02 / result.time_step_s), 1)
                        n = result.time_s[::step].size
                        volt_rows["config"] += [config] * n
                        volt_rows["time_s"] += result.time_s[::step].tolist()
                        volt_rows["capacitor_v"] += result.capacitor_v[::step].tolist()
                        if config in ("PEMSS", "A alpha=1.0", "B"):
                            w = welch_psds(result, exp.settle_s)
                            keep = (w.freq_hz > 0) & (w.freq_hz <= 30.0)
                            psd_rows["config"] += [config] * int(keep.sum())
                            psd_rows["freq_hz"] += w.freq_hz[keep].tolist()
                            psd_rows["body_acc_psd"] += w.body_acc[keep].tolist()
                            psd_rows["current_psd"] += w.current[keep].tolist()
                    if progress is not None:
                        progress(1)
    return _table(rows), _table(psd_rows), _table(volt_rows)


def _table(rows: dict[str, list]) -> Table:
    return {k: np.asarray(v) for k, v in rows.items()}
