"""The solver interface shared by every IK solver, and the trajectory driver."""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike
from scipy.spatial.transform import Rotation

from dualarm_opt.exceptions import IKFailedError, InvalidParameterError
from dualarm_opt.model import (
    JOINTS_PER_ARM,
    N_ARMS,
    DualArmRobot,
    FloatArray,
    as_array,
    as_rotations,
)
from dualarm_opt.trajectory import Trajectory

#: Default acceptance tolerances of the exact solvers (ipopt, qp).
EXACT_POSITION_TOL_MM = 1e-10
EXACT_ORIENTATION_TOL_RAD = 1e-11


def geodesic_angle(rotation_a: ArrayLike, rotation_b: ArrayLike) -> float:
    """Angle of the rotation between two rotation matrices [rad], in [0, pi]."""
    relative = np.asarray(rotation_a).T @ np.asarray(rotation_b)
    return float(Rotation.from_matrix(relative).magnitude())


@dataclass(frozen=True)
class IKResult:
    """Result of one single-arm IK solve, the same for every solver.

    Attributes
    ----------
    q_rad
        Joint angles (7,) [rad], always within the joint limits.
    position_error_mm
        ``|p(q) - p_target|`` on the true FK [mm].
    orientation_error_rad
        Geodesic angle between R(q) and R_target [rad].
    success
        The solver converged and both errors are within its tolerances.
    iterations
        Solver iterations.
    status
        Solver status text.
    solve_time_s
        Wall-clock time of the solve [s]; when several arms are solved in one
        call (:meth:`IKSolver.solve_many`), this arm's equal share of it.
    """

    q_rad: FloatArray
    position_error_mm: float
    orientation_error_rad: float
    success: bool
    iterations: int
    status: str
    solve_time_s: float


@dataclass(frozen=True)
class RawSolution:
    """What a solver back-end returns before the common checks."""

    q_rad: FloatArray
    converged: bool
    iterations: int
    status: str


class IKSolver(ABC):
    """Inverse kinematics of one arm, built once per robot, solved many times.

    Subclasses implement :meth:`_solve`; :meth:`solve` validates the input,
    times the call, measures the errors on the true FK and decides success.

    Parameters
    ----------
    robot
        The robot model whose CasADi functions the solver uses.
    position_tol_mm, orientation_tol_rad
        Acceptance tolerances on the true pose error [mm], [rad].
    """

    #: Registry name of the solver.
    name: ClassVar[str]
    default_position_tol_mm: ClassVar[float] = EXACT_POSITION_TOL_MM
    default_orientation_tol_rad: ClassVar[float] = EXACT_ORIENTATION_TOL_RAD

    def __init__(
        self,
        robot: DualArmRobot,
        *,
        position_tol_mm: float | None = None,
        orientation_tol_rad: float | None = None,
    ) -> None:
        self.robot = robot
        self.position_tol_mm = (
            self.default_position_tol_mm if position_tol_mm is None else position_tol_mm
        )
        self.orientation_tol_rad = (
            self.default_orientation_tol_rad if orientation_tol_rad is None else orientation_tol_rad
        )
        for label, value in (("position_tol_mm", self.position_tol_mm),
                             ("orientation_tol_rad", self.orientation_tol_rad)):
            if not (np.isfinite(value) and value > 0):
                raise InvalidParameterError(f"{label} must be finite and positive, got {value}")

    @abstractmethod
    def _solve(
        self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray, *, seed: int
    ) -> RawSolution:
        """Solve for one arm; ``q_ref`` lies within the limits."""

    def options(self) -> dict[str, Any]:
        """The solver's settings, for reports."""
        return {"position_tol_mm": self.position_tol_mm,
                "orientation_tol_rad": self.orientation_tol_rad}

    def _pose_errors(
        self, q: FloatArray, position_mm: FloatArray, rotation: FloatArray
    ) -> tuple[float, float, float]:
        """Errors of ``q`` on the true FK.

        Returns the position error [mm], the geodesic orientation error [rad]
        and the orientation residual that decides success (by default the
        geodesic error; a solver whose objective does not pin the orientation
        may use its own residual, see :class:`~dualarm_opt.solvers.pso.PsoSolver`).
        """
        p, r = self.robot.arm_fk(q)
        angle = geodesic_angle(r, rotation)
        residual = self.orientation_residual(r, rotation, angle)
        return float(np.linalg.norm(p - position_mm)), angle, residual

    def orientation_residual(self, rotation: FloatArray, target: FloatArray, angle: float) -> float:
        """Orientation residual compared with ``orientation_tol_rad``: the geodesic angle."""
        return angle

    def _solve_many(
        self, positions_mm: FloatArray, rotations: FloatArray, q_refs: FloatArray,
        seeds: Sequence[int],
    ) -> tuple[list[RawSolution], float]:
        """Solve several independent arms; return the solutions and the time [s].

        The default solves one arm after the other; a back-end may solve them in
        one problem. The time is shared equally between the arms in the results.
        """
        start = time.perf_counter()
        raws = [
            self._solve(p, r, q, seed=s)
            for p, r, q, s in zip(positions_mm, rotations, q_refs, seeds, strict=True)
        ]
        return raws, time.perf_counter() - start

    def solve_many(
        self, positions_mm: ArrayLike, rotations: ArrayLike, q_refs: ArrayLike,
        *, seeds: Sequence[int] | None = None,
    ) -> list[IKResult]:
        """Solve the IK of ``k`` arms at once, each in its own base frame.

        Parameters
        ----------
        positions_mm
            Target grasp points, shape (k, 3) [mm].
        rotations
            Target tool rotations, shape (k, 3, 3).
        q_refs
            Reference configurations, shape (k, 7) [rad]; clipped into the limits.
        seeds
            One seed per arm for the stochastic solvers (default 0, 1, ...).
        """
        p = as_array(positions_mm, (-1, 3), "target positions")
        k = p.shape[0]
        r = as_rotations(rotations, k, "target rotation")
        refs = np.clip(
            as_array(q_refs, (k, JOINTS_PER_ARM), "q_ref"),
            self.robot.lower_limits_rad, self.robot.upper_limits_rad,
        )
        raws, elapsed = self._solve_many(p, r, refs, list(range(k)) if seeds is None else seeds)
        results = []
        for raw, p_i, r_i in zip(raws, p, r, strict=True):
            q = np.clip(raw.q_rad, self.robot.lower_limits_rad, self.robot.upper_limits_rad)
            pos_err, rot_err, residual = self._pose_errors(q, p_i, r_i)
            ok = bool(
                raw.converged
                and pos_err <= self.position_tol_mm
                and residual <= self.orientation_tol_rad
            )
            results.append(
                IKResult(q, pos_err, rot_err, ok, raw.iterations, raw.status, elapsed / k)
            )
        return results

    def solve(
        self, position_mm: ArrayLike, rotation: ArrayLike, q_ref: ArrayLike, *, seed: int = 0
    ) -> IKResult:
        """Solve the IK of one arm for a tool target in its base frame.

        Parameters
        ----------
        position_mm
            Target grasp point (3,) [mm], arm base frame.
        rotation
            Target tool rotation (3, 3).
        q_ref
            Reference configuration (7,) [rad], for example the previous point's
            solution; clipped into the joint limits.
        seed
            Seed of the stochastic solvers (ignored by the deterministic ones).
        """
        p = as_array(position_mm, (3,), "target position")
        r = as_array(rotation, (3, 3), "target rotation")
        q = self.robot.check_arm_configuration(q_ref, "q_ref")
        return self.solve_many(p[None], r[None], q[None], seeds=[seed])[0]


@dataclass(frozen=True)
class TrajectoryIKResult:
    """IK of both arms at every point of a trajectory.

    Attributes
    ----------
    solver
        Registry name of the solver.
    trajectory
        The trajectory solved.
    q_rad
        Joint angles, shape (n, 14) [rad].
    position_error_mm, orientation_error_rad
        Per point and arm, shape (n, 2) [mm], [rad].
    success, iterations, solve_time_s
        Per point and arm, shape (n, 2); times in [s].
    status
        Per point, the two arms' status texts.
    """

    solver: str
    trajectory: Trajectory
    q_rad: FloatArray
    position_error_mm: FloatArray
    orientation_error_rad: FloatArray
    success: np.ndarray[Any, np.dtype[np.bool_]]
    iterations: np.ndarray[Any, np.dtype[np.int64]]
    solve_time_s: FloatArray
    status: tuple[tuple[str, str], ...]

    @property
    def all_success(self) -> bool:
        """Whether every point of both arms succeeded."""
        return bool(np.all(self.success))

    @property
    def first_failure(self) -> tuple[int, int] | None:
        """(0-based point index, 1-based arm) of the first failure, or None."""
        bad = np.argwhere(~self.success)
        return None if bad.size == 0 else (int(bad[0, 0]), int(bad[0, 1]) + 1)


def solve_trajectory(
    solver: IKSolver,
    trajectory: Trajectory,
    *,
    q_start: ArrayLike | None = None,
    seed: int = 0,
    raise_on_failure: bool = True,
    progress: Callable[[int], None] | None = None,
) -> TrajectoryIKResult:
    """Solve both arms at every point, each warm-started from the previous point.

    Parameters
    ----------
    solver
        A built solver.
    trajectory
        The platform trajectory.
    q_start
        Reference for the first point: 14 angles [rad]; default the robot's
        home configuration for both arms.
    seed
        Base seed; point i of arm a uses a seed derived from (seed, i, a).
    raise_on_failure
        Raise :class:`IKFailedError` at the first failing point (default);
        otherwise return per-point success.
    progress
        Called with the index of each finished point.
    """
    robot = solver.robot
    start = (
        np.tile(robot.home_configuration, N_ARMS)
        if q_start is None
        else as_array(q_start, (JOINTS_PER_ARM * N_ARMS,), "q_start")
    )
    targets_p, targets_r = robot.tool_targets(trajectory.centres_mm, trajectory.rotations)
    n = trajectory.n_points
    q = np.zeros((n, JOINTS_PER_ARM * N_ARMS))
    pos_err = np.zeros((n, N_ARMS))
    rot_err = np.zeros((n, N_ARMS))
    success = np.zeros((n, N_ARMS), dtype=bool)
    iterations = np.zeros((n, N_ARMS), dtype=np.int64)
    times = np.zeros((n, N_ARMS))
    status: list[tuple[str, str]] = []
    seeds = np.random.SeedSequence(seed).generate_state(n * N_ARMS).reshape(n, N_ARMS)
    ref = start.reshape(N_ARMS, JOINTS_PER_ARM).copy()
    for i in range(n):
        results = solver.solve_many(targets_p[i], targets_r[i], ref, seeds=seeds[i].tolist())
        for arm, result in enumerate(results):
            cols = slice(arm * JOINTS_PER_ARM, (arm + 1) * JOINTS_PER_ARM)
            q[i, cols] = result.q_rad
            pos_err[i, arm] = result.position_error_mm
            rot_err[i, arm] = result.orientation_error_rad
            success[i, arm] = result.success
            iterations[i, arm] = result.iterations
            times[i, arm] = result.solve_time_s
            if not result.success and raise_on_failure:
                raise IKFailedError(i, arm + 1, result.position_error_mm,
                                    result.orientation_error_rad, result.status)
            ref[arm] = result.q_rad
        status.append((results[0].status, results[1].status))
        if progress is not None:
            progress(i)
    return TrajectoryIKResult(
        solver.name, trajectory, q, pos_err, rot_err, success, iterations, times, tuple(status)
    )
