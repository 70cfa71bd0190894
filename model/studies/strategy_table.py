"""The strategy table (docs/model.md §6): every strategy and the passive EMD over R, for one road
class and speed, on the same road seeds.

Entries, in this order (each an ``emd-lab sim --controller NAME [--set KEY=VALUE]`` run over
the table's base parameters):

* ``passive`` — the PEMSS at the paper's R = :data:`PAPER_R_OHM` Ω (``--set R=5.5``, whatever
  the base R);
* ``hybrid:alpha=A`` for A in :data:`HYBRID_ALPHAS` — the on-off hybrid law at α = A
  (``--controller hybrid --set alpha=A``; α = 0 is groundhook, α = 1 two-state skyhook);
* every other law of :data:`~model.timedomain.controllers.CONTROLLER_NAMES` under its own
  name, with the base parameters (its R_min, R_max, R_c, …);
* the passive curve ``passive:R=…`` — the PEMSS at ``passive_points`` log-spaced resistances
  over :data:`PASSIVE_CURVE_R_OHM` (the dashboard's R slider), the envelope a semi-active law
  must beat in the comfort/road-holding plane.

The table is a study over these fixed designs: each entry is a
:class:`~model.studies.definition.Design` (:class:`TableEntry`, with its name and settings), the
entries run on the same road seeds (:func:`~model.studies.sampling.road_seeds` of the root
seed, as studies derive them: common random numbers), and :func:`model.studies.results.summarise`
gives its :class:`~model.studies.results.StudyResult` — per metric the mean and the 95 %
Student-t interval over the seeds (:func:`model.studies.intervals.t_interval`), as for any
study; the table has no objectives, hence no Pareto set. The ISO
synthesis keeps the amplitudes fixed and draws only phases: the intervals are over road
realisations of exactly that spectrum. The model is homogeneous in road amplitude, so the
ranking of the entries is the same on every ISO class (docs/model.md §3).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from model.params import SuspensionParams
from model.scenario import Scenario, ScenarioError
from model.studies.definition import Design, check_duration
from model.studies.inputs import (
    DEFAULT_PASSIVE_POINTS,
    DEFAULT_TABLE_DURATION_S,
    HYBRID_ALPHAS,
    MAX_PASSIVE_POINTS,
    MAX_SEEDS,
    MIN_PASSIVE_POINTS,
    MIN_TABLE_SEEDS,
    PAPER_R_OHM,
    PASSIVE_CURVE_R_OHM,
    StudyError,
    check_count,
    synthesised_road,
)
from model.studies.intervals import interval_note
from model.studies.objectives import Objective
from model.studies.results import StudyResult, json_number, metric_columns, runs_table
from model.studies.runs import RunSpec, plan_runs
from model.studies.sampling import road_seeds
from model.studies.size import StudySize
from model.timedomain.controllers import CONTROLLER_LABELS, CONTROLLER_NAMES, PAPER_LAWS
from model.timedomain.metrics import METRIC_KEYS

__all__ = [
    "STRATEGY",
    "PASSIVE_CURVE",
    "passive_curve_r_ohm",
    "TableEntry",
    "StrategyTable",
    "TableResult",
    "TABLE_FORMAT",
    "JSON_NAMES",
    "entries_table",
    "table_runs",
    "table_document",
]

TABLE_FORMAT = "emd-suspension-lab/strategy-table"
STRATEGY = "strategy"
PASSIVE_CURVE = "passive-curve"


@dataclass(frozen=True, kw_only=True)
class TableEntry(Design):
    """One entry of the table: a design of the table's study, a law with its settings.

    Attributes
    ----------
    index : int
        Entry id (row of ``strategies.csv``; the ``design`` of its runs).
    strategy : str
        The law (``emd-lab sim --controller``; also :attr:`controller`).
    road : str
        The table's road.
    params : SuspensionParams
        Every parameter of the entry.
    name : str
        ``"passive"``, ``"hybrid:alpha=0.2"``, ``"skyhook"``, ``"passive:R=0.5"``, …
    kind : str
        :data:`STRATEGY` or :data:`PASSIVE_CURVE`.
    settings : tuple of (str, float)
        The parameters set over the base (``emd-lab sim --set NAME=VALUE``) [SI].
    """

    params: SuspensionParams  # never None: every entry is valid with the table's base
    name: str
    kind: str
    settings: tuple[tuple[str, float], ...]

    @property
    def controller(self) -> str:
        """The law (``emd-lab sim --controller``)."""
        return self.strategy

    @property
    def label(self) -> str:
        """What the entry is, e.g. ``"SAEMSS-A on-off hybrid, α = 0.2"``."""
        shown = {"alpha": "α", "R": "R"}
        units = {"R": " Ω"}
        extra = [f"{shown.get(k, k)} = {v:.4g}{units.get(k, '')}" for k, v in self.settings]
        return ", ".join([CONTROLLER_LABELS[self.controller], *extra])

    @property
    def in_paper(self) -> bool:
        """Whether the entry's law is one of the paper's (docs/model.md §3; else §3c)."""
        return PAPER_LAWS[self.controller]

    def sim_args(self) -> list[str]:
        """The ``emd-lab sim`` options of the entry (besides the base, road, seed, duration)."""
        args = ["--controller", self.controller]
        for key, value in self.settings:
            args += ["--set", f"{key}={value!r}"]
        return args


def passive_curve_r_ohm(points: int) -> NDArray[np.float64]:
    """The ``points`` R values of the passive curve [Ω]: log-spaced over
    :data:`PASSIVE_CURVE_R_OHM`, both ends included."""
    return np.geomspace(*PASSIVE_CURVE_R_OHM, points)


_EntrySpec = tuple[str, str, str, tuple[tuple[str, float], ...]]


def _entry_specs(points: int) -> list[_EntrySpec]:
    """(name, kind, controller, settings) of every entry, in table order."""
    specs: list[_EntrySpec] = [("passive", STRATEGY, "passive", (("R", PAPER_R_OHM),))]
    specs += [(f"hybrid:alpha={a:g}", STRATEGY, "hybrid", (("alpha", a),)) for a in HYBRID_ALPHAS]
    specs += [(n, STRATEGY, n, ()) for n in CONTROLLER_NAMES if n not in ("passive", "hybrid")]
    grid = passive_curve_r_ohm(points)
    specs += [(f"passive:R={r:.4g}", PASSIVE_CURVE, "passive", (("R", float(r)),)) for r in grid]
    return specs


@dataclass(frozen=True)
class StrategyTable:
    """The definition of a strategy table (SI units): a study over the fixed designs of
    :meth:`entries`.

    Attributes
    ----------
    road : str
        A synthesised road class (``"smooth-highway"``, ``"A"`` … ``"H"``).
    base : SuspensionParams
        The parameters every entry starts from; ``base.speed`` is the vehicle speed [m/s].
    duration_s : float
        Simulated time of every run [s] (≥ 1.5 s: the metrics start after 1 s).
    n_seeds : int
        Road seeds (:data:`MIN_TABLE_SEEDS` … :data:`~model.studies.definition.MAX_SEEDS`).
    root_seed : int
        Seed the road seeds derive from, ≥ 0.
    passive_points : int
        R values of the passive curve (:data:`MIN_PASSIVE_POINTS` …
        :data:`MAX_PASSIVE_POINTS`).

    Raises
    ------
    StudyError
        For a bad entry or a table above the size limits of :mod:`model.studies.size`; the
        message names it and what is allowed.
    """

    road: str = "C"
    base: SuspensionParams = field(default_factory=SuspensionParams)
    duration_s: float = DEFAULT_TABLE_DURATION_S
    n_seeds: int = 10
    root_seed: int = 0
    passive_points: int = DEFAULT_PASSIVE_POINTS
    _entries: tuple[TableEntry, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.base, SuspensionParams):
            raise StudyError("base must be a SuspensionParams")
        object.__setattr__(self, "road", synthesised_road(self.road))
        object.__setattr__(self, "duration_s", check_duration(self.duration_s))
        check_count(self.n_seeds, "seeds", MIN_TABLE_SEEDS, MAX_SEEDS)
        check_count(self.root_seed, "root seed", 0, 2**63 - 1)
        check_count(self.passive_points, "passive points", MIN_PASSIVE_POINTS, MAX_PASSIVE_POINTS)
        if self.size().refusal:
            raise StudyError(self.size().refusal)
        object.__setattr__(self, "_entries", self._make_entries())
        for entry in self._entries:  # every law and setting valid with this base
            try:
                Scenario(entry.params, entry.controller, self.road, 0, self.duration_s)
            except ScenarioError as exc:
                raise StudyError(f"entry {entry.name}: {exc}") from None

    def _make_entries(self) -> tuple[TableEntry, ...]:
        out = []
        for k, (name, kind, controller, settings) in enumerate(_entry_specs(self.passive_points)):
            try:
                params = self.base.replace(**dict(settings))
            except ValueError as exc:  # e.g. R_c outside R_min … R_max for the laws using it
                raise StudyError(f"entry {name}: {exc}") from None
            out.append(
                TableEntry(index=k, strategy=controller, road=self.road, values=(), params=params,
                           name=name, kind=kind, settings=settings)
            )  # fmt: skip
        return tuple(out)

    def entries(self) -> tuple[TableEntry, ...]:
        """Every entry, in table order (see the module docstring)."""
        return self._entries

    def designs(self) -> tuple[Design, ...]:
        """The table's designs: its entries."""
        return self._entries

    def rows(self, kind: str) -> tuple[int, ...]:
        """Rows of the entries of ``kind`` (:data:`STRATEGY` or :data:`PASSIVE_CURVE`)."""
        return tuple(k for k, e in enumerate(self._entries) if e.kind == kind)

    @property
    def objectives(self) -> tuple[Objective, ...]:
        """None: the table has no Pareto set (its picture shows the plane)."""
        return ()

    def road_seeds(self) -> tuple[int, ...]:
        """The road seeds every entry runs on."""
        return road_seeds(self.root_seed, self.n_seeds)

    def interval_note(self) -> str:
        """What the intervals are."""
        return (
            f"{interval_note(self.n_seeds)} (realisations of one road spectrum: random phases, "
            "fixed amplitudes)"
        )

    def size(self) -> StudySize:
        """Entries × seeds × duration."""
        n = len(_entry_specs(self.passive_points))
        return StudySize(n, self.n_seeds, self.duration_s)

    def runs(self) -> tuple[RunSpec, ...]:
        """Every entry on every road seed, entry by entry (the order of ``runs.csv``)."""
        return plan_runs(self._entries, self.road_seeds())


TableResult = StudyResult[StrategyTable]
"""What a strategy table computed: the result of a study over its entries."""

JSON_NAMES: dict[str, str] = {"ride_index_m_s2": "ri_m_s2"}
"""Metric key → its name in the table's JSON, where it differs (every other key as it is)."""


def entries_table(result: TableResult) -> dict[str, list[Any]]:
    """The table (``strategies.csv``): a row per entry with ``entry``, ``name``, ``kind``,
    ``controller``, ``label``, ``in_paper``, ``settings`` (the ``--set`` items), ``R_ohm``
    (passive entries), then :func:`~model.studies.results.metric_columns` (``valid``,
    ``reason``, ``<key>_mean``/``_lo``/``_hi`` of every metric; None without results)."""
    entries = result.study.entries()
    table: dict[str, list[Any]] = {
        "entry": [e.index for e in entries],
        "name": [e.name for e in entries],
        "kind": [e.kind for e in entries],
        "controller": [e.controller for e in entries],
        "label": [e.label for e in entries],
        "in_paper": [e.in_paper for e in entries],
        "settings": [" ".join(f"{k}={v!r}" for k, v in e.settings) for e in entries],
        "R_ohm": [e.params.R if e.controller == "passive" else None for e in entries],
    }
    table.update(metric_columns(result))
    return table


def table_runs(result: TableResult) -> dict[str, list[Any]]:
    """The runs (``runs.csv``): a row per finished run with ``entry``, ``name``, then the
    columns of :func:`model.studies.results.runs_table` (an ``emd-lab sim`` command each)."""
    names = [e.name for e in result.study.entries()]
    first: dict[str, Callable[[RunSpec], Any]] = {
        "entry": lambda s: s.design,
        "name": lambda s: names[s.design],
    }
    return runs_table(result.runs, result.outcomes, first)


def _entry_document(result: TableResult, k: int) -> dict[str, Any]:
    entry = result.study.entries()[k]
    out: dict[str, Any] = {
        "name": entry.name,
        "label": entry.label,
        "controller": entry.controller,
        "in_paper": entry.in_paper,
        "set": dict(entry.settings),
        "sim_args": entry.sim_args(),
        "error": result.reasons[k] or None,
    }
    if entry.kind == PASSIVE_CURVE:
        out["R_ohm"] = entry.params.R
    for m, key in enumerate(METRIC_KEYS):
        mean, lo, hi = (json_number(x[k, m]) for x in (result.mean, result.lo, result.hi))
        ci = None if lo is None or hi is None else [lo, hi]
        out[JSON_NAMES.get(key, key)] = {"mean": mean, "ci95": ci}
    return out


def table_document(result: TableResult) -> dict[str, Any]:
    """The table as a JSON-able dict (SI units; no NaN: a missing number is None):
    its definition, ``strategies`` and ``passive_curve``, each entry with its name, law,
    settings, ``emd-lab sim`` options and per metric ``{"mean", "ci95": [lo, hi]}``."""
    t = result.study
    return {
        "format": TABLE_FORMAT,
        "version": 1,
        "road": t.road,
        "speed_m_s": t.base.speed,
        "duration_s": t.duration_s,
        "settle_s": Scenario(t.base, "passive", t.road, 0, t.duration_s).settle,
        "n_seeds": t.n_seeds,
        "root_seed": t.root_seed,
        "road_seeds": list(t.road_seeds()),
        "interval": result.interval_note(),
        "base": t.base.as_dict(),
        "strategies": [_entry_document(result, k) for k in t.rows(STRATEGY)],
        "passive_curve": [_entry_document(result, k) for k in t.rows(PASSIVE_CURVE)],
    }
