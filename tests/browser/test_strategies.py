"""The Strategies tab in a real browser: a small strategy table fills the comfort/road-holding
picture with the animated entry ringed, and "Use this law" sets the model panel's strategy
from it (app/dashboard/sidetabs/strategies.py, wired into the page by
app/dashboard/spine/layout.py and session.py)."""

from __future__ import annotations

import re
import time
from collections.abc import Callable
from typing import Any

import pytest

from tests.browser.harness import DashboardPage

pytestmark = pytest.mark.browser

_TABLE_JS = """
() => {
  const gd = [...document.querySelectorAll('.js-plotly-plot')]
    .find(g => g.layout && g.layout.meta && g.layout.meta.kind === 'strategy-table');
  if (!gd || !gd.data) return null;
  return {
    meta: gd.layout.meta,
    names: gd.data.map(t => t.name || ''),
    x: (gd.layout.xaxis && gd.layout.xaxis.title && gd.layout.xaxis.title.text) || '',
    y: (gd.layout.yaxis && gd.layout.yaxis.title && gd.layout.yaxis.title.text) || '',
  };
}
"""


def _table_plot(tab: DashboardPage) -> dict[str, Any] | None:
    return tab.page.evaluate(_TABLE_JS)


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


def test_a_small_table_fills_the_picture_and_sets_the_strategy(
    open_dashboard: Callable[[], DashboardPage],
) -> None:
    tab = open_dashboard()
    tab.show_tab("Strategies")
    _fill(tab, "table road seeds [–]", "2")
    _fill(tab, "table duration per run [s]", "2")
    time.sleep(0.3)  # the values reach the server before the click
    tab.page.get_by_role("button", name="Run table", exact=True).click()

    def finished() -> dict[str, Any] | None:
        plot = _table_plot(tab)
        meta = (plot or {}).get("meta") or {}
        return plot if meta.get("total") and meta.get("done") == meta.get("total") else None

    plot = _wait_for(finished, "the strategy table's picture", timeout_s=180)
    assert "road holding" in plot["x"] and "comfort" in plot["y"]
    names = plot["names"]
    assert "passive EMD" in names[0]
    points = [n for n in names[1:] if n.startswith("simulation: ")]
    assert len(points) >= 7, names
    # the dashboard starts on the on-off hybrid at α = 0.2: that entry is ringed
    assert plot["meta"]["animated"] == "hybrid:alpha=0.2" and not plot["meta"]["stale"]
    assert any(n.startswith("animated: simulation of SAEMSS-A") for n in names)

    n = tab.update_number()
    tab.select("table law", "hybrid:alpha=0.5")
    time.sleep(0.3)
    tab.page.get_by_role("button", name="Use this law", exact=True).click()
    tab.wait_settled(after=n, timeout_s=60)
    assert abs(float(tab.slider_box("α [–]").input_value()) - 0.5) <= 1e-9
    assert tab.dropdown_value("strategy").startswith("SAEMSS-A")

    def ringed() -> bool:
        meta = ((_table_plot(tab) or {}).get("meta")) or {}
        return meta.get("animated") == "hybrid:alpha=0.5" and meta.get("stale") is False

    _wait_for(ringed, "the ring on the α = 0.5 entry", timeout_s=30)
    n = tab.update_number()
    tab.step_slider("speed [km/h]")
    tab.wait_settled(after=n, timeout_s=60)
    _wait_for(lambda: ((_table_plot(tab) or {}).get("meta") or {}).get("stale"), "stale", 10)
    assert tab.page.get_by_text("stale:", exact=False).count() >= 1


def test_about_states_the_eq19_misprint_with_its_computed_effect(
    open_dashboard: Callable[[], DashboardPage],
) -> None:
    tab = open_dashboard()
    tab.show_tab("About the model")
    tab.page.get_by_text("The paper's Eq. 19 is a misprint of skyhook").wait_for(timeout=10_000)
    # the numbers come with the Paper tab's runs (computed once per server, in the background)
    note = tab.page.get_by_text(re.compile("physical law's RI is [+-]"))
    note.wait_for(timeout=400_000)
    assert re.search(r"\d+\.\d+% \[", note.first.text_content() or "")
    assert tab.page.get_by_role("cell", name="Eq. 19 as printed (SAEMSS-B)").count() == 1
