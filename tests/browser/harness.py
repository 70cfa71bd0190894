"""Shared helpers of the browser tests and the dashboard benchmark.

* :class:`ServerProcess`, :func:`free_port`, :func:`headless_tab` — from
  ``tests/server_harness.py`` (no browser needed);
* :func:`launch_chromium` — Debian's Chromium with the flags that work here (no download);
* :class:`DashboardPage` — finding controls, reading plot fingerprints and the status line.

Plots are told apart by ``layout.meta.kind`` (``bode``, ``psd``, ``voltage``) set by
``app.figures``; ``layout.meta.gen`` is the server's recompute generation.
"""

from __future__ import annotations

import contextlib
import os
import re
import time
from typing import Any

from tests.server_harness import REPO, ServerProcess, free_port, headless_tab

__all__ = [
    "REPO",
    "CHROMIUM",
    "SIX_SLIDERS",
    "ADVANCED_LABELS",
    "ServerProcess",
    "free_port",
    "headless_tab",
    "chromium_available",
    "launch_chromium",
    "DashboardPage",
    "trace_hashes",
]

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
SIX_SLIDERS = ("R [Ω]", "L_i [mH]", "k_a [kN/m]", "α [–]", "R_c [Ω]", "speed [km/h]")
ADVANCED_LABELS = (
    "m_s [kg]",
    "m_u [kg]",
    "k_s [kN/m]",
    "k_t [kN/m]",
    "Φ [N/A]",
    "I_e [kg]",
    "c_e [N·s/m]",
    "m_EMD [kg]",
    "c_cap [F]",
    "R_min [Ω]",
    "R_max [Ω]",
)
_UPDATE_RE = re.compile(r"\(update (\d+)\)")


def chromium_available() -> bool:
    """Whether Debian's Chromium is installed."""
    return os.path.isfile(CHROMIUM) and os.access(CHROMIUM, os.X_OK)


def launch_chromium(playwright: Any) -> Any:
    """Headless Debian Chromium (SwiftShader WebGL); never downloads a browser."""
    return playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS)


_FINGERPRINT_JS = """
(kind) => {
  const gd = [...document.querySelectorAll('.js-plotly-plot')]
    .find(g => g.layout && g.layout.meta && g.layout.meta.kind === kind);
  if (!gd || !gd.data) return null;
  const hash = (v) => {
    if (v === undefined || v === null) return '0';
    let s = (v.bdata !== undefined) ? v.bdata : JSON.stringify(Array.from(v));
    let h = 5381;
    for (let i = 0; i < s.length; i++) h = ((h * 33) ^ s.charCodeAt(i)) >>> 0;
    return h.toString(16) + ':' + s.length;
  };
  return {
    gen: gd.layout.meta.gen,
    traces: gd.data.map(t => ({name: t.name, mode: t.mode, x: hash(t.x), y: hash(t.y)})),
  };
}
"""


class DashboardPage:
    """A Playwright page showing the dashboard, with helpers to drive and read it.

    Parameters
    ----------
    page : playwright.sync_api.Page
    """

    def __init__(self, page: Any) -> None:
        self.page = page
        self.errors: list[str] = []
        page.on("pageerror", lambda exc: self.errors.append(str(exc)))

    def open(self, url: str, timeout_s: float = 60.0, pause: bool = True) -> DashboardPage:
        """Load the page and wait for the first complete update (all three plots).

        With ``pause`` the animation is stopped: in software WebGL (SwiftShader) continuous
        rendering takes every CPU cycle the browser gets, which slows every Playwright call
        (a page evaluation ~200 ms instead of ~3 ms) and every plot update.
        """
        self.page.goto(url)
        self.page.wait_for_function(
            "document.querySelectorAll('.js-plotly-plot').length >= 3", timeout=timeout_s * 1e3
        )
        self.wait_up_to_date(timeout_s=timeout_s)
        self.close_notifications()
        if pause:
            self.set_playing(False)
        return self

    def set_playing(self, playing: bool) -> None:
        """Press Play / Pause unless the animation is already in that state."""
        name = "Pause" if playing else "Play"
        button = self.page.get_by_role("button", name="Play" if playing else "Pause")
        if button.count():
            button.click()
            self.page.get_by_role("button", name=name).wait_for(timeout=10_000)

    def close_notifications(self) -> None:
        """Close the "Software WebGL rendering detected" (and any other) notification."""
        self.page.evaluate(
            "document.querySelectorAll('.mantine-Notification-closeButton').forEach(b => b.click())"
        )
        with contextlib.suppress(Exception):
            self.page.wait_for_function(
                "document.querySelectorAll('.mantine-Notification-root').length === 0",
                timeout=2000,
            )

    # -- controls
    def control_id(self, label: str) -> str:
        """Id of the input element a label belongs to (exact label text)."""
        loc = self.page.locator("label").filter(has_text=re.compile(f"^{re.escape(label)}$"))
        return str(loc.first.get_attribute("for"))

    def slider_thumb(self, label: str) -> Any:
        """The thumb of the slider labelled ``label`` (focus + arrow keys to step)."""
        return self.page.locator(f'[id="{self.control_id(label)}"]').get_by_role("slider")

    def slider_box(self, label: str) -> Any:
        """The number box next to the slider labelled ``label``."""
        root = self.page.locator(f'[id="{self.control_id(label)}"]')
        return root.locator("xpath=..").locator("input").last

    def number_box(self, label: str) -> Any:
        """A number input labelled ``label``."""
        return self.page.locator(f'[id="{self.control_id(label)}"]')

    def file_input(self, accept: str) -> Any:
        """The hidden file input of an upload button, told apart by its ``accept`` types
        (``".csv,text/csv"``: road CSV; ``".json,application/json"``: scenario)."""
        return self.page.locator(f'input[type="file"][accept="{accept}"]')

    def select(self, label: str, option: str) -> None:
        """Choose ``option`` (exact text) in the dropdown labelled ``label``."""
        self.page.locator(f'[id="{self.control_id(label)}"]').click()
        self.page.get_by_role("option", name=option, exact=True).click()

    def dropdown_value(self, label: str) -> str:
        """Text shown by the dropdown labelled ``label``."""
        return str(self.page.locator(f'[id="{self.control_id(label)}"]').input_value())

    def show_tab(self, name: str) -> None:
        """Bring the panel tab ``name`` (e.g. ``"Paper"``) to the front."""
        tab = self.page.get_by_role("tab").filter(has=self.page.get_by_text(name, exact=True))
        tab.click()

    def metrics_table(self) -> list[list[str]]:
        """The time-domain metrics readout as rows of cells (header row first)."""
        rows = self.page.evaluate(
            """() => { const t = [...document.querySelectorAll('table')]
                 .find(t => t.textContent.includes('final E [V]'));
               if (!t) return [];
               return [...t.rows].map(r => [...r.cells].map(c => c.textContent.trim())); }"""
        )
        return [list(r) for r in rows]

    def step_slider(self, label: str, key: str = "ArrowRight") -> None:
        """Move a slider one step with the keyboard."""
        thumb = self.slider_thumb(label)
        thumb.focus()
        thumb.press(key)

    # -- status and plots
    def status_text(self) -> str:
        """The status line at the top of the control panel."""
        return str(
            self.page.evaluate(
                """() => { const re = /\\(update \\d+\\)/;
                const el = [...document.querySelectorAll('p, div')]
                  .filter(e => re.test(e.textContent) && e.children.length <= 3)
                  .pop(); return el ? el.textContent : ''; }"""
            )
        )

    def update_number(self) -> int:
        """Generation shown in the status line (0 before the first)."""
        m = _UPDATE_RE.search(self.status_text())
        return int(m.group(1)) if m else 0

    def wait_up_to_date(self, after: int = 0, timeout_s: float = 30.0) -> int:
        """Wait until the status says "up to date" for an update newer than ``after``."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            text = self.status_text()
            m = _UPDATE_RE.search(text)
            if m and int(m.group(1)) > after and "up to date" in text:
                return int(m.group(1))
            time.sleep(0.05)
        raise TimeoutError(f"no update after #{after} within {timeout_s} s; status: {text!r}")

    def wait_settled(self, after: int = 0, quiet_s: float = 0.4, timeout_s: float = 30.0) -> int:
        """Wait for an update newer than ``after``, then until the status stays "up to date"
        with the same update number for ``quiet_s`` (several control changes in a row)."""
        deadline = time.monotonic() + timeout_s
        last = self.wait_up_to_date(after=after, timeout_s=timeout_s)
        stable_since = time.monotonic()
        while time.monotonic() - stable_since < quiet_s:
            if time.monotonic() > deadline:
                raise TimeoutError(f"updates never settled; status: {self.status_text()!r}")
            time.sleep(0.05)
            text = self.status_text()
            now = self.update_number()
            if now != last or "up to date" not in text:
                last, stable_since = now, time.monotonic()
        return last

    def wait_status(self, pattern: str, timeout_s: float = 15.0) -> str:
        """Wait until the status line matches the regular expression ``pattern``."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            text = self.status_text()
            if re.search(pattern, text):
                return text
            time.sleep(0.05)
        raise TimeoutError(f"status never matched {pattern!r}; last: {self.status_text()!r}")

    def fingerprint(self, kind: str) -> dict[str, Any] | None:
        """Hashes of every trace of the plot ``kind`` as drawn in the page."""
        return self.page.evaluate(_FINGERPRINT_JS, kind)

    def snapshot(self, settle_s: float = 0.15, timeout_s: float = 5.0) -> dict[str, Any]:
        """Fingerprints of the three plots once they stop changing."""
        deadline = time.monotonic() + timeout_s
        last = None
        while time.monotonic() < deadline:
            now = {k: self.fingerprint(k) for k in ("bode", "psd", "voltage")}
            if now == last:
                return now
            last = now
            time.sleep(settle_s)
        return last or {}

    def canvas_png(self) -> bytes:
        """Screenshot of the 3D canvas."""
        return self.page.locator("canvas").first.screenshot()


def trace_hashes(snapshot: dict[str, Any], kind: str, name: str | None = None) -> list[str]:
    """Data hashes of the traces of one plot (optionally only those whose name starts with
    ``name``, e.g. ``"analytic"`` for the analytic PSD lines)."""
    fp = snapshot.get(kind) or {"traces": []}
    return [
        t["x"] + t["y"]
        for t in fp["traces"]
        if name is None or str(t.get("name") or "").startswith(name)
    ]
