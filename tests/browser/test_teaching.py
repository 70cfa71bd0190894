"""The lecture-room features in a real browser: event roads, pin and compare, the energy flow.

Fingerprints of what plotly drew in the page tell whether a plot changed; the pinned car is
found by its label in the 3D view (viser draws scene labels as page elements).
"""

from __future__ import annotations

import io
import re

import numpy as np
import pytest

from tests.browser.harness import DashboardPage, trace_hashes

pytestmark = pytest.mark.browser

EVENT_ROADS = {
    "bump (half-cosine)": ("event height [mm]", "event length [m]", "event start [m]"),
    "pothole (half-cosine)": ("event height [mm]", "event length [m]", "event start [m]"),
    "step": ("event height [mm]", "event start [m]"),
    "sine wave": ("sine amplitude [mm]", "sine wavelength [m]", "event start [m]"),
}
ALL_BOXES = {box for boxes in EVENT_ROADS.values() for box in boxes}


def _visible_labels(tab: DashboardPage) -> set[str]:
    return {t.strip() for t in tab.page.locator("label:visible").all_inner_texts()}


def _energy_meta(tab: DashboardPage, flows: int) -> dict:
    """The energy-flow plot as drawn (its tab shown meanwhile), once it has ``flows`` Sankeys."""
    tab.show_tab("Energy flow")
    tab.page.wait_for_function(
        """(n) => [...document.querySelectorAll('.js-plotly-plot')].some(g => g.layout &&
             g.layout.meta && g.layout.meta.kind === 'energy' && g.data.length === n)""",
        arg=flows,
        timeout=10_000,
    )
    meta = tab.page.evaluate(
        """() => { const gd = [...document.querySelectorAll('.js-plotly-plot')]
             .find(g => g.layout && g.layout.meta && g.layout.meta.kind === 'energy');
           return gd ? {meta: gd.layout.meta, n: gd.data.length,
                        values: gd.data.map(t => t.link.value),
                        note: gd.layout.annotations[0].text} : null; }"""
    )
    tab.show_tab("Time domain")
    return meta


def test_each_event_road_shows_its_boxes_and_changes_the_plots(shared_tab: DashboardPage) -> None:
    """Every event road moves the plots away from the random road's; bump, step and sine
    differ from each other. A pothole is a bump mirrored: the model is odd-symmetric, so its
    plots (E, PSDs, maxima) equal the bump's — the 3D road shows the difference."""
    tab = shared_tab
    random_road = tab.snapshot()
    seen: dict[str, dict] = {}
    pictures: dict[str, bytes] = {}
    for label, boxes in EVENT_ROADS.items():
        n = tab.update_number()
        tab.select("road", label)
        tab.wait_up_to_date(after=n)
        seen[label] = after = tab.snapshot()
        pictures[label] = _canvas(tab)
        shown = _visible_labels(tab)
        assert set(boxes) <= shown, f"{label}: boxes {boxes} not all shown in {shown}"
        assert not (ALL_BOXES - set(boxes)) & shown, f"{label}: another road's boxes shown"
        for kind in ("voltage", "psd"):
            assert trace_hashes(after, kind) != trace_hashes(random_road, kind), (label, kind)
        assert not trace_hashes(after, "psd", "modified model"), "an event road has no PSD"
    volts = [tuple(trace_hashes(seen[k], "voltage")) for k in ("bump (half-cosine)", "step",
                                                                "sine wave")]  # fmt: skip
    assert len(set(volts)) == 3, "bump, step and sine give the same E(t)"
    assert pictures["pothole (half-cosine)"] != pictures["bump (half-cosine)"]
    before = seen["sine wave"]
    # a box moves the event: a higher bump, another E(t)
    n = tab.update_number()
    tab.select("road", "bump (half-cosine)")
    n = tab.wait_settled(after=n)
    before = tab.snapshot()
    box = tab.number_box("event height [mm]")
    box.fill("80")
    box.press("Enter")
    tab.wait_up_to_date(after=n)
    assert trace_hashes(tab.snapshot(), "voltage") != trace_hashes(before, "voltage")
    box.fill("0")  # out of its range: a message, the plots stay
    box.press("Enter")
    text = tab.wait_status("out of range")
    assert "height" in text
    tab.close_notifications()
    n = tab.update_number()
    tab.select("road", "smooth highway (paper)")
    tab.wait_up_to_date(after=n)
    assert not _visible_labels(tab) & ALL_BOXES


def _set(tab: DashboardPage, label: str, value: str) -> None:
    box = tab.slider_box(label)
    box.fill(value)
    box.press("Enter")


def _canvas(tab: DashboardPage) -> bytes:
    tab.close_notifications()  # a notification over the canvas would count as a change
    tab.page.wait_for_timeout(500)
    return tab.canvas_png()


def _changed_share(a: bytes, b: bytes) -> float:
    """Share of the background of screenshot ``a`` (its most common colour) that differs in
    ``b``: a second car appears where the first picture showed background, while redrawing the
    first car (another instant, another design) changes pixels on and around that car only."""
    from PIL import Image

    x, y = (np.asarray(Image.open(io.BytesIO(p)).convert("RGB"), dtype=int) for p in (a, b))
    colors, counts = np.unique(x.reshape(-1, 3), axis=0, return_counts=True)
    background = np.abs(x - colors[np.argmax(counts)]).sum(axis=2) <= 6
    return float((np.abs(x - y).sum(axis=2) > 30)[background].mean())


def test_pin_ghosts_differences_second_car_and_clear(shared_tab: DashboardPage) -> None:
    tab = shared_tab
    page = tab.page
    alone = _canvas(tab)
    n = tab.update_number()
    page.get_by_role("button", name="Pin as reference", exact=True).click()
    n = tab.wait_settled(after=n)
    # the pinned car and its lane cover ~5 % of the background; redrawing the first car ≲ 0.5 %
    share = _changed_share(alone, _canvas(tab))
    assert share > 0.02, f"no second car in the 3D view ({share:.1%} of the background changed)"
    assert page.get_by_text(re.compile("^Pinned:")).count() >= 1
    _set(tab, "k_a [kN/m]", "120")  # a box, not arrow keys: those also move viser's camera
    n = tab.wait_settled(after=n)
    snap = tab.snapshot()
    for kind in ("bode", "psd", "voltage"):
        assert trace_hashes(snap, kind, "pinned"), f"no ghost traces in the {kind} plot"
    table = page.locator("table").filter(has_text="current − pinned")
    rows = table.locator("tr").all_inner_texts()
    assert len(rows) == 6, rows  # header + ΔRI, ΔMST, ΔMTD, ΔE, Δ harvested energy
    assert all(re.search(r"[+-]\d", r) and "%" in r for r in rows[1:]), rows
    energy = _energy_meta(tab, flows=2)
    assert energy is not None and energy["n"] == 2, "the pinned design's energy flow beside"
    _set(tab, "k_a [kN/m]", "200")
    n = tab.wait_settled(after=n)
    page.get_by_role("button", name="Clear pin", exact=True).click()
    tab.wait_settled(after=n)
    snap = tab.snapshot()
    for kind in ("bode", "psd", "voltage"):
        assert not trace_hashes(snap, kind, "pinned"), f"ghosts left in the {kind} plot"
    assert page.locator("table").filter(has_text="current − pinned").count() == 0
    assert _energy_meta(tab, flows=1)["n"] == 1
    share = _changed_share(alone, _canvas(tab))
    assert share < 0.01, f"the second car is still there ({share:.1%} of the background changed)"


def test_energy_flows_add_up_to_the_input_within_the_balance_error(
    shared_tab: DashboardPage,
) -> None:
    energy = _energy_meta(shared_tab, flows=1)
    assert energy is not None
    flows = energy["meta"]["flows"][0]
    drawn = energy["values"][0]
    assert len(drawn) == 4  # friction, resistor, capacitor, coil
    assert drawn == pytest.approx(flows["flows_j"], rel=1e-12)
    error = flows["mechanical_in_j"] - sum(drawn)
    assert error == pytest.approx(flows["balance_error_j"], abs=1e-9)
    assert abs(error) <= 1e-4 * flows["mechanical_in_j"], "the balance closes"
    assert "of the input" in energy["note"]
