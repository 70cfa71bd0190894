"""The results of a study, whatever its designs: per design the mean and 95 % interval over the
road seeds (:mod:`model.studies.intervals`), the Pareto set over its objectives, and the tables
of its files.

One core for every study: a design study (:class:`~model.studies.definition.Study`, sampled or
searched designs) and the strategy table (:class:`~model.studies.strategy_table.StrategyTable`,
a study over a fixed set of designs) are both a :class:`DesignSet` — designs, each run on the
same road seeds for the same duration — and :func:`summarise` gives either a
:class:`StudyResult`. A design is *complete* when every one of its runs has finished; it has
results when every run succeeded. The Pareto set (:func:`model.studies.pareto.pareto_mask`) is
taken over the per-design means of the objectives, among the designs with results; invalid,
failed and unfinished designs are never in it, and a set without objectives has none.

Tables are plain ``{column: list}`` dicts in a fixed order (designs by id, runs by id), so the
files they are written to do not depend on the order the runs finished in.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Generic, Protocol, TypeVar

import numpy as np
from numpy.typing import NDArray

from model.params import SuspensionParams
from model.studies.definition import Design, Study
from model.studies.intervals import t_interval
from model.studies.objectives import Objective
from model.studies.pareto import pareto_mask
from model.studies.runs import RunOutcome, RunSpec
from model.timedomain.metrics import METRIC_KEYS

__all__ = [
    "PENDING",
    "DesignSet",
    "StudyResult",
    "summarise",
    "seed_summary",
    "json_number",
    "metric_columns",
    "design_table",
    "run_table",
    "runs_table",
]

PENDING = "pending: not every run has finished"
"""The reason shown for a design whose runs are not all done."""


class DesignSet(Protocol):
    """What a result summarises: designs run on the same road seeds (a study, a table)."""

    @property
    def n_seeds(self) -> int:
        """Road seeds every design runs on."""

    @property
    def duration_s(self) -> float:
        """Simulated time of every run [s]."""

    @property
    def objectives(self) -> tuple[Objective, ...]:
        """What the Pareto set is taken over (none: no Pareto set)."""

    def road_seeds(self) -> tuple[int, ...]:
        """The road seeds, in order."""

    def designs(self) -> tuple[Design, ...]:
        """Every design, ids 0, 1, …"""

    def interval_note(self) -> str:
        """What the intervals are."""


S = TypeVar("S", bound=DesignSet, covariant=True)
D = TypeVar("D", bound=DesignSet)


@dataclass(frozen=True)
class StudyResult(Generic[S]):
    """Everything a study computed (SI units).

    Attributes
    ----------
    study : DesignSet
        What was run: a :class:`~model.studies.definition.Study` or a strategy table.
    designs : tuple of Design
        Every design, by id (invalid ones included).
    runs : tuple of RunSpec
        Every run, by id.
    outcomes : tuple of (RunOutcome or None)
        By run id; None for a run not finished yet.
    mean, lo, hi : ndarray, shape (n_designs, n_metrics)
        Per design and metric (:data:`METRIC_KEYS` order): mean and 95 % interval over the
        seeds; NaN for a design without results.
    reasons : tuple of str
        Per design, why it has no results ("" when it has): invalid parameters, a failed run
        or :data:`PENDING`.
    pareto : ndarray of bool, shape (n_designs,)
        Membership of the Pareto set over the study's objectives.
    """

    study: S
    designs: tuple[Design, ...]
    runs: tuple[RunSpec, ...]
    outcomes: tuple[RunOutcome | None, ...]
    mean: NDArray[np.float64]
    lo: NDArray[np.float64]
    hi: NDArray[np.float64]
    reasons: tuple[str, ...]
    pareto: NDArray[np.bool_]

    @property
    def n_done(self) -> int:
        """Runs finished so far."""
        return sum(o is not None for o in self.outcomes)

    @property
    def complete(self) -> bool:
        """True when every run has finished."""
        return self.n_done == len(self.runs)

    @property
    def has_result(self) -> NDArray[np.bool_]:
        """Per design: True when every run of it succeeded."""
        return np.array([not r for r in self.reasons], dtype=bool)

    @property
    def pareto_ids(self) -> tuple[int, ...]:
        """Ids of the designs in the Pareto set."""
        return tuple(int(self.designs[i].index) for i in np.flatnonzero(self.pareto))

    def metric(self, key: str) -> NDArray[np.float64]:
        """Per-design mean of metric ``key`` (NaN without results)."""
        return self.mean[:, METRIC_KEYS.index(key)]

    def interval(self, key: str) -> tuple[NDArray[np.float64], ...]:
        """Per design: mean, lo and hi of metric ``key`` (NaN without results)."""
        m = METRIC_KEYS.index(key)
        return self.mean[:, m], self.lo[:, m], self.hi[:, m]

    def interval_note(self) -> str:
        """What the intervals are (the study's words)."""
        return self.study.interval_note()

    def objective_values(self) -> NDArray[np.float64]:
        """Per-design means of the objectives, one column each (NaN without results)."""
        columns = [self.metric(o.key) for o in self.study.objectives]
        return np.column_stack(columns) if columns else np.empty((len(self.designs), 0))


def summarise(
    study: D,
    designs: Sequence[Design],
    runs: Sequence[RunSpec],
    outcomes: Mapping[int, RunOutcome],
) -> StudyResult[D]:
    """Aggregate the outcomes so far (by run id) into a :class:`StudyResult`.

    ``runs`` must hold each valid design's runs on every one of the study's seeds.
    """
    row_of = {d.index: k for k, d in enumerate(designs)}
    groups: list[list[RunSpec]] = [[] for _ in designs]
    for spec in runs:
        groups[row_of[spec.design]].append(spec)
    mean, lo, hi, reasons = seed_summary(
        groups, [d.reason for d in designs], outcomes, study.n_seeds
    )
    result = StudyResult(
        study=study,
        designs=tuple(designs),
        runs=tuple(runs),
        outcomes=tuple(outcomes.get(s.run) for s in runs),
        mean=mean,
        lo=lo,
        hi=hi,
        reasons=reasons,
        pareto=np.zeros(len(designs), dtype=bool),
    )
    if not study.objectives:
        return result
    flags = [o.maximise for o in study.objectives]
    return dataclasses.replace(result, pareto=pareto_mask(result.objective_values(), flags))


def seed_summary(
    groups: Sequence[Sequence[RunSpec]],
    given: Sequence[str],
    outcomes: Mapping[int, RunOutcome],
    n_seeds: int,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], tuple[str, ...]]:
    """Per group of runs (a design, on every seed): mean, lo, hi of every metric
    (:data:`METRIC_KEYS` order, NaN without results) and why a group has none.

    ``given`` is a reason known beforehand per group ("" if none, e.g. invalid parameters);
    else a group has no results when one of its runs failed or is not finished
    (:data:`PENDING`).

    Raises
    ------
    ValueError
        If a group without a given reason does not have ``n_seeds`` runs.
    """
    mean = np.full((len(groups), len(METRIC_KEYS)), np.nan)
    lo, hi = mean.copy(), mean.copy()
    reasons: list[str] = []
    for k, specs in enumerate(groups):
        reason = given[k] or _run_reason(specs, outcomes, n_seeds)
        if not reason:
            samples = np.array([outcomes[s.run].metrics for s in specs], dtype=float)
            mean[k], lo[k], hi[k] = t_interval(samples)
        reasons.append(reason)
    return mean, lo, hi, tuple(reasons)


def _run_reason(specs: Sequence[RunSpec], outcomes: Mapping[int, RunOutcome], n_seeds: int) -> str:
    if len(specs) != n_seeds:
        raise ValueError(f"a design has {len(specs)} runs for {n_seeds} seeds")
    for spec in specs:
        outcome = outcomes.get(spec.run)
        if outcome is None:
            return PENDING
        if not outcome.ok:
            return f"the run on road seed {spec.seed} failed: {outcome.error}"
    return ""


def json_number(value: float) -> float | None:
    """``value`` as a float, None where it is not finite (a missing number in a file)."""
    return float(value) if math.isfinite(value) else None


def metric_columns(result: StudyResult[DesignSet]) -> dict[str, list[Any]]:
    """``valid``, ``reason`` and ``<key>_mean``/``_lo``/``_hi`` of every metric key, a row per
    design (None where a design has no results): the columns every study's table ends with."""
    table: dict[str, list[Any]] = {
        "valid": [not r for r in result.reasons],
        "reason": list(result.reasons),
    }
    for m, key in enumerate(METRIC_KEYS):
        for suffix, values in (("mean", result.mean), ("lo", result.lo), ("hi", result.hi)):
            table[f"{key}_{suffix}"] = [json_number(v) for v in values[:, m]]
    return table


def design_table(result: StudyResult[Study], generations: bool = False) -> dict[str, list[Any]]:
    """The designs table: ``design``, [``generation``], ``strategy``, ``road``, each varied
    parameter, then :func:`metric_columns`, then ``pareto``.

    Missing numbers (no results) are None.
    """
    table: dict[str, list[Any]] = {"design": [d.index for d in result.designs]}
    if generations:
        table["generation"] = [d.generation for d in result.designs]
    table["strategy"] = [d.strategy for d in result.designs]
    table["road"] = [d.road for d in result.designs]
    for j, name in enumerate(result.study.names):
        table[name] = [d.values[j] for d in result.designs]
    table.update(metric_columns(result))
    table["pareto"] = [bool(p) for p in result.pareto]
    return table


def run_table(result: StudyResult[Study]) -> dict[str, list[Any]]:
    """The runs table (finished runs, by id): ``design``, ``strategy``, ``road``, ``seed``, every
    parameter of :class:`SuspensionParams`, ``error``, then the metrics by their ``emd-lab sim``
    keys: with the duration, each row is an ``emd-lab sim`` command."""
    return runs_table(result.runs, result.outcomes, {"design": lambda s: s.design})


def runs_table(
    runs: Sequence[RunSpec],
    outcomes: Sequence[RunOutcome | None],
    first: Mapping[str, Callable[[RunSpec], Any]],
) -> dict[str, list[Any]]:
    """A row per finished run: the columns ``first`` (name → value of a run), ``strategy``,
    ``road``, ``seed``, every parameter, ``error`` and every metric (None for a failed run)."""
    done = [(s, o) for s, o in zip(runs, outcomes, strict=True) if o is not None]
    table: dict[str, list[Any]] = {name: [get(s) for s, _ in done] for name, get in first.items()}
    table["strategy"] = [s.strategy for s, _ in done]
    table["road"] = [s.road for s, _ in done]
    table["seed"] = [s.seed for s, _ in done]
    for name in (f.name for f in dataclasses.fields(SuspensionParams)):
        table[name] = [getattr(s.params, name) for s, _ in done]
    table["error"] = [o.error for _, o in done]
    for m, key in enumerate(METRIC_KEYS):
        table[key] = [o.metrics[m] if o.ok else None for _, o in done]
    return table
