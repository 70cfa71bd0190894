"""`emd-lab reproduce --quick`: every file is written and every verdict follows from the CSVs.

The verdicts are recomputed here from the written CSV files with a second, plain
implementation of the documented criteria (share of agreeing comparisons: all → holds,
≥ half → partly, else does not hold).
"""

from __future__ import annotations

import csv
import itertools
import re
from pathlib import Path

import numpy as np
import pytest

from app.cli.main import main

FIGS = ("04", "05", "06", "07", "08", "09", "13", "14", "15", "16", "17", "18")
CONFIGS = ["PEMSS", *(f"A alpha={a:.1f}" for a in (0, 0.2, 0.4, 0.6, 0.8, 1.0)), "B"]


@pytest.fixture(scope="module")
def out_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("reproduce")
    assert main(["reproduce", "--quick", "--out", str(out)]) == 0
    return out


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _verdict(flags: list[bool]) -> str:
    share = sum(flags) / len(flags)
    return "holds" if share == 1 else ("partly" if share >= 0.5 else "does not hold")


def _reported(out: Path) -> dict[str, str]:
    text = (out / "claims.md").read_text()
    return dict(re.findall(r"^\| (C\d+) \|.*?\| \*\*(.+?)\*\* \|", text, flags=re.M))


def test_every_file_is_written(out_dir: Path) -> None:
    for fig in FIGS:
        for ext in ("html", "png", "csv"):
            path = out_dir / f"fig{fig}.{ext}"
            assert path.stat().st_size > 200, path
        assert (out_dir / f"fig{fig}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert "plotly" in (out_dir / f"fig{fig}.html").read_text()[:5000].lower()
    for name in ("runs.csv", "sweep_R.csv", "sweep_Li.csv", "claims.md", "plotly.min.js"):
        assert (out_dir / name).exists(), name
    assert set(_reported(out_dir)) == {f"C{k}" for k in range(1, 11)}


def test_runs_cover_every_condition(out_dir: Path) -> None:
    runs = _rows(out_dir / "runs.csv")
    combos = {(r["road"], float(r["speed_m_s"]), r["seed"], r["config"]) for r in runs}
    expected = set(
        itertools.product("BCD", (10.0, 20.0), ("0", "1", "2"), CONFIGS),
    )
    assert combos == expected
    for r in runs:
        for key in ("ride_index_m_s2", "mst_m", "mtd_m", "capacitor_voltage_final_v"):
            assert np.isfinite(float(r[key])) and float(r[key]) >= 0


def _sweep(out: Path, name: str, x: str) -> dict[float, dict[str, np.ndarray]]:
    rows = _rows(out / f"sweep_{name}.csv")
    by_speed: dict[float, list[dict[str, str]]] = {}
    for r in rows:
        by_speed.setdefault(float(r["speed_m_s"]), []).append(r)
    out_curves = {}
    for v, rs in by_speed.items():
        rs.sort(key=lambda r: float(r[x]))
        out_curves[v] = {k: np.array([float(r[k]) for r in rs]) for k in rs[0]}
    return out_curves


def test_frequency_claims_recomputed(out_dir: Path) -> None:
    reported = _reported(out_dir)
    sr = _sweep(out_dir, "R", "R_ohm")
    sl = _sweep(out_dir, "Li", "Li_h")
    # C1: RI at 5.5 Ω (log-log interpolation) within 2 % of the minimum over R, per speed.
    c1 = []
    for c in sr.values():
        ri55 = np.exp(np.interp(np.log(5.5), np.log(c["R_ohm"]), np.log(c["ride_index_m_s2"])))
        c1.append(ri55 <= 1.02 * c["ride_index_m_s2"].min())
    assert reported["C1"] == _verdict(c1)
    # C2: both peaks rise along R (each step) and along v (each step).
    c2 = []
    speeds = sorted(sr)
    for col in ("max_psd_suspension_travel", "max_psd_tyre_deflection"):
        for v in speeds:
            c2 += list(np.diff(sr[v][col]) > 0)
        stack = np.array([sr[v][col] for v in speeds])
        c2 += list((np.diff(stack, axis=0) > 0).ravel())
    assert reported["C2"] == _verdict(c2)
    # C3: RI rises with v at every R and every L_i.
    c3 = []
    for curves in (sr, sl):
        stack = np.array([curves[v]["ride_index_m_s2"] for v in sorted(curves)])
        c3 += list((np.diff(stack, axis=0) > 0).ravel())
    assert reported["C3"] == _verdict(c3)
    # C4: each metric varies ≤ 5 % over the L_i range, per speed.
    c4 = [
        c[col].max() / c[col].min() - 1 <= 0.05
        for c in sl.values()
        for col in ("ride_index_m_s2", "max_psd_suspension_travel", "max_psd_tyre_deflection")
    ]
    assert reported["C4"] == _verdict(c4)


def test_time_domain_claims_recomputed(out_dir: Path) -> None:
    reported = _reported(out_dir)
    runs = _rows(out_dir / "runs.csv")
    table: dict[tuple, dict[str, dict[str, float]]] = {}
    for r in runs:
        cond = (r["road"], r["speed_m_s"], r["seed"])
        table.setdefault(cond, {})[r["config"]] = {
            k: float(v) for k, v in r.items() if k not in ("road", "config")
        }
    alphas = [c for c in CONFIGS if c.startswith("A")]
    semi = [*alphas, "B"]
    metrics = ("ride_index_m_s2", "mst_m", "mtd_m")
    conds = list(table.values())
    c5 = [t[s][m] < t["PEMSS"][m] for m in metrics for s in semi for t in conds]
    assert reported["C5"] == _verdict(c5)
    volt = "capacitor_voltage_final_v"
    c6 = [t[s][volt] > t["PEMSS"][volt] for s in semi for t in conds]
    assert reported["C6"] == _verdict(c6)
    c7 = [t[a][m] < t["B"][m] for m in metrics for a in alphas for t in conds]
    assert reported["C7"] == _verdict(c7)
    shares = []
    for m, claimed in (("ride_index_m_s2", 0.2), ("mtd_m", 0.2), ("mst_m", 0.0)):
        best = [min(alphas, key=lambda a, t=t: t[a][m]) for t in conds]
        shares.append(np.mean([float(b.split("=")[1]) == claimed for b in best]))
    share8 = float(np.mean(shares))
    v8 = "holds" if share8 == 1 else ("partly" if share8 >= 0.5 else "does not hold")
    assert reported["C8"] == v8
    c9 = [
        (t["B"][volt] < t[a][volt]) if a == "A alpha=1.0" else (t["B"][volt] > t[a][volt])
        for a in alphas
        for t in conds
    ]
    assert reported["C9"] == _verdict(c9)
    # C10: within each road/speed/seed, rank correlation of current r.m.s. and RI negative.
    c10 = []
    for t in conds:
        cur = np.array([t[c]["current_rms_a"] for c in CONFIGS])
        ri = np.array([t[c]["ride_index_m_s2"] for c in CONFIGS])
        rank = lambda x: np.argsort(np.argsort(x))  # noqa: E731
        c10.append(np.corrcoef(rank(cur), rank(ri))[0, 1] < 0)
    assert reported["C10"] == _verdict(c10)


def test_figure_csv_matches_runs(out_dir: Path) -> None:
    """Fig. 13's data are the RI values of runs.csv (the figure shows computed data)."""
    runs = {
        (r["road"], r["speed_m_s"], r["seed"], r["config"]): float(r["ride_index_m_s2"])
        for r in _rows(out_dir / "runs.csv")
    }
    fig = _rows(out_dir / "fig13.csv")
    assert len(fig) == len(runs)
    for r in fig:
        key = (r["road"], r["speed_m_s"], r["seed"], r["config"])
        assert float(r["ride_index_m_s2"]) == pytest.approx(runs[key], rel=1e-9)


def test_bad_out_dir_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["reproduce", "--quick", "--out", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err
    assert "error" in err and "Traceback" not in err
