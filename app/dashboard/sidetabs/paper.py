"""The dashboard's Paper tab: one button per figure of the paper (Figs. 4–9, 13–18).

A button sets the tab's controls to the conditions under which the paper drew that figure
(:data:`FIGURE_SCENARIOS`) and shows the figure; the claims table sits below. Figures and
claims come from :class:`app.paper.data.PaperData`, computed once per server in the background.
:class:`PaperTab` builds its widgets beside their callbacks.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import viser

from app.paper.data import PaperData
from app.plots import PrebuiltFigure, placeholder_figure
from model.params import SuspensionParams
from model.scenario import Scenario

__all__ = [
    "FIGURE_BUTTONS",
    "FigureConditions",
    "FIGURE_SCENARIOS",
    "PAPER_COMPUTING",
    "PaperTab",
    "paper_placeholder",
]

FIGURE_BUTTONS: dict[str, str] = {
    f"Fig. {n}": f"fig{n:02d}" for n in (4, 5, 6, 7, 8, 9, 13, 14, 15, 16, 17, 18)
}
"""Button label → figure key of :func:`app.paper.figures.paper_figures`."""
PAPER_COMPUTING = "*computing the paper's figures…*"
"""What the Paper tab says until the server's paper data are ready."""


@dataclass(frozen=True)
class FigureConditions:
    """What a figure button sets: a scenario (the paper's parameters with a few changed).

    Attributes
    ----------
    scenario : Scenario
        Parameters, animated strategy, road and seed.
    note : str
        What the dashboard then shows, in one sentence (markdown).
    """

    scenario: Scenario
    note: str


def _sweep(swept: str, fixed: str, changes: dict[str, float]) -> FigureConditions:
    """Figs. 4–9: the PEMSS on the smooth highway at 72 km/h, one of R, L_i swept."""
    params = SuspensionParams().replace(speed=20.0, **changes)
    note = (
        f"PEMSS on the smooth highway, {fixed}, 72 km/h (the figure sweeps {swept}; the Bode "
        f"and PSD plots show {'R = 5.5 Ω' if swept == 'R' else 'L_i = 2 mH'})."
    )
    return FigureConditions(Scenario(params, "passive", "smooth-highway"), note)


def _time_run(alpha: float, shows: str) -> FigureConditions:
    """Figs. 13–18: ISO 8608 class C, seed 0, 72 km/h, SAEMSS-A with ``alpha`` animated."""
    params = SuspensionParams().replace(speed=20.0, alpha=alpha)
    note = (
        f"ISO 8608 class C, seed 0, 72 km/h, paper parameters; SAEMSS-A α = {alpha:g} "
        f"animated ({shows})."
    )
    return FigureConditions(Scenario(params, "hybrid", "C", seed=0), note)


_SWEEP_R = _sweep("R", "L_i = 2 mH", {"Li": 0.002})
_SWEEP_LI = _sweep("L_i", "R = 5.5 Ω", {"R": 5.5})
_TIME_A02 = _time_run(0.2, "the time-domain tab compares it with PEMSS and SAEMSS-B")
_TIME_A1 = _time_run(1.0, "its Welch PSDs beside the analytic PEMSS ones")
FIGURE_SCENARIOS: dict[str, FigureConditions] = {
    **dict.fromkeys(("fig04", "fig05", "fig06"), _SWEEP_R),
    **dict.fromkeys(("fig07", "fig08", "fig09"), _SWEEP_LI),
    **dict.fromkeys(("fig13", "fig14", "fig15", "fig16"), _TIME_A02),
    **dict.fromkeys(("fig17", "fig18"), _TIME_A1),
}
"""Figure key → the conditions its button sets."""


def paper_placeholder(message: str) -> PrebuiltFigure:
    """An empty figure of kind ``paper`` with ``message`` in its middle."""
    return placeholder_figure({"kind": "paper", "key": None}, message)


class PaperTab:
    """The Paper tab of one browser tab (build it inside the tab's ``with`` block).

    Parameters
    ----------
    gui : viser.GuiApi
        ``client.gui`` of the browser tab.
    paper : PaperData or None
        The server's shared data; without it the tab says so.
    apply : callable
        Sets the tab's controls to a scenario (raises ``ValueError`` if it does not fit).
    report : callable
        Shows an error message in the page.
    """

    def __init__(
        self,
        gui: viser.GuiApi,
        paper: PaperData | None,
        apply: Callable[[Scenario], None],
        report: Callable[[str], None],
    ) -> None:
        self._status = gui.add_markdown(PAPER_COMPUTING)
        self.buttons = gui.add_button_group(
            "paper figure", tuple(FIGURE_BUTTONS),
            hint="Set this tab's controls to the figure's conditions and show the figure",
        )  # fmt: skip
        self._note = gui.add_markdown("")
        self._plot = gui.add_plotly(
            paper_placeholder("choose a figure above"), aspect=0.75, visible=False
        )
        self._claims = gui.add_markdown("")
        self._paper = paper
        self._apply = apply
        self._report = report
        self._key: str | None = None
        self._closed = False
        self._cancel: Callable[[], None] | None = None
        self.buttons.on_click(lambda _event: self.choose(self.buttons.value))
        if paper is None:
            self._status.content = "*the paper's figures are not computed by this server*"
        else:
            self._cancel = paper.subscribe(self._on_ready)

    def choose(self, label: str) -> None:
        """Set the controls to the figure ``label``'s conditions and show the figure."""
        key = FIGURE_BUTTONS.get(label)
        if key is None:
            return
        cond = FIGURE_SCENARIOS[key]
        try:
            self._apply(cond.scenario)
        except ValueError as exc:  # the paper's values always fit: a bug
            self._report(f"cannot set the conditions of {label}: {exc}")
            return
        self._key = key
        self._note.content = f"**{label}** — controls set to: {cond.note}"
        self._show_figure()

    def _show_figure(self) -> None:
        if self._key is None or self._closed:
            return
        results = self._paper.get() if self._paper is not None else None
        if results is not None:
            self._plot.figure = results.figures[self._key]
        elif self._paper is not None and self._paper.ready:
            self._plot.figure = paper_placeholder("the paper's figures could not be computed")
        else:
            self._plot.figure = paper_placeholder("computing the paper's figures…")
        self._plot.visible = True

    def _on_ready(self) -> None:
        """Called once the server's paper data are ready (on the paper thread)."""
        if self._closed or self._paper is None:
            return
        results = self._paper.get()
        if results is None:
            self._status.content = (
                f"**⚠ the paper's figures could not be computed** ({self._paper.error}); "
                "the rest of the dashboard works as usual."
            )
        else:
            self._status.content = (
                "Each button sets this tab's controls to the figure's conditions and shows the "
                f"figure, drawn from {results.source} ({results.elapsed_s:.1f} s)."
            )
            self._claims.content = results.claims_markdown
        self._show_figure()

    def close(self) -> None:
        """Stop listening for the paper data (on disconnect)."""
        self._closed = True
        if self._cancel is not None:
            self._cancel()
