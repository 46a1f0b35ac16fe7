"""The solver interface shared by every IK solver, and the trajectory driver."""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array, as_rotations
from dualarm_opt.checks import positive_float, positive_int
from dualarm_opt.exceptions import IKFailedError, InvalidInputError, InvalidParameterError
from dualarm_opt.kinematics import MappedFunctions
from dualarm_opt.mechanism.mechanism import Mechanism
from dualarm_opt.rotations import rotation_angles
from dualarm_opt.trajectory import Trajectory

#: Default acceptance tolerances of the exact solvers (ipopt, qp).
EXACT_POSITION_TOL_MM = 1e-10
EXACT_ORIENTATION_TOL_RAD = 1e-11


@runtime_checkable
class ArmModel(Protocol):
    """What an IK solver needs of the serial chain it solves (one limb, in its base frame).

    :class:`~dualarm_opt.mechanism.limb_model.LimbModel` is the library's
    (one limb of any mechanism); any object with these members will do.
    """

    @property
    def arm_joints(self) -> int:
        """Independent joints of the chain."""

    @property
    def lower_limits_rad(self) -> FloatArray:
        """Lower limits [rad] or [mm], shape (arm_joints,)."""

    @property
    def upper_limits_rad(self) -> FloatArray:
        """Upper limits [rad] or [mm], shape (arm_joints,)."""

    @property
    def prismatic(self) -> np.ndarray[Any, np.dtype[np.bool_]]:
        """Per joint, whether it is prismatic (its values in mm, not rad)."""

    @property
    def characteristic_length_mm(self) -> float:
        """Length that scales position errors against orientation errors [mm]."""

    @property
    def fk_function(self) -> Any:
        """CasADi function q -> tip position (3) [mm] and rotation (9, row by row)."""

    @property
    def jacobian_function(self) -> Any:
        """CasADi function q -> dp/dq (3 x n) and the angular Jacobian (3 x n)."""

    def arm_fk(self, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Numeric tip position (3,) [mm] and rotation (3, 3)."""


@dataclass(frozen=True)
class IKResult:
    """Result of one single-limb IK solve, the same for every solver.

    Attributes
    ----------
    q_rad
        The limb's independent joints (n,) [rad] or [mm], always within the
        joint limits.
    position_error_mm
        ``|p(q) - p_target|`` on the true FK [mm].
    orientation_error_rad
        Geodesic angle between R(q) and R_target [rad].
    success
        The pose is reached: the position error and the true (geodesic)
        orientation error are both within the solver's tolerances.
    iterations
        Solver iterations.
    status
        Solver status text; it says so when the objective does not pin the
        orientation and the orientation was not reached.
    solve_time_s
        Wall-clock time of the solve [s]; when several limbs are solved in one
        call (:meth:`IKSolver.solve_many`), this limb's equal share of it.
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
    """What a solver back-end returns before the common checks.

    There is no "converged" flag: success is decided on the true pose errors
    only, never on the back-end's own status (which goes into ``status``).
    """

    q_rad: FloatArray
    iterations: int
    status: str


class IKSolver(ABC):
    """Inverse kinematics of one limb, built once per limb model, solved many times.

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
    #: Whether a cold start searches beyond ``q_ref`` (see :meth:`solve_many`).
    searches: ClassVar[bool] = False
    #: Whether its solution depends on a seed (a swarm): studies run it once per seed.
    stochastic: ClassVar[bool] = False
    default_position_tol_mm: ClassVar[float] = EXACT_POSITION_TOL_MM
    default_orientation_tol_rad: ClassVar[float] = EXACT_ORIENTATION_TOL_RAD

    def __init__(
        self,
        robot: ArmModel,
        *,
        position_tol_mm: float | None = None,
        orientation_tol_rad: float | None = None,
    ) -> None:
        if not isinstance(robot, ArmModel):
            raise InvalidParameterError(
                f"robot must be a LimbModel (or another ArmModel), got {type(robot).__name__}"
            )
        self.robot = robot
        self._mapped = MappedFunctions()
        self.position_tol_mm = positive_float(
            "position_tol_mm",
            self.default_position_tol_mm if position_tol_mm is None else position_tol_mm,
        )
        if orientation_tol_rad is None:
            orientation_tol_rad = self.default_orientation_tol_rad
        self.orientation_tol_rad = positive_float("orientation_tol_rad", orientation_tol_rad)

    @property
    def pins_orientation(self) -> bool:
        """Whether the objective constrains the full orientation.

        When it does not (the paper's PSO objective), a trajectory solve fails
        only on the position error, and results that miss the orientation are
        reported as such (``success`` False, the status says why).
        """
        return True

    @abstractmethod
    def _solve(
        self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray, *, seed: int
    ) -> RawSolution:
        """Solve for one limb; ``q_ref`` lies within the limits."""

    def options(self) -> dict[str, Any]:
        """The solver's settings, for reports."""
        return {"position_tol_mm": self.position_tol_mm,
                "orientation_tol_rad": self.orientation_tol_rad}

    def _solve_many(
        self, positions_mm: FloatArray, rotations: FloatArray, q_refs: FloatArray,
        seeds: Sequence[int], *, cold: bool = False,
    ) -> tuple[list[RawSolution], float]:
        """Solve several independent limbs; return the solutions and the time [s].

        The default solves one limb after the other; a back-end may solve them in
        one problem. The time is shared equally between the limbs in the results.
        ``cold`` says that ``q_refs`` are no warm starts (a single pose, or a
        trajectory's first point): a back-end may then search further (the
        default ignores it).
        """
        start = time.perf_counter()
        raws = [
            self._solve(p, r, q, seed=s)
            for p, r, q, s in zip(positions_mm, rotations, q_refs, seeds, strict=True)
        ]
        return raws, time.perf_counter() - start

    def _solve_sequence(self, positions_mm: FloatArray, rotations: FloatArray,
                        q_start: FloatArray) -> tuple[list[RawSolution], float] | None:
        """Solve one limb's targets (m, ...) in order, each warm-started from the previous one.

        A back-end that can follow a sequence faster than the point-by-point
        driver (a closed form) returns the solutions and the time [s]; the
        default None leaves the points to :func:`solve_trajectory`'s loop.
        ``q_start`` is the reference of the first target.
        """
        return None

    def solve_many(
        self, positions_mm: ArrayLike, rotations: ArrayLike, q_refs: ArrayLike,
        *, seeds: Sequence[int] | None = None, cold: bool = True,
    ) -> list[IKResult]:
        """Solve the IK of ``k`` limbs of this chain at once, each in its own base frame.

        Parameters
        ----------
        positions_mm
            Target grasp points, shape (k, 3) [mm].
        rotations
            Target tool rotations, shape (k, 3, 3).
        q_refs
            Reference configurations, shape (k, n) [rad] or [mm]; clipped into the limits.
        seeds
            One seed per limb for the stochastic solvers and the restart
            search (default 0, 1, ...).
        cold
            The references are no warm starts (default): a solver with a
            restart search (``ipopt``) searches for the pose from seeded random
            in-limit starts too. Trajectory tracking passes False after the
            first point, where the previous point's solution is the start.
        """
        p = as_array(positions_mm, (-1, 3), "target positions")
        k = p.shape[0]
        if k == 0:
            raise InvalidInputError("target positions: at least one target is needed")
        r = as_rotations(rotations, k, "target rotation")
        if seeds is None:
            seeds = list(range(k))
        elif len(seeds) != k:
            raise InvalidInputError(f"seeds: one seed per target is needed, got {len(seeds)} "
                                    f"for {k} targets")
        seeds = [positive_int("seed", s, minimum=0) for s in seeds]
        refs = np.clip(
            as_array(q_refs, (k, self.robot.arm_joints), "q_ref"),
            self.robot.lower_limits_rad, self.robot.upper_limits_rad,
        )
        raws, elapsed = self._solve_many(p, r, refs, seeds, cold=cold)
        qs = [self.clip(raw.q_rad) for raw in raws]
        errors = self.pose_errors(np.array(qs), p, r)
        return [self.result(q, raw, errs, elapsed / k)
                for q, raw, errs in zip(qs, raws, errors, strict=True)]

    def clip(self, q: FloatArray) -> FloatArray:
        """``q`` clipped into the joint limits."""
        return np.clip(q, self.robot.lower_limits_rad, self.robot.upper_limits_rad)

    def result(self, q: FloatArray, raw: RawSolution, errors: tuple[float, float],
               time_s: float) -> IKResult:
        """The checked result of a back-end's solution ``q`` (clipped) with its pose errors.

        Success means the pose is reached: both errors within the tolerances.
        """
        pos_err, rot_err = errors
        orientation_ok = rot_err <= self.orientation_tol_rad
        status = raw.status
        if not (orientation_ok or self.pins_orientation):
            status += (f"; orientation not enforced by the {self.name} objective "
                       f"(error {rot_err:.3g} rad)")
        ok = pos_err <= self.position_tol_mm and orientation_ok
        return IKResult(q, pos_err, rot_err, ok, raw.iterations, status, time_s)

    def pose_errors(self, q: FloatArray, positions_mm: FloatArray,
                    rotations: FloatArray) -> list[tuple[float, float]]:
        """Position error [mm] and geodesic orientation error [rad] of solutions (m, n).

        Measured on the true FK, all in one mapped call; each norm and angle is
        taken alone, so the numbers do not depend on how many are checked.
        """
        m = q.shape[0]
        if m == 0:
            return []
        p, r = self._mapped(self.robot.fk_function, m)(q.T)
        tips = np.asarray(p).T
        tip_rotations = np.asarray(r).T.reshape(-1, 3, 3)
        angles = rotation_angles(tip_rotations, rotations)
        distances = np.sqrt(np.sum((tips - positions_mm) ** 2, axis=1))
        return list(zip(distances.tolist(), angles.tolist(), strict=True))

    def solve(
        self, position_mm: ArrayLike, rotation: ArrayLike, q_ref: ArrayLike, *, seed: int = 0
    ) -> IKResult:
        """Solve the IK of one limb for a tip target in its base frame.

        Parameters
        ----------
        position_mm
            Target tip position (3,) [mm], limb base frame.
        rotation
            Target tool rotation (3, 3).
        q_ref
            Reference configuration (n,) [rad] or [mm], for example the previous point's
            solution; clipped into the joint limits.
        seed
            Seed of the stochastic solvers (ignored by the deterministic ones),
            a non-negative integer.
        """
        p = as_array(position_mm, (3,), "target position")
        r = as_array(rotation, (3, 3), "target rotation")
        q = as_array(q_ref, (self.robot.arm_joints,), "q_ref")
        return self.solve_many(p[None], r[None], q[None], seeds=[seed])[0]


@dataclass(frozen=True)
class TrajectoryIKResult:
    """IK of every limb at every point of a trajectory (k limbs, n points).

    Attributes
    ----------
    solver
        Registry name of the solver.
    trajectory
        The trajectory solved.
    q_rad
        Every independent joint, limb after limb, shape (n, n_joints) [rad] or [mm].
    position_error_mm, orientation_error_rad
        Per point and limb, shape (n, k) [mm], [rad].
    success, iterations, solve_time_s
        Per point and limb, shape (n, k); times in [s].
    status
        Per point, each limb's status text.
    platform_error_mm, platform_angle_rad
        Per point and limb, the distance [mm] and angle [rad] between the
        platform pose implied by that limb's FK and the planned one, shape (n, k).
    closure_gap_mm, closure_angle_rad
        Per point, the largest distance [mm] between the platform centre
        implied by limb 1 and that implied by another limb, and the largest
        angle [rad] between their platform orientations, shape (n,): the
        closed chain is closed when both vanish.
    position_tol_mm, orientation_tol_rad
        The solver's tolerances that decide ``success`` [mm], [rad].
    pins_orientation
        Whether the solver's objective constrains the orientation
        (:attr:`IKSolver.pins_orientation`).
    """

    solver: str
    trajectory: Trajectory
    q_rad: FloatArray
    position_error_mm: FloatArray
    orientation_error_rad: FloatArray
    success: np.ndarray[Any, np.dtype[np.bool_]]
    iterations: np.ndarray[Any, np.dtype[np.int64]]
    solve_time_s: FloatArray
    status: tuple[tuple[str, ...], ...]
    platform_error_mm: FloatArray
    platform_angle_rad: FloatArray
    closure_gap_mm: FloatArray
    closure_angle_rad: FloatArray
    position_tol_mm: float
    orientation_tol_rad: float
    pins_orientation: bool

    @property
    def all_success(self) -> bool:
        """Whether every limb reached its pose at every point."""
        return bool(np.all(self.success))

    @property
    def position_reached(self) -> np.ndarray[Any, np.dtype[np.bool_]]:
        """Per point and limb, whether the position error is within the tolerance."""
        return np.asarray(self.position_error_mm <= self.position_tol_mm)

    @property
    def first_failure(self) -> tuple[int, int] | None:
        """(0-based point index, 1-based limb) of the first failure, or None."""
        bad = np.argwhere(~self.success)
        return None if bad.size == 0 else (int(bad[0, 0]), int(bad[0, 1]) + 1)

    def error_rows(self, limb_names: Sequence[str]) -> list[dict[str, Any]]:
        """Per point: each limb's pose errors and whether its pose is reached, the closure.

        Columns ``point``, per limb ``NAME`` of ``limb_names``
        ``position_error_NAME_mm``, ``orientation_error_NAME_rad``,
        ``platform_error_NAME_mm``, ``pose_reached_NAME``, then
        ``closure_gap_mm`` and ``closure_angle_rad``.
        """
        rows = []
        for i in range(self.trajectory.n_points):
            row: dict[str, Any] = {"point": i}
            for a, name in enumerate(limb_names):
                row[f"position_error_{name}_mm"] = float(self.position_error_mm[i, a])
                row[f"orientation_error_{name}_rad"] = float(self.orientation_error_rad[i, a])
                row[f"platform_error_{name}_mm"] = float(self.platform_error_mm[i, a])
                row[f"pose_reached_{name}"] = bool(self.success[i, a])
            row["closure_gap_mm"] = float(self.closure_gap_mm[i])
            row["closure_angle_rad"] = float(self.closure_angle_rad[i])
            rows.append(row)
        return rows


@dataclass(frozen=True)
class LimbSolvers:
    """One IK solver per limb of a mechanism, built once (see :func:`make_limb_solvers`).

    Limbs with the same chain share one solver object, which solves them
    together (in one :meth:`IKSolver.solve_many` call per point).

    Attributes
    ----------
    mechanism
        The mechanism.
    solvers
        The solver of each limb, in limb order, each built on a model of that
        limb in its base frame.
    """

    mechanism: Mechanism
    solvers: tuple[IKSolver, ...]

    def __post_init__(self) -> None:
        """Check one solver per limb, of one registered kind, sized for its limb."""
        limbs = self.mechanism.limbs
        if len(self.solvers) != len(limbs) or not all(
                isinstance(s, IKSolver) and s.robot.arm_joints == limb.n_independent
                for s, limb in zip(self.solvers, limbs, strict=False)):
            raise InvalidParameterError(
                f"solvers: one per limb of mechanism {self.mechanism.name!r}, in limb order, "
                "each built on that limb's model"
            )
        if len({s.name for s in self.solvers}) != 1:
            raise InvalidParameterError("solvers: every limb needs the same kind of solver")

    @property
    def name(self) -> str:
        """Registry name of the solvers."""
        return self.solvers[0].name

    def options(self) -> dict[str, Any]:
        """The first limb's solver settings, for reports (every limb's are built alike)."""
        return self.solvers[0].options()

    def groups(self) -> list[tuple[IKSolver, list[int]]]:
        """Each distinct solver with the 0-based limbs it solves."""
        out: dict[int, tuple[IKSolver, list[int]]] = {}
        for limb, solver in enumerate(self.solvers):
            out.setdefault(id(solver), (solver, []))[1].append(limb)
        return list(out.values())


def solve_trajectory(
    solvers: LimbSolvers,
    trajectory: Trajectory,
    *,
    q_start: ArrayLike | None = None,
    seed: int = 0,
    raise_on_failure: bool = True,
    progress: Callable[[int], None] | None = None,
) -> TrajectoryIKResult:
    """Solve every limb at every point, each warm-started from the previous point.

    Parameters
    ----------
    solvers
        The mechanism's limb solvers (:func:`~dualarm_opt.solvers.make_limb_solvers`).
    trajectory
        The platform trajectory.
    q_start
        Reference for the first point, every independent joint [rad] or [mm];
        default the mechanism's home configuration. The first point is
        warm-started from it; a limb that misses the pose from there is solved
        from a cold start (the ``ipopt`` restart search), so a trajectory may
        start anywhere the limbs can reach.
    seed
        Base seed; point i of limb a uses a seed derived from (seed, i, a).
    raise_on_failure
        Raise :class:`IKFailedError` at the first failing point (default);
        otherwise return per-point success.
    progress
        Called with the index of each finished point.
    """
    if not isinstance(solvers, LimbSolvers):
        raise InvalidParameterError(
            "solve_trajectory needs the limb solvers of a mechanism, "
            f"make_limb_solvers(name, mechanism); got {type(solvers).__name__}"
        )
    mechanism = solvers.mechanism
    start = (mechanism.home_configuration if q_start is None
             else mechanism.check_configuration(q_start, "q_start"))
    targets_p, targets_r = mechanism.limb_targets(trajectory.centres_mm, trajectory.rotations)
    tracked = _track(solvers.groups(), targets_p, targets_r,
                     [start[cols] for cols in mechanism.limb_slices], seed, raise_on_failure,
                     progress, [limb.name for limb in mechanism.limbs])
    return _result(solvers.solvers[0], trajectory, tracked,
                   *mechanism.platform_poses(tracked[0]))


_Tracked = tuple[FloatArray, FloatArray, FloatArray, np.ndarray[Any, np.dtype[np.bool_]],
                 np.ndarray[Any, np.dtype[np.int64]], FloatArray, tuple[tuple[str, ...], ...]]


def _track(
    groups: Sequence[tuple[IKSolver, list[int]]],
    targets_p: FloatArray,
    targets_r: FloatArray,
    start: Sequence[FloatArray],
    seed: int,
    raise_on_failure: bool,
    progress: Callable[[int], None] | None,
    names: Sequence[str],
) -> _Tracked:
    """Follow per-limb targets (n, k, ...) point by point, each limb warm-started.

    ``groups`` pairs each solver with the limbs it solves (together, in one
    :meth:`IKSolver.solve_many` call per point); ``names`` names the limbs in
    errors. At the first point a limb whose warm start from ``start`` misses
    the pose is solved again from a cold start (a solver that
    :attr:`~IKSolver.searches`). The points after the first are solved by
    the back-ends alone and checked together at the end, in one mapped FK call
    per limb (the same numbers as checking each point); a failure is raised
    for the first failing point, as soon as it is known. Returns the joints
    (n, sum of the limbs' joints) and, per point and limb, the errors,
    success, iterations, times and status texts.
    """
    seed = positive_int("seed", seed, minimum=0)
    n, k = targets_p.shape[:2]
    sizes = [len(q) for q in start]
    offsets = np.cumsum((0, *sizes))
    seeds = np.random.SeedSequence(seed).generate_state(n * k).reshape(n, k)
    ref = [np.array(q_limb, dtype=float) for q_limb in start]
    solved: list[list[tuple[FloatArray, RawSolution, float]]] = [[] for _ in range(k)]
    first: dict[int, IKResult] = {}
    for solver, limbs in groups:  # checked at once: a limb that misses may need a cold search
        refs = np.array([ref[a] for a in limbs])
        for limb, result in zip(limbs, _first_point(solver, targets_p[0, limbs],
                                                    targets_r[0, limbs], refs, seeds[0, limbs]),
                                strict=True):
            if raise_on_failure and _failed(solver, result):  # no start: stop now
                raise IKFailedError(0, limb + 1, result.position_error_mm,
                                    result.orientation_error_rad, result.status,
                                    solver.name, seed, names[limb])
            first[limb] = result
            ref[limb] = result.q_rad
    pointwise = [(solver, limbs) for solver, limbs in groups
                 if not _follow_alone(solver, limbs, targets_p, targets_r, ref, solved)]
    if progress is not None:
        progress(0)
    for i in range(1, n):
        for solver, limbs in pointwise:
            refs = np.array([ref[a] for a in limbs])
            raws, elapsed = solver._solve_many(targets_p[i, limbs], targets_r[i, limbs],
                                               np.array([solver.clip(r) for r in refs]),
                                               seeds[i, limbs].tolist(), cold=False)
            for limb, raw in zip(limbs, raws, strict=True):
                q_limb = solver.clip(raw.q_rad)
                solved[limb].append((q_limb, raw, elapsed / len(limbs)))
                ref[limb] = q_limb
        if progress is not None:
            progress(i)
    results = _checked(groups, solved, first, targets_p, targets_r)
    failure = next(((i, limb, solver) for i in range(n) for solver, limbs in groups
                    for limb in limbs if _failed(solver, results[limb][i])), None)
    if failure is not None and raise_on_failure:
        i, limb, solver = failure
        result = results[limb][i]
        raise IKFailedError(i, limb + 1, result.position_error_mm, result.orientation_error_rad,
                            result.status, solver.name, seed, names[limb])
    q = np.zeros((n, int(offsets[-1])))
    for limb in range(k):
        q[:, offsets[limb] : offsets[limb + 1]] = [r.q_rad for r in results[limb]]
    pos_err = np.array([[results[a][i].position_error_mm for a in range(k)] for i in range(n)])
    rot_err = np.array([[results[a][i].orientation_error_rad for a in range(k)]
                        for i in range(n)])
    success = np.array([[results[a][i].success for a in range(k)] for i in range(n)],
                       dtype=bool)
    iterations = np.array([[results[a][i].iterations for a in range(k)] for i in range(n)],
                          dtype=np.int64)
    times = np.array([[results[a][i].solve_time_s for a in range(k)] for i in range(n)])
    status = tuple(tuple(results[a][i].status for a in range(k)) for i in range(n))
    return q, pos_err, rot_err, success, iterations, times, status


def _follow_alone(
    solver: IKSolver, limbs: Sequence[int], targets_p: FloatArray, targets_r: FloatArray,
    ref: Sequence[FloatArray], solved: list[list[tuple[FloatArray, RawSolution, float]]],
) -> bool:
    """Solve the limbs' points after the first by the back-end's own sequence solver.

    Fills ``solved`` and returns True, or returns False at once when the
    back-end has none (:meth:`IKSolver._solve_sequence`).
    """
    for limb in limbs:
        sequence = solver._solve_sequence(targets_p[1:, limb], targets_r[1:, limb], ref[limb])
        if sequence is None:
            return False
        raws, elapsed = sequence
        qs = solver.clip(np.array([raw.q_rad for raw in raws]).reshape(len(raws), -1))
        solved[limb] = [(q, raw, elapsed / max(len(raws), 1))
                        for q, raw in zip(qs, raws, strict=True)]
    return True


def _first_point(solver: IKSolver, positions: FloatArray, rotations: FloatArray,
                 refs: FloatArray, seeds: np.ndarray[Any, Any]) -> list[IKResult]:
    """The first point: warm from the start, then a cold search for the limbs that missed."""
    results = solver.solve_many(positions, rotations, refs, seeds=seeds.tolist(), cold=False)
    missed = [j for j, r in enumerate(results) if not r.success]
    if missed and solver.searches:  # no warm start: search from cold
        found = solver.solve_many(positions[missed], rotations[missed], refs[missed],
                                  seeds=seeds[missed].tolist())
        for j, result in zip(missed, found, strict=True):
            results[j] = result
    return results


def _checked(
    groups: Sequence[tuple[IKSolver, list[int]]],
    solved: Sequence[Sequence[tuple[FloatArray, RawSolution, float]]],
    first: Mapping[int, IKResult],
    targets_p: FloatArray,
    targets_r: FloatArray,
) -> list[list[IKResult]]:
    """Every point's result per limb, the points after the first checked in one batch."""
    results: list[list[IKResult]] = [[] for _ in solved]
    for solver, limbs in groups:
        for limb in limbs:
            rest = solved[limb]
            q = np.array([s[0] for s in rest]).reshape(len(rest), -1)
            errors = solver.pose_errors(q, targets_p[1:, limb], targets_r[1:, limb])
            results[limb] = [first[limb]] + [
                solver.result(q_i, raw, errs, time_s)
                for (q_i, raw, time_s), errs in zip(rest, errors, strict=True)]
    return results


def _failed(solver: IKSolver, result: IKResult) -> bool:
    """A trajectory fails on the position, and on the orientation where the solver pins it."""
    return result.position_error_mm > solver.position_tol_mm or (
        solver.pins_orientation and not result.success)





def _result(
    solver: IKSolver, trajectory: Trajectory, tracked: _Tracked,
    platform_centres_mm: FloatArray, platform_rotations: FloatArray,
) -> TrajectoryIKResult:
    closure = closure_errors(platform_centres_mm, platform_rotations, trajectory)
    return TrajectoryIKResult(
        solver.name, trajectory, *tracked, *closure, solver.position_tol_mm,
        solver.orientation_tol_rad, solver.pins_orientation,
    )


def closure_errors(
    platform_centres_mm: FloatArray, platform_rotations: FloatArray, trajectory: Trajectory
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Closed-chain errors of the platform poses implied by each limb, shape (n, k, ...).

    Returns the platform error of each limb against the planned pose [mm]
    and its angle [rad] (both (n, k)), then the largest distance between
    limb 1's platform centre and another limb's [mm] and the largest angle
    between their platform orientations [rad] (both (n,); for two limbs, the
    gap between the two).
    """
    centres, rotations = platform_centres_mm, platform_rotations
    k = centres.shape[1]
    planned_c, planned_r = trajectory.centres_mm, trajectory.rotations
    platform_error = np.linalg.norm(centres - planned_c[:, None], axis=2)
    platform_angle = np.stack(
        [rotation_angles(rotations[:, a], planned_r) for a in range(k)], axis=1)
    gap = np.linalg.norm(centres[:, 1:] - centres[:, :1], axis=2).max(axis=1)
    angle = np.stack([rotation_angles(rotations[:, 0], rotations[:, a]) for a in range(1, k)],
                     axis=1).max(axis=1)
    return platform_error, platform_angle, gap, angle


