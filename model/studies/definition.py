"""Design studies (docs/model.md §5): the definition, its designs and its size.

A :class:`Study` varies any fields of :class:`model.params.SuspensionParams` over ranges
(:class:`ParamRange`, linear or logarithmic) around a base set of parameters, for one or more
strategies (resistance laws) and synthesised road classes, at one speed and duration, and
evaluates every design on the same N road seeds (:mod:`model.studies.sampling`: points,
seeds and how they derive from the root seed).

Categories. The strategy and the road are categorical design variables: a *category* is one
(strategy, road) pair, strategies varying slowest. A sampled study crosses them with the
sampled points: every point is run under every category — the same points for each, on the
same road seeds (common random numbers), so a difference between two laws at a point is
never sampling noise of the points. Designs are numbered category by category (design
``c · P + i`` is point i under category c, P points). For a search (NSGA-II) each category
with more than one value is one more coordinate of the unit cube after the ranges, cut into
equal bins (value k of K for u in [k/K, (k+1)/K)); the crossed designs sit at the bins'
middles (:meth:`Study.search_points`). With one strategy and one road there is no such
coordinate. The Pareto set is one set over every design of every category.

Validation (:mod:`model.studies.inputs`): a range must be non-empty and inside the
parameter's allowed range (its end points are checked by :class:`SuspensionParams` with the
other parameters at the base values, and by every strategy of the study for the ranges that tie
the parameters it reads: R_min < R_max, and R_min < R_c < R_max for the skyhook laws only —
a study over R_min with the hybrid and ADD laws ignores R_c). For R_min, R_max and R_c varied
together an end point need only be valid with the other two at some corner of their ranges:
a sampled combination that breaks the rule is then an invalid design that carries the reason
(never silently dropped). A study above the size limits of
:mod:`model.studies.size` is refused.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from model.limits import MAX_DURATION_S
from model.params import SuspensionParams
from model.scenario import (
    MIN_METRIC_WINDOW_S,
    SYNTHESISED_SETTLE_S,
    Scenario,
    ScenarioError,
)
from model.studies import intervals
from model.studies.inputs import (
    DEFAULT_ROAD,
    DEFAULT_STRATEGY,
    DEFAULT_STUDY_DURATION_S,
    MAX_SAMPLES,
    MAX_SEEDS,
    SAMPLERS,
    ParamRange,
    StudyError,
    check_count,
    check_finite,
    synthesised_road,
)
from model.studies.objectives import DEFAULT_OBJECTIVES, Objective
from model.studies.sampling import points_of, road_seeds, unit_points
from model.studies.size import StudySize
from model.timedomain.controllers import IGNORED_PARAMS, check_law_params

__all__ = ["Design", "Study", "check_duration"]

_COUPLED = frozenset({"R_min", "R_max", "R_c"})  # R_min < R_c < R_max


@dataclass(frozen=True)
class Design:
    """One point of a study under one category.

    Attributes
    ----------
    index : int
        Design id (0, 1, …), the row of ``designs.csv``.
    strategy : str
        The resistance law (``emd-lab sim --controller``).
    road : str
        The synthesised road class (``emd-lab sim --road``).
    values : tuple of float
        The varied parameters, in the order of :attr:`Study.ranges` [SI].
    params : SuspensionParams or None
        Every parameter of the design; None when the combination is invalid.
    reason : str
        Why the combination is invalid ("" when it is valid).
    generation : int
        Generation of the optimisation that proposed it (0 for a sampled study).
    """

    index: int
    strategy: str
    road: str
    values: tuple[float, ...]
    params: SuspensionParams | None
    reason: str = ""
    generation: int = 0

    @property
    def valid(self) -> bool:
        """True when the parameters are a valid :class:`SuspensionParams`."""
        return self.params is not None


def _invalid(
    base: SuspensionParams, changes: dict[str, float], strategies: tuple[str, ...]
) -> str | None:
    """Why ``base`` with ``changes`` is not a valid parameter set for every law of
    ``strategies`` (None if it is): each law is held to the ranges of what it reads only
    (:func:`~model.timedomain.controllers.check_law_params`)."""
    try:
        params = base.replace(**changes)
        for strategy in strategies:
            check_law_params(strategy, params)
    except ValueError as exc:
        return str(exc)
    return None


def _categories(given: tuple[str, ...], one: str, default: str, what: str) -> tuple[str, ...]:
    """The category list from ``given`` (a list), else ``one`` (a single value), else the
    default; ``one`` given beside a list must be one of it."""
    names = tuple(given)
    if not names:
        return (one or default,)
    if one and one not in names:
        raise StudyError(f"{what} {one!r} is not one of {', '.join(names)}: give one of them")
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise StudyError(f"{what} {', '.join(twice)} given twice: give each once")
    return names


def _bin(u: float, k: int) -> int:
    """Bin of ``u`` ∈ [0, 1] among ``k`` equal bins."""
    return min(max(math.floor(u * k), 0), k - 1)


@dataclass(frozen=True)
class Study:
    """A design study (docs/model.md §5), SI units.

    Attributes
    ----------
    ranges : tuple of ParamRange
        The varied parameters (at least one, each once).
    strategy : str
        The law of a one-law study (default ``"hybrid"``); set to the first of
        ``strategies`` when those are given (it must then be one of them, if given).
    road : str
        The road of a one-road study (default ``"C"``), likewise the first of ``roads``.
    base : SuspensionParams
        The parameters that are not varied (its ``speed`` is the vehicle speed unless
        ``speed`` is a range).
    duration_s : float
        Simulated time of every run [s]; the metrics start after the road's default settling
        time (1 s), so at least 1.5 s.
    n_seeds : int
        Road seeds every design is run on (1 … :data:`MAX_SEEDS`).
    samples : int
        Points to sample (1 … :data:`MAX_SAMPLES`; a grid takes at most this many); each is
        run under every category.
    sampler : str
        ``"sobol"``, ``"lhs"`` or ``"grid"``.
    root_seed : int
        Seed of everything random (designs and roads), ≥ 0.
    objectives : tuple of Objective
        What the Pareto set is taken over.
    strategies : tuple of str
        The laws compared (names of :data:`model.timedomain.controllers.CONTROLLER_NAMES`);
        default ``(strategy,)``.
    roads : tuple of str
        The synthesised road classes compared; default ``(road,)``.

    Raises
    ------
    StudyError
        For any bad entry, and for a study above the size limits (:class:`StudySize`); the
        message names it and what is allowed.
    """

    ranges: tuple[ParamRange, ...]
    strategy: str = ""
    road: str = ""
    base: SuspensionParams = field(default_factory=SuspensionParams)
    duration_s: float = DEFAULT_STUDY_DURATION_S
    n_seeds: int = 10
    samples: int = 256
    sampler: str = "sobol"
    root_seed: int = 0
    objectives: tuple[Objective, ...] = DEFAULT_OBJECTIVES
    strategies: tuple[str, ...] = ()
    roads: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "ranges", tuple(self.ranges))
        object.__setattr__(self, "objectives", tuple(self.objectives))
        if not self.ranges or not all(isinstance(r, ParamRange) for r in self.ranges):
            raise StudyError("a study needs at least one parameter range (NAME=LO:HI)")
        names = [r.name for r in self.ranges]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise StudyError(f"parameter {', '.join(twice)} has two ranges: give one each")
        if not self.objectives or not all(isinstance(o, Objective) for o in self.objectives):
            raise StudyError("a study needs at least one objective")
        if not isinstance(self.base, SuspensionParams):
            raise StudyError("base must be a SuspensionParams")
        check_count(self.n_seeds, "seeds", 1, MAX_SEEDS)
        check_count(self.samples, "samples", 1, MAX_SAMPLES)
        check_count(self.root_seed, "root seed", 0, 2**63 - 1)
        if self.sampler not in SAMPLERS:
            raise StudyError(f"unknown sampler {self.sampler!r}; allowed: {', '.join(SAMPLERS)}")
        check_duration(self.duration_s)
        self._check_categories()
        self._check_end_points()
        if self.size().refusal:
            raise StudyError(self.size().refusal)

    def _check_categories(self) -> None:
        strategies = _categories(self.strategies, self.strategy, DEFAULT_STRATEGY, "strategy")
        roads = tuple(
            synthesised_road(r) for r in _categories(self.roads, self.road, DEFAULT_ROAD, "road")
        )
        if len(set(roads)) < len(roads):
            raise StudyError(f"roads {', '.join(roads)}: a road class is given twice")
        for strategy in strategies:
            try:
                check = Scenario(self.base, strategy, roads[0], 0, self.duration_s)
            except ScenarioError as exc:
                raise StudyError(str(exc)) from None
        object.__setattr__(self, "strategies", strategies)
        object.__setattr__(self, "roads", roads)
        object.__setattr__(self, "strategy", strategies[0])
        object.__setattr__(self, "road", roads[0])
        object.__setattr__(self, "duration_s", check.duration_s)

    def _check_end_points(self) -> None:
        by_name = {r.name: r for r in self.ranges}
        for r in self.ranges:
            partners = sorted((_COUPLED - {r.name}) & set(by_name)) if r.name in _COUPLED else []
            corners = list(itertools.product(*[(by_name[p].lo, by_name[p].hi) for p in partners]))
            for value in (r.lo, r.hi):
                error = _invalid(self.base, {r.name: value}, self.strategies)
                if error is None or any(
                    _invalid(
                        self.base,
                        {r.name: value, **dict(zip(partners, c, strict=True))},
                        self.strategies,
                    )
                    is None
                    for c in corners  # [()] without partners: the check above again
                ):
                    continue
                raise StudyError(f"range {r.text}: {error}")

    @property
    def names(self) -> tuple[str, ...]:
        """The varied parameters, in order."""
        return tuple(r.name for r in self.ranges)

    @property
    def categories(self) -> tuple[tuple[str, str], ...]:
        """Every (strategy, road) pair, strategies varying slowest."""
        return tuple(itertools.product(self.strategies, self.roads))

    @property
    def n_variables(self) -> int:
        """Coordinates of a search point: the ranges, then one per category list with more
        than one value (strategy, then road)."""
        return len(self.ranges) + (len(self.strategies) > 1) + (len(self.roads) > 1)

    def ignored_by(self, strategy: str) -> tuple[str, ...]:
        """Varied parameters ``strategy`` does not use (its designs differing only there are
        equal; say so to the user)."""
        unused = IGNORED_PARAMS.get(strategy, frozenset())
        return tuple(n for n in self.names if n in unused)

    @property
    def ignored(self) -> tuple[str, ...]:
        """Varied parameters some strategy of the study does not use (:meth:`ignored_by`)."""
        return tuple(n for n in self.names if any(n in self.ignored_by(s) for s in self.strategies))

    def road_seeds(self) -> tuple[int, ...]:
        """The study's road seeds (:func:`~model.studies.sampling.road_seeds` of
        ``root_seed``, ``n_seeds``)."""
        return road_seeds(self.root_seed, self.n_seeds)

    def interval_note(self) -> str:
        """What the intervals of its results are (:func:`model.studies.intervals.interval_note`)."""
        return intervals.interval_note(self.n_seeds)

    def unit_points(self) -> NDArray[np.float64]:
        """The sampler's points of the unit cube of the ranges, one row per point."""
        return unit_points(self.sampler, self.samples, len(self.ranges), self.root_seed)

    def size(self, generations: int = 1) -> StudySize:
        """The size of the sampled study (× ``generations`` for a search)."""
        points = points_of(self.sampler, self.samples, len(self.ranges))
        return StudySize(points * len(self.categories) * generations, self.n_seeds, self.duration_s)

    def search_points(self) -> NDArray[np.float64]:
        """The sampled points crossed with every category, as points of the search's cube
        (:attr:`n_variables` columns; a category at the middle of its bin), in design order."""
        points = self.unit_points()
        blocks = []
        for i, j in itertools.product(range(len(self.strategies)), range(len(self.roads))):
            extra = [(k + 0.5) / len(names) for k, names in ((i, self.strategies), (j, self.roads))
                     if len(names) > 1]  # fmt: skip
            blocks.append(np.hstack([points, np.tile(extra, (len(points), 1))]))
        return np.vstack(blocks)

    def designs(self) -> tuple[Design, ...]:
        """Every sampled design, ids 0, 1, … (invalid combinations included, with reasons)."""
        return self.designs_at(self.search_points())

    def _category_of(self, coordinates: NDArray[np.float64]) -> tuple[str, str]:
        """The (strategy, road) of a search point's category coordinates."""
        extra = iter(float(c) for c in coordinates)
        strategy, road = (
            names[_bin(next(extra), len(names))] if len(names) > 1 else names[0]
            for names in (self.strategies, self.roads)
        )
        return strategy, road

    def designs_at(
        self, unit: NDArray[np.float64], first_index: int = 0, generation: int = 0
    ) -> tuple[Design, ...]:
        """Designs at points ``unit`` of the search's cube (rows of :attr:`n_variables`
        coordinates), numbered from ``first_index``."""
        u = np.atleast_2d(np.asarray(unit, dtype=float))
        if u.shape[1] != self.n_variables:
            raise StudyError(f"points have {u.shape[1]} coordinates for {self.n_variables}")
        columns = [r.values(u[:, j]) for j, r in enumerate(self.ranges)]
        labels = [self._category_of(row) for row in u[:, len(self.ranges) :]]
        out = []
        for i, (strategy, road) in enumerate(labels):
            values = tuple(float(col[i]) for col in columns)
            changes = dict(zip(self.names, values, strict=True))
            params: SuspensionParams | None = None
            try:
                candidate = self.base.replace(**changes)
                check_law_params(strategy, candidate)
                params, reason = candidate, ""
            except ValueError as exc:
                reason = str(exc)
            out.append(Design(first_index + i, strategy, road, values, params, reason, generation))
        return tuple(out)

    def scenario(
        self, params: SuspensionParams, seed: int, strategy: str = "", road: str = ""
    ) -> Scenario:
        """The run of ``params`` on road seed ``seed`` (what ``emd-lab sim`` runs), under
        ``strategy`` and ``road`` (default the first of the study's)."""
        return Scenario(params, strategy or self.strategy, road or self.road, seed, self.duration_s)


def check_duration(duration_s: object) -> float:
    """``duration_s`` [s] if a study can run it (the metrics need their window after the
    settling time), else :class:`StudyError`."""
    shortest = SYNTHESISED_SETTLE_S + MIN_METRIC_WINDOW_S
    duration = check_finite(duration_s, "duration")
    if duration < shortest:
        raise StudyError(
            f"duration = {duration:g} s is out of range: allowed ≥ {shortest:g} s "
            f"(the metrics start after {SYNTHESISED_SETTLE_S:g} s and need "
            f"{MIN_METRIC_WINDOW_S:g} s)"
        )
    if duration > MAX_DURATION_S:
        raise StudyError(
            f"duration = {duration:g} s is out of range: allowed {shortest:g} … "
            f"{MAX_DURATION_S:g} s (a run's longest simulated time)"
        )
    return duration
