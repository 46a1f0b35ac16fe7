"""Every candidate under several criteria: values, rankings, Pareto set, recommendation.

The dynamic criteria (``dyn_*``, ``energy_J``) are infinite for a candidate
whose forces are unbounded along the path (singular at a point, or crossing
an actuation singularity between two,
:class:`~dualarm_opt.physics.singularity.PathSingularity`): they rank it last,
and the JSON gives ``null``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.physics.actuator_kinds import scheme_kinds
from dualarm_opt.physics.dynamics import SchemeDynamics
from dualarm_opt.physics.statics import SchemeStatics
from dualarm_opt.schemes import InputScheme
from dualarm_opt.selection.criteria import (
    CRITERION_REGISTRY,
    CandidatePath,
    Criterion,
    check_criteria,
)
from dualarm_opt.selection.pareto import Recommendation, pareto_set, recommend
from dualarm_opt.selection.ranking import DEFAULT_TIE_RTOL, SchemeScore, rank_values, score_in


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
        of :meth:`unit`.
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
    units
        Each criterion's unit for these candidates (Q's adds mm^2/s^4 where
        they actuate prismatic joints); None: each criterion's own
        (:data:`~dualarm_opt.selection.criteria.CRITERION_UNITS`).
    """

    criteria: tuple[str, ...]
    candidates: tuple[InputScheme, ...]
    values: FloatArray
    rankings: Mapping[str, tuple[SchemeScore, ...]]
    pareto: tuple[InputScheme, ...]
    recommendation: Recommendation
    statics: tuple[SchemeStatics, ...] = ()
    weights: Mapping[str, float] | None = None
    units: Mapping[str, str] | None = None

    def unit(self, criterion: str) -> str:
        """The unit of ``criterion``'s values, for tables and axis labels."""
        if self.units is not None and criterion in self.units:
            return self.units[criterion]
        return CRITERION_REGISTRY[criterion].unit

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
    joint_units: Sequence[str] = (),
) -> CriteriaResult:
    """Every criterion of every candidate, its rankings, the Pareto set and the recommendation.

    ``q_values`` are the candidates' Q (eq. 15) and ``statics`` their
    statics along the path, both in the order of ``candidates`` (``statics``
    may be empty when no criterion needs them). ``rankings``, by criterion
    name, are rankings already made of the same values under ``tie_rtol``
    (a selection's Q ranking), used as they are instead of ranking again.
    ``dynamics`` are the candidates' dynamics (empty when no criterion needs them).
    ``joint_units``, every independent joint's unit
    (:attr:`~dualarm_opt.mechanism.mechanism.Mechanism.joint_units`), gives
    the criteria's units for these candidates (:attr:`CriteriaResult.units`);
    without it every joint counts as revolute.
    """
    names = check_criteria(criteria)
    schemes = tuple(candidates)
    if len(q_values) != len(schemes) or any(extra and len(extra) != len(schemes)
                                            for extra in (statics, dynamics)):
        raise InvalidInputError("q_values, statics and dynamics need one entry per candidate")
    paths = [CandidatePath(q, statics[k] if statics else None, dynamics[k] if dynamics else None)
             for k, q in enumerate(q_values)]
    values = np.stack([_column(CRITERION_REGISTRY[n], paths, bool(statics), bool(dynamics))
                       for n in names], axis=1)
    known = rankings or {}
    ranked_by = {n: known[n] if n in known else
                 rank_values(values[:, i].tolist(), schemes, tie_rtol,
                             maximised=CRITERION_REGISTRY[n].maximised)
                 for i, n in enumerate(names)}
    front = pareto_set(values, names, tie_rtol)
    prismatic = "prismatic" in scheme_kinds(joint_units, schemes) if joint_units else False
    return CriteriaResult(names, schemes, values, ranked_by,
                          tuple(schemes[i] for i in front),
                          recommend(values, names, weights=weights, tie_rtol=tie_rtol),
                          tuple(statics), dict(weights) if weights is not None else None,
                          {n: CRITERION_REGISTRY[n].unit_for(prismatic) for n in names})
