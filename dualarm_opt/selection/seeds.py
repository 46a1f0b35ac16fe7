"""A stochastic solver over repeated seeds: Q averaged over the seeds, and the best per seed.

A best scheme that changes with the seed is solver noise, and the study says so.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from dualarm_opt.schemes import InputScheme
from dualarm_opt.selection.ranking import SchemeScore, rank_schemes, score_in
from dualarm_opt.selection.runs import SolverSelection
from dualarm_opt.units import unit_text


@dataclass(frozen=True)
class SeedStudy:
    """One stochastic solver over repeated seeds: Q averaged over seeds, and the best per seed.

    Attributes
    ----------
    solver
        Solver name.
    runs
        One selection per seed.
    best_counts
        Number of seeds in which each scheme is (co-)best.
    mean_scores
        Every candidate ranked by its Q averaged over the seeds, best first
        (Q is linear in the joint variances, so this is the ranking of the
        seed-averaged variances).
    q_std
        Per candidate, the sample standard deviation of Q over the seeds
        [``q_unit``] (0 for one seed).
    q_unit
        The unit of Q: rad^2/s^4, plus mm^2/s^4 where the candidates
        actuate prismatic joints
        (:attr:`~dualarm_opt.selection.select.SelectionResult.q_unit`).
    """

    solver: str
    runs: tuple[SolverSelection, ...]
    best_counts: Mapping[InputScheme, int]
    mean_scores: tuple[SchemeScore, ...]
    q_std: Mapping[InputScheme, float]
    q_unit: str = "rad^2/s^4"

    @property
    def stable(self) -> bool:
        """Whether every seed gives the same best scheme(s)."""
        return len({frozenset(r.best) for r in self.runs}) == 1

    @cached_property
    def _index(self) -> dict[InputScheme, SchemeScore]:
        return {s.scheme: s for s in self.mean_scores}

    def mean_score_of(self, scheme: InputScheme) -> SchemeScore:
        """The seed-averaged score of ``scheme``."""
        return score_in(self._index, scheme)

    @property
    def mean_best(self) -> tuple[InputScheme, ...]:
        """The scheme(s) of rank 1 by seed-averaged Q."""
        return tuple(s.scheme for s in self.mean_scores if s.rank == 1)

    @property
    def lead_is_significant(self) -> bool:
        """Whether the mean-best scheme leads the next one by more than both seed spreads."""
        if len(self.mean_scores) < 2 or len(self.runs) < 2:
            return False
        first, second = self.mean_scores[0], self.mean_scores[1]
        lead = second.q_index - first.q_index
        return lead > self.q_std[first.scheme] + self.q_std[second.scheme]

    @property
    def verdict(self) -> str:
        """The outcome in words: mean-Q best, its margin, and the best of each seed."""
        n = len(self.runs)
        mean_best = " = ".join(s.label for s in self.mean_best)
        first = self.mean_scores[0]
        per_seed = "; ".join(f"seed {r.seed}: {' = '.join(s.label for s in r.best)}"
                             for r in self.runs)
        if n < 2:
            return (f"{self.solver}: one seed only, best {mean_best}; robustness to solver "
                    "noise not measured")
        head = (f"{self.solver} over {n} seeds: best by mean Q {mean_best} "
                f"(Q = {first.q_index:.3e} +- {self.q_std[first.scheme]:.1e} "
                f"{unit_text(self.q_unit)})")
        if self.stable:
            return f"{head}; the same best scheme in every seed"
        margin = ("its lead over the next scheme exceeds the seed spread"
                  if self.lead_is_significant else
                  "its lead over the next scheme is within the seed spread, so the choice "
                  "is solver noise")
        return f"{head}; {margin}; the best changes between seeds ({per_seed})"


def seed_study(runs: Sequence[SolverSelection], rtol: float,
               q_unit: str = "rad^2/s^4") -> SeedStudy:
    """Summarise the runs of one solver over seeds (see :class:`.SeedStudy`)."""
    candidates = [s.scheme for s in runs[0].scores]
    mean_variances = np.mean([r.variances for r in runs], axis=0)
    q = np.array([[r.score_of(c).q_index for c in candidates] for r in runs])
    std = q.std(axis=0, ddof=1) if len(runs) > 1 else np.zeros(len(candidates))
    return SeedStudy(
        runs[0].solver, tuple(runs),
        dict(Counter(scheme for run in runs for scheme in run.best)),
        rank_schemes(mean_variances, candidates, rtol),
        {c: float(v) for c, v in zip(candidates, std, strict=True)}, q_unit,
    )
