"""Selection of the best input scheme along trajectories, under several solvers.

For each solver the joint trajectories are solved, the acceleration variance
of every joint computed (eq. 14-15) and each candidate's Q summed over its
actuated joints, then ranked once, ties grouped (:mod:`.ranking`), with the
requested criteria beside it (:mod:`.criteria`). For stochastic solvers the
study is repeated over seeds (:mod:`.seeds`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError, UnknownNameError
from dualarm_opt.mechanism import Mechanism, check_mechanism
from dualarm_opt.physics.actuator_kinds import scheme_kinds
from dualarm_opt.physics.dynamics import ChainDynamics
from dualarm_opt.physics.motion import DIFFERENCES, joint_motion, scheme_indices
from dualarm_opt.physics.statics import Payload, path_statics
from dualarm_opt.schemes import InputScheme, SchemePathCheck, check_schemes_along
from dualarm_opt.selection.criteria import (
    CRITERION_REGISTRY,
    Q_CRITERION,
    check_actuator_kinds,
    needs_dynamics,
    needs_statics,
)
from dualarm_opt.selection.criteria_result import evaluate_criteria
from dualarm_opt.selection.jobs import Job, Solved, solve_jobs
from dualarm_opt.selection.options import SelectionOptions, selection_options
from dualarm_opt.selection.ranking import DEFAULT_TIE_RTOL, rank_values
from dualarm_opt.selection.runs import SolverSelection, kendall_tau
from dualarm_opt.selection.seeds import SeedStudy, seed_study
from dualarm_opt.solvers import is_stochastic, reference_solver
from dualarm_opt.trajectory import Trajectory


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
    payload
        The payload of the load criteria, if one was given.
    joint_units
        Every independent joint's unit (``"rad"``, or ``"mm"`` if prismatic),
        as :attr:`~dualarm_opt.mechanism.mechanism.Mechanism.joint_units`;
        empty: every joint revolute.
    """

    trajectory: Trajectory
    candidates: tuple[InputScheme, ...]
    selections: Mapping[str, SolverSelection]
    seed_studies: Mapping[str, SeedStudy]
    kendall_tau: Mapping[tuple[str, str], float]
    path_checks: tuple[SchemePathCheck, ...]
    tie_rtol: float = field(default=DEFAULT_TIE_RTOL)
    payload: Payload | None = None
    joint_units: tuple[str, ...] = ()

    @property
    def actuator_kinds(self) -> frozenset[str]:
        """The kinds of actuator the candidates have (``"revolute"``, ``"prismatic"``)."""
        if not self.joint_units:
            return frozenset({"revolute"} if self.candidates else ())
        return scheme_kinds(self.joint_units, self.candidates)

    @property
    def q_unit(self) -> str:
        """The unit of Q: rad^2/s^4, plus mm^2/s^4 where candidates actuate prismatic joints."""
        return CRITERION_REGISTRY[Q_CRITERION].unit_for("prismatic" in self.actuator_kinds)

    @property
    def reference(self) -> SolverSelection:
        """The run of :func:`.reference_solver`: the first exact solver's."""
        return self.selections[reference_solver(list(self.selections))]

    def best_of(self, solver: str) -> tuple[InputScheme, ...]:
        """The best scheme(s) under ``solver``: by Q averaged over the seeds for a stochastic one.

        That is :attr:`~dualarm_opt.selection.seeds.SeedStudy.mean_best` where the solver has
        a seed study, else the best of its one run
        (:attr:`~dualarm_opt.selection.runs.SolverSelection.best`).
        """
        if solver not in self.selections:
            raise UnknownNameError("solver", solver, self.selections)
        study = self.seed_studies.get(solver)
        return study.mean_best if study is not None else self.selections[solver].best

    @property
    def best_agree(self) -> bool:
        """Whether the solvers' best-scheme sets share at least one scheme."""
        sets = [set(s.best) for s in self.selections.values()]
        return bool(set.intersection(*sets)) if sets else False

    @property
    def singular_candidates(self) -> tuple[InputScheme, ...]:
        """Candidates that lose rank 6 somewhere on the trajectory."""
        return tuple(c.scheme for c in self.path_checks if not c.valid_everywhere)


def select_scheme(
    mechanism: Mechanism,
    trajectory: Trajectory,
    options: SelectionOptions | None = None,
    **changes: Any,
) -> SelectionResult:
    """Select the best input scheme for ``trajectory`` under each solver.

    Parameters
    ----------
    mechanism
        The mechanism (for example :func:`~dualarm_opt.mechanism.builtins.registry.get_mechanism`
        ``("paper")``).
    trajectory
        The platform trajectory.
    options
        How to select (default :class:`~dualarm_opt.selection.options.SelectionOptions`
        ``()``: the solvers ``pso`` and ``ipopt``, the candidates of the
        generic study defaults, seed 0, forward differences, the paper's Q
        alone; ``study_defaults=get_study_defaults(name)`` a built-in's).
    **changes
        Options by field name, applied to ``options``: for example
        ``select_scheme(m, t, solvers=("ipopt",), seeds=(0, 1))``.
    """
    if not isinstance(trajectory, Trajectory):
        raise InvalidParameterError(
            f"trajectory must be a Trajectory, got {type(trajectory).__name__}")
    return select_schemes(mechanism, [trajectory], options, **changes)[trajectory.name]


def _check_trajectories(trajectories: Sequence[Trajectory],
                        difference: str) -> tuple[Trajectory, ...]:
    """Trajectories with distinct names, each with enough points for ``difference``."""
    checked = tuple(trajectories)
    for trajectory in checked:
        if not isinstance(trajectory, Trajectory):
            raise InvalidParameterError(
                f"trajectories must be Trajectory objects, got {type(trajectory).__name__}")
    names = [t.name for t in checked]
    if not checked or len(set(names)) != len(names):
        raise InvalidInputError("trajectories: at least one, with distinct names")
    for trajectory in checked:
        if trajectory.n_points < DIFFERENCES[difference]:
            raise InvalidInputError(
                f"trajectory {trajectory.name!r} has {trajectory.n_points} points; selection "
                f"with {difference} differences needs at least {DIFFERENCES[difference]}"
            )
    return checked


def select_schemes(
    mechanism: Mechanism,
    trajectories: Sequence[Trajectory],
    options: SelectionOptions | None = None,
    **changes: Any,
) -> dict[str, SelectionResult]:
    """:func:`.select_scheme` on several trajectories, by trajectory name.

    Every solve of every trajectory (one per solver and seed) shares one pool
    of ``workers`` processes, the long stochastic ones first, so no worker
    idles between trajectories; the results equal separate calls.
    """
    check_mechanism(mechanism)
    chosen = selection_options(options, changes)
    trajectories = _check_trajectories(trajectories, chosen.difference)
    chosen.check_solvers_for(mechanism)
    candidates = chosen.candidates_for(mechanism)
    if candidates:
        check_actuator_kinds(chosen.criteria, scheme_kinds(mechanism.joint_units, candidates),
                             f"the candidates of {mechanism.name}")
    jobs = [
        Job(trajectory, name, chosen.options_of(name), seed)
        for trajectory in trajectories
        for name in chosen.solvers
        for seed in (chosen.seeds if is_stochastic(name) else chosen.seeds[:1])
    ]
    solved = solve_jobs(mechanism, jobs, chosen.workers, chosen.progress, chosen.limb_solvers)
    dynamics = ChainDynamics(mechanism) if needs_dynamics(chosen.criteria) else None
    return {t.name: _selection(mechanism, t, candidates,
                               [(job, out) for job, out in zip(jobs, solved, strict=True)
                                if job.trajectory is t], chosen, dynamics)
            for t in trajectories}


def _run(mechanism: Mechanism, trajectory: Trajectory, candidates: tuple[InputScheme, ...],
         job: Job, out: Solved, options: SelectionOptions,
         dynamics: ChainDynamics | None) -> SolverSelection:
    """One solved job's run: Q ranked once, and the criteria beside it.

    ``dynamics`` is built once per selection when a criterion needs it.
    """
    ik, settings = out
    variances = joint_motion(ik.q, trajectory, options.difference).acceleration_variance
    q_values = scheme_indices(variances, candidates)
    scores = rank_values(q_values, candidates, options.tie_rtol)
    statics = (path_statics(mechanism, candidates, ik.q, trajectory,
                            options.payload or Payload())
               if needs_statics(options.criteria) else [])
    forces = ([] if dynamics is None else
              dynamics.scheme_dynamics(candidates, ik.q, trajectory.times_s,
                                       options.payload, options.motors))
    multi = evaluate_criteria(candidates, options.criteria, q_values, statics,
                              weights=options.weights, tie_rtol=options.tie_rtol,
                              rankings={Q_CRITERION: scores}, dynamics=forces,
                              joint_units=mechanism.joint_units)
    return SolverSelection(job.solver, job.seed, scores, variances, ik, settings, multi)


def _selection(
    mechanism: Mechanism, trajectory: Trajectory, candidates: tuple[InputScheme, ...],
    solved: Sequence[tuple[Job, Solved]], options: SelectionOptions,
    dynamics: ChainDynamics | None = None,
) -> SelectionResult:
    """One trajectory's selection from its solved jobs."""
    runs: dict[str, list[SolverSelection]] = {}
    for job, out in solved:
        runs.setdefault(job.solver, []).append(
            _run(mechanism, trajectory, candidates, job, out, options, dynamics))
    selections = {name: name_runs[0] for name, name_runs in runs.items()}
    kinds = scheme_kinds(mechanism.joint_units, candidates)
    q_unit = CRITERION_REGISTRY[Q_CRITERION].unit_for("prismatic" in kinds)
    studies = {name: seed_study(runs[name], options.tie_rtol, q_unit) for name in runs
               if is_stochastic(name)}
    names = list(selections)
    taus = {
        (a, b): kendall_tau(selections[a], selections[b])
        for i, a in enumerate(names) for b in names[i + 1 :]
    }
    reference = selections[reference_solver(names)]
    checks = tuple(check_schemes_along(mechanism, candidates, reference.ik.q))
    return SelectionResult(trajectory, candidates, selections, studies, taus, checks,
                           options.tie_rtol, options.payload, mechanism.joint_units)
