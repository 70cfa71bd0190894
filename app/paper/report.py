"""The paper's reproduction written to a folder: figures (HTML, PNG, CSV), tables and the claims
report ``claims.md`` (``emd-lab reproduce``)."""

from __future__ import annotations

import csv
import os
import sys
import time
from collections.abc import Sequence

import numpy as np
from tqdm import tqdm

from app.paper.figures import paper_figures, to_plotly, write_png
from model.claims import Claim, evaluate_claims
from model.paper import ExperimentPlan, Table, frequency_sweeps, plan, time_comparison

__all__ = [
    "reproduce",
    "write_table",
    "read_table",
    "claims_markdown",
    "conditions_text",
]


def write_table(path: str, table: Table) -> None:
    """Write a table (dict of equal-length columns) as CSV with a header row."""
    cols = list(table)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for row in zip(*(table[c].tolist() for c in cols), strict=True):
            w.writerow([f"{v:.10g}" if isinstance(v, float) else v for v in row])


def read_table(path: str) -> Table:
    """Read a CSV written by :func:`write_table`; numeric columns become float arrays."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    header, body = rows[0], rows[1:]
    out: Table = {}
    for k, name in enumerate(header):
        col = [r[k] for r in body]
        try:
            out[name] = np.array([float(v) for v in col])
        except ValueError:
            out[name] = np.array(col)
    return out


_VERDICT_RULE = (
    "Verdict: *holds* when every comparison agrees with the claim, *partly* when at least "
    "half do, *does not hold* otherwise."
)


def _claims_table(claims: Sequence[Claim]) -> str:
    """The claims as a markdown table: claim, statement, verdict, share, numbers, conditions."""
    lines = [
        "| claim | statement | verdict | share agreeing | numbers | conditions |",
        "|---|---|---|---|---|---|",
    ]
    for c in claims:
        cells = (c.key, c.text, f"**{c.verdict}**", f"{c.share:.0%}", c.evidence, c.conditions)
        lines.append("| " + " | ".join(s.replace("|", "\\|") for s in cells) + " |")
    return "\n".join(lines)


def claims_markdown(
    claims: Sequence[Claim],
    conditions: str,
    source: str = "Computed by `emd-lab reproduce` from the CSV files beside this report.",
    heading: str = "#",
) -> str:
    """The claims report: one table row per claim with verdict, share and numbers.

    ``source`` says where the data came from; ``heading`` is the title's markdown level
    (``"####"`` in the dashboard's Paper tab).
    """
    lines = [
        f"{heading} Claims of the paper, checked against the model",
        "",
        conditions,
        "",
        f"{_VERDICT_RULE} {source}",
        "",
        _claims_table(claims),
    ]
    return "\n".join(lines) + "\n"


def conditions_text(exp: ExperimentPlan, quick: bool) -> str:
    """One paragraph naming the conditions of a reproduction run (roads, speeds, seeds, …)."""
    return (
        f"Conditions: Figs. 4–9 on the smooth highway (C_sp = 4.8e-7, N = 2.1) at "
        f"{', '.join(f'{v * 3.6:g}' for v in exp.sweep_speeds_m_s)} km/h; Figs. 13–18 on ISO "
        f"8608 classes {', '.join(exp.roads)} at "
        f"{', '.join(f'{v * 3.6:g}' for v in exp.time_speeds_m_s)} km/h, seeds "
        f"{', '.join(map(str, exp.seeds))}, {exp.duration_s:g} s records (metrics after "
        f"{exp.settle_s:g} s), paper parameters (k_a = 200 kN/m, L_i = 2 mH, c_cap = 10 F, "
        f"R_min = 1.16 Ω, R_max = 5.5 Ω, R_c = 1.5 Ω; PEMSS R = 5.5 Ω)"
        + (" — quick mode." if quick else ".")
    )


def reproduce(out_dir: str, quick: bool = False) -> list[Claim]:
    """Run the experiments, write every figure (HTML, PNG, CSV), runs.csv and claims.md.

    Returns the claims, as also written to ``claims.md``.
    """
    t0 = time.perf_counter()
    exp = plan(quick)
    n_figs = 12
    total = 1 + exp.n_time_runs + n_figs
    with tqdm(total=total, desc="reproduce", unit="step", file=sys.stderr) as bar:
        sweeps = frequency_sweeps(exp)
        bar.update(1)
        runs, psds, voltage = time_comparison(exp, progress=bar.update)
        write_table(os.path.join(out_dir, "sweep_R.csv"), sweeps["R"])
        write_table(os.path.join(out_dir, "sweep_Li.csv"), sweeps["Li"])
        write_table(os.path.join(out_dir, "runs.csv"), runs)
        for spec in paper_figures(sweeps, runs, psds, voltage):
            base = os.path.join(out_dir, spec.key)
            write_table(base + ".csv", spec.data)
            to_plotly(spec).write_html(base + ".html", include_plotlyjs="directory")
            write_png(spec, base + ".png")
            bar.update(1)
    claims = evaluate_claims(sweeps["R"], sweeps["Li"], runs)
    conditions = conditions_text(exp, quick)
    with open(os.path.join(out_dir, "claims.md"), "w") as fh:
        fh.write(claims_markdown(claims, conditions))
    elapsed = time.perf_counter() - t0
    print(f"wrote {n_figs} figures, runs.csv and claims.md to {out_dir} in {elapsed:.1f} s")
    for c in claims:
        print(f"  {c.key:<4} {c.verdict:<14} {c.text}")
    return claims
