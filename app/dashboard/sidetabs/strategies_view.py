"""What the dashboard's Strategies tab shows, as plain data (no GUI handles, no threads).

:func:`table_key` — what a strategy table depends on among a tab's inputs (its stale mark);
:func:`animated_row` — the table's entry a scenario runs (ringed in the picture);
:func:`panel_layout` — the picture's layout for the narrow panel; :func:`rows_markdown` — the
table's strategy rows, each naming the model it simulates; :func:`cli_command` — the
``emd-lab strategies`` command of a table; :func:`table_meta` — the plot's ``layout.meta``;
:func:`table_view` and :func:`table_contents` — what the tab's state makes the tab show (the
page sends it through :func:`app.dashboard.spine.plan.plan`, as the main tab's elements).
"""

from __future__ import annotations

import math
from collections.abc import Hashable
from typing import Any

from app.dashboard.state.tab import TableShown, TabState
from app.explore.strategy_figure import (
    COMFORT_KEY,
    ENERGY_KEY,
    ROAD_HOLDING_KEY,
    strategy_table_spec,
)
from app.plots import PrebuiltFigure
from model.params import SuspensionParams
from model.scenario import Scenario
from model.studies.inputs import MIN_TABLE_SEEDS
from model.studies.strategy_table import STRATEGY, StrategyTable, TableEntry, TableResult
from model.timedomain.controllers import IGNORED_PARAMS

__all__ = [
    "TABLE_ENTRIES",
    "STRATEGY_ENTRIES",
    "table_key",
    "animated_row",
    "table_meta",
    "rows_markdown",
    "panel_layout",
    "cli_command",
    "table_view",
    "table_contents",
]

TABLE_ENTRIES = StrategyTable(n_seeds=MIN_TABLE_SEEDS).entries()  # every table's, in order
STRATEGY_ENTRIES = tuple(e for e in TABLE_ENTRIES if e.kind == STRATEGY)
_USED = frozenset().union(
    *(set(SuspensionParams().as_dict()) - IGNORED_PARAMS[e.controller] - dict(e.settings).keys()
      for e in TABLE_ENTRIES)
)  # fmt: skip


def table_key(road: str, params: SuspensionParams) -> Hashable:
    """What a strategy table depends on among the tab's inputs: the road and every parameter
    that some entry takes from the base (not set by the entry, not ignored by its law)."""
    values = params.as_dict()
    return road, tuple((name, values[name]) for name in sorted(_USED))


def _matches(entry: TableEntry, scenario: Scenario) -> bool:
    values = scenario.params.as_dict()
    return entry.controller == scenario.controller and all(
        math.isclose(values[k], v, rel_tol=1e-9) for k, v in entry.settings
    )


def animated_row(result: TableResult, scenario: Scenario | None) -> int | None:
    """The row of the entry whose law and settings ``scenario`` runs, or None."""
    if scenario is None:
        return None
    return next((e.index for e in result.study.entries() if _matches(e, scenario)), None)


def table_meta(
    gen: int, result: TableResult | None, animated: int | None, stale: bool
) -> dict[str, Any]:
    """The plot's ``layout.meta`` (see :mod:`app.dashboard.sidetabs.strategies`)."""
    if result is None:
        return {"kind": "strategy-table", "gen": gen, "done": 0, "total": 0, "entries": [],
                "animated": None, "stale": stale}  # fmt: skip
    return {
        "kind": "strategy-table",
        "gen": gen,
        "done": result.n_done,
        "total": len(result.runs),
        "entries": [e.name for e in result.study.entries()],
        "animated": None if animated is None else result.study.entries()[animated].name,
        "stale": stale,
    }


def _cell(result: TableResult, key: str, k: int, scale: float = 1.0) -> str:
    mean, lo, hi = (float(v[k]) * scale for v in result.interval(key))
    return "—" if not math.isfinite(mean) else f"{mean:.4g} [{lo:.4g}, {hi:.4g}]"


def rows_markdown(result: TableResult, animated: int | None) -> str:
    """The table's strategy rows (markdown), each naming the model it simulates."""
    lines = [
        "| row | RI [m/s²] | r.m.s. tyre defl. [mm] | energy [J] |",
        "|---|---|---|---|",
    ]
    for k in result.study.rows(STRATEGY):
        entry = result.study.entries()[k]
        mark = " **(animated)**" if k == animated else ""
        lines.append(
            f"| simulation of {entry.label}{mark} | {_cell(result, COMFORT_KEY, k)} | "
            f"{_cell(result, ROAD_HOLDING_KEY, k, 1e3)} | {_cell(result, ENERGY_KEY, k)} |"
        )
    return "\n".join(lines) + f"\n\nMeans and {result.interval_note()}."


def panel_layout(layout: dict[str, Any], result: TableResult) -> dict[str, Any]:
    """The picture's layout for the narrow panel: short titles, the legend below in small type
    (the rows under the plot give the full text)."""
    t = result.study
    out = {k: v for k, v in layout.items() if k not in ("width", "height")}
    out["title"] = {
        "text": f"Strategy table: simulations on road {t.road}, {t.base.speed * 3.6:.4g} km/h"
        f"<br><sub>{t.duration_s:g} s per run, mean and 95 % interval over {t.n_seeds} road "
        "seeds; lower left is better</sub>",
        "font": {"size": 12},
    }
    out["xaxis"] = {"title": {"text": "road holding: r.m.s. tyre deflection [mm]"}}
    out["yaxis"] = {"title": {"text": "comfort: RI [m/s²]"}}
    coloraxis = dict(out["coloraxis"])
    coloraxis["colorbar"] = {"title": {"text": "energy [J]", "side": "right"}, "thickness": 12}
    out["coloraxis"] = coloraxis
    out["legend"] = {"orientation": "v", "yanchor": "top", "y": -0.14, "x": 0.0,
                     "font": {"size": 9}}  # fmt: skip
    out["margin"] = {"l": 55, "r": 10, "t": 55, "b": 40}
    return out


def cli_command(table: StrategyTable) -> str:
    """The ``emd-lab strategies`` command that computes ``table``."""
    paper, base = SuspensionParams().as_dict(), table.base.as_dict()
    sets = "".join(
        f" --set {k}={v!r}" for k, v in base.items() if k != "speed"
        and v != paper[k] and k in _USED
    )  # fmt: skip
    return (
        f"emd-lab strategies --road {table.road} --speed {table.base.speed:g}{sets} --seeds "
        f"{table.n_seeds} --seed {table.root_seed} --duration {table.duration_s:g} "
        f"--points {table.passive_points} --out DIR"
    )


def table_view(state: TabState) -> tuple[TableShown, int | None, bool] | None:
    """The table the state holds, its entry ringed (the landed run's law and settings) and
    whether the tab's inputs changed a thing the table depends on since; None without one."""
    shown = state.table
    if shown is None:
        return None
    inputs = state.inputs
    stale = inputs is None or table_key(inputs.road, inputs.params) != shown.key
    return shown, animated_row(shown.result, state.time_scenario), stale


def table_contents(
    shown: TableShown, animated: int | None, stale: bool
) -> tuple[PrebuiltFigure, str, str]:
    """(the picture, the stale mark, the rows) of the table ``shown``."""
    result = shown.result
    spec = strategy_table_spec(result, animated)
    layout = panel_layout(spec["layout"], result)
    layout["meta"] = table_meta(shown.run, result, animated, stale)
    mark = (
        "**⚠ stale:** the tab's road or parameters changed since this table was computed; "
        "run it again for the current settings." if stale else ""
    )  # fmt: skip
    return PrebuiltFigure({**spec, "layout": layout}), mark, rows_markdown(result, animated)
