"""The paper's experiments turned into figures and a claims table, computed once per server.

:func:`compute_paper_results` runs :mod:`model.paper` (``plan(quick=True)``: about 3 s) and
turns the data into ready-to-send figures (:func:`app.paper.figures.to_plotly`) and the claims
table (:func:`model.claims.evaluate_claims`). :class:`PaperData` does it in a background thread
started with the server; the result is immutable and shared read-only by every tab, and a tab
never waits for it: :meth:`PaperData.get` returns None until it is ready and
:meth:`PaperData.subscribe` calls back when it is.
"""

from __future__ import annotations

import json
import logging
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

from app.paper.figures import FigureSpec, paper_figures, to_plotly
from app.paper.report import claims_markdown, conditions_text
from app.plots import PrebuiltFigure
from model.claims import Claim, evaluate_claims
from model.paper import frequency_sweeps, plan, time_comparison

__all__ = ["PaperResults", "PaperData", "compute_paper_results"]

log = logging.getLogger("emd_lab.dashboard")


@dataclass(frozen=True)
class PaperResults:
    """Everything the Paper tab shows, computed once per server (read-only).

    Attributes
    ----------
    figures : dict
        Figure key (``"fig04"`` … ``"fig18"``) → plotly figure, ``layout.meta.kind ==
        "paper"``, serialised once.
    claims : tuple of Claim
        The paper's claims judged from the computed data.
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


def compute_paper_results(quick: bool = True) -> PaperResults:
    """Run the paper's experiments and build the figures and the claims table (~3 s quick)."""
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
        result: PaperResults | None = None
        error: str | None = None
        try:
            result = self._compute(self._quick)
        except Exception as exc:  # a bug: every tab says so, the dashboard keeps working
            log.exception("computing the paper's figures failed")
            error = f"{type(exc).__name__}: {exc}"
        else:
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
