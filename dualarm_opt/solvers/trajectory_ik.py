"""Trajectory IK of a whole mechanism: every limb's solver at every point, and the closure.

:func:`solve_trajectory` drives the single-limb solvers of
:mod:`dualarm_opt.solvers.base` (one per limb, :class:`.LimbSolvers`) along a
platform trajectory, each limb warm-started from the previous point, and
measures how well the limbs' platform poses agree (:func:`closure_errors`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import positive_int
from dualarm_opt.exceptions import IKFailedError, InvalidParameterError
from dualarm_opt.mechanism.closure import closure_gaps
from dualarm_opt.mechanism.mechanism import Mechanism
from dualarm_opt.rotations import rotation_angles
from dualarm_opt.solvers.base import IKResult, IKSolver, RawSolution
from dualarm_opt.solvers.trajectory_result import LimbPaths, TrajectoryIKResult
from dualarm_opt.trajectory import Trajectory


@dataclass(frozen=True)
class LimbSolvers:
    """One IK solver per limb of a mechanism, built once.

    :func:`~dualarm_opt.solvers.registry.make_limb_solvers` builds them. Limbs with
    the same chain share one solver object, which solves them together (in
    one :meth:`~dualarm_opt.solvers.base.IKSolver.solve_many` call per point).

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
                isinstance(s, IKSolver) and s.limb.n_joints == limb.n_independent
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
        The mechanism's limb solvers (:func:`~dualarm_opt.solvers.registry.make_limb_solvers`).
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
        Raise :class:`~dualarm_opt.exceptions.IKFailedError` at the first failing point (default);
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
                   *mechanism.platform_poses(tracked.q))


#: Each solver with the 0-based limbs it solves together (:meth:`LimbSolvers.groups`).
_Groups = Sequence[tuple[IKSolver, list[int]]]
#: A point of one limb solved by a back-end: its joints (clipped), the raw solution and
#: the limb's share of the solve time [s].
_Solved = tuple[FloatArray, RawSolution, float]


def _track(
    groups: _Groups,
    targets_p: FloatArray,
    targets_r: FloatArray,
    start: Sequence[FloatArray],
    seed: int,
    raise_on_failure: bool,
    progress: Callable[[int], None] | None,
    names: Sequence[str],
) -> LimbPaths:
    """Follow per-limb targets (n, k, ...) point by point, each limb warm-started.

    ``groups`` pairs each solver with the limbs it solves (together, in one
    :meth:`IKSolver.solve_many` call per point); ``names`` names the limbs in
    errors. At the first point a limb whose warm start from ``start`` misses
    the pose is solved again from a cold start (a solver that
    :attr:`~IKSolver.searches`). The points after the first are solved by
    the back-ends alone and checked together at the end, in one mapped FK call
    per limb (the same numbers as checking each point); a failure is raised
    for the first failing point, as soon as it is known.
    """
    seed = positive_int("seed", seed, minimum=0)
    n, k = targets_p.shape[:2]
    seeds = np.random.SeedSequence(seed).generate_state(n * k).reshape(n, k)
    ref = [np.array(q_limb, dtype=float) for q_limb in start]
    solved: list[list[_Solved]] = [[] for _ in range(k)]
    first: dict[int, IKResult] = {}
    for solver, limbs in groups:  # checked at once: a limb that misses may need a cold search
        refs = np.array([ref[a] for a in limbs])
        for limb, result in zip(limbs, _first_point(solver, targets_p[0, limbs],
                                                    targets_r[0, limbs], refs, seeds[0, limbs]),
                                strict=True):
            if raise_on_failure and _failed(solver, result):  # no start: stop now
                raise _failure(solver, 0, limb, result, seed, names)
            first[limb] = result
            ref[limb] = result.q
    pointwise = [(solver, limbs) for solver, limbs in groups
                 if not _follow_alone(solver, limbs, targets_p, targets_r, ref, solved)]
    if progress is not None:
        progress(0)
    _follow_pointwise(pointwise, targets_p, targets_r, seeds, ref, solved, progress)
    results = _checked(groups, solved, first, targets_p, targets_r)
    if raise_on_failure:
        _raise_first_failure(groups, results, seed, names)
    return _tabulated(results, [len(q) for q in start])


def _follow_alone(
    solver: IKSolver, limbs: Sequence[int], targets_p: FloatArray, targets_r: FloatArray,
    ref: Sequence[FloatArray], solved: list[list[_Solved]],
) -> bool:
    """Solve the limbs' points after the first by the back-end's own sequence solver.

    Fills ``solved`` and returns True, or returns False at once when the
    back-end has none (:meth:`IKSolver.solve_sequence_raw`).
    """
    for limb in limbs:
        sequence = solver.solve_sequence_raw(targets_p[1:, limb], targets_r[1:, limb],
                                             ref[limb])
        if sequence is None:
            return False
        raws, elapsed = sequence
        qs = solver.clip(np.array([raw.q for raw in raws]).reshape(len(raws), -1))
        solved[limb] = [(q, raw, elapsed / max(len(raws), 1))
                        for q, raw in zip(qs, raws, strict=True)]
    return True


def _follow_pointwise(
    groups: _Groups, targets_p: FloatArray, targets_r: FloatArray,
    seeds: np.ndarray[Any, Any], ref: list[FloatArray], solved: list[list[_Solved]],
    progress: Callable[[int], None] | None,
) -> None:
    """Solve the limbs' points after the first one by one, each from the previous solution.

    Appends to ``solved`` and moves ``ref`` along; ``progress`` is called
    after each point.
    """
    for i in range(1, targets_p.shape[0]):
        for solver, limbs in groups:
            refs = np.array([ref[a] for a in limbs])
            raws, elapsed = solver.solve_raw(targets_p[i, limbs], targets_r[i, limbs],
                                             np.array([solver.clip(r) for r in refs]),
                                             seeds[i, limbs].tolist(), cold=False)
            for limb, raw in zip(limbs, raws, strict=True):
                q_limb = solver.clip(raw.q)
                solved[limb].append((q_limb, raw, elapsed / len(limbs)))
                ref[limb] = q_limb
        if progress is not None:
            progress(i)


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
    groups: _Groups,
    solved: Sequence[Sequence[_Solved]],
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


def _failure(solver: IKSolver, point: int, limb: int, result: IKResult, seed: int,
             names: Sequence[str]) -> IKFailedError:
    """The error for ``result``, limb ``limb`` (0-based) failing at ``point`` (0-based)."""
    return IKFailedError(point, limb + 1, result.position_error_mm, result.orientation_error_rad,
                         result.status, solver.name, seed, names[limb])


def _raise_first_failure(groups: _Groups, results: Sequence[Sequence[IKResult]], seed: int,
                         names: Sequence[str]) -> None:
    """Raise :class:`.IKFailedError` for the first point at which a limb fails, if any."""
    n = len(results[0])
    failure = next(((i, limb, solver) for i in range(n) for solver, limbs in groups
                    for limb in limbs if _failed(solver, results[limb][i])), None)
    if failure is not None:
        i, limb, solver = failure
        raise _failure(solver, i, limb, results[limb][i], seed, names)


def _tabulated(results: Sequence[Sequence[IKResult]], sizes: Sequence[int]) -> LimbPaths:
    """The joints and the per point and limb fields of ``results[limb][point]``.

    ``sizes`` are the limbs' joint counts: limb a's joints fill its own
    columns of the joints, limb after limb.
    """
    n, k = len(results[0]), len(results)
    offsets = np.cumsum((0, *sizes))
    q = np.zeros((n, int(offsets[-1])))
    for limb in range(k):
        q[:, offsets[limb] : offsets[limb + 1]] = [r.q for r in results[limb]]
    points = [[results[a][i] for a in range(k)] for i in range(n)]
    return LimbPaths(
        q=q,
        position_error_mm=np.array([[r.position_error_mm for r in row] for row in points]),
        orientation_error_rad=np.array([[r.orientation_error_rad for r in row]
                                        for row in points]),
        success=np.array([[r.success for r in row] for row in points], dtype=bool),
        iterations=np.array([[r.iterations for r in row] for row in points], dtype=np.int64),
        solve_time_s=np.array([[r.solve_time_s for r in row] for row in points]),
        status=tuple(tuple(r.status for r in row) for row in points),
        methods=tuple(tuple(r.method for r in row) for row in points),
    )


def _result(
    solver: IKSolver, trajectory: Trajectory, tracked: LimbPaths,
    platform_centres_mm: FloatArray, platform_rotations: FloatArray,
) -> TrajectoryIKResult:
    """The trajectory's result: the tracked limbs, their closure and the solver's settings."""
    platform_error, platform_angle, gap, angle = closure_errors(
        platform_centres_mm, platform_rotations, trajectory)
    paths = {f.name: getattr(tracked, f.name) for f in fields(LimbPaths)}
    return TrajectoryIKResult(
        solver=solver.name, trajectory=trajectory, **paths, platform_error_mm=platform_error,
        platform_angle_rad=platform_angle, closure_gap_mm=gap, closure_angle_rad=angle,
        position_tol_mm=solver.position_tol_mm, orientation_tol_rad=solver.orientation_tol_rad,
        pins_orientation=solver.pins_orientation,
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
    gaps = closure_gaps(centres, rotations)
    return platform_error, platform_angle, gaps.gap_mm.max(axis=1), gaps.angle_rad.max(axis=1)
