"""Closed-loop inverse kinematics of a tree: its output frames along a path, loops held closed.

One problem over every joint of the tree (:class:`ClosedLoopProblem`, built
once in CasADi from the tree's symbolic kinematics, the targets as
parameters): the loop closures (the tree's closure residual) and the output
task, per output frame its origin's offset from its target over L and, when
the task is ``pose``, the rotation vector from the target orientation to the
frame's. Each point is solved from the previous one (a path stays in one
assembly mode), two ways:

- :func:`track_output_path`, Newton's method with least-norm steps
  ``dq = -J^+ F`` by SVD in the joints' units per L: dependent closure rows
  and idle motions leave ``J`` rank deficient, and the least-norm step moves
  the joints least (the paper's redundancy rule), so idle motions stay where
  they were;
- :func:`solve_output_path_ipopt`, IPOPT on ``min |D^-1 (q - q_prev)|^2``
  subject to the same residual and the joint limits: the least displacement
  exactly, one NLP built once and solved per point.

A point is reached when every loop closes within 1e-9 mm and 1e-9 rad and
every output frame is within 1e-6 mm and 1e-6 rad of its target (the tracked
rows only); otherwise :class:`~dualarm_opt.exceptions.IKFailedError` names it.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Literal

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray
from dualarm_opt.exceptions import IKFailedError, InvalidInputError, InvalidParameterError
from dualarm_opt.kinematics import BatchEvaluator
from dualarm_opt.kinematics.damped_newton import NewtonSettings, damped_newton
from dualarm_opt.kinematics.pose_problem import (
    log_jacobian_inverse,
    pose_residual,
    rotation_vector,
)
from dualarm_opt.mechanism.tree import TreeMechanism
from dualarm_opt.rotations import rotation_angles

#: The output task: the output frames' full poses, or their origins only.
Task = Literal["pose", "position"]
#: A loop is closed within these [mm] and [rad] ...
LOOP_TOL_MM, LOOP_TOL_RAD = 1e-9, 1e-9
#: ... and an output frame on its target within these [mm] and [rad].
OUTPUT_TOL_MM, OUTPUT_TOL_RAD = 1e-6, 1e-6
#: The untracked output coordinates may be off by this much (dimensionless: 1e-6 L, about
#: 1e-3 mm for a robot of 1 m), as a nearly planar linkage leaves them.
UNTRACKED_TOL = 1e-6
#: Newton's iteration per point: 40 steps at most, solved below 1e-14 (dimensionless).
NEWTON = NewtonSettings(max_steps=40, tol=1e-14)


@dataclass(frozen=True)
class OutputPath:
    """A tree's configurations along its output path, and how well they meet it.

    Attributes
    ----------
    q
        Every independent joint at every point, (m, n) [rad, or mm for a prismatic joint].
    loop_gap_mm, loop_angle_rad
        The worst loop's gap at every point (m,) [mm], [rad].
    output_error_mm, output_angle_rad
        The worst output frame's distance from its target (m,) [mm], and its
        angle [rad] (0 when the task is ``position``).
    iterations
        Newton steps (or IPOPT iterations) at every point (m,).
    method
        ``"newton"`` or ``"ipopt"``.
    """

    q: FloatArray
    loop_gap_mm: FloatArray
    loop_angle_rad: FloatArray
    output_error_mm: FloatArray
    output_angle_rad: FloatArray
    iterations: np.ndarray[Any, np.dtype[np.int64]]
    method: str


class ClosedLoopProblem:
    """The closed-loop IK problem of a tree (module docstring), built once.

    Parameters
    ----------
    tree
        The mechanism; it needs an output frame.
    at
        A closed configuration where the tracked output coordinates are
        decided (the path's start) [rad, or mm].
    task
        ``pose`` or ``position``: what of each output frame is tracked.

    Notes
    -----
    Of the task's coordinates, those the output can move at ``at`` are
    tracked (:attr:`directions`, the column space of ``J_task N`` above 1e-6
    of its largest singular value): a planar robot's off-plane coordinate, a
    Delta robot's orientation or the coordinate a nearly planar linkage
    moves by 1e-7 of the others are left to the mechanism. Tracking them
    would ask the joints for huge motions.
    """

    def __init__(self, tree: TreeMechanism, at: ArrayLike, task: Task = "pose") -> None:
        if not tree.output_frames:
            raise InvalidParameterError(f"{tree.name}: closed-loop IK needs an output frame "
                                        "(output_frame=...)", parameter="output_frame")
        if task not in ("pose", "position"):
            raise InvalidParameterError(f"task must be pose or position, got {task!r}",
                                        parameter="task")
        self.tree = tree
        self.task: Task = task
        self.length_mm = tree.characteristic_length_mm
        self.units = np.where(tree.prismatic, self.length_mm, 1.0)
        q = ca.SX.sym("q", tree.n_joints)
        targets = ca.SX.sym("targets", 12 * len(tree.output_frames))
        residual, jacobian = self._residual(q, targets)
        #: (q, targets (12 per output frame: position [mm], rotation row by row)) -> (F, J).
        self.function = ca.Function("closed_loop_ik", [q, targets], [residual, jacobian])
        self._shape = jacobian.shape
        #: F and J in one column, evaluated on numpy buffers (compiled once it pays).
        self._stacked = BatchEvaluator(ca.Function(
            "closed_loop_ik_stacked", [q, targets], [ca.vertcat(residual, ca.vec(jacobian))]),
            1, compile=True)
        smooth = self._smooth_residual(q, targets)
        #: The same constraints, smooth to every order (the skew part, not the rotation
        #: vector, whose norm has no derivative at 0): IPOPT's, with their Jacobian.
        self.smooth_function = ca.Function("closed_loop_smooth", [q, targets],
                                           [smooth, ca.jacobian(smooth, q)])
        self._symbols = (q, targets, smooth)
        start = tree.check_configuration(at, "at")
        #: The tracked output coordinates: an orthonormal basis (task rows, tracked).
        self.directions = self._directions(start)

    def _directions(self, at: FloatArray) -> FloatArray:
        here = self.pack(np.array([[self.tree.loop_frame_poses(at)[f]
                                    for f in self.tree.output_frames]]))[0]
        _, jac = self.function(at, here)
        jac = np.asarray(jac) * self.units
        c = self.n_closure
        _, s, vt = np.linalg.svd(jac[:c], full_matrices=True)
        null = vt[int(np.sum(s > 1e-8 * s[0])) if s.size else 0:].T
        u, s, _ = np.linalg.svd(jac[c:] @ null, full_matrices=False)
        return np.ascontiguousarray(u[:, :int(np.sum(s > 1e-6 * s[0])) if s.size else 0])

    @property
    def n_closure(self) -> int:
        """Rows of the closure residual."""
        return self.tree.n_closure_rows

    def _residual(self, q: ca.SX, targets: ca.SX) -> tuple[ca.SX, ca.SX]:
        tree = self.tree
        closure, closure_jacobian = tree.closure_residual_function(q)
        poses, jacobians = tree.symbolic_frames(q)
        where = {n: k for k, n in enumerate(tree.kinematic_frames)}
        values, rows = [closure], [closure_jacobian]
        for i, frame in enumerate(tree.output_frames):
            pose, jac = poses[where[frame]], jacobians[where[frame]]
            target_p = targets[12 * i:12 * i + 3]
            target_r = ca.reshape(targets[12 * i + 3:12 * i + 12], 3, 3).T
            values.append((pose[:3, 3] - target_p) / self.length_mm)
            rows.append(jac[3:, :] / self.length_mm)
            if self.task == "pose":
                phi = rotation_vector(target_r.T @ pose[:3, :3])
                values.append(phi)
                rows.append(log_jacobian_inverse(phi) @ target_r.T @ jac[:3, :])
        return ca.vertcat(*values), ca.vertcat(*rows)

    def _smooth_residual(self, q: ca.SX, targets: ca.SX) -> ca.SX:
        tree = self.tree
        poses, _ = tree.symbolic_frames(q)
        where = {n: k for k, n in enumerate(tree.kinematic_frames)}
        rows = []
        for loop in tree.loops:
            a, b = poses[where[loop.frame_a]], poses[where[loop.frame_b]]
            full = pose_residual(a[:3, 3], a[:3, :3], b[:3, 3], b[:3, :3], self.length_mm)
            rows.append(full if loop.kind == "6d" else full[:3])
        for i, frame in enumerate(tree.output_frames):
            pose = poses[where[frame]]
            target_r = ca.reshape(targets[12 * i + 3:12 * i + 12], 3, 3).T
            full = pose_residual(pose[:3, 3], pose[:3, :3], targets[12 * i:12 * i + 3], target_r,
                                 self.length_mm)
            rows.append(full if self.task == "pose" else full[:3])
        out: ca.SX = ca.vertcat(*rows)
        return out

    def independent_rows(self, q: FloatArray, packed: FloatArray) -> tuple[int, ...]:
        """The closure rows of the smooth residual whose Jacobian rows are independent at ``q``.

        Loops that repeat constraints give dependent rows, which make the NLP
        over-constrained; the rows kept are those of QR with column pivoting
        of ``J^T``, a rank decided at 1e-9 relative.
        """
        from scipy.linalg import qr

        _, jac = (np.asarray(v) for v in self.smooth_function(q, packed))
        jac = jac[:self.n_closure]
        _, r, pivots = qr((jac * self.units).T, mode="economic", pivoting=True)
        diagonal = np.abs(np.diag(r))
        rank = int(np.sum(diagonal > 1e-9 * diagonal[0])) if diagonal.size else 0
        return tuple(sorted(int(p) for p in pivots[:rank]))

    def pack(self, targets: ArrayLike) -> FloatArray:
        """Packed targets (m, 12 k) of output poses (m, k, 4, 4) [mm]."""
        t = np.asarray(targets, dtype=float)
        return np.concatenate([t[:, :, :3, 3], t[:, :, :3, :3].reshape(*t.shape[:2], 9)],
                              axis=2).reshape(t.shape[0], -1)

    def errors(self, q: FloatArray, targets: FloatArray) -> tuple[float, float, float, float]:
        """Worst loop gap [mm], angle [rad]; worst output error [mm], [rad] at ``q``.

        The output error is that of the tracked coordinates (:attr:`directions`);
        infinite where the untracked ones are off by more than
        :data:`UNTRACKED_TOL` (a path the output cannot follow: a planar
        robot asked to leave its plane).
        """
        tree = self.tree
        poses = tree.loop_frame_poses(q)
        gaps, angles = [0.0], [0.0]
        for loop in tree.loops:
            a, b = poses[loop.frame_a], poses[loop.frame_b]
            gaps.append(float(np.linalg.norm(a[:3, 3] - b[:3, 3])))
            if loop.kind == "6d":
                angles.append(float(rotation_angles(a[None, :3, :3], b[None, :3, :3])[0]))
        value, _ = self.function(q, self.pack(targets[None])[0])
        output = np.asarray(value).ravel()[self.n_closure:]
        tracked = self.directions @ (self.directions.T @ output)
        if np.linalg.norm(output - tracked) > UNTRACKED_TOL:
            return max(gaps), max(angles), np.inf, np.inf  # the path leaves the output's motion
        per_frame = tracked.reshape(len(tree.output_frames), -1)  # (p / L; phi) or (p / L)
        distance = np.linalg.norm(per_frame[:, :3], axis=1) * self.length_mm
        turn = np.linalg.norm(per_frame[:, 3:], axis=1) if self.task == "pose" else [0.0]
        return max(gaps), max(angles), float(np.max(distance)), float(np.max(turn))

    def reached(self, errors: tuple[float, float, float, float]) -> bool:
        """Whether errors (:meth:`errors`) are within the tolerances of the module docstring."""
        gap, angle, distance, turn = errors
        return (gap <= LOOP_TOL_MM and angle <= LOOP_TOL_RAD and distance <= OUTPUT_TOL_MM
                and turn <= OUTPUT_TOL_RAD)

    def _evaluate(self, q: FloatArray, packed: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The closure rows and the tracked output coordinates, with their Jacobian."""
        rows, cols = self._shape
        out = self._stacked(q, packed)
        f, c = out[:rows], self.n_closure
        jac = out[rows:].reshape(cols, rows).T  # CasADi's vec stacks the columns
        w = self.directions
        return np.concatenate([f[:c], w.T @ f[c:]]), np.vstack([jac[:c], w.T @ jac[c:]])

    def newton(self, start: FloatArray, packed: FloatArray) -> tuple[FloatArray, int]:
        """Newton's method with damped least-norm steps from ``start`` (module docstring).

        :func:`~dualarm_opt.kinematics.damped_newton.damped_newton`: the damping
        from 1e-6 of the largest singular value down to 1e-10, so a nearly
        dependent row (a coordinate the output almost cannot move) cannot
        throw the joints far.
        """
        run = damped_newton(lambda q: self._evaluate(q, packed), start, NEWTON,
                            units=self.units, lower=self.tree.lower_limits,
                            upper=self.tree.upper_limits)
        return run.q, run.steps

    @lru_cache(maxsize=4)  # noqa: B019 - one NLP per set of rows, the problem lives long
    def _ipopt(self, rows: tuple[int, ...]) -> ca.Function:
        q, targets, residual = self._symbols
        previous = ca.SX.sym("previous", self.tree.n_joints)
        scaled = (q - previous) / ca.DM(self.units)
        c = self.n_closure
        tracked = ca.DM(self.directions).T @ residual[c:]
        nlp = {"x": q, "p": ca.vertcat(targets, previous), "f": ca.sumsqr(scaled),
               "g": ca.vertcat(residual[list(rows)], tracked)}
        options: dict[str, Any] = {"print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes",
                   "ipopt.tol": 1e-14, "ipopt.constr_viol_tol": 1e-13,
                   "ipopt.max_iter": 200}
        return ca.nlpsol("closed_loop_ipopt", "ipopt", nlp, options)

    def ipopt(self, start: FloatArray, packed: FloatArray) -> tuple[FloatArray, int]:
        """IPOPT's least displacement from ``start`` meeting the residual (module docstring).

        The NLP holds the independent rows of the smooth residual at ``start``
        (:meth:`independent_rows`).
        """
        solver = self._ipopt(self.independent_rows(start, packed))
        lower = np.where(np.isfinite(self.tree.lower_limits), self.tree.lower_limits, -ca.inf)
        upper = np.where(np.isfinite(self.tree.upper_limits), self.tree.upper_limits, ca.inf)
        out = solver(x0=start, p=np.concatenate([packed, start]), lbx=lower, ubx=upper, lbg=0,
                     ubg=0)
        return np.asarray(out["x"]).ravel(), int(solver.stats()["iter_count"])


def _solve_path(problem: ClosedLoopProblem, start: ArrayLike, targets: ArrayLike,
                method: str) -> OutputPath:
    tree = problem.tree
    poses = np.asarray(targets, dtype=float)
    if poses.ndim != 4 or poses.shape[1:] != (len(tree.output_frames), 4, 4):
        raise InvalidParameterError(f"targets need shape (m, {len(tree.output_frames)}, 4, 4): "
                                    "a pose per output frame per point", parameter="targets")
    packed = problem.pack(poses)
    q = tree.check_configuration(start, "start")
    rows, errors, steps = [], [], []
    for index in range(poses.shape[0]):
        solve = problem.newton if method == "newton" else problem.ipopt
        q, count = solve(q, packed[index])
        found = problem.errors(q, poses[index])
        if not np.isfinite(found[2]):
            raise InvalidInputError(
                f"trajectory: at point {index} the path leaves the motions the output can make "
                "(it moves a coordinate the mechanism cannot move, such as a planar robot's "
                "off-plane one)", parameter="trajectory")
        if not problem.reached(found):
            raise IKFailedError(index, 1, found[2], found[3],
                                f"{method}: loops {found[0]:.2e} mm, {found[1]:.2e} rad apart",
                                solver=method, limb_name=tree.output_frame)
        rows.append(q)
        errors.append(found)
        steps.append(count)
    e = np.array(errors)
    return OutputPath(np.array(rows), e[:, 0], e[:, 1], e[:, 2], e[:, 3], np.array(steps),
                      method)


def track_output_path(problem: ClosedLoopProblem, start: ArrayLike,
                      targets: ArrayLike) -> OutputPath:
    """The configurations along output targets (m, frames, 4, 4) [mm], by Newton's method.

    ``start``: a closed configuration near the first target [rad, or mm].
    Raises :class:`~dualarm_opt.exceptions.IKFailedError` at the first point
    not reached, naming it, the distance and the loops' gaps.
    """
    return _solve_path(problem, start, targets, "newton")


def solve_output_path_ipopt(problem: ClosedLoopProblem, start: ArrayLike,
                            targets: ArrayLike) -> OutputPath:
    """The configurations along output targets by IPOPT, least displacement exactly."""
    return _solve_path(problem, start, targets, "ipopt")
