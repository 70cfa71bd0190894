"""Pin and compare, and the energy flow, without a browser: what the session hands the plots."""

from __future__ import annotations

import numpy as np
import pytest

from app.dashboard.compute.comparison import describe_design, moved_to_road, road_of
from app.dashboard.compute.pipeline import TimeCache, compute_time
from app.dashboard.figures.energy import energy_figure, energy_flows
from app.dashboard.figures.readout import metrics_markdown
from model.params import SuspensionParams
from model.scenario import Scenario


@pytest.fixture(scope="module")
def runs():
    now = compute_time(Scenario(controller="hybrid", road="C", duration_s=4.0))
    pinned = compute_time(
        Scenario(controller="passive", road="C", duration_s=4.0), selected_only=True
    )
    return now, pinned


def test_energy_flows_close_to_the_balance_error(runs) -> None:
    now, _ = runs
    flows = energy_flows(now.run)
    m = now.run.metrics
    assert flows.mechanical_in_j == pytest.approx(m.energy_mechanical_in_j + m.energy_friction_j)
    # the circuit's closing error, relative to ∫Φ i v, is the integrator's energy balance
    assert flows.balance_error_j == pytest.approx(
        m.energy_balance_error * m.energy_mechanical_in_j, rel=1e-6, abs=1e-12
    )
    assert abs(flows.balance_error_j) < 1e-4 * flows.mechanical_in_j
    spec = energy_figure(now).spec
    assert spec["layout"]["meta"]["kind"] == "energy"
    assert spec["data"][0]["link"]["value"] == pytest.approx(list(flows.flows_j))


def test_pinned_outputs_only_its_strategy_and_the_differences(runs) -> None:
    now, pinned = runs
    assert set(pinned.runs) == {"passive"}
    text = metrics_markdown(None, now, pinned=pinned)
    a = now.run.metrics.ride_index_m_s2
    b = pinned.run.metrics.ride_index_m_s2
    assert f"{a - b:+.3g}" in text and f"{(a - b) / b:+.1%}" in text
    assert "SAEMSS-A now" in text and "PEMSS pinned" in text
    assert len(energy_figure(now, pinned=pinned).spec["data"]) == 2


def test_the_road_of_a_pin_ignores_the_design() -> None:
    a = Scenario(controller="hybrid", road="C", seed=2)
    b = a.replace(params=SuspensionParams(speed=30.0, ka=1e5), controller="passive")
    assert road_of(a) == road_of(b)
    assert road_of(a) != road_of(a.replace(seed=3)) != road_of(a.replace(road="bump"))
    assert describe_design(b) == "PEMSS on C, seed 2 at 108 km/h; ka = 100000"


def test_a_pinned_design_rides_the_current_road() -> None:
    pinned = Scenario(
        SuspensionParams(speed=15.0, ka=1e5), controller="passive", road="C", duration_s=3.0
    )
    moved = moved_to_road(pinned, Scenario(controller="hybrid", road="bump", duration_s=3.0))
    assert (moved.params, moved.controller) == (pinned.params, "passive")  # its own design
    cache = TimeCache()
    on_bump = compute_time(moved, cache, selected_only=True)
    assert on_bump is not None and on_bump.road_label.startswith("bump")
    assert moved.settle == 0.0  # the new road's default, not the synthesised road's 1 s
    direct = Scenario(pinned.params, controller="passive", road="bump", duration_s=3.0)
    np.testing.assert_array_equal(
        on_bump.run.series.zs_m, compute_time(direct, selected_only=True).run.series.zs_m
    )
