"""Dashboard figures and scene geometry without a browser: what the PSD plot and the spring
meshes hold, checked against the model's numbers and against geometry."""

from __future__ import annotations

import base64

import numpy as np
import pytest

from app.dashboard.figures import psd_figure
from app.dashboard.geometry import helix_points, helix_tube
from app.dashboard.pipeline import compute_frequency, compute_time
from model.scenario import Scenario


def _decode(arr: dict) -> np.ndarray:
    return np.frombuffer(base64.b64decode(arr["bdata"]), dtype=arr["dtype"])


@pytest.fixture(scope="module")
def outputs():
    scenario = Scenario(controller="hybrid", road="smooth-highway", seed=0)
    return compute_frequency(scenario), compute_time(scenario)


def test_psd_figure_holds_the_model_psds_on_two_panels(outputs) -> None:
    freq, time = outputs
    spec = psd_figure(freq, time, gen=7).spec
    layout, data = spec["layout"], spec["data"]
    assert layout["meta"] == {"kind": "psd", "gen": 7}
    analytic = {t["name"]: t for t in data if t["name"].startswith("analytic: ")}
    panel = freq.panel
    expected = {
        "analytic: road input z_g": (panel.road_psd, "y2"),
        "analytic: body acceleration": (panel.psd_body_acceleration, "y"),
        "analytic: suspension travel": (panel.psd_suspension_travel, "y2"),
        "analytic: tyre deflection": (panel.psd_tyre_deflection, "y2"),
    }
    assert set(analytic) == set(expected)
    for name, (values, axis) in expected.items():
        trace = analytic[name]
        assert trace["yaxis"] == axis, name
        np.testing.assert_allclose(_decode(trace["y"]), values, rtol=1e-6)  # float32 on the wire
        lo, hi = layout["yaxis" if axis == "y" else "yaxis2"]["range"]
        assert lo < np.log10(values.min()) and np.log10(values.max()) < hi, name
    welch = [t for t in data if t["name"].startswith("Welch: ")]
    assert len(welch) == 4
    for t in welch:
        assert t["line"]["dash"] == "dot"
        partner = analytic["analytic: " + t["name"].removeprefix("Welch: ")]
        assert t["line"]["color"] == partner["line"]["color"] and t["yaxis"] == partner["yaxis"]
    assert "SAEMSS-A" in layout["title"]["text"]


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


def test_welch_road_input_follows_the_analytic_road_psd(outputs) -> None:
    """The simulated road input's Welch PSD (per rad/s, as plotted) agrees with Eq. 11."""
    freq, time = outputs
    spec = psd_figure(freq, time).spec
    by_name = {t["name"]: t for t in spec["data"]}
    fw = _decode(by_name["Welch: road input z_g"]["x"]).astype(float)
    gw = _decode(by_name["Welch: road input z_g"]["y"]).astype(float)
    fa = freq.panel.freq_hz
    ga = np.interp(np.log(fw), np.log(fa), np.log(freq.panel.road_psd))
    band = (fw > 0.5) & (fw < 20.0)
    ratio = np.median(gw[band] / np.exp(ga[band]))
    assert 0.7 < ratio < 1.4, f"Welch / Eq. 11 = {ratio:.3f}"
