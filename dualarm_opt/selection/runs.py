"""One solver run's ranking of the candidates, and Kendall's tau between two runs."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

from dualarm_opt.arrays import FloatArray
from dualarm_opt.schemes import InputScheme
from dualarm_opt.selection.criteria_result import CriteriaResult
from dualarm_opt.selection.ranking import SchemeScore, score_in
from dualarm_opt.solvers import TrajectoryIKResult


@dataclass(frozen=True)
class SolverSelection:
    """Ranking of the candidates under one solver run.

    Attributes
    ----------
    solver
        Solver name.
    seed
        Seed of the run.
    scores
        Every candidate ranked by Q, best first.
    variances
        Acceleration variance of every joint [rad^2/s^4] (or [mm^2/s^4] for a prismatic one).
    ik
        The trajectory IK behind the ranking.
    options
        The solver's settings (:meth:`~dualarm_opt.solvers.base.IKSolver.options`).
    criteria
        Every requested criterion of every candidate along this run's path,
        its rankings, the Pareto set and the recommended scheme (its Q
        ranking, when ``q_paper`` is one of the criteria, is ``scores``).
    """

    solver: str
    seed: int
    scores: tuple[SchemeScore, ...]
    variances: FloatArray
    ik: TrajectoryIKResult
    options: Mapping[str, Any] = field(default_factory=dict)
    criteria: CriteriaResult | None = None

    @property
    def best(self) -> tuple[InputScheme, ...]:
        """The scheme(s) of rank 1: several when they tie."""
        return tuple(s.scheme for s in self.scores if s.rank == 1)

    @cached_property
    def _index(self) -> dict[InputScheme, SchemeScore]:
        return {s.scheme: s for s in self.scores}

    def score_of(self, scheme: InputScheme) -> SchemeScore:
        """The score of ``scheme``."""
        return score_in(self._index, scheme)


def kendall_tau(a: SolverSelection, b: SolverSelection) -> float:
    """Kendall's tau-b between two rankings of the same candidates (ties as ties)."""
    schemes = [s.scheme for s in a.scores]
    rank_a = [a.score_of(s).rank for s in schemes]
    rank_b = [b.score_of(s).rank for s in schemes]
    if len(set(rank_a)) == 1 or len(set(rank_b)) == 1:
        return float("nan")
    from scipy.stats import kendalltau  # 0.3 s to import: only when two solvers are compared

    return float(kendalltau(rank_a, rank_b).statistic)
