"""The registry of resistance laws (model/timedomain/laws/): every registered law is listed in
every place that offers the laws — the command line, scenario files, studies, the strategy
table, the page's menu and colours, the docs and the accuracy matrix — and what a law says it
reads is what its constants and step depend on.

The reference for "reads" is the law's own constants and step, recomputed with one parameter
moved: a parameter the law claims to ignore must change neither, one it reads must change one
of them (else the claim would grey out a control that works, or keep one that does nothing).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from app.cli.main import build_parser
from app.dashboard.figures.plot_style import STRATEGY_COLORS
from app.dashboard.panels.specs import STRATEGY_OPTIONS
from model.params import SuspensionParams
from model.scenario import Scenario, scenario_from_json, scenario_to_json
from model.studies.definition import Study
from model.studies.inputs import parse_range
from model.studies.strategy_table import StrategyTable
from model.timedomain import controllers
from model.timedomain.laws.registry import LAW_PARAMETERS, LAWS, LawSpec, law_named
from model.timedomain.simulate import default_time_step
from tests import test_switching

REPO = Path(__file__).resolve().parents[1]
NAMES = [law.name for law in LAWS]
PAPER = SuspensionParams()
# A valid other value of each law parameter (R_c stays inside R_min … R_max)
MOVED = {
    "R": 9.0, "alpha": 0.6, "R_c": 2.5, "R_min": 0.8, "R_max": 8.0, "f_cross": 3.0,
    "lqr_q_tyre": 3e5, "lqr_q_travel": 2e4, "lqr_r_force": 3e-6,
}  # fmt: skip


def _subcommand_help(command: str) -> str:
    parser = build_parser()
    for action in parser._actions:
        choices = getattr(action, "choices", None)
        if isinstance(choices, dict) and command in choices:
            # one line; argparse wraps after a hyphen ("skyhook-\nphysical")
            return re.sub(r"-\s+", "-", " ".join(choices[command].format_help().split()))
    raise AssertionError(f"no {command!r} command")


def test_a_laws_kind_is_its_place_and_every_name_label_and_colour_is_its_own() -> None:
    assert [law.kind for law in LAWS] == list(range(len(LAWS)))
    for field in ("name", "label", "short_label", "colour"):
        values = [getattr(law, field) for law in LAWS]
        assert len(set(values)) == len(values), f"{field} repeated: {values}"
    assert [law.name for law in LAWS if law.paper] == ["passive", "hybrid", "skyhook"]
    assert NAMES[:3] == ["passive", "hybrid", "skyhook"], "the paper's three first"
    names = ("PASSIVE", "HYBRID", "SKYHOOK", "SKYHOOK_PHYSICAL", "ADD", "SH_ADD", "LQR")
    assert tuple(getattr(controllers, n) for n in names) == tuple(range(len(LAWS)))


def test_the_law_parameters_are_the_suspensions_and_unknown_names_are_refused() -> None:
    assert set(PAPER.as_dict()) >= LAW_PARAMETERS
    with pytest.raises(ValueError, match=r"unknown controller 'groundhook'; allowed: passive, "):
        law_named("groundhook")
    assert law_named("  SkyHook ") is law_named("skyhook")
    with pytest.raises(ValueError, match="reads unknown parameters"):
        LawSpec("x", 9, "x", "x", frozenset({"ks"}), lambda p: (), "#000000")


@pytest.mark.parametrize("name", NAMES)
def test_what_a_law_reads_is_what_its_constants_and_step_follow(name: str) -> None:
    law = law_named(name)
    base = (
        law.constants(PAPER),
        default_time_step(PAPER, controllers.controller_from_name(name, PAPER)),
    )
    for parameter in sorted(LAW_PARAMETERS):
        moved = PAPER.replace(**{parameter: MOVED[parameter]})
        ctrl = controllers.controller_from_name(name, moved)
        now = (law.constants(moved), default_time_step(moved, ctrl))
        if parameter in law.reads:
            assert now != base, f"{name} reads {parameter}, yet nothing follows it"
        else:
            assert now == base, f"{name} ignores {parameter}, yet {base} → {now}"
    assert controllers.IGNORED_PARAMS[name] == LAW_PARAMETERS - law.reads


@pytest.mark.parametrize("name", NAMES)
def test_every_law_is_offered_wherever_the_laws_are(name: str) -> None:
    law = law_named(name)
    ctrl = controllers.controller_from_name(name, PAPER)
    assert (ctrl.name, ctrl.kind, ctrl.label) == (name, law.kind, law.label)
    assert ctrl.resistance((0.0, 0.0, 0.0, 0.1, 0.0, -0.1, 0.0, 0.0)) > 0.0  # the compiled rule
    assert f"{name} = {law.label}" in _subcommand_help("sim")  # sim --controller
    assert name in _subcommand_help("explore")  # explore --strategy
    scenario = Scenario(PAPER, name, "C", 0, 2.0)
    assert scenario_from_json(scenario_to_json(scenario)).controller == name
    assert json.loads(scenario_to_json(scenario))["controller"] == name
    study = Study((parse_range("R_max=6:8"),), strategies=(name,), duration_s=2.0, samples=2)
    assert study.strategy == name
    assert name in {e.controller for e in StrategyTable(duration_s=2.0, n_seeds=2).entries()}
    assert name in STRATEGY_OPTIONS.values() and STRATEGY_COLORS[name] == law.colour
    assert name in test_switching.CONTROLLERS, "the accuracy matrix"
    assert (
        name in controllers.CONTROLLER_NAMES
        and law.short_label in controllers.CONTROLLER_SHORT_LABELS.values()
    )


@pytest.mark.parametrize("name", NAMES)
def test_every_law_has_its_paragraph_in_the_docs(name: str) -> None:
    model_md = (REPO / "docs" / "model.md").read_text(encoding="utf-8")
    assert f"`{name}`" in model_md, f"docs/model.md does not name `{name}`"
    adding = (REPO / "docs" / "adding-a-law.md").read_text(encoding="utf-8")
    assert re.search(r"model/timedomain/laws/", adding)
