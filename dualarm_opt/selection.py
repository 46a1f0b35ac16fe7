"""Selection of the best input scheme along a trajectory, under several solvers.

For each solver the joint trajectories are solved, the acceleration variance
of every joint computed (eq. 14-15) and each candidate's Q summed over its
actuated joints. Schemes whose Q differ by less than a relative tolerance are
*tied*: they share a rank and are reported together, never as a winner and a
loser. For stochastic solvers (``pso``) the study is repeated over seeds; a
best scheme that changes with the seed is solver noise, and the result says so.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.stats import kendalltau

from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError
from dualarm_opt.metrics import joint_motion, scheme_index
from dualarm_opt.model import DualArmRobot, FloatArray
from dualarm_opt.screws import (
    InputScheme,
    SchemePathCheck,
    check_schemes_along,
    enumerate_schemes,
)
from dualarm_opt.solvers import TrajectoryIKResult, make_solver, solve_trajectory
from dualarm_opt.trajectory import Trajectory

#: Default relative tolerance under which two Q values tie.
DEFAULT_TIE_RTOL = 1e-6
#: Solvers whose results depend on the seed.
STOCHASTIC_SOLVERS = frozenset({"pso"})


@dataclass(frozen=True)
class SchemeScore:
    """One candidate's index under one solver.

    Attributes
    ----------
    scheme
        The input scheme.
    q_index
        Q of eq. (15) [rad^2/s^4].
    rank
        1-based competition rank; tied schemes share the rank.
    tied_with
        The other schemes within the tie tolerance of this one.
    """

    scheme: InputScheme
    q_index: float
    rank: int
    tied_with: tuple[InputScheme, ...]


def rank_schemes(
    variances: ArrayLike, candidates: Sequence[InputScheme], rtol: float = DEFAULT_TIE_RTOL
) -> tuple[SchemeScore, ...]:
    """Rank candidates by Q, smallest first, grouping ties.

    Two schemes tie when their Q differ by at most ``rtol`` times the larger
    (ties are grouped transitively along the sorted order).

    Examples
    --------
    Joints 12 and 13 have equal variance, so two schemes that differ only
    there tie:

    >>> a = InputScheme((1, 2, 3, 4, 8, 9, 10, 12), 0)
    >>> b = InputScheme((1, 2, 3, 4, 8, 9, 10, 13), 0)
    >>> [s.rank for s in rank_schemes(np.r_[np.ones(11), 0, 0, 1], [a, b])]
    [1, 1]
    """
    if not candidates:
        raise InvalidInputError("no candidate schemes to rank")
    if not 0 <= rtol < 1:
        raise InvalidParameterError(f"tie tolerance must lie in [0, 1), got {rtol}")
    values = [scheme_index(variances, s) for s in candidates]
    order = sorted(range(len(candidates)), key=lambda k: (values[k], candidates[k].table_key()))
    groups: list[list[int]] = []
    for k in order:
        if groups and values[k] - values[groups[-1][-1]] <= rtol * max(abs(values[k]), 1e-300):
            groups[-1].append(k)
        else:
            groups.append([k])
    scores = []
    rank = 1
    for group in groups:
        for k in group:
            others = tuple(candidates[j] for j in group if j != k)
            scores.append(SchemeScore(candidates[k], values[k], rank, others))
        rank += len(group)
    return tuple(scores)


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
        Every candidate, best first.
    variances
        Acceleration variance of each of the 14 joints [rad^2/s^4].
    ik
        The trajectory IK behind the ranking.
    """

    solver: str
    seed: int
    scores: tuple[SchemeScore, ...]
    variances: FloatArray
    ik: TrajectoryIKResult

    @property
    def best(self) -> tuple[InputScheme, ...]:
        """The scheme(s) of rank 1: several when they tie."""
        return tuple(s.scheme for s in self.scores if s.rank == 1)

    def score_of(self, scheme: InputScheme) -> SchemeScore:
        """The score of ``scheme``."""
        for s in self.scores:
            if s.scheme == scheme:
                return s
        raise InvalidInputError(f"scheme {scheme} is not a candidate")


@dataclass(frozen=True)
class SeedStudy:
    """How often each scheme comes out best over repeated seeds of one solver.

    Attributes
    ----------
    solver
        Solver name.
    runs
        One selection per seed.
    best_counts
        Number of seeds in which each scheme is (co-)best.
    """

    solver: str
    runs: tuple[SolverSelection, ...]
    best_counts: Mapping[InputScheme, int]

    @property
    def stable(self) -> bool:
        """Whether every seed gives the same best scheme(s)."""
        return len({frozenset(r.best) for r in self.runs}) == 1

    @property
    def verdict(self) -> str:
        """One sentence on the robustness of the choice."""
        n = len(self.runs)
        if n < 2:
            return f"{self.solver}: one seed only; robustness to solver noise not measured"
        if self.stable:
            return f"{self.solver}: the same best scheme in all {n} seeds"
        top, count = max(self.best_counts.items(), key=lambda kv: (kv[1], kv[0].table_key()))
        return (f"{self.solver}: the best scheme changes between seeds (solver noise); "
                f"{top.label} is best in {count} of {n}")


@dataclass(frozen=True)
class SelectionResult:
    """Scheme selection along one trajectory under several solvers.

    Attributes
    ----------
    trajectory
        The trajectory.
    candidates
        The candidate schemes.
    selections
        Per solver, the primary run (first seed).
    seed_studies
        Per stochastic solver, the runs over all seeds.
    kendall_tau
        Kendall's tau-b between the candidate rankings of each pair of solvers.
    path_checks
        Each candidate's worst conditioning along the reference solution.
    tie_rtol
        The tie tolerance used.
    """

    trajectory: Trajectory
    candidates: tuple[InputScheme, ...]
    selections: Mapping[str, SolverSelection]
    seed_studies: Mapping[str, SeedStudy]
    kendall_tau: Mapping[tuple[str, str], float]
    path_checks: tuple[SchemePathCheck, ...]
    tie_rtol: float = field(default=DEFAULT_TIE_RTOL)

    @property
    def best_agree(self) -> bool:
        """Whether the solvers' best-scheme sets share at least one scheme."""
        sets = [set(s.best) for s in self.selections.values()]
        return bool(set.intersection(*sets)) if sets else False

    @property
    def singular_candidates(self) -> tuple[InputScheme, ...]:
        """Candidates that lose rank 6 somewhere on the trajectory."""
        return tuple(c.scheme for c in self.path_checks if not c.valid_everywhere)


def kendall_tau(a: SolverSelection, b: SolverSelection) -> float:
    """Kendall's tau-b between two rankings of the same candidates (ties as ties)."""
    schemes = [s.scheme for s in a.scores]
    rank_a = [a.score_of(s).rank for s in schemes]
    rank_b = [b.score_of(s).rank for s in schemes]
    if len(set(rank_a)) == 1 or len(set(rank_b)) == 1:
        return float("nan")
    return float(kendalltau(rank_a, rank_b).statistic)


def _select_once(
    robot: DualArmRobot,
    trajectory: Trajectory,
    solver_name: str,
    solver: Any,
    candidates: Sequence[InputScheme],
    *,
    seed: int,
    difference: str,
    tie_rtol: float,
    progress: Callable[[int], None] | None,
) -> SolverSelection:
    ik = solve_trajectory(solver, trajectory, seed=seed, progress=progress)
    variances = joint_motion(ik.q_rad, trajectory, difference).acceleration_variance
    return SolverSelection(solver_name, seed, rank_schemes(variances, candidates, tie_rtol),
                           variances, ik)


def select_scheme(
    robot: DualArmRobot,
    trajectory: Trajectory,
    solvers: Sequence[str] = ("pso", "ipopt"),
    candidates: Sequence[InputScheme] | None = None,
    *,
    seeds: Sequence[int] = (0,),
    difference: str = "forward",
    tie_rtol: float = DEFAULT_TIE_RTOL,
    solver_options: Mapping[str, Mapping[str, Any]] | None = None,
    progress: Callable[[int], None] | None = None,
) -> SelectionResult:
    """Select the best input scheme for ``trajectory`` under each solver.

    Parameters
    ----------
    robot
        The robot model.
    trajectory
        The platform trajectory.
    solvers
        Registered solver names.
    candidates
        Schemes to compare; default the candidates of :func:`enumerate_schemes`
        at the paper's initial configuration (26, score >= 44).
    seeds
        Seeds of the stochastic solvers; deterministic solvers run once.
    difference
        ``"forward"`` (eq. 14) or ``"central"``.
    tie_rtol
        Relative tolerance under which two Q values tie.
    solver_options
        Per solver name, keyword options for its constructor.
    progress
        Called once per solved trajectory point.
    """
    if not solvers:
        raise InvalidInputError("at least one solver is needed")
    if not seeds:
        raise InvalidInputError("at least one seed is needed")
    if candidates is None:
        candidates = enumerate_schemes(robot, robot.initial_configuration()).candidates
    candidates = tuple(candidates)
    options = solver_options or {}
    selections: dict[str, SolverSelection] = {}
    studies: dict[str, SeedStudy] = {}
    for name in solvers:
        solver = make_solver(name, robot, **options.get(name, {}))
        run_seeds = list(seeds) if name in STOCHASTIC_SOLVERS else [seeds[0]]
        runs = tuple(
            _select_once(robot, trajectory, name, solver, candidates, seed=s,
                         difference=difference, tie_rtol=tie_rtol, progress=progress)
            for s in run_seeds
        )
        selections[name] = runs[0]
        if name in STOCHASTIC_SOLVERS:
            counts = Counter(scheme for run in runs for scheme in run.best)
            studies[name] = SeedStudy(name, runs, dict(counts))
    names = list(selections)
    taus = {
        (a, b): kendall_tau(selections[a], selections[b])
        for i, a in enumerate(names) for b in names[i + 1 :]
    }
    reference = next((selections[n] for n in names if n not in STOCHASTIC_SOLVERS),
                     selections[names[0]])
    checks = tuple(check_schemes_along(robot, candidates, reference.ik.q_rad))
    return SelectionResult(trajectory, candidates, selections, studies, taus, checks, tie_rtol)


def q_table(result: SelectionResult) -> list[dict[str, Any]]:
    """One row per candidate: joints, score, Q and rank per solver, conditioning."""
    rows = []
    checks = {c.scheme: c for c in result.path_checks}
    for scheme in result.candidates:
        row: dict[str, Any] = {"joints": " ".join(map(str, scheme.joints)), "labels": scheme.label,
                               "score": scheme.score}
        for name, selection in result.selections.items():
            score = selection.score_of(scheme)
            row[f"Q_{name}_rad2_s4"] = score.q_index
            row[f"rank_{name}"] = score.rank
            row[f"tied_{name}"] = len(score.tied_with)
        row["worst_conditioning"] = checks[scheme].worst_conditioning
        row["valid_along_path"] = checks[scheme].valid_everywhere
        rows.append(row)
    return rows


def best_labels(selection: SolverSelection) -> str:
    """The best scheme(s) as paper labels, ties joined by ' = '."""
    return " = ".join(s.label for s in selection.best)


def variance_vector(selection: SolverSelection) -> FloatArray:
    """The 14 acceleration variances of a run [rad^2/s^4] (copy)."""
    return np.array(selection.variances, dtype=float)
