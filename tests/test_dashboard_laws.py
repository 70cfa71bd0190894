"""The dashboard's strategies, controls and readout against the model (no browser): which laws
the dropdown offers and simulates, which parameters the frequency keys follow, every
parameter's control, the run limits of the ranges, the readout's rows and cautions."""

from __future__ import annotations

import dataclasses
import re
from types import SimpleNamespace

import numpy as np
import pytest

from app.dashboard.compute.laws import paper_laws, time_laws
from app.dashboard.compute.pipeline import (
    MODIFIED_FREQ_PARAMS,
    PAPER_FREQ_PARAMS,
    compute_frequency,
    compute_time,
)
from app.dashboard.figures.readout import METRIC_ROWS, metrics_markdown
from app.dashboard.panels.controls import check_control_ranges
from app.dashboard.panels.specs import ADVANCED, EVENT_BOXES, SLIDERS, STRATEGY_OPTIONS
from model import limits
from model.frequency.performance import frequency_panel
from model.params import SuspensionParams
from model.roads.spectrum import road_spectrum
from model.scenario import DEFAULT_DURATION_S, Scenario
from model.timedomain.controllers import CONTROLLER_NAMES
from model.timedomain.metrics import SimulationMetrics
from model.timedomain.simulate import SimulationResult

PAPER = SuspensionParams()
# A valid other value of every parameter (R_c stays inside R_min … R_max).
OTHER = {
    "alpha": 0.5, "R_c": 2.0, "R_min": 1.0, "R_max": 6.0, "ce": 30.0, "lqr_q_tyre": 2e5,
    "lqr_q_travel": 2e3, "lqr_r_force": 2e-6, "f_cross": 3.0,
}  # fmt: skip


def _changed(name: str) -> SuspensionParams:
    value = OTHER.get(name, getattr(PAPER, name) * 1.1)
    return PAPER.replace(**{name: value})


def test_the_dropdown_offers_every_law_and_says_which_are_the_papers() -> None:
    assert sorted(STRATEGY_OPTIONS.values()) == sorted(CONTROLLER_NAMES)
    assert paper_laws() == ("passive", "hybrid", "skyhook"), "PEMSS, SAEMSS-A, SAEMSS-B"
    labels = {name: label for label, name in STRATEGY_OPTIONS.items()}
    assert labels["skyhook"].startswith("SAEMSS-B") and "Eq. 19 as printed" in labels["skyhook"]
    assert labels["hybrid"].startswith("SAEMSS-A") and "Eq. 17–18" in labels["hybrid"]
    assert labels["passive"].startswith("PEMSS")
    for name, label in labels.items():
        assert ("(the paper's)" in label) == (name in paper_laws()), label
        assert ("not in the paper" in label) == (name not in paper_laws()), label


def test_the_time_domain_simulates_the_papers_laws_and_the_animated_one() -> None:
    assert time_laws("hybrid") == paper_laws()
    others = [n for n in CONTROLLER_NAMES if n not in paper_laws()]
    if not others:
        pytest.skip("the model has no law beyond the paper's yet")
    for name in others:
        assert time_laws(name) == (*paper_laws(), name)
    time = compute_time(Scenario(controller=others[0], road="C", duration_s=2.0))
    assert time is not None and list(time.runs) == [*paper_laws(), others[0]]
    assert time.selected == others[0]


def test_every_parameter_has_a_control_with_its_unit_in_range() -> None:
    specs = {spec.name: spec for spec in (*SLIDERS, *ADVANCED)}
    fields = [f.name for f in dataclasses.fields(SuspensionParams)]
    assert sorted(specs) == sorted(fields)
    for spec in specs.values():
        assert re.search(r"\[[^\]]+\]$", spec.label), f"no unit on {spec.label!r}"
        assert spec.lo <= spec.default <= spec.hi, spec
    check_control_ranges(PAPER)


@pytest.mark.parametrize("name", [f.name for f in dataclasses.fields(SuspensionParams)])
def test_the_frequency_keys_follow_the_parameters_the_models_use(name: str) -> None:
    """A parameter moves the model's curves (the model's own response, computed here) iff it
    is in the key's set; so a change of any other parameter resends no curve."""
    spectrum = road_spectrum("C")
    freq_hz = np.logspace(-1, 2, 60)
    params = _changed(name)
    for model, used in (("paper", PAPER_FREQ_PARAMS), ("modified", MODIFIED_FREQ_PARAMS)):
        a = frequency_panel(PAPER, spectrum, freq_hz=freq_hz, model=model)
        b = frequency_panel(params, spectrum, freq_hz=freq_hz, model=model)
        moved = not np.array_equal(a.response.h1, b.response.h1) or not np.array_equal(
            a.response.h3, b.response.h3
        )
        assert moved == (name in used), (model, name)
    base = compute_frequency(Scenario(PAPER, "passive", "C", duration_s=2.0))
    other = compute_frequency(Scenario(params, "passive", "C", duration_s=2.0))
    assert (base.bode_key != other.bode_key) == (name in MODIFIED_FREQ_PARAMS)
    psd_moved = not np.array_equal(
        base.modified.psd_body_acceleration, other.modified.psd_body_acceleration
    )
    assert (base.psd_key != other.psd_key) == psd_moved, name


def test_control_ranges_stay_within_the_run_limits() -> None:
    speed = next(s for s in SLIDERS if s.name == "speed")
    fastest = speed.hi * speed.to_si
    assert fastest <= limits.max_speed_m_s(DEFAULT_DURATION_S)
    resolvable = limits.MIN_STEPS_PER_FEATURE * limits.MIN_TIME_STEP_S * fastest
    for box in EVENT_BOXES:
        if box.key in ("length", "wavelength"):  # resolvable at the top speed, and accepted
            shortest = box.lo * box.to_si
            assert shortest >= resolvable
            limits.check_resolvable(limits.RoadFeature(shortest, "distance", box.label), fastest)
            Scenario(PAPER.replace(speed=fastest), "passive", f"bump:length={shortest!r}")
    with pytest.raises(limits.LimitError, match="cannot resolve"):
        feature = limits.RoadFeature(resolvable / 2, "distance", "half of it")
        limits.check_resolvable(feature, fastest)


@pytest.fixture(scope="module")
def hybrid():
    scenario = Scenario(controller="hybrid", road="C", duration_s=3.0)
    return compute_frequency(scenario), compute_time(scenario)


def test_the_readout_has_a_row_for_each_metric_of_the_model(hybrid) -> None:
    freq, time = hybrid
    fields = {f.name for f in dataclasses.fields(SimulationMetrics)}
    text = metrics_markdown(freq, time)
    wanted = {
        "rms_suspension_travel_m": ("r.m.s. susp. travel [mm]", 1e3),
        "rms_tyre_deflection_m": ("r.m.s. tyre defl. [mm]", 1e3),
        "mean_power_w": ("mean power [W]", 1.0),
    }
    labels = [label for label, _ in METRIC_ROWS]
    for name, (label, factor) in wanted.items():
        assert (label in labels) == (name in fields), name
        if name in fields:
            row = next(line for line in text.splitlines() if line.startswith(f"| {label}"))
            values = [float(v) for v in row.split("|")[2:-1]]
            expected = [getattr(run.metrics, name) * factor for run in time.runs.values()]
            np.testing.assert_allclose(values, expected, rtol=5e-3)  # printed to 3 digits


def test_the_readout_of_the_default_runs_has_no_integrator_caution(hybrid) -> None:
    """Every run starts from rest on its switching surfaces; that first switch, at t = 0, is not
    one the integrator failed to locate (the readout cautioned every law for it)."""
    freq, time = hybrid
    assert all(run.series.integrator.step_end_fallbacks == 0 for run in time.runs.values())
    assert "step's end" not in metrics_markdown(freq, time)


def test_the_readout_cautions_a_run_with_step_end_fallbacks(hybrid) -> None:
    freq, time = hybrid
    if "integrator" not in {f.name for f in dataclasses.fields(SimulationResult)}:
        pytest.skip("SimulationResult.integrator is not there yet")
    run = time.runs["skyhook"]
    counts = SimpleNamespace(step_end_fallbacks=3)
    series = dataclasses.replace(run.series, integrator=counts)
    runs = {**time.runs, "skyhook": dataclasses.replace(run, series=series)}
    text = metrics_markdown(freq, dataclasses.replace(time, runs=runs))
    assert "SAEMSS-B: 3 steps of its run took a switch at the step's end" in text
    clean = {
        n: dataclasses.replace(r, series=dataclasses.replace(
            r.series, integrator=SimpleNamespace(step_end_fallbacks=0)))
        for n, r in time.runs.items()
    }  # fmt: skip
    assert "step's end" not in metrics_markdown(freq, dataclasses.replace(time, runs=clean))
