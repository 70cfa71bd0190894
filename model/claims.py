"""Verdicts on the paper's conclusions C1–C10 (MODEL.md §4), computed from experiment tables.

Every verdict is a share of comparisons that agree with the claim: ``holds`` when all agree,
``partly`` when at least half do, ``does not hold`` otherwise. Time-domain comparisons are
paired per road class, speed and seed, so no verdict rests on one random road.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from model.paper import CONFIGS, Table

__all__ = ["Claim", "verdict", "evaluate_claims", "HOLDS", "PARTLY", "FAILS"]

HOLDS, PARTLY, FAILS = "holds", "partly", "does not hold"

_ALPHAS = tuple(c for c in CONFIGS if c.startswith("A "))
_SEMI_ACTIVE = (*_ALPHAS, "B")
_TIME_METRICS = (("ride_index_m_s2", "RI"), ("mst_m", "MST"), ("mtd_m", "MTD"))


@dataclass(frozen=True)
class Claim:
    """One conclusion of the paper and what the model gives.

    Attributes
    ----------
    key : str
        ``"C1"`` … ``"C10"``.
    text : str
        The claim, as in MODEL.md §4.
    verdict : str
        ``"holds"``, ``"partly"`` or ``"does not hold"``.
    share : float
        Fraction of comparisons that agree with the claim (0–1).
    evidence : str
        The numbers behind the verdict.
    conditions : str
        When the verdict changes.
    """

    key: str
    text: str
    verdict: str
    share: float
    evidence: str
    conditions: str


def verdict(share: float) -> str:
    """Verdict of a share: ``holds`` (all agree), ``partly`` (≥ half), else ``does not hold``."""
    if share >= 1.0 - 1e-12:
        return HOLDS
    return PARTLY if share >= 0.5 else FAILS


def _share(flags: Iterable[bool]) -> float:
    arr = np.fromiter(flags, dtype=bool)
    return float(arr.mean()) if arr.size else 0.0


def _curves(table: Table, x_col: str) -> dict[float, tuple[np.ndarray, dict[str, np.ndarray]]]:
    """Per speed: sorted x values and each metric column along them."""
    out = {}
    for v in np.unique(table["speed_m_s"]):
        sel = table["speed_m_s"] == v
        order = np.argsort(table[x_col][sel])
        cols = {k: np.asarray(c[sel][order], dtype=float) for k, c in table.items()}
        out[float(v)] = (cols[x_col], cols)
    return out


def _c1(sweep_r: Table) -> Claim:
    parts, flags = [], []
    for v, (r, cols) in _curves(sweep_r, "R_ohm").items():
        ri = cols["ride_index_m_s2"]
        r_best = float(r[np.argmin(ri)])
        ri_55 = float(np.exp(np.interp(np.log(5.5), np.log(r), np.log(ri))))
        excess = ri_55 / float(ri.min()) - 1.0
        flags.append(excess <= 0.02)
        parts.append(
            f"{v * 3.6:g} km/h: min at R = {r_best:.2f} Ω, RI(5.5 Ω) {excess:+.1%} above min"
        )
    share = _share(flags)
    return Claim(
        "C1",
        "For the PEMSS the RI is lowest near R = 5.5 Ω at every speed (Fig. 4).",
        verdict(share),
        share,
        "; ".join(parts),
        "Counted as near when RI(5.5 Ω) is within 2 % of the minimum over R at that speed.",
    )


def _c2(sweep_r: Table) -> Claim:
    flags, parts = [], []
    curves = _curves(sweep_r, "R_ohm")
    for col, label in (
        ("max_psd_suspension_travel", "Max G_Zsu"),
        ("max_psd_tyre_deflection", "Max G_Zug"),
    ):
        falling_below = []
        for _v, (r, cols) in curves.items():
            steps = np.diff(cols[col]) > 0
            flags.extend(steps.tolist())
            if not steps.all():
                falling_below.append(float(r[1:][~steps].max()))
        speeds = sorted(curves)
        by_speed = np.array([curves[v][1][col] for v in speeds])
        speed_steps = (np.diff(by_speed, axis=0) > 0).ravel()
        flags.extend(speed_steps.tolist())
        txt = f"{label}: rises with v in {speed_steps.mean():.0%} of steps"
        txt += (
            f", falls with R up to R = {max(falling_below):.2f} Ω"
            if falling_below
            else ", rises with R over the whole sweep"
        )
        parts.append(txt)
    share = _share(flags)
    r_all = sweep_r["R_ohm"]
    r_mono = _monotonic_from(curves, ("max_psd_suspension_travel", "max_psd_tyre_deflection"))
    return Claim(
        "C2",
        "Max G_Zsu and Max G_Zug grow with R and with v (Figs. 5, 6).",
        verdict(share),
        share,
        "; ".join(parts) + f" (R = {r_all.min():g}–{r_all.max():g} Ω)",
        (
            f"Both peaks rise with R for R ≥ {r_mono:.2f} Ω at every speed."
            if r_mono is not None
            else "No R range of the sweep where both peaks rise with R at every speed."
        ),
    )


def _monotonic_from(curves: dict, cols: tuple[str, ...]) -> float | None:
    """Smallest swept x from which every column rises along x at every speed."""
    start = None
    for _v, (x, c) in curves.items():
        for col in cols:
            falls = np.flatnonzero(np.diff(c[col]) <= 0)
            k = 0 if falls.size == 0 else int(falls.max()) + 1
            if k >= x.size - 1:
                return None
            start = max(start if start is not None else -np.inf, float(x[k]))
    return start


def _c3(sweep_r: Table, sweep_li: Table) -> Claim:
    flags = []
    for table, x_col in ((sweep_r, "R_ohm"), (sweep_li, "Li_h")):
        for x in np.unique(table[x_col]):
            sel = table[x_col] == x
            order = np.argsort(table["speed_m_s"][sel])
            flags.extend((np.diff(table["ride_index_m_s2"][sel][order]) > 0).tolist())
    share = _share(flags)
    return Claim(
        "C3",
        "RI grows with v (Figs. 4, 7).",
        verdict(share),
        share,
        f"RI rises with speed in {share:.0%} of {len(flags)} speed steps over all R and L_i.",
        "For the Eq. 11 road form every output PSD scales with v^(N−1): with N = 2.1 the RI "
        "grows as v^0.55 whatever the EMD; it would not for N ≤ 1.",
    )


def _c4(sweep_li: Table) -> Claim:
    flags, parts = [], []
    li = np.unique(sweep_li["Li_h"])
    small = li <= 10e-3
    worst_all, worst_small = 0.0, 0.0
    for _v, (x, cols) in _curves(sweep_li, "Li_h").items():
        for col in ("ride_index_m_s2", "max_psd_suspension_travel", "max_psd_tyre_deflection"):
            y = cols[col]
            spread = float(y.max() / y.min() - 1.0)
            spread_small = float(y[x <= 10e-3].max() / y[x <= 10e-3].min() - 1.0)
            worst_all = max(worst_all, spread)
            worst_small = max(worst_small, spread_small)
            flags.append(spread <= 0.05)
    share = _share(flags)
    parts.append(
        f"largest relative spread over L_i = {li.min() * 1e3:g}–{li.max() * 1e3:g} mH: "
        f"{worst_all:.1%}; over L_i ≤ 10 mH: {worst_small:.1%}"
    )
    li_ok = _largest_flat_li(sweep_li, 0.05)
    return Claim(
        "C4",
        "L_i has almost no effect on RI, Max G_Zsu, Max G_Zug (Figs. 7–9).",
        verdict(share),
        share,
        "; ".join(parts) + f" ({int(small.sum())} of {li.size} L_i values are ≤ 10 mH)",
        f"Counted as no effect when a metric varies by ≤ 5 % over the L_i range; that holds "
        f"from {li.min() * 1e3:g} mH up to L_i = {li_ok * 1e3:.3g} mH at every speed.",
    )


def _largest_flat_li(sweep_li: Table, tol: float) -> float:
    """Largest swept L_i such that every metric varies ≤ ``tol`` over [L_i min, L_i]."""
    curves = _curves(sweep_li, "Li_h")
    x = next(iter(curves.values()))[0]
    best = float(x[0])
    for k in range(1, x.size):
        ok = all(
            c[col][: k + 1].max() / c[col][: k + 1].min() - 1.0 <= tol
            for _v, (_x, c) in curves.items()
            for col in ("ride_index_m_s2", "max_psd_suspension_travel", "max_psd_tyre_deflection")
        )
        if not ok:
            break
        best = float(x[k])
    return best


def _paired(runs: Table, a: str, b: str, col: str) -> list[tuple[float, float]]:
    """(value of config a, value of config b) per road, speed and seed."""
    out = []
    keys = zip(runs["road"], runs["speed_m_s"], runs["seed"], strict=True)
    index = {}
    for k, (cond, cfg) in enumerate(zip(keys, runs["config"], strict=True)):
        index[(cond, cfg)] = k
    conds = sorted({c for c, _ in index})
    for cond in conds:
        if (cond, a) in index and (cond, b) in index:
            out.append((float(runs[col][index[(cond, a)]]), float(runs[col][index[(cond, b)]])))
    return out


def _lower_than(runs: Table, configs: tuple[str, ...], reference: str) -> tuple[list, list]:
    """Flags "config below reference" for RI, MST, MTD, and the share per metric as text."""
    flags, parts = [], []
    for col, label in _TIME_METRICS:
        f_metric = [x < y for cfg in configs for x, y in _paired(runs, cfg, reference, col)]
        flags += f_metric
        parts.append(f"{label} lower than {reference} in {_share(f_metric):.0%}")
    return flags, parts


def _c5(runs: Table) -> Claim:
    flags, parts = _lower_than(runs, _SEMI_ACTIVE, "PEMSS")
    share = _share(flags)
    return Claim(
        "C5",
        "The SAEMSS (A and B) has lower RI, MST and MTD than the PEMSS (Figs. 13–15).",
        verdict(share),
        share,
        "; ".join(parts) + " of paired runs (all α and B, every road, speed and seed)",
        "PEMSS here is the modified model at R = 5.5 Ω = R_max, the least damping the "
        "semi-active laws can set.",
    )


def _c6(runs: Table) -> Claim:
    flags, ratios = [], []
    for cfg in _SEMI_ACTIVE:
        pairs = _paired(runs, cfg, "PEMSS", "capacitor_voltage_final_v")
        flags += [x > y for x, y in pairs]
        ratios += [x / y for x, y in pairs if y > 0]
    share = _share(flags)
    return Claim(
        "C6",
        "The SAEMSS regenerates more energy (higher final capacitor voltage) than the PEMSS "
        "(Fig. 16).",
        verdict(share),
        share,
        f"final E higher than PEMSS in {share:.0%} of paired runs; median ratio "
        f"{np.median(ratios):.2f}×",
        "Lower R draws more current, so more charge reaches the capacitor while Φ|ż_sE| ≥ E.",
    )


def _c7(runs: Table) -> Claim:
    flags, parts = _lower_than(runs, _ALPHAS, "B")
    share = _share(flags)
    return Claim(
        "C7",
        "The on-off hybrid (A) has better RI/MST/MTD than the continuous skyhook (B) "
        "(Figs. 13–15).",
        verdict(share),
        share,
        "A: " + "; ".join(parts) + " of paired runs over all α",
        "Depends on α: the verdict per α is in the runs CSV (config column).",
    )


def _best_alpha(runs: Table, col: str) -> list[float]:
    best = []
    conds = sorted(set(zip(runs["road"], runs["speed_m_s"], runs["seed"], strict=True)))
    for road, speed, seed in conds:
        sel = (
            (runs["road"] == road)
            & (runs["speed_m_s"] == speed)
            & (runs["seed"] == seed)
            & np.isin(runs["config"], _ALPHAS)
        )
        alphas = np.asarray(runs["alpha"][sel], dtype=float)
        best.append(float(alphas[np.argmin(np.asarray(runs[col][sel], dtype=float))]))
    return best


def _c8(runs: Table) -> Claim:
    shares, parts = [], []
    for col, label, claimed in (
        ("ride_index_m_s2", "RI", 0.2),
        ("mtd_m", "MTD", 0.2),
        ("mst_m", "MST", 0.0),
    ):
        best = _best_alpha(runs, col)
        share = _share(abs(b - claimed) < 1e-9 for b in best)
        values, counts = np.unique(best, return_counts=True)
        mode = values[np.argmax(counts)]
        shares.append(share)
        parts.append(
            f"least {label} at α = {claimed:g} in {share:.0%} of runs (most often α = {mode:g})"
        )
    share = float(np.mean(shares))
    return Claim(
        "C8",
        "Among α values, α = 0.2 gives the least RI and MTD, α = 0 the least MST (Figs. 13–15).",
        verdict(share),
        share,
        "; ".join(parts),
        "Share = mean over the three sub-claims of the runs where the claimed α is the best.",
    )


def _c9(runs: Table) -> Claim:
    flags = []
    for cfg in _ALPHAS:
        pairs = _paired(runs, "B", cfg, "capacitor_voltage_final_v")
        if cfg == "A alpha=1.0":
            flags += [x < y for x, y in pairs]
        else:
            flags += [x > y for x, y in pairs]
    share = _share(flags)
    b_vs_1 = _share(
        x < y for x, y in _paired(runs, "B", "A alpha=1.0", "capacitor_voltage_final_v")
    )
    return Claim(
        "C9",
        "B regenerates more than A except for α = 1 (Fig. 16).",
        verdict(share),
        share,
        f"ordering as claimed in {share:.0%} of paired comparisons; "
        f"A(α = 1) above B in {b_vs_1:.0%} of runs",
        "Paired per road, speed and seed over the six α values.",
    )


def _spearman(x: np.ndarray, y: np.ndarray) -> float:
    rx = np.argsort(np.argsort(x)).astype(float)
    ry = np.argsort(np.argsort(y)).astype(float)
    return float(np.corrcoef(rx, ry)[0, 1])


def _c10(runs: Table) -> Claim:
    rhos = []
    conds = sorted(set(zip(runs["road"], runs["speed_m_s"], runs["seed"], strict=True)))
    for road, speed, seed in conds:
        sel = (runs["road"] == road) & (runs["speed_m_s"] == speed) & (runs["seed"] == seed)
        rhos.append(
            _spearman(
                np.asarray(runs["current_rms_a"][sel], dtype=float),
                np.asarray(runs["ride_index_m_s2"][sel], dtype=float),
            )
        )
    share = _share(r < 0 for r in rhos)
    return Claim(
        "C10",
        "Higher current PSD goes with lower RI (Figs. 17, 18).",
        verdict(share),
        share,
        f"Spearman ρ(current r.m.s., RI) over the 8 configurations: median {np.median(rhos):+.2f} "
        f"(range {min(rhos):+.2f} … {max(rhos):+.2f}); negative in {share:.0%} of "
        f"{len(rhos)} road/speed/seed groups",
        "Current r.m.s. = √∫ current PSD df after settling.",
    )


def evaluate_claims(sweep_r: Table, sweep_li: Table, runs: Table) -> list[Claim]:
    """Judge C1–C10 from the frequency sweeps (Figs. 4–9) and the time-domain runs (13–18).

    Parameters
    ----------
    sweep_r, sweep_li : Table
        From :func:`model.paper.frequency_sweeps` (or read back from its CSV files).
    runs : Table
        From :func:`model.paper.time_comparison` (or its CSV file).
    """
    return [
        _c1(sweep_r),
        _c2(sweep_r),
        _c3(sweep_r, sweep_li),
        _c4(sweep_li),
        _c5(runs),
        _c6(runs),
        _c7(runs),
        _c8(runs),
        _c9(runs),
        _c10(runs),
    ]
