"""The dashboard's Explore tab: a design study around this browser tab's settings.

The user picks up to :data:`SLOTS` parameters with their ranges (display units; the controls'
ranges by default), the number of designs, road seeds, the run duration and the objectives.
"Run study" samples the ranges around the tab's current scenario (its strategy, road, speed
and every other parameter) and runs the study on a small embedded Dask cluster
(:data:`WORKERS` worker process, created on the first run and closed with the tab) from a
background thread of the tab — never in a GUI callback, so the rest of the page stays live.
A progress bar follows the runs and "Cancel" stops the outstanding ones. The Pareto scatter
(RI against MTD, colour = harvested energy, the Pareto set ringed) fills in as batches arrive.
viser 1.1.1 reports no clicks on plotly points, so a design is chosen by its id ("design #",
shown when hovering a point) and "Show design" sets the tab's controls to it (on the study's
first road seed) through ``apply``.

The plot's ``layout.meta`` is ``{"kind": "explore", "gen": …, "designs": …, "done": …,
"total": …}`` (designs with results, runs done and in all) for the browser tests.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import viser
from viser import Icon

from app.dashboard.panels.specs import (
    ADVANCED,
    SLIDERS,
    ControlSpec,
    r_c_range,
    set_value,
)
from app.dashboard.sidetabs.engine_job import EngineJob
from app.dashboard.sidetabs.study_run import RunControls, RunWords, StudyRun
from app.explore.figures import pareto_scatter_spec
from app.plots import PrebuiltFigure, placeholder_figure
from model.scenario import DEFAULT_DURATION_S, Scenario
from model.studies.definition import ParamRange, Study, StudyError
from model.studies.objectives import Objective
from model.studies.results import StudyResult
from model.timedomain.controllers import CONTROLLER_LABELS

__all__ = ["ExploreTab", "SLOTS", "WORKERS", "NONE_LABEL", "SAMPLER_OPTIONS", "OBJECTIVE_BOXES"]

SLOTS = 3
"""Parameters a study of the tab can vary at once."""
WORKERS = 1
"""Worker processes of the tab's cluster: the dashboard shares the machine."""
NONE_LABEL = "(none)"
SAMPLER_OPTIONS: dict[str, str] = {"Sobol": "sobol", "Latin hypercube": "lhs", "grid": "grid"}
OBJECTIVE_BOXES: dict[str, Objective] = {
    "minimise RI": Objective("ri"),
    "minimise MST": Objective("mst"),
    "minimise MTD": Objective("mtd"),
    "maximise harvested energy": Objective("energy", maximise=True),
}
"""Checkbox label → objective (RI, MTD and energy checked at first)."""
_DEFAULT_SLOTS = ("alpha", "ka", None)
_SPECS: dict[str, ControlSpec] = {s.label: s for s in (*SLIDERS, *ADVANCED)}


def _meta(gen: int, result: StudyResult[Study] | None = None) -> dict[str, Any]:
    if result is None:
        return {"kind": "explore", "gen": gen, "designs": 0, "done": 0, "total": 0}
    return {
        "kind": "explore",
        "gen": gen,
        "designs": int(result.has_result.sum()),
        "done": result.n_done,
        "total": len(result.runs),
    }


class _Slot:
    """One varied parameter: which, from, to, log scale (display units)."""

    def __init__(
        self, gui: viser.GuiApi, k: int, name: str | None, current: Callable[[], Scenario | None]
    ) -> None:
        spec = next((s for s in _SPECS.values() if s.name == name), None)
        self.k = k
        self._current = current
        self.choice = gui.add_dropdown(
            f"parameter {k}",
            (NONE_LABEL, *_SPECS),
            initial_value=spec.label if spec else NONE_LABEL,
        )
        self.lo = gui.add_number(f"{k}: from", 0.0, step=0.01)
        self.hi = gui.add_number(f"{k}: to", 1.0, step=0.01)
        self.log = gui.add_checkbox(f"{k}: log scale", False)
        self.follow(None)
        self.choice.on_update(self._on_choice)

    def _on_choice(self, _event: Any) -> None:
        self.follow(self._current())

    def spec(self) -> ControlSpec | None:
        """The chosen parameter's control, or None."""
        return _SPECS.get(self.choice.value)

    def follow(self, current: Scenario | None) -> None:
        """Set the range to the chosen parameter's control range (R_c: inside R_min, R_max)."""
        spec = self.spec()
        for handle in (self.lo, self.hi, self.log):
            handle.disabled = spec is None
        if spec is None:
            return
        lo, hi = spec.lo, spec.hi
        if spec.name == "R_c" and current is not None:
            lo, hi = r_c_range(current.params.R_min, current.params.R_max)
        unit = spec.label.rpartition("[")[2].rstrip("]")
        for handle, value, end in ((self.lo, lo, "from"), (self.hi, hi, "to")):
            handle.min, handle.max, handle.step = spec.lo, spec.hi, spec.step
            handle.label = f"{self.k}: {end} [{unit}]"
            set_value(handle, value)

    def range(self) -> ParamRange | None:
        """The range in SI units, or None without a parameter.

        Raises
        ------
        StudyError
            For a bad range (empty, a log range through zero, …).
        """
        spec = self.spec()
        if spec is None:
            return None
        scale = "log" if self.log.value else "linear"
        return ParamRange(
            spec.name, float(self.lo.value) * spec.to_si, float(self.hi.value) * spec.to_si, scale
        )


class ExploreTab:
    """The Explore tab of one browser tab (build it inside the tab's ``with`` block).

    Parameters
    ----------
    gui : viser.GuiApi
        ``client.gui`` of the browser tab.
    apply : callable
        Sets the tab's controls to a scenario (raises ``ValueError`` if it does not fit).
    report : callable
        Shows an error message in the page.
    current : callable
        The tab's current scenario (raises ``ValueError`` if the controls hold none).
    """

    def __init__(
        self,
        gui: viser.GuiApi,
        apply: Callable[[Scenario], None],
        report: Callable[[str], None],
        current: Callable[[], Scenario],
    ) -> None:
        self._apply, self._report, self._current = apply, report, current
        self.job = EngineJob("explore-study", WORKERS)
        self.result: StudyResult[Study] | None = None
        gui.add_markdown(
            "A design study around this tab's settings: the strategy, road, speed and every "
            "parameter not varied below are the tab's. Each design is simulated on the same "
            "road seeds; the plot shows per-design means."
        )
        self.slots = [
            _Slot(gui, k + 1, name, self._scenario_or_none) for k, name in enumerate(_DEFAULT_SLOTS)
        ]
        self.samples = gui.add_number("designs [–]", 32, min=1, max=4096, step=1)
        self.sampler = gui.add_dropdown("sampler", tuple(SAMPLER_OPTIONS), initial_value="Sobol")
        self.seeds = gui.add_number("road seeds per design [–]", 3, min=1, max=100, step=1)
        self.duration = gui.add_number(
            "duration per run [s]", DEFAULT_DURATION_S, min=1.5, max=60.0, step=0.5
        )
        self.objectives = {
            label: gui.add_checkbox(label, label != "minimise MST") for label in OBJECTIVE_BOXES
        }
        self.run_button = gui.add_button("Run study", icon=Icon.PLAYER_PLAY)
        self.cancel_button = gui.add_button("Cancel", icon=Icon.X, color="red", disabled=True)
        self.progress = gui.add_progress_bar(0.0, visible=False, animated=True)
        self.status = gui.add_markdown("*no study yet*")
        controls = RunControls(self.run_button, self.cancel_button, self.progress, self.status)
        words = RunWords("study", "study", "the plot keeps the designs that finished")
        self.runner: StudyRun[Study] = StudyRun(self.job, controls, words, report)
        self.plot = gui.add_plotly(
            placeholder_figure(_meta(0), "run a study: its designs appear here"), aspect=1.0
        )
        self.design = gui.add_number("design #", 0, min=0, step=1)
        self.show_button = gui.add_button("Show design", icon=Icon.EYE)
        self.design_info = gui.add_markdown("")
        self.run_button.on_click(lambda _e: self.start())
        self.cancel_button.on_click(lambda _e: self.cancel())
        self.show_button.on_click(lambda _e: self.show_design(int(self.design.value)))

    # ------------------------------------------------------------------ reading the controls
    def _scenario_or_none(self) -> Scenario | None:
        try:
            return self._current()
        except ValueError:
            return None

    def study(self) -> Study:
        """The study the controls describe, around the tab's current scenario.

        Raises
        ------
        StudyError
            For a bad entry, a road that is not synthesised or no objective chosen.
        """
        try:
            scenario = self._current()
        except ValueError as exc:
            raise StudyError(f"the tab's controls hold no valid scenario: {exc}") from None
        ranges = [r for r in (slot.range() for slot in self.slots) if r is not None]
        objectives = tuple(OBJECTIVE_BOXES[k] for k, box in self.objectives.items() if box.value)
        if not objectives:
            raise StudyError("choose at least one objective")
        return Study(
            ranges=tuple(ranges),
            strategy=scenario.controller,
            road=scenario.road,
            base=scenario.params,
            duration_s=float(self.duration.value),
            n_seeds=int(self.seeds.value),
            samples=int(self.samples.value),
            sampler=SAMPLER_OPTIONS.get(self.sampler.value, "sobol"),
            objectives=objectives,
        )

    # ------------------------------------------------------------------ running a study
    def start(self) -> None:
        """Start a study from the controls in a background thread (cheap: a GUI callback)."""
        self.runner.start(self.study, self._running, self._show, self._summary)

    @staticmethod
    def _running(study: Study) -> str:
        ignored = f" ({', '.join(study.ignored)} do(es) not act on it)" if study.ignored else ""
        return (
            f"running up to {study.samples * study.n_seeds} simulations of "
            f"{CONTROLLER_LABELS[study.strategy]}{ignored}…"
        )

    def cancel(self) -> None:
        """Stop the running study (its finished designs stay on the plot)."""
        self.runner.cancel()

    def _show(self, result: StudyResult[Study], gen: int) -> None:
        if self.job.closed:
            return
        self.result = result
        spec = pareto_scatter_spec(result, _meta(gen, result))
        self.plot.figure = PrebuiltFigure(spec)
        self.design.max = max(len(result.designs) - 1, 0)

    @staticmethod
    def _summary(result: StudyResult[Study], seconds: float) -> str:
        s = result.study
        goals = ", ".join(o.description for o in s.objectives)
        without = int((~result.has_result).sum())
        return (
            f"✓ {len(result.designs)} designs × {s.n_seeds} road seed{'s' if s.n_seeds > 1 else ''}"
            f" = {len(result.runs)} "
            f"runs in {seconds:.1f} s; Pareto set ({goals}): {len(result.pareto_ids)} designs "
            f"— {', '.join(map(str, result.pareto_ids[:20]))}"
            f"{' …' if len(result.pareto_ids) > 20 else ''}. {result.interval_note()}."
            + (f" {without} designs without results (invalid or failed)." if without else "")
        )

    # ------------------------------------------------------------------ choosing a design
    def show_design(self, index: int) -> None:
        """Set the tab's controls to design ``index`` of the last study (its first seed)."""
        result = self.result
        if result is None or not 0 <= index < len(result.designs):
            self._report(f"no design #{index}: run a study first, ids are shown on hover")
            return
        design = result.designs[index]
        if design.params is None:
            self._report(f"design #{index} is invalid: {design.reason}")
            return
        study = result.study
        seed = study.road_seeds()[0]
        try:
            self._apply(Scenario(design.params, study.strategy, study.road, seed))
        except ValueError as exc:
            self._report(f"design #{index} does not fit the controls: {exc}")
            return
        values = ", ".join(
            f"{n} = {v:.4g}" for n, v in zip(study.names, design.values, strict=True)
        )
        flag = " (in the Pareto set)" if result.pareto[index] else ""
        self.design_info.content = (
            f"Showing design **#{index}**{flag}: {values} — on road seed {seed}, the first of "
            f"the study's {study.n_seeds}; the plot shows means over all of them."
        )

    # ------------------------------------------------------------------ lifecycle
    def close(self) -> None:
        """Stop the study and close the tab's cluster (on disconnect; does not block)."""
        self.job.close()
