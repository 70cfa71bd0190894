"""Dashboard figures and scene geometry without a browser: what the Bode, PSD and readout
hold, checked against the model's numbers (each curve from the model its legend names), and
the spring meshes against geometry."""

from __future__ import annotations

import base64
import re

import numpy as np
import pytest

from app.dashboard.compute.pipeline import compute_frequency, compute_time
from app.dashboard.figures.bode import COHERENCE_MIN, bode_figure
from app.dashboard.figures.psd import psd_figure
from app.dashboard.figures.readout import metrics_markdown
from app.dashboard.scene.geometry import (
    LEAD_M,
    PINNED_ROAD_HALF_WIDTH,
    ROAD_HALF_WIDTH,
    helix_points,
    helix_tube,
    road_geometry,
    zigzag_ribbon,
)
from app.dashboard.sidetabs.about import about_markdown
from model.frequency.performance import frequency_panel
from model.limits import MIN_STEPS_PER_FEATURE
from model.params import SuspensionParams
from model.quoted_facts import model_facts
from model.roads.spectrum import road_spectrum
from model.scenario import Scenario


def _decode(arr: dict) -> np.ndarray:
    return np.frombuffer(base64.b64decode(arr["bdata"]), dtype=arr["dtype"])


def _outputs(scenario: Scenario):
    return compute_frequency(scenario), compute_time(scenario)


@pytest.fixture(scope="module")
def passive():
    return _outputs(Scenario(controller="passive", road="C", seed=0))


@pytest.fixture(scope="module")
def hybrid():
    return _outputs(Scenario(controller="hybrid", road="smooth-highway", seed=0))


def _traces(spec: dict, prefix: str) -> list[dict]:
    return [t for t in spec["data"] if str(t.get("name", "")).startswith(prefix)]


def test_psd_welch_lies_over_the_analytic_psd_of_the_same_model(passive) -> None:
    freq, time = passive
    spec = psd_figure(freq, time, gen=7).spec
    assert spec["layout"]["meta"] == {"kind": "psd", "gen": 7, "stage": "time"}
    modified = frequency_panel(SuspensionParams(), road_spectrum("C"), freq_hz=freq.paper.freq_hz,
                               model="modified")  # fmt: skip
    analytic = _traces(spec, "modified model")
    expected = (modified.psd_body_acceleration, modified.psd_suspension_travel,
                modified.psd_tyre_deflection)  # fmt: skip
    assert len(analytic) == 3
    for trace, values, axis in zip(analytic, expected, ("y", "y2", "y2"), strict=True):
        assert trace["yaxis"] == axis
        np.testing.assert_allclose(_decode(trace["y"]), values, rtol=1e-6)  # float32 on wire
    welch = _traces(spec, "Welch of the PEMSS simulation")
    assert len(welch) == 4 and all(t["line"]["dash"] == "dot" for t in welch)
    paper = _traces(spec, "Section 2 PEMSS")
    assert len(paper) == 3 and all(t["visible"] == "legendonly" for t in paper)
    assert "not simulated" in paper[0]["name"]
    # Where the road has content, the simulated body-acceleration PSD follows the analytic one
    # of the modified model (the PEMSS is nearly linear), not Section 2's at 15–20 Hz. Both are
    # compared as gains over the road: a seed is one road realisation, whose Welch PSD scatters
    # around Eq. 11's (the first Welch trace is the road's own).
    fr, gr = (_decode(welch[0][k]).astype(float) for k in ("x", "y"))
    fw, gw = (_decode(welch[1][k]).astype(float) for k in ("x", "y"))
    gw = gw / np.exp(np.interp(np.log(fw), np.log(fr), np.log(gr)))
    band = (fw > 12.0) & (fw < 20.0)

    def gain(psd: np.ndarray) -> np.ndarray:
        with np.errstate(divide="ignore", invalid="ignore"):  # no road outside its band
            ratio = np.log(psd / modified.road_psd)
        return np.exp(np.interp(np.log(fw), np.log(freq.paper.freq_hz), ratio))

    model_at = gain(modified.psd_body_acceleration)
    paper_at = gain(freq.paper.psd_body_acceleration)
    err_model = np.median(np.abs(np.log(gw[band] / model_at[band])))
    err_paper = np.median(np.abs(np.log(gw[band] / paper_at[band])))
    assert err_model < 0.35 < err_paper, (err_model, err_paper)


def test_psd_of_a_semi_active_strategy_shows_the_r_min_r_max_band(hybrid) -> None:
    freq, time = hybrid
    spec = psd_figure(freq, time).spec
    band = _traces(spec, "modified model, E = 0: band R_min … R_max")
    assert len(band) == 3 and all(t["fill"] == "toself" for t in band)
    low, high = freq.bounds
    y = _decode(band[0]["y"])
    n = low.freq_hz.size
    np.testing.assert_allclose(y[:n], low.psd_body_acceleration, rtol=1e-6)
    np.testing.assert_allclose(y[n:], high.psd_body_acceleration[::-1], rtol=1e-6)
    assert _traces(spec, "Welch of the SAEMSS-A simulation")


def test_bode_holds_both_models_and_the_estimate(passive, hybrid) -> None:
    freq, time = passive
    spec = bode_figure(freq, time, gen=3).spec
    assert spec["layout"]["meta"] == {"kind": "bode", "gen": 3, "stage": "time"}
    groups = {t["legendgroup"] for t in spec["data"]}
    assert {"paper", "modified", "estimate"} <= groups
    assert len(spec["data"]) > 6, "more than the three Section 2 curves (magnitude + phase)"
    modified = [t for t in spec["data"] if t["legendgroup"] == "modified" and t["yaxis"] == "y"]
    h1 = freq.modified.response.h1
    np.testing.assert_allclose(_decode(modified[0]["y"]), 20 * np.log10(np.abs(h1)), rtol=1e-5)
    dots = [t for t in spec["data"] if t["legendgroup"] == "estimate" and t["yaxis"] == "y"]
    est = time.run.estimate
    f = _decode(dots[0]["x"]).astype(float)
    k = np.searchsorted(est.freq_hz, f)
    assert np.all(est.coherence1[k] > COHERENCE_MIN) and f.min() >= 0.1 and f.max() <= 100
    legend = " ".join(str(t.get("name", "")) for t in spec["data"])
    for trace in spec["data"]:  # every curve names its model (hover and legend)
        assert re.match(
            r"(Section 2 PEMSS|modified model|Ĥ of the PEMSS simulation)", trace["name"]
        )
    assert "Ĥ of the PEMSS simulation" in legend
    semi = bode_figure(*hybrid).spec
    assert any(t.get("fill") == "toself" for t in semi["data"] if t["legendgroup"] == "modified")


def test_pinned_ghosts_are_one_trace_per_subplot_holding_each_curve(passive, hybrid) -> None:
    freq, time = passive
    pinned_freq, pinned_time = hybrid
    bode = bode_figure(freq, time, pinned=pinned_freq).spec["data"]
    ghosts = [t for t in bode if t["legendgroup"] == "pinned"]
    assert sorted(t["yaxis"] for t in ghosts) == ["y", "y2"]
    assert [t["showlegend"] for t in ghosts] == [True, False]
    magnitude = _decode(next(t for t in ghosts if t["yaxis"] == "y")["y"]).astype(float)
    pieces = np.split(magnitude, np.flatnonzero(np.isnan(magnitude)))
    pieces = [pieces[0]] + [q[1:] for q in pieces[1:]]
    panels = pinned_freq.animated
    expected = [
        20 * np.log10(np.abs(h))
        for panel in panels
        for h in (panel.response.h1, panel.response.h2, panel.response.h3)
    ]
    assert len(pieces) == len(expected) == 3 * len(panels)
    for got, want in zip(pieces, expected, strict=True):
        np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-4)
    psd = psd_figure(freq, time, pinned=pinned_time).spec["data"]
    welch_ghosts = [t for t in psd if t["legendgroup"] == "pinned"]
    assert sorted(t["yaxis"] for t in welch_ghosts) == ["y", "y2"]
    lower = _decode(next(t for t in welch_ghosts if t["yaxis"] == "y2")["y"]).astype(float)
    assert np.isnan(lower).sum() == 2, "road input, suspension travel, tyre deflection"


def test_ka_moves_the_modified_bode_curves_only() -> None:
    base = compute_frequency(Scenario(controller="passive"))
    soft = compute_frequency(Scenario(controller="passive", params=SuspensionParams(ka=5e4)))
    assert base.bode_key != soft.bode_key and base.psd_key != soft.psd_key
    np.testing.assert_array_equal(base.paper.response.h1, soft.paper.response.h1)
    assert not np.allclose(base.modified.response.h1, soft.modified.response.h1)


def test_readout_names_each_models_ri_and_why_they_differ(passive) -> None:
    freq, time = passive
    facts = model_facts()
    text = metrics_markdown(freq, time, facts)
    assert f"**{freq.paper.ride_index_m_s2:.3g}**" in text  # Section 2, analytic
    assert f"**{freq.modified.ride_index_m_s2:.3g}**" in text  # modified, E = 0
    simulated = time.runs["passive"].metrics.ride_index_m_s2
    assert f"{simulated / freq.modified.ride_index_m_s2 - 1:+.1%}" in text
    assert f"{facts.back_emf_excess:+.1%}" in text and "back-EMF" in text
    assert (
        "metrics after 1 s; time step 0.2 ms, each law's default: the road's finest feature, if "
        f"any, passes in ≥ {MIN_STEPS_PER_FEATURE} steps" in text
    )
    assert "Finer time step" not in text


def test_readout_says_when_the_resolution_rule_refined_the_step() -> None:
    """A 0.1 m bump at 150 km/h passes in 2.4 ms: 20 steps need 0.12 ms, not the default
    0.2 ms; the header says the step was refined and the caution below says why."""
    params = SuspensionParams(speed=150 / 3.6)
    scenario = Scenario(params, "passive", "bump:length=0.1", duration_s=2.0)
    step = scenario.time_step()
    assert step.note is not None and step.time_step_s < step.default_step_s
    time = compute_time(scenario, selected_only=True)
    assert time is not None and time.resolution_notes == (step.note,)
    text = metrics_markdown(None, time)
    shown = f"{step.time_step_s * 1e3:.3g}"
    assert shown == "0.12"
    assert f"; time step {shown} ms, refined by the resolution rule (see below)):" in text
    assert "each law's default" not in text
    assert "**⚠ Finer time step (resolution rule, docs/model.md §3):** " + step.note in text


def test_about_states_what_the_model_computes() -> None:
    f = model_facts()
    text = about_markdown(f)
    assert f"R = {f.r_best_ohm:.2g} Ω" in text
    assert f"{f.li_matters_above_h * 1e3:.3g} mH" in text
    assert f"{f.ka_paper_ri_m_s2:.3g} → {f.ka_soft_ri_m_s2:.3g} m/s²" in text
    # directions come from the numbers: the measured case (softer k_a raises both)
    assert f.ka_soft_ri_m_s2 > f.ka_paper_ri_m_s2 and "raises the simulated PEMSS RI" in text
    assert f.ka_soft_energy_j > f.ka_paper_energy_j and "raises the harvest" in text
    assert "Φ|ż_sE| ≥ E **and** i·sgn(ż_sE) ≥ 0" in text and "E\\nnever decreases" not in text
    assert "blocks reverse current" not in text and "tens of mH" not in text
    rows = {line.split("|")[1].strip(): line.split("|")[3] for line in text.splitlines()
            if line.startswith("| α") or line.startswith("| R_c")}  # fmt: skip
    alpha, r_c = rows["α [–]"], rows["R_c [Ω]"]  # which laws use them: the paper's laws first
    assert alpha.strip().startswith("SAEMSS-A") and alpha.strip().endswith("only")
    assert "SAEMSS-B" in r_c and r_c.strip().endswith("only")
    assert "PEMSS" not in alpha + r_c and "SAEMSS-B" not in alpha and "SAEMSS-A" not in r_c
    assert "being computed" in about_markdown(None)


@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_spring_tube_is_round_at_rest_and_closed_around_its_centre_line(direction) -> None:
    centre = helix_points(coils=5, radius=0.045, direction=direction)
    rest, wire, sides = 0.3, 0.006, 6
    verts, faces = helix_tube(centre, wire_radius=wire, rest_length=rest, sides=sides)
    assert verts.shape == (centre.shape[0] * sides, 3)
    assert faces.min() == 0 and faces.max() == verts.shape[0] - 1
    shown = verts.astype(float) * [1.0, 1.0, rest]  # the node's z scale at rest
    axis = np.repeat(centre * [1.0, 1.0, rest], sides, axis=0)
    np.testing.assert_allclose(np.linalg.norm(shown - axis, axis=1), wire, rtol=1e-4)
    assert np.sign(centre[-1, 2]) == direction and abs(centre[-1, 2]) == 1.0


@pytest.mark.parametrize("half_width", [ROAD_HALF_WIDTH, PINNED_ROAD_HALF_WIDTH])
def test_road_surface_follows_the_profile_over_its_width(passive, half_width) -> None:
    """The road surface spans the lead-in, the profile and the lead-out, ``2 * half_width``
    wide, at z_g of every sample; its stripes lie on it every 2 m."""
    time = passive[1]
    run, speed = time.run, time.speed_m_s
    surface, wall, stripes = road_geometry(run, speed, half_width)
    x = speed * run.series.time_s
    verts = surface[0].astype(float)
    assert verts[:, 0].min() == pytest.approx(-LEAD_M)
    assert verts[:, 0].max() == pytest.approx(x[-1] + LEAD_M)
    np.testing.assert_allclose(np.abs(verts[:, 1]), half_width, rtol=1e-6)
    inside = (verts[:, 0] >= 0.0) & (verts[:, 0] <= x[-1])
    np.testing.assert_allclose(
        verts[inside, 2], np.interp(verts[inside, 0], x, run.series.zg_m), atol=1e-6
    )
    corners = stripes[0].astype(float)
    assert np.all(np.abs(corners[:, 1]) < half_width)
    np.testing.assert_allclose(np.diff(corners[::4, 0]), 2.0, atol=1e-4)
    for verts_, faces in (surface, wall, stripes):
        assert faces.min() == 0 and faces.max() == verts_.shape[0] - 1


@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_zigzag_spring_spans_its_length_within_its_radius(direction) -> None:
    radius, width, coils = 0.045, 0.012, 5
    verts, faces = zigzag_ribbon(coils=coils, radius=radius, width=width, direction=direction)
    assert faces.max() == verts.shape[0] - 1 and faces.shape[0] == 2 * (verts.shape[0] - 2)
    front, back = np.split(faces, 2)
    np.testing.assert_array_equal(back, front[:, ::-1])  # seen from both sides, one pass
    lower, upper = verts[0::2].astype(float), verts[1::2].astype(float)
    np.testing.assert_allclose(upper[:, 0] - lower[:, 0], width, rtol=1e-5)  # constant width
    centre = (lower + upper) / 2
    assert np.max(np.abs(centre[:, 0])) == pytest.approx(radius, rel=1e-5)
    assert centre[0, 2] == 0.0 and centre[-1, 2] == pytest.approx(direction)
    assert np.all(np.diff(centre[:, 2]) * direction > 0)  # climbs steadily along the spring
    turns = np.sum(np.diff(np.sign(np.diff(centre[1:-1, 0]))) != 0)
    assert turns == 2 * coils - 1  # 2·coils strokes between the two ends on the axis


def test_welch_road_input_follows_the_analytic_road_psd(hybrid) -> None:
    """The simulated road input's Welch PSD (per rad/s, as plotted) agrees with Eq. 11."""
    freq, time = hybrid
    spec = psd_figure(freq, time).spec
    road = next(t for t in _traces(spec, "Welch of") if t["yaxis"] == "y2")
    fw, gw = (_decode(road[k]).astype(float) for k in ("x", "y"))
    fa = freq.paper.freq_hz
    ga = np.interp(np.log(fw), np.log(fa), np.log(freq.paper.road_psd))
    band = (fw > 0.5) & (fw < 20.0)
    ratio = np.median(gw[band] / np.exp(ga[band]))
    assert 0.7 < ratio < 1.4, f"Welch / Eq. 11 = {ratio:.3f}"
