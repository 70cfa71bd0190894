"""`emd-lab reproduce --quick`: every file is written and every verdict follows from the CSVs.

The verdicts are recomputed here from the written CSV files with a second, plain
implementation of the documented rule (claims.md, MODEL.md §4 v2), independent of
model/claims*.py:

* frequency domain (deterministic): a case is true when it holds at every swept point inside
  the operating range (R 1–20 Ω, L_i 0.5–10 mH);
* time domain: a case is the mean paired relative difference x/y − 1 over the independent
  roads (speed, seed) with its 95 % Student-t interval — on the claim's side when the whole
  interval is, on the other side when the whole interval is, else open; shares come with 95 %
  Wilson intervals;
* a part holds when every case is on the claim's side, does not hold when every case is on
  the other side, partly when some are on the claim's side, undecided otherwise.
"""

from __future__ import annotations

import csv
import math
import re
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from app.cli.main import main

FIGS = ("04", "05", "06", "07", "08", "09", "13", "14", "15", "16", "17", "18")
ALPHAS = [f"A alpha={a:.1f}" for a in (0, 0.2, 0.4, 0.6, 0.8, 1.0)]
CONFIGS = ["PEMSS", *ALPHAS, "B"]
SEMI = [*ALPHAS, "B"]
ROWS = [
    ("C1", "—"),
    ("C2", "G_Zsu with R"),
    ("C2", "G_Zsu with v"),
    ("C2", "G_Zug with R"),
    ("C2", "G_Zug with v"),
    ("C3", "—"),
    ("C4", "—"),
    ("C5", "RI"),
    ("C5", "MST"),
    ("C5", "MTD"),
    ("C6", "—"),
    ("C7", "RI"),
    ("C7", "MST"),
    ("C7", "MTD"),
    ("C8", "least RI at α = 0.2"),
    ("C8", "least MTD at α = 0.2"),
    ("C8", "least MST at α = 0"),
    ("C9", "—"),
    ("C10", "—"),
]
METRIC = {"RI": "ride_index_m_s2", "MST": "mst_m", "MTD": "mtd_m"}
R_RANGE, LI_RANGE = (1.0, 20.0), (0.5e-3, 10e-3)
PEAKS = {"G_Zsu": "max_psd_suspension_travel", "G_Zug": "max_psd_tyre_deflection"}
SWEEP_METRICS = ("ride_index_m_s2", "max_psd_suspension_travel", "max_psd_tyre_deflection")


@pytest.fixture(scope="module")
def out_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("reproduce")
    assert main(["reproduce", "--quick", "--out", str(out)]) == 0
    return out


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _table(out: Path) -> dict[tuple[str, str], list[str]]:
    """claims.md rows: (claim, part) → cells."""
    rows = {}
    for line in (out / "claims.md").read_text().splitlines():
        if re.match(r"^\| C\d+ \|", line):
            cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
            rows[(cells[0], cells[1])] = cells
    return rows


def _verdicts(out: Path) -> dict[tuple[str, str], str]:
    return {k: re.fullmatch(r"\*\*(.+)\*\*", c[3]).group(1) for k, c in _table(out).items()}


def _combine(sides: list[str]) -> str:
    """The documented rule: 'claim', 'other' or 'open' per case → the part's verdict."""
    if all(s == "claim" for s in sides):
        return "holds"
    if all(s == "other" for s in sides):
        return "does not hold"
    return "partly" if "claim" in sides else "undecided"


def _fact(ok: bool) -> str:
    return "claim" if ok else "other"


def test_every_file_is_written(out_dir: Path) -> None:
    for fig in FIGS:
        for ext in ("html", "png", "csv"):
            path = out_dir / f"fig{fig}.{ext}"
            assert path.stat().st_size > 200, path
        assert (out_dir / f"fig{fig}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert "plotly" in (out_dir / f"fig{fig}.html").read_text()[:5000].lower()
    for name in ("runs.csv", "sweep_R.csv", "sweep_Li.csv", "claims.md", "plotly.min.js"):
        assert (out_dir / name).exists(), name
    assert list(_table(out_dir)) == ROWS  # every part a row of its own, in order
    for verdict in _verdicts(out_dir).values():
        assert verdict in ("holds", "partly", "undecided", "does not hold")


def test_runs_cover_every_condition(out_dir: Path) -> None:
    runs = _rows(out_dir / "runs.csv")
    assert {r["road"] for r in runs} == {"C"}  # one class: rankings do not depend on it
    speeds = sorted({float(r["speed_m_s"]) for r in runs})
    assert speeds == [10.0, 20.0, 30.0, 40.0]  # 36–144 km/h
    seeds = sorted({int(r["seed"]) for r in runs})
    assert len(seeds) >= 10  # ≥ 10 independent roads per speed
    combos = {(float(r["speed_m_s"]), int(r["seed"]), r["config"]) for r in runs}
    assert combos == {(v, s, c) for v in speeds for s in seeds for c in CONFIGS}
    assert len(runs) == len(combos)
    for r in runs:
        for key in ("ride_index_m_s2", "mst_m", "mtd_m", "capacitor_voltage_final_v"):
            assert np.isfinite(float(r[key])) and float(r[key]) >= 0


def _sweep(out: Path, name: str, x: str) -> dict[float, dict[str, np.ndarray]]:
    by_speed: dict[float, list[dict[str, str]]] = {}
    for r in _rows(out / f"sweep_{name}.csv"):
        by_speed.setdefault(float(r["speed_m_s"]), []).append(r)
    curves = {}
    for v, rs in sorted(by_speed.items()):
        rs.sort(key=lambda r: float(r[x]))
        curves[v] = {k: np.array([float(r[k]) for r in rs]) for k in rs[0]}
    return curves


def _in(x: np.ndarray, lo_hi: tuple[float, float]) -> np.ndarray:
    return (x >= lo_hi[0] * (1 - 1e-9)) & (x <= lo_hi[1] * (1 + 1e-9))


def test_frequency_claims_recomputed(out_dir: Path) -> None:
    got = _verdicts(out_dir)
    sr, sl = _sweep(out_dir, "R", "R_ohm"), _sweep(out_dir, "Li", "Li_h")
    speeds = sorted(sr)
    # C1: RI(5.5 Ω) within 2 % of the least RI over 1–20 Ω, per speed.
    c1 = []
    for c in sr.values():
        sel = _in(c["R_ohm"], R_RANGE)
        ri55 = np.exp(np.interp(np.log(5.5), np.log(c["R_ohm"]), np.log(c["ride_index_m_s2"])))
        c1.append(_fact(ri55 <= 1.02 * c["ride_index_m_s2"][sel].min()))
    assert got[("C1", "—")] == _combine(c1)
    for short, col in PEAKS.items():
        # with R: every step inside 1–20 Ω rises, per speed
        with_r = [_fact(bool(np.all(np.diff(c[col][_in(c["R_ohm"], R_RANGE)]) > 0)))
                  for c in sr.values()]  # fmt: skip
        assert got[("C2", f"{short} with R")] == _combine(with_r)
        # with v: each speed step rises at every R inside 1–20 Ω
        sel = _in(sr[speeds[0]]["R_ohm"], R_RANGE)
        stack = np.array([sr[v][col][sel] for v in speeds])
        with_v = [_fact(bool(np.all(step > 0))) for step in np.diff(stack, axis=0)]
        assert got[("C2", f"{short} with v")] == _combine(with_v)
    # C3: RI rises with each speed step at every R and every L_i of the ranges.
    c3 = []
    for k in range(len(speeds) - 1):
        ok = True
        for curves, x, rng in ((sr, "R_ohm", R_RANGE), (sl, "Li_h", LI_RANGE)):
            sel = _in(curves[speeds[0]][x], rng)
            step = curves[speeds[k + 1]]["ride_index_m_s2"] - curves[speeds[k]]["ride_index_m_s2"]
            ok = ok and bool(np.all(step[sel] > 0))
        c3.append(_fact(ok))
    assert got[("C3", "—")] == _combine(c3)
    # C4: each metric varies by ≤ 5 % (max/min − 1) over 0.5–10 mH at every speed.
    c4 = []
    for col in SWEEP_METRICS:
        spreads = [c[col][_in(c["Li_h"], LI_RANGE)] for c in sl.values()]
        c4.append(_fact(max(s.max() / s.min() - 1 for s in spreads) <= 0.05))
    assert got[("C4", "—")] == _combine(c4)


def _number(pattern: str, text: str) -> float:
    found = re.search(pattern, text)
    assert found, (pattern, text)
    return float(found.group(1))


def test_where_the_wide_sweeps_break_the_claims(out_dir: Path) -> None:
    """The break points in claims.md lie between the CSV grid points that bracket them."""
    table = _table(out_dir)
    sr, sl = _sweep(out_dir, "R", "R_ohm"), _sweep(out_dir, "Li", "Li_h")
    # Max G_Zug falls with R below its minimum over the wide sweep.
    c = next(iter(sr.values()))
    r, y = c["R_ohm"], c["max_psd_tyre_deflection"]
    k = int(np.argmin(y))
    assert 0 < k < r.size - 1  # it does fall, then rise
    turn = _number(r"falls with R below ([\d.]+) Ω", table[("C2", "G_Zug with R")][5])
    assert r[k - 1] <= turn <= r[k + 1]
    # The L_i spread (max/min − 1 from 0.5 mH up) first passes 5 % between two grid points.
    first = math.inf
    for c in sl.values():
        for col in SWEEP_METRICS:
            spread = np.maximum.accumulate(c[col]) / np.minimum.accumulate(c[col]) - 1
            over = np.flatnonzero(spread > 0.05)
            if over.size:
                first = min(first, int(over[0]))
    li = next(iter(sl.values()))["Li_h"]
    passes = _number(r"passes 5 % above ([\d.]+) mH", table[("C4", "—")][5]) * 1e-3
    assert li[first - 1] * (1 - 1e-3) <= passes <= li[first] * (1 + 1e-3)
    assert passes > LI_RANGE[1]  # consistent with C4 holding over the range


def _roads(out: Path) -> dict[str, dict[str, np.ndarray]]:
    """metric → configuration → values over the roads (speed, seed), in one order."""
    runs = _rows(out / "runs.csv")
    units = sorted({(float(r["speed_m_s"]), int(r["seed"])) for r in runs})
    at = {(float(r["speed_m_s"]), int(r["seed"]), r["config"]): r for r in runs}
    cols = (*METRIC.values(), "capacitor_voltage_final_v", "current_rms_a")
    return {m: {c: np.array([float(at[(*u, c)][m]) for u in units]) for c in CONFIGS}
            for m in cols}  # fmt: skip


def _t_side(d: np.ndarray, claim_lower: bool) -> tuple[str, tuple[float, float, float]]:
    mean = float(np.mean(d))
    half = stats.t.ppf(0.975, d.size - 1) * np.std(d, ddof=1) / math.sqrt(d.size)
    lo, hi = mean - half, mean + half
    below, above = hi < 0, lo > 0
    side = "open" if not (below or above) else ("claim" if below == claim_lower else "other")
    return side, (mean, lo, hi)


def _wilson(k: int, n: int) -> tuple[float, float]:
    """Wilson bounds as the roots in p of (k/n − p)² = z² p (1 − p) / n."""
    z2, ph = 1.959963984540054**2, k / n
    roots = np.roots([1 + z2 / n, -(2 * ph + z2 / n), ph * ph])
    return float(max(min(roots.real), 0.0)), float(min(max(roots.real), 1.0))


PAIRS = {  # (claim, part) → metric and cases (x, y, the claim says x < y)
    **{("C5", m): (METRIC[m], [(c, "PEMSS", True) for c in SEMI]) for m in METRIC},
    ("C6", "—"): ("capacitor_voltage_final_v", [(c, "PEMSS", False) for c in SEMI]),
    **{("C7", m): (METRIC[m], [(a, "B", True) for a in ALPHAS]) for m in METRIC},
    ("C9", "—"): (
        "capacitor_voltage_final_v",
        [("B", a, a == "A alpha=1.0") for a in ALPHAS],
    ),
    **{
        ("C8", f"least {m} at α = {best:g}"): (
            METRIC[m],
            [(f"A alpha={best:.1f}", a, True) for a in ALPHAS if a != f"A alpha={best:.1f}"],
        )
        for m, best in (("RI", 0.2), ("MTD", 0.2), ("MST", 0.0))
    },
}


def test_time_domain_claims_recomputed(out_dir: Path) -> None:
    table, data = _table(out_dir), _roads(out_dir)
    for key, (metric, cases) in PAIRS.items():
        sides = []
        reported = re.findall(
            r"d = ([-+][\d.]+) % \[([-+][\d.]+), ([-+][\d.]+)\], \w+ on (\d+) % \[(\d+), (\d+) %\]",
            table[key][4],
        )
        assert len(reported) == len(cases), key
        for (x, y, lower), numbers in zip(cases, reported, strict=True):
            d = data[metric][x] / data[metric][y] - 1
            side, interval = _t_side(d, lower)
            sides.append(side)
            np.testing.assert_allclose([float(v) for v in numbers[:3]], np.array(interval) * 100,
                                       atol=0.006, err_msg=str(key))  # fmt: skip
            k = int(np.sum(d < 0 if lower else d > 0))
            lo, hi = _wilson(k, d.size)
            assert [int(v) for v in numbers[3:]] == [round(100 * k / d.size), round(lo * 100),
                                                     round(hi * 100)], key  # fmt: skip
        assert table[key][3] == f"**{_combine(sides)}**", key
    # C10: per road, Spearman ρ(current r.m.s., RI) over the 8 configurations is negative.
    cur = np.array([data["current_rms_a"][c] for c in CONFIGS])
    ri = np.array([data["ride_index_m_s2"][c] for c in CONFIGS])
    rho = np.array([stats.spearmanr(cur[:, k], ri[:, k])[0] for k in range(cur.shape[1])])
    side, _ = _t_side(rho, True)
    assert table[("C10", "—")][3] == f"**{_combine([side])}**"


def test_c8_reports_how_often_alpha_0_has_the_least_mst(out_dir: Path) -> None:
    data = _roads(out_dir)["mst_m"]
    best = np.argmin(np.array([data[a] for a in ALPHAS]), axis=0)
    share = np.mean(best == 0)
    text = _table(out_dir)[("C8", "least MST at α = 0")][4]
    assert f"least MST of all α is at α = 0 on {share * 100:.0f} %" in text


def test_figure_csv_matches_runs(out_dir: Path) -> None:
    """Fig. 13's data are the RI values of runs.csv (the figure shows computed data)."""
    runs = {
        (r["speed_m_s"], r["seed"], r["config"]): float(r["ride_index_m_s2"])
        for r in _rows(out_dir / "runs.csv")
    }
    fig = _rows(out_dir / "fig13.csv")
    assert len(fig) == len(runs)
    for r in fig:
        key = (r["speed_m_s"], r["seed"], r["config"])
        assert float(r["ride_index_m_s2"]) == pytest.approx(runs[key], rel=1e-9)


def test_bad_out_dir_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["reproduce", "--quick", "--out", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err
    assert "error" in err and "Traceback" not in err
