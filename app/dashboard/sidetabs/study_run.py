"""A study tab's run on its cluster, one component for the Explore tab's studies and the
Strategies tab's tables (a table is a study over fixed designs).

A :class:`StudyRun` holds the tab's :class:`~app.dashboard.sidetabs.engine_job.EngineJob` and
its four run controls (:class:`RunControls`: Run, Cancel, the progress bar, the status line).
:meth:`StudyRun.start` reads the study from the tab's inputs — a bad one is said in the status
line and reported, and nothing starts — sets the controls to running and runs the study in the
job's thread: the cluster started the first time, :func:`app.explore.engine.run_study` with a
progress callback that moves the bar, stops at a cancel and shows a snapshot of the designs
finished so far at most every :data:`PLOT_EVERY_S`; then the result and the tab's summary, or
why there is none (cancelled, or the engine's error), and the controls back to idle.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

import viser
from viser._gui_handles import GuiProgressBarHandle  # not exported by viser 1.1.1

from app.dashboard.panels.specs import set_value, show_running
from app.dashboard.sidetabs.engine_job import EngineJob
from app.explore.engine import EngineError, StudyCancelledError, run_study
from model.studies.inputs import StudyError
from model.studies.results import DesignSet, StudyResult

__all__ = ["PLOT_EVERY_S", "RunControls", "RunWords", "StudyRun"]

PLOT_EVERY_S = 0.5
"""While a study runs, its picture is redrawn at most this often."""

D = TypeVar("D", bound=DesignSet)


@dataclass(frozen=True)
class RunControls:
    """A study tab's run controls."""

    run: viser.GuiButtonHandle
    cancel: viser.GuiButtonHandle
    progress: GuiProgressBarHandle
    status: viser.GuiMarkdownHandle


@dataclass(frozen=True)
class RunWords:
    """How a tab names its work in the status line and its reports.

    Attributes
    ----------
    noun : str
        ``"study"``: "starting the study's cluster…", "the study failed: …".
    reported : str
        ``"study"``: "study not started: …" (the page's report).
    kept : str
        What stays shown after a cancel: "the plot keeps the designs that finished".
    counted : bool
        The status line counts the runs done while the study runs.
    """

    noun: str
    reported: str
    kept: str
    counted: bool = False


class StudyRun(Generic[D]):
    """One study tab's work: its job (:attr:`job`), controls and words.

    Parameters
    ----------
    job : EngineJob
        The tab's background work and cluster.
    controls : RunControls
    words : RunWords
    report : callable
        Shows an error message in the page.
    """

    def __init__(
        self, job: EngineJob, controls: RunControls, words: RunWords, report: Callable[[str], None]
    ) -> None:
        self.job, self._controls, self._words, self._report = job, controls, words, report

    def start(
        self,
        build: Callable[[], D],
        running: Callable[[D], str],
        show: Callable[[StudyResult[D], int], None],
        summary: Callable[[StudyResult[D], float], str],
    ) -> bool:
        """Run the study ``build()`` in the job's thread (cheap: a GUI callback may call it).

        ``running(study)`` is the status line while it runs, ``show(result, gen)`` shows a
        result (a snapshot while it runs; ``gen`` counts the starts), ``summary(result,
        seconds)`` is the status line after it. False when nothing started (work running, the
        tab closed, or ``build`` raised :class:`StudyError`).
        """

        def run(study: D, gen: int) -> None:
            self._run(study, gen, show, summary)

        return self.job.start(lambda: self._prepare(build, running), run)

    def cancel(self) -> None:
        """Stop the running study (what finished stays shown)."""
        self.job.cancel()

    def _prepare(self, build: Callable[[], D], running: Callable[[D], str]) -> D | None:
        """The study to run, the controls set to running (None, with the reason, if none)."""
        c = self._controls
        try:
            study = build()
        except StudyError as exc:
            c.status.content = f"**⚠ {exc}**"
            self._report(f"{self._words.reported} not started: {exc}")
            return None
        show_running(c.run, c.cancel, c.progress, True)
        c.status.content = running(study)
        return study

    def _run(
        self,
        study: D,
        gen: int,
        show: Callable[[StudyResult[D], int], None],
        summary: Callable[[StudyResult[D], float], str],
    ) -> None:
        """The job's thread: start the cluster if needed, run, show the results."""
        c, words, last = self._controls, self._words, [0.0]

        def progress(done: int, total: int, snapshot: Callable[[], StudyResult[Any]]) -> None:
            if self.job.cancelled.is_set():
                raise StudyCancelledError
            set_value(c.progress, min(100.0, 100.0 * done / max(total, 1)))
            if words.counted:
                c.status.content = f"{done} of {total} simulations done…"
            if time.monotonic() - last[0] >= PLOT_EVERY_S:
                last[0] = time.monotonic()
                show(snapshot(), gen)

        started = time.perf_counter()
        try:
            starting = self.job.engine is None
            c.status.content = f"starting the {words.noun}'s cluster…" if starting else ""
            engine = self.job.engine_started()
            if self.job.cancelled.is_set():
                raise StudyCancelledError
            result = run_study(engine, study, progress)
            show(result, gen)
            c.status.content = summary(result, time.perf_counter() - started)
        except StudyCancelledError:
            c.status.content = f"*{words.noun} cancelled; {words.kept}*"
        except (EngineError, StudyError) as exc:
            c.status.content = f"**⚠ the {words.noun} failed: {exc}**"
        finally:
            show_running(c.run, c.cancel, c.progress, False)
