"""The ``select`` workflow: the study's candidates ranked along a trajectory under each solver."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from dualarm_opt.app.progress import Progress, no_progress
from dualarm_opt.app.study import Study
from dualarm_opt.physics.dynamics import Motors
from dualarm_opt.physics.motion import DIFFERENCES
from dualarm_opt.physics.statics import Payload
from dualarm_opt.selection import SelectionResult, check_solver_names, select_scheme
from dualarm_opt.solvers import is_stochastic


@dataclass(frozen=True)
class SelectOptions:
    """The trajectory, the solvers and seeds, the criteria and the loads of a selection.

    Attributes
    ----------
    trajectory
        A named trajectory or a file (default: the study's).
    duration_s
        Retime the trajectory over this duration [s] (default: its own times).
    solvers
        Solvers the study offers.
    seeds
        Seeds of the stochastic solvers (a deterministic one runs once).
    criteria
        Criteria in lexicographic order
        (:data:`~dualarm_opt.selection.criteria.CRITERIA`).
    payload
        What the platform carries (the load criteria need one).
    motors
        The motors on every actuated joint (dynamic criteria).
    weights
        Per criterion, a weight: recommend by the weighted sum instead.
    solver_options
        Per solver, its constructor options.
    workers
        Processes for the trajectory solves.
    """

    trajectory: str | None = None
    duration_s: float | None = None
    solvers: tuple[str, ...] = ("pso", "ipopt")
    seeds: tuple[int, ...] = (0,)
    criteria: tuple[str, ...] = ("q_paper",)
    payload: Payload | None = None
    motors: Motors | None = None
    weights: Mapping[str, float] | None = None
    solver_options: Mapping[str, Mapping[str, Any]] | None = None
    workers: int = 1


def run_count(solvers: Sequence[str], seeds: int) -> int:
    """Trajectory solves of ``solvers`` over ``seeds`` seeds: a deterministic solver runs once."""
    return sum(seeds if is_stochastic(name) else 1 for name in solvers)


def run_select(study: Study, options: SelectOptions,
               progress: Progress = no_progress) -> SelectionResult:
    """Rank the study's candidates along the trajectory ``options`` names.

    Forward differences (the paper's). One ``progress`` step per solved
    point of every run.
    """
    trajectory = study.trajectory(options.trajectory, DIFFERENCES["forward"], options.duration_s)
    solvers = check_solver_names(options.solvers)
    total = run_count(solvers, len(options.seeds)) * trajectory.n_points
    with progress(total, f"select {trajectory.name}") as step:
        return select_scheme(
            study.mechanism, trajectory, solvers=solvers, seeds=options.seeds,
            solver_options=options.solver_options, workers=options.workers, progress=step,
            criteria=options.criteria, payload=options.payload, weights=options.weights,
            motors=options.motors, study_defaults=study.defaults)
