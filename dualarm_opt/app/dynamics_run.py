"""The ``dynamics`` workflow: actuator forces of schemes along a trajectory, from its solved path.

The schemes are one the caller names, checked, or every candidate of the
study (:func:`dynamics_schemes`); the path is the exact solver's (or the one
the options name) along the study's trajectory.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from dualarm_opt.app.progress import Progress, no_progress
from dualarm_opt.app.study import Study
from dualarm_opt.physics.dynamics import ChainDynamics, Motors, SchemeDynamics
from dualarm_opt.physics.statics import Payload
from dualarm_opt.schemes import InputScheme, scheme_for
from dualarm_opt.selection import check_candidates
from dualarm_opt.solvers import TrajectoryIKResult, solve_trajectory

#: Fewest points of a path whose rates and accelerations the dynamics take
#: (:func:`~dualarm_opt.physics.dynamics.path_rates`).
MIN_PATH_POINTS = 4


@dataclass(frozen=True)
class DynamicsOptions:
    """The path, the solver and the loads.

    Attributes
    ----------
    trajectory
        A named trajectory or a file (default: the study's).
    duration_s
        Retime the trajectory over this duration [s] (default: its own times).
    solver
        A solver the study offers.
    payload
        What the platform carries (default none).
    motors
        The motors on every actuated joint (default none).
    """

    trajectory: str | None = None
    duration_s: float | None = None
    solver: str = "exact"
    payload: Payload | None = None
    motors: Motors | None = None


@dataclass(frozen=True)
class DynamicsRun:
    """The solved path and each scheme's dynamics along it.

    Attributes
    ----------
    ik
        The trajectory's solve (its joint path and the trajectory).
    results
        Per scheme, in the order given, its forces, speeds, power and energy.
    """

    ik: TrajectoryIKResult
    results: tuple[SchemeDynamics, ...]


def dynamics_schemes(study: Study, joints: Sequence[int] | None) -> tuple[InputScheme, ...]:
    """The scheme actuating ``joints`` (1-based), checked; without them every candidate."""
    if joints is None:
        return study.candidates()
    return check_candidates([scheme_for(study.mechanism, joints)], study.mechanism)


def run_dynamics(study: Study, schemes: Sequence[InputScheme], options: DynamicsOptions,
                 progress: Progress = no_progress) -> DynamicsRun:
    """The dynamics of ``schemes`` along the path solved for the trajectory of ``options``.

    One ``progress`` step per solved point.
    """
    trajectory = study.trajectory(options.trajectory, MIN_PATH_POINTS, options.duration_s)
    solvers = study.limb_solvers(options.solver)
    with progress(trajectory.n_points, f"{options.solver} {trajectory.name}") as step:
        ik = solve_trajectory(solvers, trajectory, progress=step)
    results = ChainDynamics(study.mechanism).scheme_dynamics(
        schemes, ik.q, trajectory.times_s, options.payload, options.motors)
    return DynamicsRun(ik, tuple(results))
