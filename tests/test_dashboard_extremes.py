"""Every dashboard control at its extremes, through the path the page uses: the controls'
values → :func:`app.dashboard.panels.controls.read_scenario` → the tab's staged recompute
(:class:`app.dashboard.spine.stages.StagedRecompute`: frequency domain, every shown law, the
half-step checks), with the peak memory of each request measured in a child process.

The dearest request the controls allow (:data:`DEAREST`): the top speed of the slider
(150 km/h), the longest run the page makes (10 s: the dashboard's duration; an uploaded road
may only shorten it), the finest sine the wavelength box allows (0.01 m) over as much road as
the sample budget allows (its start at the box's first 0.1 m that keeps it within
:data:`model.limits.MAX_ROAD_SAMPLES`), with the stiffest coil the boxes allow (L_i / R_max at
the smallest step, 10⁻⁵ s): 10⁶ steps per law, four laws, 3.2·10⁶ road samples.

Peak memory per request (an uploaded road's parsing included): the child's ``VmHWM``
(/proc/self/status) over its RSS just before the request, the high-water mark reset there
(``/proc/self/clear_refs``, 5) — so the interpreter, numpy, scipy, the law's libraries and the
compiled loop (~300 MB, loaded by a first request on the paper's road before) are not counted,
only what the request itself allocates. Bound: :data:`MAX_REQUEST_PEAK_MB`.

Also here: where the resolution rule refined a run's time step, the readout says so (the step
chosen and why).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import time
from dataclasses import dataclass, field
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

from app.dashboard.compute.budget import SimulationBudget
from app.dashboard.panels.controls import ModelHandles, read_scenario
from app.dashboard.panels.files import read_road_upload
from app.dashboard.panels.specs import (
    ADVANCED,
    EVENT_BOXES,
    ROAD_OPTIONS,
    SLIDERS,
    STRATEGY_OPTIONS,
    InputError,
    r_c_range,
    strategy_label,
)
from app.dashboard.spine.plan import initial_shown, plan
from app.dashboard.spine.stages import StagedRecompute
from app.dashboard.state.owner import TabOwner
from app.dashboard.state.tab import SetInputs, TabState
from model import limits
from model.roads.events import parse_event_road
from model.roads.profiles import MAX_CSV_BYTES, MAX_CSV_ROWS
from model.scenario import Scenario
from model.timedomain.simulate import _TABLE_CHUNK, _road_table
from model.timedomain.step import road_table
from tests.server_harness import REPO

MAX_REQUEST_PEAK_MB = 300.0
"""Bound on the memory one page request allocates at its peak [MB, 10⁶ B]."""

_SLIDER = {s.name: s for s in SLIDERS}
_ADVANCED = {s.name: s for s in ADVANCED}
_BOX = {b.key: b for b in EVENT_BOXES}
TOP_SPEED_KMH = _SLIDER["speed"].hi
FINEST_M = _BOX["wavelength"].lo


@dataclass(frozen=True)
class Controls:
    """What a tab's controls hold (display units, as the page sends them)."""

    values: dict[str, float] = field(default_factory=dict)
    road: str = "smooth highway (paper)"
    strategy: str = strategy_label("hybrid")
    events: dict[str, float] = field(default_factory=dict)
    csv: str = ""  # "distance" or "time": an uploaded road of the most rows allowed

    def handles(self) -> ModelHandles:
        """Stand-ins for the tab's handles, holding these values."""
        box = SimpleNamespace
        r_c = r_c_range(_ADVANCED["R_min"].default, _ADVANCED["R_max"].default)
        sliders = {s.name: box(value=self.values.get(s.name, s.default)) for s in SLIDERS}
        if "R_c" not in self.values:
            sliders["R_c"] = box(value=min(max(_SLIDER["R_c"].default, r_c[0]), r_c[1]))
        advanced = {s.name: box(value=self.values.get(s.name, s.default)) for s in ADVANCED}
        events = {b.key: box(value=self.events.get(b.key, b.default())) for b in EVENT_BOXES}
        parts: dict[str, Any] = {
            "sliders": sliders, "strategy": box(value=self.strategy), "road": box(value=self.road),
            "seed": box(value=0), "events": events, "upload": None, "road_info": None,
            "advanced": advanced, "reset": None,
        }  # fmt: skip
        return ModelHandles(**parts)

    def scenario(self, upload: bytes | None = None) -> Scenario:
        """The scenario the page reads from these controls (InputError if none); ``upload``:
        the uploaded file's bytes (default :func:`csv_road` of ``csv``)."""
        if self.csv and upload is None:
            upload = csv_road(self.csv)
        profile = read_road_upload(upload, f"{self.csv}.csv") if upload is not None else None
        return read_scenario(self.handles(), profile)


def csv_road(kind: str) -> bytes:
    """An uploaded road of :data:`MAX_CSV_ROWS` rows within :data:`MAX_CSV_BYTES`, sampled as
    finely as the resolution rule accepts at the top speed (twice the spacing in 20 steps of
    10⁻⁵ s: 4.2 mm, or 0.1 ms on a time profile)."""
    v = TOP_SPEED_KMH / 3.6
    finest = limits.MIN_STEPS_PER_FEATURE * limits.MIN_TIME_STEP_S / 2
    spacing = math.ceil(finest * (v if kind == "distance" else 1.0) * 1e5 * 1.01) / 1e5
    head = "distance_m,elevation_m" if kind == "distance" else "time_s,elevation_m"
    rows = [head] + [
        f"{i * spacing:.5f},{0.01 * math.sin(i * 0.001):.5f}" for i in range(MAX_CSV_ROWS - 1)
    ]
    data = ("\n".join(rows) + "\n").encode()
    assert len(data) <= MAX_CSV_BYTES
    return data


def finest_sine_start_m(speed_kmh: float) -> float:
    """The first start on the box's 0.1 m grid at which the finest sine fits the samples."""
    values = {"speed": speed_kmh}
    start = 0.0
    while True:
        try:
            Controls(
                values, "sine wave", events={"wavelength": FINEST_M, "start": start}
            ).scenario()
            return start
        except InputError:
            start = round(start + 0.1, 1)
            assert start <= _BOX["start"].hi


_STIFF_COIL = {"Li": _SLIDER["Li"].lo, "R_max": _SLIDER["Li"].lo * 1e-3 / limits.MIN_TIME_STEP_S}
_TOP = {"speed": TOP_SPEED_KMH}


def dearest() -> Controls:
    """The dearest request the controls allow (see the module docstring)."""
    start = finest_sine_start_m(TOP_SPEED_KMH)
    return Controls({**_TOP, **_STIFF_COIL}, "sine wave", strategy_label("lqr"),
                    {"wavelength": FINEST_M, "start": start})  # fmt: skip


def cases() -> dict[str, Controls]:
    """Each control at its extremes alone, and a few together."""
    lo = {s.name: s.lo for s in ADVANCED}
    hi = {s.name: s.hi for s in ADVANCED}
    sine = {"wavelength": FINEST_M}
    return {
        "paper defaults": Controls(),
        "top speed, ISO class H": Controls(_TOP, "ISO 8608 class H"),
        "lowest speed, finest sine": Controls(
            {"speed": _SLIDER["speed"].lo}, "sine wave", events=sine
        ),
        "top speed, finest sine, most road samples": Controls(
            _TOP, "sine wave", events={**sine, "start": finest_sine_start_m(TOP_SPEED_KMH)}
        ),
        "top speed, shortest highest bump": Controls(
            _TOP, "bump (half-cosine)", events={"length": _BOX["length"].lo, "height": 1000.0}
        ),
        "top speed, shortest deepest pothole": Controls(
            _TOP, "pothole (half-cosine)", events={"length": _BOX["length"].lo, "height": 1000.0}
        ),
        "stiffest coil (smallest step), every extra law": Controls(
            _STIFF_COIL, "ISO 8608 class H", strategy_label("sh-add")
        ),
        "lightest masses, stiffest springs": Controls(
            {**_TOP, "ms": lo["ms"], "mu": lo["mu"], "ks": hi["ks"], "kt": hi["kt"]},
            "ISO 8608 class H",
        ),
        "top speed, uploaded road of the most rows (distance)": Controls(
            _TOP, "uploaded CSV", csv="distance"
        ),
        "uploaded road of the most rows (time)": Controls(_TOP, "uploaded CSV", csv="time"),
        "dearest: top speed, finest sine, most samples, stiffest coil, 4 laws": dearest(),
    }


class _Page:
    def refresh(self, cheap_only: bool = False) -> None:
        pass


class _Worker:
    def newer_arrives_within(self, gen: int, timeout_s: float) -> bool:
        return False


def page_request(scenario: Scenario) -> TabState:
    """Run ``scenario`` through a tab's stages as its worker would; the tab's state after."""
    owner = TabOwner()
    owner.dispatch(SetInputs(scenario))
    stages = StagedRecompute(owner, _Page(), _Worker(), lambda: None, SimulationBudget(1))  # type: ignore[arg-type]
    stages(owner.state.gen, lambda: True)
    return owner.state


def _status_kb(key: str) -> int:
    with open("/proc/self/status") as f:
        line = next(ln for ln in f if ln.startswith(key + ":"))
    return int(line.split()[1])


def _measure(name: str) -> dict[str, Any]:
    """In the child: warm up, reset the high-water mark, run the case; its numbers."""
    controls = cases()[name]
    # imports (a law's own, e.g. python-control for the LQR), the compiled loop, first use
    page_request(Controls(strategy=controls.strategy).scenario())
    upload = csv_road(controls.csv) if controls.csv else None  # the bytes viser received
    before = _status_kb("VmRSS")
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")  # VmHWM := VmRSS
    t0 = time.perf_counter()
    scenario = controls.scenario(upload)  # the upload parsed, the controls read
    state = page_request(scenario)
    seconds = time.perf_counter() - t0
    step = min(r.metrics.time_step_s for r in state.time.runs.values()) if state.time else None
    return {
        "peak_mb": (_status_kb("VmHWM") - before) * 1024 / 1e6,
        "rss_before_mb": before * 1024 / 1e6,
        "seconds": seconds,
        "status": state.status.markdown(),
        "stage": state.stage,
        "laws": sorted(state.time.runs) if state.time else [],
        "step_s": step,
        "steps": round(scenario.duration_s / step) if step else 0,
        "road_samples": int(scenario.road_profile().x.size),
    }


def _child(name: str) -> dict[str, Any]:
    proc = subprocess.run(
        [sys.executable, "-m", "tests.test_dashboard_extremes", name],
        cwd=REPO, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    result: dict[str, Any] = json.loads(proc.stdout.strip().splitlines()[-1])
    return result


# --------------------------------------------------------------------------------- the tests
def test_the_extremes_are_what_the_controls_allow() -> None:
    assert TOP_SPEED_KMH == 150.0 and FINEST_M == 0.01
    assert ROAD_OPTIONS["sine wave"] == "sine" and strategy_label("lqr") in STRATEGY_OPTIONS
    s = dearest().scenario()
    assert s.duration_s == 10.0 and s.params.speed == pytest.approx(TOP_SPEED_KMH / 3.6)
    assert s.time_step().time_step_s == pytest.approx(limits.MIN_TIME_STEP_S)
    assert 3.0e6 < s.road_profile().x.size <= limits.MAX_ROAD_SAMPLES
    start = dict(parse_event_road(s.road).values)["start"]
    with pytest.raises(InputError, match="road samples"):  # a start 0.1 m earlier: too many
        Controls(_TOP, "sine wave", events={"wavelength": FINEST_M,
                                            "start": float(start) - 0.1}).scenario()  # fmt: skip
    with pytest.raises(InputError, match="out of range"):  # the boxes stop there
        Controls(_TOP, "sine wave", events={"wavelength": FINEST_M / 2}).scenario()
    with pytest.raises(InputError, match="out of range"):
        Controls({"speed": TOP_SPEED_KMH + 1}).scenario()


@pytest.mark.slow
def test_peak_memory_of_each_extreme_request_is_bounded() -> None:
    """Each case in a fresh child: the request's own peak ≤ :data:`MAX_REQUEST_PEAK_MB`."""
    results = {}
    for name in cases():
        results[name] = r = _child(name)
        print(f"{name}: peak {r['peak_mb']:.0f} MB in {r['seconds']:.1f} s, "
              f"{r['steps']} steps of {r['step_s']}, {r['road_samples']} road samples, "
              f"{r['status'][:40]}")  # fmt: skip
    for name, r in results.items():
        assert r["peak_mb"] <= MAX_REQUEST_PEAK_MB, (name, r)
        assert "internal error" not in r["status"], (name, r)
    dear = results[next(n for n in results if n.startswith("dearest"))]
    assert dear["steps"] == 1_000_000 and len(dear["laws"]) == 4 and dear["stage"] >= 3, dear


def test_the_readout_names_a_refined_time_step_and_why() -> None:
    """A 0.1 m bump at 150 km/h passes in 2.4 ms: 20 steps need 1.2·10⁻⁴ s, not the default
    2·10⁻⁴ s; the readout's caution names the step chosen, the default and the bump."""
    scenario = Controls(_TOP, "bump (half-cosine)", events={"length": 0.1}).scenario()
    note = scenario.resolution_note
    assert note is not None and "0.00012 s instead of 0.0002 s" in note
    state = page_request(scenario)
    assert state.time is not None and state.time.resolution_notes == (note,)
    (metrics,) = [u for u in plan(initial_shown(True), state) if u.element == "metrics"]
    assert "**⚠ Finer time step (resolution rule, docs/model.md §3):** " + note in metrics.content
    assert "the bump's length 0.1 m passes in 0.0024 s at 41.67 m/s (150 km/h)" in metrics.content
    plain = page_request(Controls().scenario())
    (metrics,) = [u for u in plan(initial_shown(True), plain) if u.element == "metrics"]
    assert "Finer time step" not in metrics.content and plain.time is not None
    assert plain.time.resolution_notes == ()


def test_the_road_table_built_in_place_is_the_kernels_road_table() -> None:
    """The memory-lean road table of a run (model/timedomain/simulate.py, chunked) is
    :func:`model.timedomain.step.road_table` bit for bit, across chunk boundaries."""
    rng = np.random.default_rng(5)
    for n in (2, 3, 1000, _TABLE_CHUNK + 1, 3 * _TABLE_CHUNK + 7):
        x = np.cumsum(rng.random(n) + 0.01)
        z = rng.standard_normal(n)
        assert np.array_equal(_road_table(x, z), road_table(x, z)), n


if __name__ == "__main__":  # the child of test_peak_memory_of_each_extreme_request_is_bounded
    print(json.dumps(_measure(sys.argv[1])))
