"""The Paper tab, scenario load / download and the time-series CSV, in a real browser.

One tab (``shared_tab``, module scope) serves every test here; each test leaves the controls
in a valid state for the next one.
"""

from __future__ import annotations

import csv
import json
import re
import time
from pathlib import Path

import pytest

from app.dashboard.panels.specs import STRATEGY_OPTIONS, label_of
from app.dashboard.sidetabs.paper import FIGURE_BUTTONS
from model.timedomain.timeseries import OUT_COLUMNS
from tests.browser.harness import (
    ADVANCED_LABELS,
    SIX_SLIDERS,
    DashboardPage,
    ServerProcess,
    trace_hashes,
)

pytestmark = pytest.mark.browser

SCENARIO_INPUT = ".json,application/json"


def _wait_text(tab: DashboardPage, text: str, timeout_s: float = 60.0) -> None:
    tab.page.get_by_text(text, exact=True).first.wait_for(timeout=timeout_s * 1e3)


def _paper_title(tab: DashboardPage) -> str:
    return str(
        tab.page.evaluate(
            """() => { const gd = [...document.querySelectorAll('.js-plotly-plot')]
                 .find(g => g.layout && g.layout.meta && g.layout.meta.kind === 'paper');
               const t = gd && gd.layout.title;
               return t ? (t.text || t) : ''; }"""
        )
    )


def _controls(tab: DashboardPage) -> dict[str, str]:
    """Every model control as shown in the page."""
    if not tab.number_box("m_s [kg]").is_visible():
        tab.page.get_by_text("Advanced parameters").click()
    values = {label: tab.slider_box(label).input_value() for label in SIX_SLIDERS}
    values |= {label: tab.number_box(label).input_value() for label in ADVANCED_LABELS}
    values |= {label: tab.dropdown_value(label) for label in ("strategy", "road")}
    values["road seed [–]"] = tab.number_box("road seed [–]").input_value()
    return values


def _fill(tab: DashboardPage, box, value: str) -> None:
    n = tab.update_number()
    box.fill(value)
    box.press("Enter")
    tab.wait_up_to_date(after=n)


def _upload_scenario(tab: DashboardPage, path: Path) -> None:
    tab.file_input(SCENARIO_INPUT).set_input_files(str(path))


def test_paper_tab_shows_every_figure_button_and_the_claims(shared_tab: DashboardPage) -> None:
    tab = shared_tab
    tab.show_tab("Paper")
    for label in FIGURE_BUTTONS:
        assert tab.page.get_by_role("button", name=label, exact=True).count() == 1, label
    _wait_text(tab, "C10")  # the claims table appears once the server's data are ready
    table = tab.page.locator("table").filter(has_text="where it breaks")
    rows = table.locator("tr").all_inner_texts()
    keys = [r.split()[0] for r in rows[1:]]
    assert set(keys) == {f"C{k}" for k in range(1, 11)}, keys
    for key in ("C2", "C5", "C7", "C8"):  # compound claims: a row per part
        assert keys.count(key) >= 3, (key, keys)
    for row in rows[1:]:
        assert re.search(r"\b(holds|partly|does not hold|undecided)\b", row), row
    assert any(r.startswith("C8") and "MST" in r and "α = 0" in r for r in rows), rows
    assert tab.page.get_by_text(re.compile("95 %")).count() >= 1
    assert tab.page.get_by_text(re.compile("quick mode")).count() == 0, "the full run is shown"


def test_figure_button_sets_its_conditions_and_shows_the_figure(
    shared_tab: DashboardPage,
) -> None:
    tab = shared_tab
    n = tab.update_number()
    _fill(tab, tab.slider_box("R [Ω]"), "8")
    tab.select("strategy", label_of(STRATEGY_OPTIONS, "skyhook"))
    tab.select("road", "ISO 8608 class D")
    tab.wait_settled(after=n)
    tab.show_tab("Paper")
    n = tab.update_number()
    tab.page.get_by_role("button", name="Fig. 7", exact=True).click()
    tab.wait_settled(after=n)
    assert tab.slider_box("R [Ω]").input_value() == "5.5"
    assert tab.slider_box("speed [km/h]").input_value() == "72"
    assert tab.dropdown_value("strategy").startswith("PEMSS")
    assert tab.dropdown_value("road") == "smooth highway (paper)"
    deadline = time.monotonic() + 15
    while "Fig. 7" not in _paper_title(tab):
        assert time.monotonic() < deadline, f"paper figure title: {_paper_title(tab)!r}"
        time.sleep(0.1)
    n = tab.update_number()
    tab.page.get_by_role("button", name="Fig. 17", exact=True).click()
    tab.wait_settled(after=n)
    assert tab.slider_box("α [–]").input_value() == "1"
    assert tab.dropdown_value("strategy").startswith("SAEMSS-A")
    assert tab.dropdown_value("road") == "ISO 8608 class C"
    assert tab.number_box("road seed [–]").input_value() == "0"
    deadline = time.monotonic() + 15
    while "Fig. 17" not in _paper_title(tab):
        assert time.monotonic() < deadline, f"paper figure title: {_paper_title(tab)!r}"
        time.sleep(0.1)


def test_scenario_round_trip(shared_tab: DashboardPage, tmp_path: Path) -> None:
    tab = shared_tab
    page = tab.page
    tab.show_tab("Time domain")
    _fill(tab, tab.slider_box("R [Ω]"), "7.3")
    _fill(tab, tab.slider_box("k_a [kN/m]"), "350")
    if not tab.number_box("m_s [kg]").is_visible():
        page.get_by_text("Advanced parameters").click()
    _fill(tab, tab.number_box("m_s [kg]"), "420")
    n = tab.update_number()
    tab.select("strategy", label_of(STRATEGY_OPTIONS, "skyhook"))
    tab.select("road", "ISO 8608 class D")
    seed = tab.number_box("road seed [–]")
    seed.fill("3")
    seed.press("Enter")
    tab.wait_settled(after=n)
    before, metrics = _controls(tab), tab.metrics_table()
    assert before["road seed [–]"] == "3" and metrics
    with page.expect_download(timeout=15_000) as info:
        page.get_by_role("button", name="Download scenario (JSON)").click()
    path = tmp_path / "roundtrip.json"
    path.write_bytes(Path(info.value.path()).read_bytes())
    assert json.loads(path.read_text())["controller"] == "skyhook"

    n = tab.update_number()
    page.get_by_role("button", name="Reset to the paper's values").click()
    tab.select("strategy", label_of(STRATEGY_OPTIONS, "passive"))
    tab.select("road", "smooth highway (paper)")
    tab.wait_settled(after=n)
    assert _controls(tab) != before

    n = tab.update_number()
    _upload_scenario(tab, path)
    tab.wait_settled(after=n)
    assert tab.page.get_by_text(re.compile("Loaded scenario.*roundtrip.json")).count() >= 1
    assert _controls(tab) == before
    assert tab.metrics_table() == metrics
    tab.close_notifications()


def test_time_series_csv_matches_the_readout(shared_tab: DashboardPage) -> None:
    tab = shared_tab
    with tab.page.expect_download(timeout=15_000) as info:
        tab.page.get_by_role("button", name="Download time series (CSV)").click()
    with open(info.value.path(), newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == list(OUT_COLUMNS)
    table = tab.metrics_table()
    header = table[0]
    col = next(k for k, cell in enumerate(header) if "▶" in cell)
    assert info.value.suggested_filename == f"emd-lab-{header[col].split()[0]}-time-series.csv"
    shown = next(r for r in table if r[0] == "final E [V]")[col]
    final_e = float(rows[-1][OUT_COLUMNS.index("capacitor_v")])
    assert f"{final_e:.3g}" == shown
    t = [float(r[0]) for r in rows[1:]]
    assert t[0] == 0.0 and t[-1] == pytest.approx(10.0)
    assert len(t) >= 2000, "expected the run's 200 Hz resolution"


BAD_SCENARIOS = {
    "not_json.json": ("{this is not json", "not a JSON document"),
    "unknown_param.json": (
        json.dumps({"format": "emd-suspension-lab/scenario", "version": 1, "params": {"R_x": 3.0}}),
        "unknown parameter R_x",
    ),
    "alpha_2.json": (
        json.dumps(
            {"format": "emd-suspension-lab/scenario", "version": 1, "params": {"alpha": 2.0}}
        ),
        "alpha = 2 is out of range",
    ),
    "r_40.json": (
        json.dumps({"format": "emd-suspension-lab/scenario", "version": 1, "params": {"R": 40}}),
        "R [Ω] = 40 is out of range",
    ),
    "deep.json": ("[" * 100_000, "nested too deeply"),  # used to log a RecursionError
    "huge_road.json": (
        json.dumps(
            {
                "format": "emd-suspension-lab/scenario",
                "version": 1,
                "road": "profile",
                "profile": {"axis": "distance", "x": [0, 1, 2], "elevation_m": [0, 0, 1e300]},
            }
        ),
        "sample 2: elevation 1e+300 m is implausible",
    ),
}


def test_bad_scenario_files_show_a_message_and_keep_the_state(
    shared_tab: DashboardPage, tmp_path: Path
) -> None:
    tab = shared_tab
    before_controls, before_plots = _controls(tab), tab.snapshot()
    n = tab.update_number()
    for name, (content, expected) in BAD_SCENARIOS.items():
        path = tmp_path / name
        path.write_text(content)
        _upload_scenario(tab, path)
        text = tab.wait_status(f"Scenario {re.escape(name)} rejected")
        assert expected in text, text
        assert "keep the last valid state" in text
        assert tab.page.get_by_text(re.compile("Nothing was changed")).count() >= 1
        tab.close_notifications()
    time.sleep(0.3)
    assert tab.update_number() == n, "a rejected scenario must not recompute"
    assert _controls(tab) == before_controls
    after = tab.snapshot()
    for kind in ("bode", "psd", "voltage"):
        assert trace_hashes(after, kind) == trace_hashes(before_plots, kind), kind


def test_about_tab_renders(shared_tab: DashboardPage) -> None:
    tab = shared_tab
    tab.show_tab("About the model")
    heading = tab.page.get_by_text("Where the paper is ambiguous, and what this model does")
    heading.wait_for(timeout=10_000)
    assert heading.is_visible()
    assert tab.page.get_by_text(re.compile("What each slider does")).count() >= 1
    tab.show_tab("Time domain")


def test_zz_no_exception_in_server_log(dashboard_server: ServerProcess) -> None:
    log = dashboard_server.log_text()
    assert "paper figures ready" in log
    for bad in ("Traceback", "Exception", "ERROR", "Error:"):
        assert bad not in log, f"{bad!r} in the server log:\n{log}"
