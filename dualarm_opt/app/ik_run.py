"""The ``ik`` workflow: every limb's inverse kinematics along a trajectory."""

from __future__ import annotations

from dataclasses import dataclass

from dualarm_opt.app.progress import Progress, no_progress
from dualarm_opt.app.study import Study
from dualarm_opt.solvers import TrajectoryIKResult, solve_trajectory


@dataclass(frozen=True)
class IkOptions:
    """What to solve and how.

    Attributes
    ----------
    trajectory
        A named trajectory or a file (default: the study's).
    duration_s
        Retime the trajectory over this duration [s] (default: its own times).
    solver
        A solver the study offers
        (:func:`~dualarm_opt.solvers.registry.solvers_for`).
    seed
        The seed of a stochastic solver.
    """

    trajectory: str | None = None
    duration_s: float | None = None
    solver: str = "exact"
    seed: int = 0


def run_ik(study: Study, options: IkOptions,
           progress: Progress = no_progress) -> TrajectoryIKResult:
    """Solve every limb of ``study`` along the trajectory ``options`` names.

    One ``progress`` step per point.
    """
    trajectory = study.trajectory(options.trajectory, duration_s=options.duration_s)
    solvers = study.limb_solvers(options.solver)
    with progress(trajectory.n_points, f"{options.solver} {trajectory.name}") as step:
        return solve_trajectory(solvers, trajectory, seed=options.seed, progress=step)
