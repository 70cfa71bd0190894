"""The dashboard's "Paper" tab: data of the paper's figures and claims, and each figure's
conditions.

:class:`PaperData` computes the paper's experiments (:mod:`model.paper` with
``plan(quick=True)``, about 3 s) **once per server**, in a background thread started with the
server, then turns them into ready-to-send figures (:func:`app.paper_figures.to_plotly`) and
the claims table (:func:`model.claims.evaluate_claims`). The result is immutable and shared
read-only by every tab; a tab never waits for it: :meth:`PaperData.get` returns None until it
is ready and :meth:`PaperData.subscribe` calls back when it is.

:data:`FIGURE_CONDITIONS` says which controls each figure button sets (the conditions under
which the paper drew that figure).
"""

from __future__ import annotations

import json
import logging
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

from app.figures import PrebuiltFigure, message_annotation
from app.paper_figures import FigureSpec
from model.claims import Claim
from model.params import SuspensionParams

__all__ = [
    "FIGURE_BUTTONS",
    "FigureConditions",
    "FIGURE_CONDITIONS",
    "PaperResults",
    "PaperData",
    "paper_placeholder",
]

log = logging.getLogger("emd_lab.dashboard")

FIGURE_BUTTONS: dict[str, str] = {
    f"Fig. {n}": f"fig{n:02d}" for n in (4, 5, 6, 7, 8, 9, 13, 14, 15, 16, 17, 18)
}
"""Button label → figure key of :func:`app.paper_figures.paper_figures`."""


@dataclass(frozen=True)
class FigureConditions:
    """The controls a figure button sets: the paper's parameters with a few changed.

    Attributes
    ----------
    changes : dict
        Parameters (SI) that differ from :class:`SuspensionParams` (the paper's values).
    controller : str
        Animated strategy: ``"passive"``, ``"hybrid"`` or ``"skyhook"``.
    road : str
        ``"smooth-highway"`` or an ISO 8608 class.
    seed : int
        Seed of a synthesised road.
    note : str
        What the dashboard then shows, in one sentence (markdown).
    """

    changes: dict[str, float]
    controller: str
    road: str
    seed: int
    note: str

    @property
    def params(self) -> SuspensionParams:
        """The paper's parameters with :attr:`changes` applied."""
        return SuspensionParams().replace(**self.changes)


_SWEEP_R = FigureConditions(
    {"Li": 0.002, "speed": 20.0},
    "passive",
    "smooth-highway",
    0,
    "PEMSS on the smooth highway, L_i = 2 mH, 72 km/h (the figure sweeps R; the Bode and PSD "
    "plots show R = 5.5 Ω).",
)
_SWEEP_LI = FigureConditions(
    {"R": 5.5, "speed": 20.0},
    "passive",
    "smooth-highway",
    0,
    "PEMSS on the smooth highway, R = 5.5 Ω, 72 km/h (the figure sweeps L_i; the Bode and "
    "PSD plots show L_i = 2 mH).",
)
_TIME_A02 = FigureConditions(
    {"alpha": 0.2, "speed": 20.0},
    "hybrid",
    "C",
    0,
    "ISO 8608 class C, seed 0, 72 km/h, paper parameters; SAEMSS-A α = 0.2 animated (the "
    "time-domain tab compares it with PEMSS and SAEMSS-B).",
)
_TIME_A1 = FigureConditions(
    {"alpha": 1.0, "speed": 20.0},
    "hybrid",
    "C",
    0,
    "ISO 8608 class C, seed 0, 72 km/h, paper parameters; SAEMSS-A α = 1 animated (its Welch "
    "PSDs beside the analytic PEMSS ones).",
)
FIGURE_CONDITIONS: dict[str, FigureConditions] = {
    **dict.fromkeys(("fig04", "fig05", "fig06"), _SWEEP_R),
    **dict.fromkeys(("fig07", "fig08", "fig09"), _SWEEP_LI),
    **dict.fromkeys(("fig13", "fig14", "fig15", "fig16"), _TIME_A02),
    **dict.fromkeys(("fig17", "fig18"), _TIME_A1),
}
"""Figure key → the conditions its button sets."""


@dataclass(frozen=True)
class PaperResults:
    """Everything the Paper tab shows, computed once per server (read-only).

    Attributes
    ----------
    figures : dict
        Figure key (``"fig04"`` … ``"fig18"``) → plotly figure, ``layout.meta.kind ==
        "paper"``, serialised once.
    claims : tuple of Claim
        C1–C10 judged from the computed data.
    claims_markdown : str
        The claims table with the run's conditions (markdown).
    elapsed_s : float
        Time the computation took [s].
    """

    figures: dict[str, PrebuiltFigure]
    claims: tuple[Claim, ...]
    claims_markdown: str
    elapsed_s: float


def _paper_figure(spec: FigureSpec) -> PrebuiltFigure:
    from app.paper_figures import to_plotly

    fig = to_plotly(spec)
    fig.update_layout(
        meta={"kind": "paper", "key": spec.key},
        title={"font": {"size": 12}, "x": 0.02, "xanchor": "left"},
        font={"size": 10},
        legend={"orientation": "h", "yref": "container", "y": 0.0, "yanchor": "bottom",
                "font": {"size": 9}},
        margin={"l": 60, "r": 10, "t": 30, "b": 95, "autoexpand": False},
    )  # fmt: skip
    return PrebuiltFigure(json.loads(fig.to_json()))


def paper_placeholder(message: str) -> PrebuiltFigure:
    """An empty figure of kind ``paper`` with ``message`` in its middle."""
    return PrebuiltFigure(
        {
            "data": [],
            "layout": {
                "meta": {"kind": "paper", "key": None},
                "xaxis": {"visible": False},
                "yaxis": {"visible": False},
                "paper_bgcolor": "white",
                "plot_bgcolor": "white",
                "margin": {"l": 10, "r": 10, "t": 10, "b": 10, "autoexpand": False},
                "annotations": [message_annotation(message)],
            },
        }
    )


def compute_paper_results(quick: bool = True) -> PaperResults:
    """Run the paper's experiments and build the figures and the claims table (~3 s quick)."""
    from app.paper_figures import paper_figures
    from app.reproduce import claims_markdown, conditions_text
    from model.claims import evaluate_claims
    from model.paper import frequency_sweeps, plan, time_comparison

    t0 = time.perf_counter()
    exp = plan(quick)
    sweeps = frequency_sweeps(exp)
    runs, psds, voltage = time_comparison(exp)
    figures = {spec.key: _paper_figure(spec) for spec in paper_figures(sweeps, runs, psds, voltage)}
    claims = tuple(evaluate_claims(sweeps["R"], sweeps["Li"], runs))
    elapsed = time.perf_counter() - t0
    markdown = claims_markdown(
        claims,
        conditions_text(exp, quick),
        source=f"Computed by this server at start ({exp.n_time_runs} simulations and the "
        f"frequency sweeps, {elapsed:.1f} s).",
        heading="####",
    )
    return PaperResults(figures, claims, markdown, elapsed)


class PaperData:
    """The Paper tab's data: computed once in a background thread, then shared read-only.

    Parameters
    ----------
    quick : bool
        ``plan(quick=True)``: coarser sweeps, 6 s records (about 3 s in all).
    after : threading.Event, optional
        Start computing once this is set (the simulation kernel warmed up).
    compute : callable, optional
        Replaces :func:`compute_paper_results` (tests).
    """

    def __init__(
        self,
        quick: bool = True,
        after: threading.Event | None = None,
        compute: Callable[[bool], PaperResults] | None = None,
    ) -> None:
        self._quick = quick
        self._after = after
        self._compute = compute or compute_paper_results
        self._lock = threading.Lock()
        self._done = threading.Event()
        self._result: PaperResults | None = None
        self._error: str | None = None
        self._listeners: list[Callable[[], None]] = []
        self._thread = threading.Thread(target=self._run, name="paper-figures", daemon=True)

    def start(self) -> None:
        """Start the background computation (once)."""
        self._thread.start()

    def _run(self) -> None:
        if self._after is not None:
            self._after.wait()
        try:
            result = self._compute(self._quick)
        except Exception as exc:  # a bug: every tab says so, the dashboard keeps working
            log.exception("computing the paper's figures failed")
            result, error = None, f"{type(exc).__name__}: {exc}"
        else:
            error = None
            log.info("paper figures ready in %.1f s", result.elapsed_s)
        with self._lock:
            self._result, self._error = result, error
            self._done.set()
            listeners = list(self._listeners)
            self._listeners.clear()
        for callback in listeners:
            self._notify(callback)

    @staticmethod
    def _notify(callback: Callable[[], None]) -> None:
        try:
            callback()
        except Exception:  # one tab's failure must not keep the others waiting
            log.exception("a tab failed to show the paper's figures")

    @property
    def ready(self) -> bool:
        """True once the computation has finished (successfully or not)."""
        return self._done.is_set()

    @property
    def error(self) -> str | None:
        """Why the computation failed, or None."""
        with self._lock:
            return self._error

    def get(self) -> PaperResults | None:
        """The results, or None while computing (or after a failure). Never blocks."""
        with self._lock:
            return self._result

    def wait(self, timeout_s: float | None = None) -> PaperResults | None:
        """Block until finished (tests and scripts only, never in a callback)."""
        self._done.wait(timeout_s)
        return self.get()

    def subscribe(self, callback: Callable[[], None]) -> Callable[[], None]:
        """Call ``callback()`` once the data are ready (at once if they are).

        Returns a function that cancels the subscription (call it when the tab closes).
        """
        with self._lock:
            pending = not self._done.is_set()
            if pending:
                self._listeners.append(callback)
        if not pending:
            self._notify(callback)

        def cancel() -> None:
            with self._lock:
                if callback in self._listeners:
                    self._listeners.remove(callback)

        return cancel
