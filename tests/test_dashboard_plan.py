"""A tab's state and what it sends to the page, without viser or a browser.

The state changes only through the pure rules of ``app/dashboard/state/tab.py`` (an intent, or a
stage's result of the newest request); ``plan`` says which elements to resend, with what, in
which stage. The page here is a dict of content keys, driven exactly as the page writer drives
the real one.
"""

from __future__ import annotations

import base64
import dataclasses
from typing import Any

import numpy as np
import pytest

from app.dashboard.compute.cache import TimeCache
from app.dashboard.compute.comparison import PinRoads
from app.dashboard.compute.pipeline import compute_frequency, compute_time, verify_time
from app.dashboard.sidetabs.strategies_view import table_key
from app.dashboard.spine.plan import (
    CHEAP,
    STRATEGIES,
    Update,
    content_of,
    initial_shown,
    plan,
    shown_after,
)
from app.dashboard.state.owner import TabOwner
from app.dashboard.state.tab import (
    NOTHING_TO_PIN,
    Checks,
    ClearPin,
    PinDesign,
    Reject,
    Seek,
    SetExaggeration,
    SetInputs,
    TabState,
    TogglePlaying,
    animation_at,
    landed_checks,
    landed_frequency,
    landed_table,
    landed_time,
    reduce,
    released_spectra,
)
from model.params import SuspensionParams
from model.scenario import Scenario
from model.studies.results import summarise
from model.studies.runs import plan_runs
from model.studies.strategy_table import StrategyTable

DURATION_S = 3.0


def _scenario(
    controller: str = "hybrid", road: str = "C", seed: int = 0, **params: float
) -> Scenario:
    return Scenario(SuspensionParams().replace(**params), controller, road, seed, DURATION_S)


class Page:
    """What a page shows (element → content key), sent to as the page writer sends."""

    def __init__(self) -> None:
        self.shown = initial_shown(about_ready=False)

    def send(self, state: TabState) -> list[Update]:
        updates = plan(self.shown, state)
        self.shown = shown_after(self.shown, updates)
        return updates


class Tab:
    """A tab's state driven through the stages by hand (the worker's path, no threads)."""

    def __init__(self) -> None:
        self.state = TabState()
        self.page = Page()
        self.cache: TimeCache[Any] = TimeCache()
        self.pins = PinRoads(self.cache)

    def intent(self, intent: Any) -> list[Update]:
        self.state = reduce(self.state, intent, now=0.0).state
        return self.page.send(self.state)

    def request(self, scenario: Scenario) -> dict[int, list[Update]]:
        """New inputs, computed through every stage; the updates sent after each."""
        sent = {0: self.intent(SetInputs(scenario))}
        gen, pin = self.state.gen, self.state.pin
        pin_freq = compute_frequency(pin.scenario) if pin and pin.freq is None else None
        self._land(landed_frequency(self.state, gen, compute_frequency(scenario), pin_freq))
        sent[1] = self.page.send(self.state)
        time = compute_time(scenario, self.cache)
        pin_time = self.pins.on_road(pin.scenario, pin.number, scenario) if pin else None
        self._land(landed_time(self.state, gen, time, pin_time, None, (1.0, 2.0)))
        sent[2] = self.page.send(self.state)
        self._land(released_spectra(self.state, gen, now=1.0))
        sent[3] = self.page.send(self.state)
        checks = Checks(time.key, verify_time(scenario, time, self.cache))
        self._land(landed_checks(self.state, gen, checks))
        sent[4] = self.page.send(self.state)
        return sent

    def _land(self, new: TabState | None) -> None:
        assert new is not None, "a result of the newest request must land"
        self.state = new


def _elements(updates: list[Update]) -> list[str]:
    return [u.element for u in updates]


def _figure(update: Update) -> dict:
    return content_of(update).spec


def _traces(update: Update, prefix: str) -> list[dict]:
    return [t for t in _figure(update)["data"] if str(t.get("name", "")).startswith(prefix)]


def _decode(arr: dict) -> np.ndarray:
    return np.frombuffer(base64.b64decode(arr["bdata"]), dtype=arr["dtype"])


def _one(updates: list[Update], element: str) -> Update:
    found = [u for u in updates if u.element == element]
    assert len(found) == 1, (element, _elements(updates))
    return found[0]


@pytest.fixture(scope="module")
def pemss_tab() -> Tab:
    tab = Tab()
    tab.request(_scenario("passive"))
    return tab


def test_stages_send_in_order_and_an_unchanged_state_sends_nothing() -> None:
    tab = Tab()
    sent = tab.request(_scenario())
    assert _elements(sent[0]) == [], "nothing before a result (the status waits for it)"
    assert set(_elements(sent[1])) == {"bode", "psd"}
    assert all(u.stage == 1 for u in sent[1])
    assert {"cars", "voltage", "metrics", "time range", "status", "cursor"} <= set(
        _elements(sent[2])
    )
    assert "energy" not in _elements(sent[2]) and "bode" not in _elements(sent[2])
    assert set(_elements(sent[3])) == {"bode", "psd", "energy"}
    assert all(_figure(u)["layout"]["meta"]["stage"] == "time" for u in sent[3])
    assert _elements(sent[4]) == ["metrics"] and "✓ < 1%" in content_of(sent[4][0])
    assert _figure(_one(sent[1], "bode"))["layout"]["meta"] == {
        "kind": "bode", "gen": 1, "stage": "frequency"
    }  # fmt: skip
    assert "up to date (update 1)" in content_of(_one(sent[2], "status"))
    assert tab.page.send(tab.state) == [], "the same state twice resends nothing"


def test_an_alpha_change_resends_no_bode_or_psd_curve_for_the_pemss(pemss_tab: Tab) -> None:
    sent = pemss_tab.request(_scenario("passive", alpha=0.7))
    every = [u for stage in sent.values() for u in stage]
    assert not {"bode", "psd", "energy", "cars"} & set(_elements(every)), _elements(every)
    volt = _one(sent[2], "voltage")  # SAEMSS-A's E(t) moved, PEMSS's did not
    assert "voltage" in _elements(sent[2]) and volt.stage == 2


def test_a_seed_change_resends_the_psds_simulated_data_not_its_analytic_curves() -> None:
    tab = Tab()
    first = tab.request(_scenario(seed=0))
    sent = tab.request(_scenario(seed=1))
    assert not {"bode", "psd"} & set(_elements(sent[1])), "the analytic curves did not change"
    psd = _one(sent[3], "psd")
    before = _one(first[3], "psd")
    assert psd.key[0] == before.key[0] and psd.key[1] != before.key[1]
    for name in ("modified model", "Eq. 11"):  # the analytic curves: the same data
        a, b = _traces(psd, name), _traces(before, name)
        assert a and [t["y"]["bdata"] for t in a] == [t["y"]["bdata"] for t in b]
    welch, old = _traces(psd, "Welch of"), _traces(before, "Welch of")
    assert welch and not np.array_equal(_decode(welch[1]["y"]), _decode(old[1]["y"]))
    assert _one(sent[3], "bode").key[0] == _one(first[3], "bode").key[0], "Ĥ only"


def test_new_analytic_curves_go_out_in_stage_1_without_stale_simulated_data() -> None:
    tab = Tab()
    tab.request(_scenario())
    sent = tab.request(_scenario(ka=1.2e5))
    psd, bode = _one(sent[1], "psd"), _one(sent[1], "bode")
    assert _traces(psd, "modified model") and not _traces(psd, "Welch of")
    assert not _traces(bode, "Ĥ of"), "Ĥ of the old system is not sent with new curves"
    assert _traces(_one(sent[3], "psd"), "Welch of") and _traces(_one(sent[3], "bode"), "Ĥ of")


def test_a_pin_adds_ghosts_and_a_second_car_and_clearing_removes_them() -> None:
    tab = Tab()
    tab.request(_scenario())
    tab.intent(PinDesign())
    pinned = tab.state.pin
    assert pinned is not None and pinned.number == 1 and tab.state.gen == 2
    assert pinned.freq is not None, "the landed frequency result is the pinned design's"
    sent = tab.request(_scenario(ka=1.2e5))
    every = {u.element: u for stage in sent.values() for u in stage}
    for name in ("bode", "psd", "voltage", "energy"):
        assert _traces(every[name], "pinned"), f"no ghost in {name}"
    assert len(_figure(every["energy"])["data"]) == 2
    assert content_of(every["pinned car"]) is not None
    assert "vs the pinned design" in content_of(every["metrics"])
    cleared = tab.intent(ClearPin())
    assert "clear pin" in _elements(cleared) and "pin info" in _elements(cleared)
    sent = tab.request(_scenario(ka=1.2e5))
    every = {u.element: u for stage in sent.values() for u in stage}
    for name in ("bode", "psd", "voltage", "energy"):
        assert not _traces(every[name], "pinned"), f"a ghost left in {name}"
    assert every["pinned car"].content is None
    assert "vs the pinned design" not in content_of(every["metrics"])


def test_the_pin_rides_a_new_road() -> None:
    tab = Tab()
    tab.request(_scenario("passive", road="C"))
    tab.intent(PinDesign())
    sent = tab.request(_scenario("hybrid", road="bump"))
    assert tab.state.pin is not None and tab.state.pin.time.road_label.startswith("bump")
    car = content_of(_one(sent[2], "pinned car"))
    direct = compute_time(_scenario("passive", road="bump"), selected_only=True)
    np.testing.assert_array_equal(car.run.series.zs_m, direct.run.series.zs_m)


def test_pin_before_a_result_is_refused_with_a_message() -> None:
    outcome = reduce(TabState(), PinDesign(), now=0.0)
    assert not outcome.compute and outcome.refused == NOTHING_TO_PIN
    assert NOTHING_TO_PIN in outcome.state.status.markdown()


def test_a_stale_result_never_lands_after_a_newer_one() -> None:
    clock = iter(float(k) for k in range(100))
    requests: list[int] = []
    owner = TabOwner(on_request=requests.append, clock=lambda: next(clock))
    old, new = _scenario(seed=0), _scenario(seed=5)
    owner.dispatch(SetInputs(old))
    freq_old = compute_frequency(old)
    assert owner.land(lambda s, now: landed_frequency(s, 1, freq_old))
    owner.dispatch(SetInputs(new))
    assert requests == [1, 2], "each model request reaches the worker, in order"
    time_old = compute_time(old)
    assert not owner.land(lambda s, now: landed_time(s, 1, time_old, None, None, (0, 0)))
    assert not owner.land(lambda s, now: released_spectra(s, 1, now))
    assert not owner.land(lambda s, now: landed_frequency(s, 1, freq_old))
    assert owner.state.time is None and owner.state.stage == 0 and owner.state.gen == 2
    # the newer request's stages land, and only in order
    assert not owner.land(lambda s, now: landed_time(s, 2, compute_time(new), None, None, (0, 0)))
    assert owner.land(lambda s, now: landed_frequency(s, 2, compute_frequency(new)))
    assert owner.land(lambda s, now: landed_time(s, 2, compute_time(new), None, None, (0, 0)))
    assert owner.state.time_scenario is new and owner.state.status.gen == 2


def test_bad_inputs_show_their_message_and_keep_the_plots() -> None:
    tab = Tab()
    tab.request(_scenario())
    shown = dict(tab.page.shown)
    sent = tab.intent(SetInputs(None, "R [Ω] = 100 is out of range: allowed 0.5 … 30"))
    assert _elements(sent) == ["status"]
    assert content_of(sent[0]) == (
        "**⚠ R [Ω] = 100 is out of range: allowed 0.5 … 30** The plots keep the last valid "
        "state. (update 2)"
    )
    assert {k: v for k, v in tab.page.shown.items() if k != "status"} == {
        k: v for k, v in shown.items() if k != "status"
    }
    assert tab.state.busy_since is None, "nothing to compute: the animation is not held"
    rejected = tab.intent(Reject("Road CSV rejected — line 2: bad"))
    assert _elements(rejected) == ["status"] and "(update 2)" in content_of(rejected[0])


def test_the_cursor_follows_the_animation_and_e_t_is_not_resent() -> None:
    tab = Tab()
    tab.request(_scenario())
    for t in (0.75, 1.5, 2.25):
        tab.state = animation_at(tab.state, t)
        sent = tab.page.send(tab.state)
        assert set(_elements(sent)) == {"cursor", "time slider"}, _elements(sent)
        assert f'data-fraction="{t / DURATION_S:.5f}"' in content_of(_one(sent, "cursor"))
        assert content_of(_one(sent, "time slider")) == t
    sent = tab.intent(Seek(1.0))
    assert {"cursor", "time slider", "play"} == set(_elements(sent))
    assert content_of(_one(sent, "play")) is False, "a seek pauses"
    assert _elements(tab.intent(TogglePlaying())) == ["play"]
    assert _elements(tab.intent(SetExaggeration(12.0))) == ["exaggeration"]
    assert tab.intent(SetExaggeration(80.0)) == [], "outside 1–50: ignored"


def test_cheap_elements_are_planned_alone_when_asked() -> None:
    tab = Tab()
    tab.intent(SetInputs(_scenario()))
    tab._land(landed_frequency(tab.state, 1, compute_frequency(_scenario())))
    assert {u.element for u in plan(tab.page.shown, tab.state, CHEAP)} <= CHEAP
    assert {"bode", "psd"} <= {u.element for u in plan(tab.page.shown, tab.state)}


# ----------------------------------------------------------------------------- Strategies tab
def _empty_table(road: str = "C", **params: float) -> Any:
    """A table of no finished run (what lands first): enough for the plan's keys."""
    table = StrategyTable(road=road, base=SuspensionParams().replace(**params), n_seeds=2,
                          duration_s=2.0)  # fmt: skip
    designs = table.designs()
    return summarise(table, designs, plan_runs(designs, table.road_seeds()), {})


def test_the_strategies_element_follows_the_table_the_ring_and_the_stale_mark() -> None:
    current = _scenario("skyhook", "C")
    result = _empty_table("C")
    state = TabState(inputs=current, time_scenario=current)
    page = Page()
    assert "strategies" not in {u.element for u in plan(page.shown, state)}  # no table yet
    landed = landed_table(state, result, 1, table_key("C", current.params))
    assert landed is not None and landed.table is not None and landed.table.number == 1
    (update,) = plan(page.shown, landed, STRATEGIES)
    names = [e.name for e in result.study.entries()]
    assert update.element == "strategies" and update.key[0] == 1 and update.key[2] is False
    assert names[update.key[1]] == "skyhook"  # the animated run's entry is ringed
    page.shown = shown_after(page.shown, [update])
    assert plan(page.shown, landed, STRATEGIES) == []  # nothing changed: nothing resent
    fresh = Page()  # the cheap refresh never plans it, even unsent
    assert "strategies" not in {u.element for u in plan(fresh.shown, landed, CHEAP)}
    # a law change is not stale (the table holds every law), a speed change is
    other_law = dataclasses.replace(landed, inputs=current.replace(controller="lqr"))
    assert plan(page.shown, other_law, STRATEGIES) == []
    faster = current.replace(params=current.params.replace(speed=25.0))
    (stale,) = plan(page.shown, dataclasses.replace(landed, inputs=faster), STRATEGIES)
    assert stale.key[2] is True
    # the ring follows the animated run
    hybrid = current.replace(controller="hybrid", params=current.params.replace(alpha=0.5))
    (ring,) = plan(page.shown, dataclasses.replace(landed, time_scenario=hybrid), STRATEGIES)
    assert names[ring.key[1]] == "hybrid:alpha=0.5" and ring.key[2] is False
    # a newer snapshot is resent; one of an older run does not land
    again = landed_table(landed, result, 1, table_key("C", current.params))
    assert again is not None and again.table is not None and again.table.number == 2
    assert plan(page.shown, again, STRATEGIES)[0].key[0] == 2
    newer = landed_table(landed, result, 2, table_key("C", current.params))
    assert newer is not None and landed_table(newer, result, 1, "old") is None
