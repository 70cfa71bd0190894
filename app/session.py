"""Per-browser state of the dashboard: one recompute worker and one animation thread per tab.

Slider callbacks never compute: they only call :meth:`RecomputeWorker.request`, which bumps a
generation counter. The worker always reads the *newest* values of the controls, so a burst of
events is coalesced into one computation; it lands the fast frequency-domain figures first, then
the time-domain ones, and drops a time-domain result as soon as a newer request is waiting — a
stale result never lands after a newer one. Every figure is stamped with its generation.

The :class:`Animator` ticks at :data:`Animator.FPS` and moves a handful of scene nodes in one
``client.atomic()`` batch; it sends nothing while paused. From the moment a control event
arrives until the recomputed plots have been sent (plus :data:`Animator.HOLD_GRACE_S`) it is
*held*: it sends no frames. viser's client renders continuously for 250 ms after every scene
update, and with software WebGL each 3D frame blocks the browser's main thread for ~40–60 ms
(its compositor commit waits for SwiftShader); holding lets that run out while the plots are
drawn, and keeps the 3D view still during a drag so the plots follow the slider. The
recomputed figures are flushed at once instead of waiting for viser's 1/60 s message window,
the time-domain ones no sooner than :data:`ClientSession.FREQUENCY_FIRST_S` after the
frequency-domain ones, so that the browser paints those first. Both threads stop on
disconnect.
"""

from __future__ import annotations

import contextlib
import io
import logging
import math
import threading
import time
from collections.abc import Callable, Iterator
from typing import Any

from app.cli_sim import write_time_series
from app.compute import (
    CSV_ROAD,
    SETTLE_S,
    FrequencyOutputs,
    Inputs,
    TimeCache,
    TimeOutputs,
    compute_frequency,
    compute_time,
    passive_key,
    run_duration_s,
)
from app.figures import SHORT_LABELS, bode_figure, metrics_markdown, psd_figure, voltage_figure
from app.gui import (
    RATE_OPTIONS,
    ROAD_OPTIONS,
    DashboardGui,
    InputError,
    apply_controls,
    build_gui,
    r_c_bounds,
    read_inputs,
    reset_to_paper,
)
from app.paper_data import FIGURE_BUTTONS, FIGURE_CONDITIONS, PaperData, paper_placeholder
from app.scene import QuarterCarScene, frame_at
from model.params import SuspensionParams
from model.road_profile import RoadProfile, RoadProfileError, load_profile_csv
from model.scenario import Scenario, ScenarioError, scenario_from_json, scenario_to_json

__all__ = ["RecomputeWorker", "Animator", "ClientSession"]

log = logging.getLogger("emd_lab.dashboard")

_CSV_LABEL = next(label for label, key in ROAD_OPTIONS.items() if key == CSV_ROAD)


class RecomputeWorker:
    """One thread that runs ``compute(generation, is_current)`` for the newest request only.

    Parameters
    ----------
    compute : callable
        ``compute(gen, is_current)``; ``is_current()`` turns False as soon as a newer request
        arrives, so long work can stop early and must not land its result.
    name : str
        Thread name.
    """

    def __init__(self, compute: Callable[[int, Callable[[], bool]], None], name: str) -> None:
        self._compute = compute
        self._cond = threading.Condition()
        self._requested = 0
        self._done = 0
        self._stopped = False
        self._thread = threading.Thread(target=self._loop, name=name, daemon=True)

    def start(self) -> None:
        """Start the thread."""
        self._thread.start()

    def request(self) -> int:
        """Ask for a recompute with the newest inputs; returns the new generation. Never blocks."""
        with self._cond:
            self._requested += 1
            self._cond.notify()
            return self._requested

    @property
    def generation(self) -> int:
        """Generation of the newest request."""
        return self._requested

    def is_current(self, gen: int) -> bool:
        """True while no request newer than ``gen`` is waiting."""
        return gen == self._requested

    def wait_newer(self, gen: int, timeout_s: float) -> bool:
        """Wait up to ``timeout_s`` [s]; returns True if ``gen`` is still the newest request."""
        deadline = time.monotonic() + timeout_s
        with self._cond:
            while gen == self._requested and not self._stopped:
                left = deadline - time.monotonic()
                if left <= 0:
                    break
                self._cond.wait(left)
            return gen == self._requested and not self._stopped

    def idle(self) -> bool:
        """True when every request has been processed."""
        with self._cond:
            return self._done == self._requested

    def _loop(self) -> None:
        while True:
            with self._cond:
                while not self._stopped and self._done == self._requested:
                    self._cond.wait()
                if self._stopped:
                    return
                gen = self._requested
            try:
                self._compute(gen, lambda gen=gen: self.is_current(gen))
            except Exception:  # a bug, not bad input: keep serving, make it visible in the log
                log.exception("recompute failed")
            finally:
                with self._cond:
                    self._done = max(self._done, gen)

    def stop(self, timeout: float = 5.0) -> None:
        """Stop the thread (waits up to ``timeout`` s for a computation in progress)."""
        with self._cond:
            self._stopped = True
            self._cond.notify_all()
        if self._thread.is_alive() and threading.current_thread() is not self._thread:
            self._thread.join(timeout)


class Animator:
    """Plays the selected strategy's run in one tab's 3D scene.

    Parameters
    ----------
    session : ClientSession
    """

    FPS = 40.0
    """Frames sent per second while playing."""
    SLOW_PERIOD_S = 0.25
    """How often the time slider and the E(t) cursor follow the animation [s]."""
    READOUT_PERIOD_S = 0.1
    """How often the current/power label is rewritten [s]."""
    HOLD_GRACE_S = 0.15
    """Frames stay held this long after the recomputed plots were sent (the browser draws
    them meanwhile) [s]."""
    MAX_HOLD_S = 2.0
    """A hold never lasts longer than this without a new control event [s]."""

    def __init__(self, session: ClientSession) -> None:
        self._session = session
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self.playing = True
        self.rate = 0.25
        self.time_s = 0.0
        self._dirty = True
        self._hold_until = 0.0
        self.frames_sent = 0
        self.frames_held = 0
        self._thread = threading.Thread(
            target=self._loop, name=f"animate-{session.client_id}", daemon=True
        )

    def start(self) -> None:
        """Start the thread."""
        self._thread.start()

    def stop(self, timeout: float = 2.0) -> None:
        """Stop the thread."""
        self._stop.set()
        if self._thread.is_alive() and threading.current_thread() is not self._thread:
            self._thread.join(timeout)

    def seek(self, time_s: float) -> None:
        """Jump to ``time_s`` [s] and pause."""
        with self._lock:
            self.time_s = max(float(time_s), 0.0)
            self.playing = False
            self._dirty = True

    def set_playing(self, playing: bool) -> None:
        """Play or pause."""
        with self._lock:
            self.playing = bool(playing)
            self._dirty = True

    def set_rate(self, rate: float) -> None:
        """Playback rate relative to real time."""
        with self._lock:
            self.rate = float(rate)

    def hold(self) -> None:
        """Send no frames until :meth:`release` (or :data:`MAX_HOLD_S`); time stands still."""
        with self._lock:
            self._hold_until = time.monotonic() + self.MAX_HOLD_S

    def release(self, grace_s: float | None = None) -> None:
        """End a hold after ``grace_s`` [s] (default :data:`HOLD_GRACE_S`)."""
        grace = self.HOLD_GRACE_S if grace_s is None else float(grace_s)
        with self._lock:
            self._hold_until = min(self._hold_until, time.monotonic() + grace)

    @property
    def held(self) -> bool:
        """True while frames are held back."""
        with self._lock:
            return time.monotonic() < self._hold_until

    def redraw(self) -> None:
        """Draw the current frame again (new run, exaggeration, … while paused)."""
        with self._lock:
            self._dirty = True

    def _loop(self) -> None:
        period = 1.0 / self.FPS
        last = time.monotonic()
        next_tick = last
        last_slow = last_readout = 0.0
        while not self._stop.is_set():
            now = time.monotonic()
            with self._lock:
                dt, last = now - last, now
                held = now < self._hold_until
                playing, dirty = self.playing, self._dirty
                if not held:
                    self._dirty = False
                    if playing:
                        self.time_s += dt * self.rate
                t = self.time_s
            if held:
                self.frames_held += int(playing)
            elif playing or dirty:
                slow = now - last_slow >= self.SLOW_PERIOD_S or dirty
                readout = now - last_readout >= self.READOUT_PERIOD_S or dirty
                t = self._session.show_frame(t, readout=readout, follow=slow)
                if t is not None:
                    with self._lock:
                        self.time_s = t
                    self.frames_sent += 1
                    if slow:
                        last_slow = now
                    if readout:
                        last_readout = now
            next_tick += period
            delay = next_tick - time.monotonic()
            if delay < -period:  # fell behind (busy machine): do not try to catch up
                next_tick = time.monotonic()
                delay = 0.0
            self._stop.wait(max(delay, 0.0))


class ClientSession:
    """Everything one browser tab owns: its GUI, scene, inputs, results and threads.

    Parameters
    ----------
    client : viser.ClientHandle
        The tab; its ``client.gui`` and ``client.scene`` are private to it.
    paper : PaperData, optional
        The server's shared paper data (the "Paper" tab); without it the tab says so.
    """

    FREQUENCY_FIRST_S = 0.08
    """The time-domain figures are sent no sooner than this after the frequency-domain ones
    [s]: arriving together, the browser would draw all of them in one task and paint the
    frequency-domain plots only at its end (~30–60 ms later with software rendering)."""

    def __init__(self, client: Any, paper: PaperData | None = None) -> None:
        self.client = client
        self.client_id = client.client_id
        self._view_lock = threading.RLock()
        self._hold_lock = threading.Lock()
        self._profile: RoadProfile | None = None
        self._cache = TimeCache()
        self._freq: FrequencyOutputs | None = None
        self._time: TimeOutputs | None = None
        self._time_gen = 0
        self._shown: dict[str, object] = {}
        self._closed = False
        self._applying = threading.local()  # set while this thread sets many controls at once
        self._paper = paper
        self._paper_key: str | None = None
        self._paper_cancel: Callable[[], None] | None = None
        self.last_error: str | None = None
        self.timings_ms: dict[str, float] = {}
        client.camera.position = (1.05, -2.2, 1.1)
        client.camera.look_at = (0.0, 0.0, 0.6)
        self.gui: DashboardGui = build_gui(client.gui)
        self.scene = QuarterCarScene(client.scene)
        self.worker = RecomputeWorker(self._recompute, name=f"recompute-{self.client_id}")
        self.animator = Animator(self)
        self.animator.set_rate(RATE_OPTIONS[self.gui.rate.value])
        self._connect_callbacks()
        self.worker.start()
        self.animator.start()
        self.request_recompute()
        if paper is None:
            self.gui.paper_status.content = "*the paper's figures are not computed by this server*"
        else:
            self._paper_cancel = paper.subscribe(self._on_paper_ready)

    # ----------------------------------------------------------------- callbacks (cheap only)
    def _connect_callbacks(self) -> None:
        g = self.gui

        def recompute(_event: Any) -> None:
            if not getattr(self._applying, "active", False):  # else one request at the end
                self.request_recompute()

        for handle in g.model_inputs():
            handle.on_update(recompute)
        g.advanced["R_min"].on_update(self._on_r_range)
        g.advanced["R_max"].on_update(self._on_r_range)
        g.upload.on_upload(self._on_upload)
        g.reset.on_click(self._on_reset)
        g.download.on_click(self._on_download)
        g.series_download.on_click(self._on_series_download)
        g.scenario_upload.on_upload(self._on_scenario_upload)
        g.paper_buttons.on_click(self._on_paper_button)
        g.play.on_click(lambda _e: self._set_playing(not self.animator.playing))
        g.rate.on_update(lambda _e: self.animator.set_rate(RATE_OPTIONS[self.gui.rate.value]))
        g.time.on_update(self._on_scrub)
        g.exaggeration.on_update(self._on_exaggeration)

    def request_recompute(self) -> None:
        """Ask the worker for a recompute and hold the animation until its plots are sent."""
        with self._hold_lock:  # so the worker cannot release this hold for an older request
            self.animator.hold()
            self.worker.request()

    def _set_playing(self, playing: bool) -> None:
        self.animator.set_playing(playing)
        self.gui.play.label = "Pause" if playing else "Play"
        self.gui.play.icon = "player-pause" if playing else "player-play"

    def _on_scrub(self, event: Any) -> None:
        if event.client is None:  # the animator moving the slider, not the user
            return
        self.animator.seek(float(self.gui.time.value))
        self.gui.play.label = "Play"
        self.gui.play.icon = "player-play"

    def _on_exaggeration(self, _event: Any) -> None:
        value = float(self.gui.exaggeration.value)
        if math.isfinite(value) and 1.0 <= value <= 50.0:
            with self._view_lock:
                self.scene.set_exaggeration(value)
            self.animator.redraw()

    def _on_r_range(self, _event: Any) -> None:
        """Keep the R_c slider strictly between R_min and R_max."""
        try:
            r_min = float(self.gui.advanced["R_min"].value)
            r_max = float(self.gui.advanced["R_max"].value)
        except (TypeError, ValueError):
            return
        if not (math.isfinite(r_min) and math.isfinite(r_max) and 0 < r_min < r_max - 0.02):
            return  # read_inputs reports the problem
        lo, hi = r_c_bounds(r_min, r_max)
        r_c = self.gui.sliders["R_c"]
        value = min(max(float(r_c.value), lo), hi)
        r_c.min, r_c.max = lo, hi
        r_c.value = round(value, 2)

    def _on_upload(self, _event: Any) -> None:
        uploaded = self.gui.upload.value
        name = uploaded.name or "uploaded CSV"
        try:
            profile = load_profile_csv(bytes(uploaded.content), name=name)
        except RoadProfileError as exc:
            self._show_error(f"Road CSV rejected — {exc}", self.worker.generation, notify=True)
            return
        self._profile = profile
        unit = "m" if profile.axis == "distance" else "s"
        self.gui.road_info.content = (
            f"Loaded **{name}**: {profile.x.size} samples over "
            f"{profile.x[-1] - profile.x[0]:.4g} {unit} ({profile.axis})."
        )
        if self.gui.road.value != _CSV_LABEL:
            self.gui.road.value = _CSV_LABEL  # triggers the recompute
        else:
            self.request_recompute()

    def _on_download(self, _event: Any) -> None:
        """Send this tab's scenario as JSON (``emd-lab sim --scenario FILE`` reruns it)."""
        try:
            inputs = read_inputs(self.gui, self._profile)
            scenario = Scenario(
                params=inputs.params,
                controller=inputs.controller,
                road="profile" if inputs.road == CSV_ROAD else inputs.road,
                seed=inputs.seed,
                duration_s=run_duration_s(inputs),
                settle_s=SETTLE_S,
                profile=inputs.profile,
            )
        except (InputError, ValueError) as exc:
            self._show_error(f"cannot write the scenario — {exc}", self.worker.generation)
            return
        self.client.send_file_download(
            "emd-lab-scenario.json", scenario_to_json(scenario).encode(), save_immediately=True
        )

    def _on_reset(self, _event: Any) -> None:
        with self._setting_controls():
            reset_to_paper(self.gui)

    def _on_series_download(self, _event: Any) -> None:
        """Send the animated strategy's time series (the run on screen) as CSV."""
        with self._view_lock:
            result = self._time
        if result is None:
            self._show_error("no time-domain result yet: wait for “up to date”", notify=True)
            return
        run = result.run
        text = io.StringIO()
        write_time_series(text, run)
        name = f"emd-lab-{SHORT_LABELS[run.controller]}-time-series.csv"
        self.client.send_file_download(name, text.getvalue().encode(), save_immediately=True)

    def _apply_controls(
        self,
        params: SuspensionParams,
        controller: str,
        road: str,
        seed: int,
        profile: RoadProfile | None = None,
    ) -> None:
        """Set every model control at once and recompute once (a scenario, a paper figure).

        Raises
        ------
        InputError
            If a value does not fit its control; nothing is changed then.
        """
        with self._setting_controls():
            apply_controls(self.gui, params, controller, road, seed)  # checks before it sets
            if profile is not None:
                self._profile = profile

    @contextlib.contextmanager
    def _setting_controls(self) -> Iterator[None]:
        """Set several controls in this block; one recompute follows instead of one each."""
        self._applying.active = True
        try:
            yield
        finally:
            self._applying.active = False
        self.request_recompute()

    def _on_scenario_upload(self, _event: Any) -> None:
        """Load a scenario JSON: validate it completely, then set every control."""
        uploaded = self.gui.scenario_upload.value
        name = uploaded.name or "scenario"
        try:
            scenario = scenario_from_json(bytes(uploaded.content))
            road = CSV_ROAD if scenario.profile is not None else scenario.road
            inputs = Inputs(scenario.params, scenario.controller, road, scenario.seed,
                            scenario.profile)  # fmt: skip
            duration = run_duration_s(inputs)  # a stored road too short for its speed fails
            self._apply_controls(
                scenario.params, scenario.controller, road, scenario.seed, scenario.profile
            )
        except (ScenarioError, InputError, RoadProfileError, ValueError) as exc:
            message = f"Scenario {name} rejected — {exc}"
            self.gui.scenario_info.content = f"**⚠ {message}.** Nothing was changed."
            self._show_error(message, self.worker.generation, notify=True)
            return
        notes = []
        if scenario.profile is not None:
            p = scenario.profile
            unit = "m" if p.axis == "distance" else "s"
            self.gui.road_info.content = (
                f"Loaded road **{p.name}** from {name}: {p.x.size} samples over "
                f"{p.x[-1] - p.x[0]:.4g} {unit} ({p.axis})."
            )
            notes.append(f"its road profile {p.name}")
        if abs(scenario.duration_s - duration) > 1e-9 or scenario.settle_s != SETTLE_S:
            notes.append(
                f"the dashboard simulates {duration:g} s with metrics after {SETTLE_S:g} s "
                f"(the file's {scenario.duration_s:g} s / {scenario.settle_s:g} s apply to "
                "`emd-lab sim --scenario`)"
            )
        extra = f" — {'; '.join(notes)}" if notes else ""
        self.gui.scenario_info.content = f"Loaded scenario **{name}**{extra}."

    # ------------------------------------------------------------------ the Paper tab
    def _on_paper_button(self, _event: Any) -> None:
        """Set the controls to a figure's conditions and show the figure (if computed)."""
        label = self.gui.paper_buttons.value
        key = FIGURE_BUTTONS.get(label)
        if key is None:
            return
        cond = FIGURE_CONDITIONS[key]
        try:
            self._apply_controls(cond.params, cond.controller, cond.road, cond.seed)
        except InputError as exc:  # the paper's values always fit: a bug
            self._show_error(f"cannot set the conditions of {label}: {exc}", notify=True)
            return
        self._paper_key = key
        self.gui.paper_note.content = f"**{label}** — controls set to: {cond.note}"
        self._show_paper_figure()

    def _show_paper_figure(self) -> None:
        key = self._paper_key
        if key is None or self._closed:
            return
        plot = self.gui.paper_plot
        results = self._paper.get() if self._paper is not None else None
        if results is not None:
            plot.figure = results.figures[key]
        elif self._paper is not None and self._paper.ready:
            plot.figure = paper_placeholder("the paper's figures could not be computed")
        else:
            plot.figure = paper_placeholder("computing the paper's figures…")
        plot.visible = True

    def _on_paper_ready(self) -> None:
        """Called once the server's paper data are ready (on the paper thread)."""
        if self._closed or self._paper is None:
            return
        results = self._paper.get()
        g = self.gui
        if results is None:
            g.paper_status.content = (
                f"**⚠ the paper's figures could not be computed** ({self._paper.error}); "
                "the rest of the dashboard works as usual."
            )
        else:
            g.paper_status.content = (
                "Each button sets this tab's controls to the figure's conditions and shows the "
                "figure, drawn from the experiments this server ran at start "
                f"({results.elapsed_s:.1f} s)."
            )
            g.paper_claims.content = results.claims_markdown
        self._show_paper_figure()

    # ------------------------------------------------------------------ the recompute path
    def _recompute(self, gen: int, is_current: Callable[[], bool]) -> None:
        """The one recompute path (runs on the worker thread only)."""
        if self._closed:
            return
        try:
            self._recompute_newest(gen, is_current)
        except Exception as exc:  # a bug: tell the page, keep the state, log the traceback
            self._show_error(f"internal error ({type(exc).__name__}: {exc})", gen)
            raise
        finally:
            with self._hold_lock:
                if is_current():  # every plot of the newest request is sent: resume
                    self.animator.release()

    def _recompute_newest(self, gen: int, is_current: Callable[[], bool]) -> None:
        try:
            inputs = read_inputs(self.gui, self._profile)
            run_duration_s(inputs)  # an uploaded road too short for this speed fails here
        except (InputError, RoadProfileError) as exc:
            self._show_error(str(exc), gen)
            return
        t0 = time.perf_counter()
        try:
            freq = compute_frequency(inputs)
        except (ValueError, ArithmeticError) as exc:
            self._show_error(f"the frequency-domain model failed: {exc}", gen)
            return
        t1 = time.perf_counter()
        self._land_frequency(gen, inputs, freq)
        self.client.flush()  # send now, not at the end of viser's 1/60 s message window
        sent = time.monotonic()
        self.timings_ms["frequency"] = 1e3 * (t1 - t0)
        if not is_current():
            return
        t2 = time.perf_counter()
        try:
            result = compute_time(inputs, self._cache, is_current)
        except (ValueError, ArithmeticError) as exc:
            self._show_error(f"the time-domain simulation failed: {exc}", gen, time_only=True)
            return
        if result is None or not is_current():
            return
        t3 = time.perf_counter()
        gap = self.FREQUENCY_FIRST_S - (time.monotonic() - sent)
        if gap > 0 and not self.worker.wait_newer(gen, gap):
            return
        self._land_time(gen, inputs, result)
        self.client.flush()
        self.timings_ms["time"] = 1e3 * (t3 - t2)
        self._show_ok(gen)

    def _land_frequency(self, gen: int, inputs: Inputs, freq: FrequencyOutputs) -> None:
        g = self.gui
        with self._view_lock:
            self._freq = freq
            bode_key = passive_key(inputs.params)
            if self._shown.get("bode") != bode_key:
                g.bode.figure = bode_figure(freq, gen)
                self._shown["bode"] = bode_key
            self._send_psd(gen, inputs)

    def _send_psd(self, gen: int, inputs: Inputs) -> None:
        analytic = (passive_key(inputs.params), inputs.road, inputs.params.speed)
        if not self._freq or not self._freq.has_road_psd:
            analytic = ("no analytic PSD", inputs.road)
        time_key = None if self._time is None else self._time_identity(self._time)
        if self._shown.get("psd") != (analytic, time_key):
            self.gui.psd.figure = psd_figure(self._freq, self._time, gen)
            self._shown["psd"] = (analytic, time_key)

    @staticmethod
    def _time_identity(t: TimeOutputs) -> tuple:
        return (t.selected, *(id(r) for r in t.runs.values()), t.road_label)

    def _land_time(self, gen: int, inputs: Inputs, result: TimeOutputs) -> None:
        g = self.gui
        with self._view_lock:
            changed = self._time is None or self._time_identity(self._time) != self._time_identity(
                result
            )
            self._time = result
            self._send_psd(gen, inputs)
            if changed:
                self._time_gen = gen
                self.scene.set_run(
                    result.run,
                    result.speed_m_s,
                    float(g.exaggeration.value),
                    road_key=(inputs.road_key(), result.duration_s),
                )
                if abs(g.time.max - result.duration_s) > 1e-9:
                    g.time.max = result.duration_s
                cursor = min(self.animator.time_s, result.duration_s)
                g.voltage.figure = voltage_figure(result, cursor, gen)
                self._shown["voltage_cursor"] = round(cursor, 2)
            markdown = metrics_markdown(self._freq, result)
            if self._shown.get("metrics") != markdown:
                g.metrics.content = markdown
                self._shown["metrics"] = markdown
        self.animator.redraw()

    def show_frame(self, time_s: float, readout: bool, follow: bool) -> float | None:
        """Draw the animation at ``time_s`` [s] (wrapped into the run); returns the time used.

        Called by the animator. ``follow`` also moves the time slider and the E(t) cursor.
        """
        with self._view_lock:
            result = self._time
            if result is None or self._closed:
                return None
            t = time_s % result.duration_s if result.duration_s > 0 else 0.0
            frame = frame_at(result.run, result.speed_m_s, t)
            with self.client.atomic():
                self.scene.show(frame, readout=readout)
            if follow:
                self.gui.time.value = round(t, 2)
                cursor = round(t, 2)
                if self._shown.get("voltage_cursor") != cursor:
                    self.gui.voltage.figure = voltage_figure(result, t, self._time_gen)
                    self._shown["voltage_cursor"] = cursor
            return t

    # ------------------------------------------------------------------------ messages
    def _show_error(
        self, message: str, gen: int | None = None, notify: bool = False, time_only: bool = False
    ) -> None:
        self.last_error = message
        kept = ""
        if time_only and self._time is not None:
            kept = " The time-domain plots keep the last valid result."
        elif self._time or self._freq:
            kept = " The plots keep the last valid state."
        stamp = "" if gen is None else f" (update {gen})"
        self.gui.status.content = f"**⚠ {message}**{kept}{stamp}"
        if notify:
            self.client.add_notification(
                "Input rejected", message, color="red", auto_close_seconds=8.0
            )

    def _show_ok(self, gen: int) -> None:
        self.last_error = None
        f = self.timings_ms.get("frequency", math.nan)
        t = self.timings_ms.get("time", math.nan)
        self.gui.status.content = (
            f"✓ up to date (update {gen}) — computed in {f:.0f} ms (frequency domain) "
            f"and {t:.0f} ms (time domain)"
        )

    # ------------------------------------------------------------------------ lifecycle
    def close(self) -> None:
        """Stop both threads and drop the results (on disconnect)."""
        self._closed = True
        if self._paper_cancel is not None:
            self._paper_cancel()
        self.worker.stop()
        self.animator.stop()
        self._cache.clear()
        with self._view_lock:
            self._time = None
            self._freq = None
