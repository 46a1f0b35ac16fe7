"""Several criteria per scheme: the registry of criteria, the Pareto set, one recommended scheme.

Every criterion is a :class:`.Criterion` in one registry: its name, unit,
direction, what it needs (the statics along the path, a payload) and how its
value follows for one candidate along one solved path; adding a criterion is
one :func:`register_criterion` call. Some are minimised (the paper's Q,
loads, speeds, power) and some maximised (the singularity margin and the
transmission). A scheme is in the **Pareto set** when no other scheme is at
least as good on every criterion and better on one (values within the tie
tolerance count as equal). The recommended scheme follows a documented rule:
lexicographic (the first criterion decides, ties within a relative tolerance
go to the next) or, with weights, the smallest weighted sum of the criteria
normalised to [0, 1] over the candidates (0 the best value, 1 the worst).

The dynamic criteria (``dyn_*``, ``energy_J``) are infinite for a candidate
whose forces are unbounded along the path (singular at a point, or crossing
an actuation singularity between two,
:class:`~dualarm_opt.physics.singularity.PathSingularity`): they rank it last,
and the JSON gives ``null``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType
from typing import Generic, TypeVar

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import registered_names
from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError
from dualarm_opt.physics.dynamics import SchemeDynamics
from dualarm_opt.physics.statics import SchemeStatics
from dualarm_opt.schemes import InputScheme
from dualarm_opt.selection.ranking import (
    DEFAULT_TIE_RTOL,
    SchemeScore,
    rank_values,
    score_in,
    strictly_less,
    tie_groups,
)

_T = TypeVar("_T")


@dataclass(frozen=True)
class CandidatePath:
    """What a criterion's value follows from: one candidate along one solved path.

    Attributes
    ----------
    q_index
        The candidate's Q of eq. (15) [rad^2/s^4].
    statics
        Its statics along the path, or None when no criterion asked for them.
    dynamics
        Its actuator forces along the timed path, or None when no criterion
        asked for them.
    """

    q_index: float
    statics: SchemeStatics | None = None
    dynamics: SchemeDynamics | None = None


@dataclass(frozen=True)
class Criterion:
    """One criterion: what it is called and measured in, its direction, and how it is computed.

    Attributes
    ----------
    name
        The name the API, the command line and the tables use.
    unit
        Its unit, for tables and axis labels (``"1"`` for a ratio).
    maximised
        True when larger is better, False when smaller is.
    value
        The criterion of one candidate along one path (None where the path
        lacks what it needs, such as the joint rates).
    needs_statics
        Whether the value needs the candidate's statics along the path.
    needs_dynamics
        Whether the value needs the candidate's dynamics along the path.
    needs_payload
        Whether it is computed from the loads, which are all zero without a payload.
    words
        A short name for prose (``"peak torque"``) and a title for an axis
        (``"Peak actuator torque"``); by default both from ``name``.
    """

    name: str
    unit: str
    maximised: bool
    value: Callable[[CandidatePath], float | None] = field(repr=False)
    needs_statics: bool = True
    needs_payload: bool = False
    needs_dynamics: bool = False
    words: tuple[str, str] | None = None

    @property
    def short_name(self) -> str:
        """The criterion in a few words, for prose and legends."""
        return self.words[0] if self.words else self.name.replace("_", " ")

    @property
    def title(self) -> str:
        """The criterion as the title of an axis, without its unit."""
        return self.words[1] if self.words else self.name.replace("_", " ").capitalize()


_REGISTRY: dict[str, Criterion] = {}
#: Every registered criterion by name, in registration order (read-only).
CRITERION_REGISTRY: Mapping[str, Criterion] = MappingProxyType(_REGISTRY)


def register_criterion(criterion: Criterion) -> Criterion:
    """Add ``criterion`` to :data:`CRITERION_REGISTRY` (a name is registered once)."""
    if criterion.name in _REGISTRY:
        raise InvalidParameterError(f"criterion {criterion.name!r} is already registered")
    _REGISTRY[criterion.name] = criterion
    return criterion


def _of_statics(read: Callable[[SchemeStatics], float | None]
                ) -> Callable[[CandidatePath], float | None]:
    """A criterion's value read from the candidate's statics along the path."""
    return lambda path: None if path.statics is None else read(path.statics)


#: The criterion that is the paper's index Q (eq. 15), the one a selection always ranks.
Q_CRITERION = "q_paper"

register_criterion(Criterion(Q_CRITERION, "rad^2/s^4", False, lambda path: path.q_index,
                             needs_statics=False, words=("Q", "Q, summed acceleration variance")))
register_criterion(Criterion("singularity_margin", "1", True,
                             _of_statics(lambda s: s.min_singularity_margin),
                             words=("singularity margin", "Singularity margin")))
register_criterion(Criterion("transmission", "1", True, _of_statics(lambda s: s.min_transmission),
                             words=("transmission", "Transmission index")))
register_criterion(Criterion("peak_torque", "N m", False, _of_statics(lambda s: s.peak_torque),
                             needs_payload=True, words=("peak torque", "Peak actuator torque")))
register_criterion(Criterion("rms_torque", "N m", False, _of_statics(lambda s: s.rms_torque),
                             needs_payload=True, words=("rms torque", "RMS actuator torque")))
register_criterion(Criterion("peak_speed", "rad/s", False, _of_statics(lambda s: s.peak_speed),
                             words=("peak speed", "Peak actuator speed")))
register_criterion(Criterion("peak_power", "W", False, _of_statics(lambda s: s.peak_power),
                             needs_payload=True, words=("peak power", "Peak actuator power")))


def _of_dynamics(read: Callable[[SchemeDynamics], float]
                 ) -> Callable[[CandidatePath], float | None]:
    """A criterion's value read from the candidate's dynamics along the path.

    Infinite for a candidate whose forces are unbounded along the path
    (:attr:`~dualarm_opt.physics.dynamics.SchemeDynamics.bounded`: it is
    singular at a point or crosses a singularity between two), so every
    dynamic criterion ranks it last: its sampled forces are not its peak.
    """
    def value(path: CandidatePath) -> float | None:
        if path.dynamics is None:
            return None
        return read(path.dynamics) if path.dynamics.bounded else math.inf

    return value


def _dynamic(name: str, unit: str, read: Callable[[SchemeDynamics], float],
             words: tuple[str, str]) -> Criterion:
    return Criterion(name, unit, False, _of_dynamics(read), needs_statics=False,
                     needs_dynamics=True, words=words)


register_criterion(_dynamic("dyn_peak_torque", "N m", lambda d: d.peak_torque,
                            ("dynamic peak torque", "Peak actuator torque, dynamic")))
register_criterion(_dynamic("dyn_rms_torque", "N m", lambda d: d.rms_torque,
                            ("dynamic rms torque", "Largest RMS actuator torque, dynamic")))
register_criterion(_dynamic("dyn_peak_power", "W", lambda d: d.peak_power,
                            ("dynamic peak power", "Peak actuator power, dynamic")))
register_criterion(_dynamic("energy_J", "J", lambda d: d.energy_j,
                            ("energy", "Positive work of the actuators")))


class _RegistryView(Mapping[str, _T], Generic[_T]):
    """A read-only mapping of criterion name to one attribute, kept in step with the registry."""

    def __init__(self, attribute: Callable[[Criterion], _T]) -> None:
        self._attribute = attribute

    def __getitem__(self, name: str) -> _T:
        return self._attribute(_REGISTRY[name])

    def __iter__(self) -> Iterator[str]:
        return iter(_REGISTRY)

    def __len__(self) -> int:
        return len(_REGISTRY)

    def __repr__(self) -> str:
        return repr(dict(self))


#: Every criterion and whether it is maximised (True) or minimised (False).
CRITERIA: Mapping[str, bool] = _RegistryView(lambda c: c.maximised)
#: Units of each criterion, for tables and axis labels.
CRITERION_UNITS: Mapping[str, str] = _RegistryView(lambda c: c.unit)


def check_criteria(criteria: Sequence[str]) -> tuple[str, ...]:
    """At least one registered criterion, none twice."""
    return registered_names("criterion", criteria, _REGISTRY)


def needs_statics(criteria: Sequence[str]) -> bool:
    """Whether any of ``criteria`` needs the candidates' statics along the path."""
    return any(_REGISTRY[name].needs_statics for name in check_criteria(criteria))


def needs_dynamics(criteria: Sequence[str]) -> bool:
    """Whether any of ``criteria`` needs the candidates' dynamics along the path."""
    return any(_REGISTRY[name].needs_dynamics for name in check_criteria(criteria))


def check_weights(weights: Mapping[str, float], criteria: Sequence[str]) -> FloatArray:
    """Weights as an array in the order of ``criteria`` (missing ones 0), or an error.

    Every named criterion must be one of ``criteria``; the weights must be
    finite and non-negative, and one of them positive.
    """
    names = check_criteria(criteria)
    unknown = sorted(set(weights) - set(names))
    if unknown:
        raise InvalidInputError(f"weights: {unknown[0]!r} is not one of the criteria "
                                f"{', '.join(names)}")
    try:
        w = np.array([float(weights.get(n, 0.0)) for n in names])
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"weights must be numbers: {exc}") from exc
    if np.any(~np.isfinite(w)) or np.any(w < 0) or not np.any(w > 0):
        raise InvalidInputError("weights must be finite, non-negative, and one of them positive")
    return w


def check_payload_needed(criteria: Sequence[str], has_payload: bool) -> None:
    """A load criterion without a payload is an error: its loads would all be zero."""
    needing = [c for c in criteria if c in _REGISTRY and _REGISTRY[c].needs_payload]
    if needing and not has_payload:
        raise InvalidParameterError(
            f"criterion {needing[0]!r} needs a payload that loads the platform (a positive "
            "Payload(mass_kg=...), --payload-kg on the command line): without one every "
            "actuator load is zero and every scheme ties")


def costs(values: ArrayLike, criteria: Sequence[str]) -> FloatArray:
    """The criteria as costs to minimise, shape (m schemes, k criteria): maximised ones negated."""
    v = np.array(values, dtype=float)
    if v.ndim != 2 or v.shape[1] != len(criteria):
        raise InvalidInputError(f"values must have shape (schemes, {len(criteria)}), "
                                f"got {v.shape}")
    if np.any(np.isnan(v)):
        raise InvalidInputError("values contain NaN")
    signs = np.array([-1.0 if _REGISTRY[c].maximised else 1.0 for c in check_criteria(criteria)])
    return np.asarray(v * signs, dtype=float)


#: Pairwise comparisons per block of :func:`pareto_set` (bounds its memory: about 8 bytes each).
PARETO_PAIRS = 1 << 22


def pareto_set(values: ArrayLike, criteria: Sequence[str],
               tie_rtol: float = DEFAULT_TIE_RTOL) -> np.ndarray:
    """Indices (ascending) of the schemes no other scheme dominates.

    ``values`` holds each scheme's criteria (m, k) in the order of
    ``criteria``. Scheme ``j`` dominates ``i`` when it is at least as good on
    every criterion and strictly better on one. Two values within
    ``tie_rtol`` times the larger magnitude tie, as in the rankings: a
    round-off difference (two schemes sharing a load, say) never decides
    dominance. Equal or tied schemes do not dominate each other, so both stay.

    With one criterion a scheme is dominated exactly when the best value is
    strictly less than its own (O(m)); with several, the schemes are compared
    pairwise in blocks of :data:`PARETO_PAIRS` comparisons, so the memory
    stays bounded whatever the number of schemes (the Stewart platform has
    44,868 candidates: one all-pairs array would take 15 GiB).
    """
    c = costs(values, criteria)
    m, k = c.shape
    if k == 1:
        return np.flatnonzero(~strictly_less(c[:, 0].min(initial=np.inf), c[:, 0], tie_rtol))
    dominated = np.zeros(m, dtype=bool)
    step = max(1, PARETO_PAIRS // max(m * k, 1))
    for a in range(0, m, step):
        block = c[a : a + step][None, :, :]
        better = strictly_less(c[:, None, :], block, tie_rtol).any(axis=2)  # [j, i]: j beats i
        worse = strictly_less(block, c[:, None, :], tie_rtol).any(axis=2)  # [j, i]: i beats j
        dominated[a : a + step] = (better & ~worse).any(axis=0)
    return np.flatnonzero(~dominated)


@dataclass(frozen=True)
class Recommendation:
    """The recommended scheme and how it was chosen.

    Attributes
    ----------
    index
        Index of the recommended scheme among the candidates.
    rule
        ``"lexicographic"`` or ``"weighted"``.
    scores
        For the weighted rule, every scheme's weighted normalised sum (0 best);
        for the lexicographic rule, None.
    """

    index: int
    rule: str
    scores: FloatArray | None


def recommend(
    values: ArrayLike, criteria: Sequence[str], *, weights: Mapping[str, float] | None = None,
    tie_rtol: float = DEFAULT_TIE_RTOL,
) -> Recommendation:
    """One scheme by a documented rule.

    Without ``weights``: lexicographic in the order of ``criteria``; two values
    within ``tie_rtol`` times the larger tie, and the next criterion decides
    (then the scheme's order among the candidates). With ``weights`` (a
    non-negative weight per criterion, at least one positive): each criterion
    is normalised to [0, 1] over the candidates' finite values, 0 the best (a
    criterion equal for all counts 0, an infinite one 1), and the smallest
    weighted sum wins; a scheme infinite on a criterion of positive weight
    (singular, or unbounded forces) only if every scheme is.
    """
    names = check_criteria(criteria)
    c = costs(values, names)
    if weights is None:
        keep = np.arange(c.shape[0])
        for column in c.T:
            first = tie_groups(column[keep].tolist(), keep.tolist(), tie_rtol)[0]
            keep = keep[np.sort(first)]
        return Recommendation(int(keep[0]), "lexicographic", None)
    w = check_weights(weights, names)
    scores = _normalised(c) @ w
    unbounded = (np.isposinf(c) & (w > 0)).any(axis=1)  # infinite on a weighted criterion
    return Recommendation(int(np.lexsort((scores, unbounded))[0]), "weighted", scores)


def _normalised(c: FloatArray) -> FloatArray:
    """Each cost column mapped to [0, 1] over its finite values: 0 the best, 1 the worst.

    An infinite cost (a singular scheme's load, an unbounded scheme's dynamic
    criterion) counts 1, the worst, and does not stretch the scale of the
    others; a column whose finite values are all equal counts 0.
    """
    finite = np.isfinite(c)
    lo = np.where(finite, c, np.inf).min(axis=0)
    hi = np.where(finite, c, -np.inf).max(axis=0)
    with np.errstate(invalid="ignore"):  # a column without finite values: every cost 1
        span = np.where(hi > lo, hi - lo, 1.0)
        scaled = np.where(hi > lo, (np.where(finite, c, lo) - lo) / span, 0.0)
    return np.asarray(np.where(finite, scaled, np.where(c > 0, 1.0, 0.0)), dtype=float)


@dataclass(frozen=True)
class CriteriaResult:
    """Every candidate under several criteria: values, rankings, Pareto set, recommendation.

    Attributes
    ----------
    criteria
        The criteria, in the user's order (the lexicographic order).
    candidates
        The candidate schemes.
    values
        Each candidate's criteria, shape (candidates, criteria), in the units
        of :data:`CRITERION_UNITS`.
    rankings
        Per criterion, every candidate best first, with ties.
    pareto
        The Pareto set: candidates no other candidate beats on every criterion.
    recommendation
        The recommended candidate and the rule that chose it.
    statics
        Each candidate's statics along the path (empty when no criterion needs them).
    weights
        The weights of the weighted rule, or None for the lexicographic rule.
    """

    criteria: tuple[str, ...]
    candidates: tuple[InputScheme, ...]
    values: FloatArray
    rankings: Mapping[str, tuple[SchemeScore, ...]]
    pareto: tuple[InputScheme, ...]
    recommendation: Recommendation
    statics: tuple[SchemeStatics, ...] = ()
    weights: Mapping[str, float] | None = None

    @property
    def recommended(self) -> InputScheme:
        """The recommended scheme."""
        return self.candidates[self.recommendation.index]

    @cached_property
    def _rows(self) -> dict[InputScheme, int]:
        return {s: i for i, s in enumerate(self.candidates)}

    @cached_property
    def _scores(self) -> dict[str, dict[InputScheme, SchemeScore]]:
        return {name: {s.scheme: s for s in scores} for name, scores in self.rankings.items()}

    def value(self, scheme: InputScheme, criterion: str) -> float:
        """The value of ``criterion`` for ``scheme``."""
        if scheme not in self._rows:
            raise InvalidInputError(f"scheme {scheme} is not a candidate")
        if criterion not in self.criteria:
            raise InvalidInputError(f"criterion {criterion!r} was not evaluated; the criteria "
                                    f"are {', '.join(self.criteria)}")
        return float(self.values[self._rows[scheme], self.criteria.index(criterion)])

    def _ranking(self, criterion: str) -> tuple[SchemeScore, ...]:
        if criterion not in self.rankings:
            raise InvalidInputError(f"criterion {criterion!r} was not evaluated")
        return self.rankings[criterion]

    def best(self, criterion: str) -> tuple[InputScheme, ...]:
        """The scheme(s) of rank 1 under ``criterion``."""
        return tuple(s.scheme for s in self._ranking(criterion) if s.rank == 1)

    def rank_of(self, scheme: InputScheme, criterion: str) -> int:
        """The rank of ``scheme`` under ``criterion`` (1 the best; tied schemes share it)."""
        self._ranking(criterion)
        return score_in(self._scores[criterion], scheme).rank


def _column(criterion: Criterion, paths: Sequence[CandidatePath],
            has_statics: bool, has_dynamics: bool = False) -> FloatArray:
    """One criterion of every candidate, or an error naming what it lacks."""
    if criterion.needs_statics and not has_statics:
        raise InvalidInputError(f"criterion {criterion.name!r} needs the candidates' statics")
    if criterion.needs_dynamics and not has_dynamics:
        raise InvalidInputError(f"criterion {criterion.name!r} needs the candidates' dynamics")
    column = [criterion.value(path) for path in paths]
    if any(v is None for v in column):
        raise InvalidInputError(f"criterion {criterion.name!r} needs the joint rates along "
                                "the path")
    return np.array(column, dtype=float)


def evaluate_criteria(
    candidates: Sequence[InputScheme],
    criteria: Sequence[str],
    q_values: Sequence[float],
    statics: Sequence[SchemeStatics] = (),
    *,
    weights: Mapping[str, float] | None = None,
    tie_rtol: float = DEFAULT_TIE_RTOL,
    rankings: Mapping[str, tuple[SchemeScore, ...]] | None = None,
    dynamics: Sequence[SchemeDynamics] = (),
) -> CriteriaResult:
    """Every criterion of every candidate, its rankings, the Pareto set and the recommendation.

    ``q_values`` are the candidates' Q (eq. 15) and ``statics`` their
    statics along the path, both in the order of ``candidates`` (``statics``
    may be empty when no criterion needs them). ``rankings``, by criterion
    name, are rankings already made of the same values under ``tie_rtol``
    (a selection's Q ranking), used as they are instead of ranking again.
    ``dynamics`` are the candidates' dynamics (empty when no criterion needs them).
    """
    names = check_criteria(criteria)
    schemes = tuple(candidates)
    if len(q_values) != len(schemes) or any(extra and len(extra) != len(schemes)
                                            for extra in (statics, dynamics)):
        raise InvalidInputError("q_values, statics and dynamics need one entry per candidate")
    paths = [CandidatePath(q, statics[k] if statics else None, dynamics[k] if dynamics else None)
             for k, q in enumerate(q_values)]
    values = np.stack([_column(_REGISTRY[n], paths, bool(statics), bool(dynamics))
                       for n in names], axis=1)
    known = rankings or {}
    ranked_by = {n: known[n] if n in known else
                 rank_values(values[:, i].tolist(), schemes, tie_rtol,
                             maximised=_REGISTRY[n].maximised)
                 for i, n in enumerate(names)}
    front = pareto_set(values, names, tie_rtol)
    return CriteriaResult(names, schemes, values, ranked_by,
                          tuple(schemes[i] for i in front),
                          recommend(values, names, weights=weights, tie_rtol=tie_rtol),
                          tuple(statics), dict(weights) if weights is not None else None)
