"""The About tab's note on the paper's Eq. 19 misprint (app/dashboard/sidetabs/about.py,
model/paper/misprint.py): its numbers are the model's — the RI of Eq. 19 as printed, of the
physical skyhook and of the passive EMD on ISO C at 72 km/h, simulated here on a few seeds
with the Paper tab's own runner and again directly with :class:`model.scenario.Scenario` —
and the note follows the Paper tab's data (waiting, ready, none)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from app.dashboard.sidetabs.about import NO_PAPER, PAPER_PENDING, MisprintNote, misprint_markdown
from model.paper.claims_time import time_claims
from model.paper.experiments import Table, time_comparison
from model.paper.misprint import eq19_effect
from model.paper.plan import plan
from model.params import SuspensionParams
from model.scenario import Scenario

SEEDS = (0, 1, 2)
PLAN = dataclasses.replace(plan(), seeds=SEEDS, time_speeds_m_s=(20.0,))


@pytest.fixture(scope="module")
def runs() -> Table:
    """The Paper tab's runs table, at 72 km/h on three roads only."""
    return time_comparison(PLAN, workers=2)[0]


def _direct_ri(controller: str, **changes: float) -> list[float]:
    """RI of ``controller`` on every seed, simulated here without the paper's runner."""
    params = SuspensionParams().replace(speed=20.0, **changes)
    out = []
    for seed in SEEDS:
        s = Scenario(params, controller, "C", seed, PLAN.duration_s, settle_s=PLAN.settle_s)
        out.append(s.metrics(s.simulate()).ride_index_m_s2)
    return out


def test_the_notes_numbers_are_the_models(runs: Table) -> None:
    effect = eq19_effect(runs)
    assert (effect.road, effect.speed_m_s, effect.seeds) == ("C", 20.0, SEEDS)
    printed, physical = _direct_ri("skyhook"), _direct_ri("skyhook-physical")
    passive = _direct_ri("passive", R=5.5)
    for interval, values in ((effect.printed, printed), (effect.physical, physical),
                             (effect.passive, passive)):  # fmt: skip
        assert interval.estimate == pytest.approx(np.mean(values), rel=1e-9)
        assert interval.n == len(SEEDS) and interval.low < interval.estimate < interval.high
    vs_printed = math.expm1(np.mean(np.log(np.array(physical) / printed)))
    vs_passive = math.expm1(np.mean(np.log(np.array(physical) / passive)))
    assert effect.physical_vs_printed.estimate == pytest.approx(vs_printed, rel=1e-9)
    assert effect.physical_vs_passive.estimate == pytest.approx(vs_passive, rel=1e-9)
    text = misprint_markdown(effect)
    assert "R = R_c ż_su/ż_s" in text and "R = R_c ż_s/ż_su" in text
    for value in (printed, physical, passive):
        assert f"{np.mean(value):.4g} [" in text
    assert f"{vs_printed:+.1%} [" in text and f"{vs_passive:+.1%} [" in text
    assert "ISO C roads at 72 km/h, 3 road seeds" in text
    (c7,) = [c for c in time_claims(runs) if c.key == "C7"]
    verdicts = {p.part: p.verdict for p in c7.parts}
    with_claims = misprint_markdown(effect, [c7])
    assert (
        f"**{verdicts['RI']}** against Eq. 19 as printed, "
        f"**{verdicts['RI (physical skyhook)']}** against the physical law"
    ) in with_claims


class _Handle:
    content = ""


@dataclasses.dataclass
class _Results:
    tables: dict[str, Table]
    claims: tuple[Any, ...] = ()


class _Paper:
    """The part of :class:`app.paper.data.PaperData` the note uses."""

    def __init__(self) -> None:
        self.results: _Results | None = None
        self.error: str | None = None
        self.listeners: list[Callable[[], None]] = []

    def subscribe(self, callback: Callable[[], None]) -> Callable[[], None]:
        self.listeners.append(callback)
        return lambda: self.listeners.remove(callback)

    def get(self) -> _Results | None:
        return self.results


def test_the_note_follows_the_paper_tabs_data(runs: Table) -> None:
    handle, paper = _Handle(), _Paper()
    handle.content = misprint_markdown(None)  # as the layout builds it
    note = MisprintNote(handle, paper)  # type: ignore[arg-type]
    assert PAPER_PENDING in handle.content and "misprint" in handle.content
    paper.results = _Results({"runs": runs})
    paper.listeners[0]()  # the data are ready
    assert handle.content == misprint_markdown(eq19_effect(runs))
    note.close()
    assert not paper.listeners
    alone = _Handle()
    MisprintNote(alone, None)  # type: ignore[arg-type]
    assert NO_PAPER in alone.content
