"""The dashboard's Strategies tab: the strategy table (docs/model.md §6) for this tab's settings.

"Run table" builds a :class:`~model.studies.strategy_table.StrategyTable` from the tab's
current inputs (road class, speed and every parameter of the model panel; the road seeds
derive from root seed 0, as ``emd-lab strategies`` does by default) with the tab's own number
of seeds and run duration, and evaluates it on a small embedded Dask cluster
(:data:`WORKERS` worker process, created on the first run and closed with the tab) from a
background thread — never in a GUI callback. A progress bar follows the runs; "Cancel" stops
the outstanding ones. The picture is :func:`app.explore.strategy_figure.strategy_table_spec`
(comfort against road holding, the passive curve, 95 % interval bars, energy as colour); the
entry the tab animates (its landed run's law and settings) is ringed and its legend says
"animated". Once the road or a parameter the table depends on changes, the tab marks the
table stale (what it shows is computed in :mod:`app.dashboard.sidetabs.strategies_view`). "Use this
law" sets the model panel's strategy (and the entry's settings: α of a hybrid entry, R of the
passive one) through ``apply``, the same path as a loaded scenario: one ``SetInputs`` intent
for the tab's owner.

The table lands in the tab's state (``land``: :func:`app.dashboard.state.tab.landed_table`,
through the tab's owner) as each batch of runs finishes; the picture, the stale mark and the
rows are then written as the main tab's elements are, by the page from the state
(:func:`app.dashboard.spine.plan.plan`): on a landed snapshot, and whenever the inputs or the
animated run change the stale mark or the ring — no thread of its own watches the state.

The plot's ``layout.meta`` is ``{"kind": "strategy-table", "entries": …, "gen": …, "done": …,
"total": …, "animated": entry name or None, "stale": …}`` for the browser tests.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from dataclasses import dataclass

import viser
from viser import Icon
from viser._gui_handles import GuiProgressBarHandle  # not exported by viser 1.1.1

from app.dashboard.sidetabs.engine_job import EngineJob
from app.dashboard.sidetabs.strategies_view import (
    STRATEGY_ENTRIES,
    cli_command,
    table_key,
    table_meta,
    table_view,
)
from app.dashboard.sidetabs.study_run import RunControls, RunWords, StudyRun
from app.dashboard.state.tab import TabState
from app.plots import PrebuiltFigure, placeholder_figure
from model.scenario import Scenario
from model.studies.inputs import MIN_TABLE_SEEDS, StudyError
from model.studies.strategy_table import StrategyTable, TableResult

__all__ = [
    "StrategiesTab",
    "StrategiesHandles",
    "build_strategies_handles",
    "show_table",
    "WORKERS",
    "DEFAULT_SEEDS",
    "DEFAULT_DURATION_S",
    "MAX_TAB_SEEDS",
    "MAX_TAB_DURATION_S",
]

WORKERS = 1
"""Worker processes of the tab's cluster: the dashboard shares the machine."""
DEFAULT_SEEDS = 10
"""The road seeds docs/model.md §6 asks for (at least)."""
DEFAULT_DURATION_S = 10.0
"""A first table of 22 entries × 10 seeds × 10 s: ~4 s of runs on one worker (~8 s with the
cluster's start), measured here."""
MAX_TAB_SEEDS = 100
MAX_TAB_DURATION_S = 60.0
"""The tab's bounds (the table's own checks and the study limits of :mod:`model.limits`
apply inside them)."""
ROOT_SEED = 0


@dataclass(frozen=True)
class StrategiesHandles:
    """The tab's controls and outputs."""

    seeds: viser.GuiNumberHandle[int]
    duration: viser.GuiNumberHandle[float]
    run: viser.GuiButtonHandle
    cancel: viser.GuiButtonHandle
    progress: GuiProgressBarHandle
    status: viser.GuiMarkdownHandle
    stale: viser.GuiMarkdownHandle
    plot: viser.GuiPlotlyHandle
    law: viser.GuiDropdownHandle[str]
    use: viser.GuiButtonHandle
    law_info: viser.GuiMarkdownHandle
    rows: viser.GuiMarkdownHandle


def build_strategies_handles(gui: viser.GuiApi) -> StrategiesHandles:
    """Add the tab's widgets (inside the tab's ``with`` block)."""
    gui.add_markdown(
        "The strategy table (docs/model.md §6) for this tab's road class, speed and "
        "parameters: every resistance law and the passive EMD swept over R, all simulated on "
        "the same road seeds. Lower left is better."
    )
    seeds = gui.add_number("table road seeds [–]", DEFAULT_SEEDS, min=MIN_TABLE_SEEDS,
                           max=MAX_TAB_SEEDS, step=1)  # fmt: skip
    duration = gui.add_number("table duration per run [s]", DEFAULT_DURATION_S, min=1.5,
                              max=MAX_TAB_DURATION_S, step=0.5)  # fmt: skip
    run = gui.add_button("Run table", icon=Icon.PLAYER_PLAY)
    cancel = gui.add_button("Cancel table", icon=Icon.X, color="red", disabled=True)
    progress = gui.add_progress_bar(0.0, visible=False, animated=True)
    status = gui.add_markdown("*no table yet*")
    stale = gui.add_markdown("")
    plot = gui.add_plotly(
        placeholder_figure(
            table_meta(0, None, None, False), "run the table: its entries appear here"
        ),
        aspect=1.5,  # height/width here (viser 1.1.1): room for the legend below
    )
    law = gui.add_dropdown("table law", tuple(e.name for e in STRATEGY_ENTRIES),
                           initial_value=STRATEGY_ENTRIES[0].name)  # fmt: skip
    use = gui.add_button("Use this law", icon=Icon.CHECK)
    law_info = gui.add_markdown("")
    rows = gui.add_markdown("")
    return StrategiesHandles(seeds, duration, run, cancel, progress, status, stale, plot, law,
                             use, law_info, rows)  # fmt: skip


def show_table(handles: StrategiesHandles, contents: tuple[PrebuiltFigure, str, str]) -> None:
    """Write a table's picture, stale mark and rows
    (:func:`app.dashboard.sidetabs.strategies_view.table_contents`) into the tab."""
    handles.plot.figure, handles.stale.content, handles.rows.content = contents


class StrategiesTab:
    """The Strategies tab of one browser tab (build it inside the tab's ``with`` block).

    Parameters
    ----------
    gui : viser.GuiApi
        ``client.gui`` of the browser tab.
    state : callable
        The tab's state (:attr:`app.dashboard.state.owner.TabOwner.state`).
    apply : callable
        Sets the tab's controls to a scenario (raises ``ValueError`` if it does not fit).
    report : callable
        Shows an error message in the page.
    land : callable
        ``land(result, run, key)``: a snapshot of the table of run ``run``, computed for the
        inputs of ``key`` (:func:`~app.dashboard.sidetabs.strategies_view.table_key`), lands
        in the tab's state and the page shows it.
    """

    def __init__(
        self,
        gui: viser.GuiApi,
        state: Callable[[], TabState],
        apply: Callable[[Scenario], None],
        report: Callable[[str], None],
        land: Callable[[TableResult, int, Hashable], None],
    ) -> None:
        self._state, self._apply, self._report, self._land = state, apply, report, land
        self.job = EngineJob("strategy-table", WORKERS)
        self.handles = h = build_strategies_handles(gui)
        words = RunWords("table", "strategy table",
                         "the picture keeps the entries that finished", counted=True)  # fmt: skip
        controls = RunControls(h.run, h.cancel, h.progress, h.status)
        self.runner: StudyRun[StrategyTable] = StudyRun(self.job, controls, words, report)
        h.run.on_click(lambda _e: self.start())
        h.cancel.on_click(lambda _e: self.cancel())
        h.use.on_click(lambda _e: self.use_law(str(h.law.value)))

    @property
    def result(self) -> TableResult | None:
        """The table the tab shows (the last snapshot landed), or None."""
        shown = self._state().table
        return None if shown is None else shown.result

    # ------------------------------------------------------------------ reading the inputs
    def table(self) -> StrategyTable:
        """The table the tab's inputs describe.

        Raises
        ------
        StudyError
            When the controls hold no scenario, the road is not synthesised, or an entry is bad.
        """
        scenario = self._state().inputs
        if scenario is None:
            raise StudyError("the tab's controls hold no valid scenario")
        h = self.handles
        return StrategyTable(road=scenario.road, base=scenario.params,
                             duration_s=float(h.duration.value), n_seeds=int(h.seeds.value),
                             root_seed=ROOT_SEED)  # fmt: skip

    def stale(self) -> bool:
        """Whether the tab's road or a parameter the table depends on changed since the
        table shown was defined (False without a table)."""
        view = table_view(self._state())
        return view is not None and view[2]

    # ------------------------------------------------------------------ running a table
    def start(self) -> None:
        """Start a table from the inputs in a background thread (cheap: a GUI callback)."""
        self.runner.start(self.table, self._running, self._show, self._summary)

    @staticmethod
    def _running(table: StrategyTable) -> str:
        return (
            f"running {table.size().runs} simulations ({len(table.entries())} entries × "
            f"{table.n_seeds} road seeds × {table.duration_s:g} s)…"
        )

    def cancel(self) -> None:
        """Stop the running table (the entries finished so far stay on the picture)."""
        self.runner.cancel()

    @staticmethod
    def _summary(result: TableResult, seconds: float) -> str:
        t = result.study
        return (
            f"✓ {len(t.entries())} entries × {t.n_seeds} road seeds = {len(result.runs)} "
            f"simulations in {seconds:.1f} s (road {t.road}, {t.base.speed * 3.6:.4g} km/h, "
            f"{t.duration_s:g} s per run). The same table: `{cli_command(t)}`."
            + (f" Fewer than the {DEFAULT_SEEDS} road seeds docs/model.md §6 asks for."
               if t.n_seeds < DEFAULT_SEEDS else "")
        )  # fmt: skip

    # ------------------------------------------------------------------ the picture
    def _show(self, result: TableResult, gen: int) -> None:
        if not self.job.closed:
            self._land(result, gen, table_key(result.study.road, result.study.base))

    # ------------------------------------------------------------------ using a law
    def use_law(self, name: str) -> None:
        """Set the model panel's strategy (and the entry's settings) to entry ``name``."""
        entry = next((e for e in STRATEGY_ENTRIES if e.name == name), None)
        scenario = self._state().inputs
        if entry is None or scenario is None:
            why = f"no law {name!r}" if entry is None else "the controls hold no valid scenario"
            self._report(f"cannot use the law: {why}")
            return
        try:
            params = scenario.params.replace(**dict(entry.settings))
            self._apply(scenario.replace(controller=entry.controller, params=params))
        except ValueError as exc:
            self._report(f"the law {name} does not fit the controls: {exc}")
            return
        self.handles.law_info.content = f"Strategy set to **{entry.label}**."

    # ------------------------------------------------------------------ lifecycle
    def close(self) -> None:
        """Stop the table and close the cluster (on disconnect; does not block)."""
        self.job.close()
