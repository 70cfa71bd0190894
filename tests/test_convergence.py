"""``emd-lab sim --verify`` and the dashboard's caution: metrics rerun at half the step, for every
resistance law."""

from __future__ import annotations

import json

import pytest

from app.cli.main import main
from app.dashboard.compute.pipeline import TimeCache, compute_time, verify_time
from app.dashboard.figures.readout import metrics_markdown
from model.params import SuspensionParams
from model.scenario import Scenario
from model.timedomain.controllers import CONTROLLER_NAMES
from model.timedomain.convergence import (
    CAUTION_LIMIT,
    CHECKED_METRICS,
    relative_differences,
    verify,
)

# The closed loop of the notes without a converged answer (hybrid α = 0.6, R_min 0.6 Ω,
# R_max 20 Ω, L_i = 20 mH, ISO C at 30 m/s).
HARD = ["--controller", "hybrid", "--set", "alpha=0.6", "--set", "R_min=0.6", "--set",
        "R_max=20", "--set", "Li=0.02", "--speed", "30", "--road", "C"]  # fmt: skip


def _sim_json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict:
    assert main(["sim", "--json", *argv]) == 0
    return json.loads(capsys.readouterr().out)


def test_verify_adds_the_relative_change_of_every_metric(capsys) -> None:
    data = _sim_json(capsys, "--verify", "--controller", "skyhook", "--duration", "4")
    conv = data["convergence"]
    assert set(conv) == set(CHECKED_METRICS)
    assert all(0.0 <= v < CAUTION_LIMIT for v in conv.values()), conv  # an ordinary run
    # the main numbers are those of the run at the default step, unchanged by --verify
    plain = _sim_json(capsys, "--controller", "skyhook", "--duration", "4")
    assert {k: v for k, v in data.items() if k not in ("convergence", "integrator")} == plain
    # and the change is that of an independent rerun at half the step
    s = Scenario(controller="skyhook", duration_s=4.0)
    full, half = s.simulate(), s.simulate(time_step_s=data["time_step_s"] / 2)
    expected = relative_differences(s.metrics(full), s.metrics(half))
    assert conv == pytest.approx(expected, rel=1e-9, abs=1e-15)


def test_relative_differences_by_hand() -> None:
    s = Scenario(duration_s=2.0)
    m = s.metrics(s.simulate())
    other = type(m)(**{**m.as_dict(), "max_tyre_deflection_m": m.max_tyre_deflection_m * 1.2})
    diff = relative_differences(m, other)
    assert diff["max_tyre_deflection_m"] == pytest.approx(0.2 / 1.2)
    assert all(v == 0.0 for k, v in diff.items() if k != "max_tyre_deflection_m")


def test_text_report_says_converged_or_caution(capsys) -> None:
    assert main(["sim", "--verify", "--duration", "3"]) == 0
    assert "at half the step" in capsys.readouterr().out


def test_dashboard_cautions_a_strategy_whose_metrics_move(capsys) -> None:
    s = Scenario(controller="hybrid", duration_s=3.0)
    time = compute_time(s)
    assert time is not None
    checks = verify_time(s, time, TimeCache())
    assert checks is not None and set(checks) == {"passive", "hybrid", "skyhook"}
    text = metrics_markdown(None, time, checks=checks)
    assert "at half the step" in text and "✓ < 1%" in text and "no converged answer" not in text
    bad = {**checks, "hybrid": {**checks["hybrid"], "max_tyre_deflection_m": 0.12}}
    text = metrics_markdown(None, time, checks=bad)
    assert "⚠ MTD 12.0%" in text and "SAEMSS-A has no converged answer here" in text
    assert "…" in metrics_markdown(None, time)  # until the check is computed


def test_verify_of_a_run_at_the_smallest_step_is_a_clear_error() -> None:
    s = Scenario(duration_s=1.0, settle_s=0.0)
    result = s.simulate(time_step_s=1e-5)
    with pytest.raises(ValueError, match=r"--verify cannot rerun at half the time step: 5e-06 s "
                       r"is below the smallest time step 1e-05 s"):  # fmt: skip
        verify(s, result)


# A loop without a converged answer: with a tiny capacitor the circuit slides along
# Φ|ż_sE| = E (a Filippov sliding mode the two-mode model only approximates, its switches held
# where they pile up) while ADD slides along z̈_s = 0: the harvested energy moves by tens of per
# cent when the step is halved (44 % on ISO C seed 0 at 30 m/s, 10 s). On the v3 roads the
# circuit's sliding alone (c_cap = 10⁻⁴ F, Eq. 19 at 30 m/s, the former case here) converges.
SLIDING = ["--controller", "add", "--set", "c_cap=3e-5", "--road", "C", "--speed", "30"]


def test_a_loop_without_a_converged_answer_is_flagged(capsys) -> None:
    conv = _sim_json(capsys, "--verify", *SLIDING)["convergence"]
    assert max(conv.values()) > 10 * CAUTION_LIMIT, conv
    assert main(["sim", "--verify", *SLIDING]) == 0
    assert "CAUTION: no converged answer" in capsys.readouterr().out
    params = SuspensionParams(c_cap=3e-5, speed=30.0)
    s = Scenario(params=params, controller="add", road="C")
    time = compute_time(s)
    assert time is not None
    checks = verify_time(s, time, TimeCache())
    assert checks is not None
    assert "ADD has no converged answer here" in metrics_markdown(None, time, checks=checks)


def test_the_notes_hard_case_converges_with_located_switches(capsys) -> None:
    """The notes' case (b) had no converged answer with switches held to the step grid; with
    every switch located inside the step its metrics hold to well under 1 % (docs/model.md §3)."""
    conv = _sim_json(capsys, "--verify", *HARD)["convergence"]
    assert max(conv.values()) < CAUTION_LIMIT, conv


@pytest.mark.parametrize("controller", CONTROLLER_NAMES)
@pytest.mark.parametrize(
    ("road", "speed_m_s", "seed"), [("C", 10.0, 1), ("C", 20.0, 2), ("D", 30.0, 3)]
)
def test_every_law_converges_on_ordinary_roads(
    controller: str, road: str, speed_m_s: float, seed: int
) -> None:
    """--verify's check for every law (the paper's and those of docs/model.md §3c): on ISO roads at
    10–30 m/s with the paper's parameters no metric moves by 1 % at half the step."""
    s = Scenario(
        params=SuspensionParams(speed=speed_m_s),
        controller=controller,
        road=road,
        seed=seed,
        duration_s=4.0,
    )
    result = s.simulate()
    changes = verify(s, result)
    assert max(changes.values()) < CAUTION_LIMIT, changes
    assert result.integrator is not None and result.integrator.held_steps == 0
