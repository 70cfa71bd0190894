"""The Explore tab in a real browser: a tiny study fills the Pareto scatter, and showing a
design sets the tab's controls to it (app/dashboard/sidetabs/explore.py, wired into the page by
app/dashboard/spine/layout.py and session.py)."""

from __future__ import annotations

import re
import time
from collections.abc import Callable
from typing import Any

import pytest

from tests.browser.harness import DashboardPage

pytestmark = pytest.mark.browser

_EXPLORE_JS = """
() => {
  const gd = [...document.querySelectorAll('.js-plotly-plot')]
    .find(g => g.layout && g.layout.meta && g.layout.meta.kind === 'explore');
  if (!gd || !gd.data) return null;
  return {
    meta: gd.layout.meta,
    title: (gd.layout.title && (gd.layout.title.text || gd.layout.title)) || '',
    x: (gd.layout.xaxis && gd.layout.xaxis.title && gd.layout.xaxis.title.text) || '',
    y: (gd.layout.yaxis && gd.layout.yaxis.title && gd.layout.yaxis.title.text) || '',
    text: gd.data.length ? Array.from(gd.data[0].text || []) : [],
  };
}
"""


def _explore_plot(tab: DashboardPage) -> dict[str, Any] | None:
    return tab.page.evaluate(_EXPLORE_JS)


def _fill(tab: DashboardPage, label: str, value: str) -> None:
    box = tab.number_box(label)
    box.fill(value)
    box.press("Enter")


def _wait_for(condition: Callable[[], Any], what: str, timeout_s: float) -> Any:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.2)
    raise AssertionError(f"timed out waiting for {what}")


def test_a_tiny_study_fills_the_scatter_and_a_design_sets_the_controls(
    open_dashboard: Callable[[], DashboardPage],
) -> None:
    tab = open_dashboard()
    tab.show_tab("Explore")
    _fill(tab, "designs [–]", "4")
    _fill(tab, "road seeds per design [–]", "1")
    _fill(tab, "duration per run [s]", "2")
    time.sleep(0.3)  # the values reach the server before the click
    tab.page.get_by_role("button", name="Run study", exact=True).click()

    def finished() -> dict[str, Any] | None:
        plot = _explore_plot(tab)
        meta = (plot or {}).get("meta") or {}
        done = meta.get("total") and meta.get("done") == meta.get("total")
        return plot if done and meta.get("designs") == 4 else None

    plot = _wait_for(finished, "the study's scatter with 4 designs", timeout_s=180)
    assert "[mm]" in plot["x"] and "MTD" in plot["x"]
    assert "[m/s²]" in plot["y"] and "RI" in plot["y"]
    assert "Simulations of SAEMSS-A" in plot["title"]  # the tab's strategy
    assert len(plot["text"]) == 4
    # A design whose α differs from the controls' (0.2): its id and α from the hover text.
    alpha_now = float(tab.slider_box("α [–]").input_value())
    chosen = None
    for text in plot["text"]:
        m = re.search(r"design (\d+)<br>alpha = ([0-9.e+-]+)", text)
        assert m, text
        if abs(float(m.group(2)) - alpha_now) > 0.05:
            chosen = (m.group(1), float(m.group(2)))
            break
    assert chosen is not None, plot["text"]
    design, alpha = chosen
    n = tab.update_number()
    _fill(tab, "design #", design)
    time.sleep(0.3)
    tab.page.get_by_role("button", name="Show design", exact=True).click()
    tab.wait_settled(after=n, timeout_s=60)
    assert abs(float(tab.slider_box("α [–]").input_value()) - alpha) <= 0.01
    assert tab.page.get_by_text(re.compile(f"Showing design #?{design}")).count() >= 1
