"""Differential-IK tracker: a QP on joint increments per step, with cvxpy.

Each step solves::

    minimise   |J du - e|^2 + damping |du|^2
    subject to (q_lower - q) / s <= du <= (q_upper - q) / s,  |du| <= step_cap

for the normalised increment du = dq / s, where e is the pose error (position
scaled by the characteristic length, rotation vector of R_target R^T) and
``s = |e|``. Normalising keeps the QP data of order one however small the error
gets, so the tracker converges to the same tolerance as IPOPT. The problem is
a parametrised cvxpy problem (DPP), built once per robot and re-solved with
new parameter values.
"""

from __future__ import annotations

from typing import Any

import cvxpy as cp
import numpy as np
from scipy.spatial.transform import Rotation

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import positive_float, positive_int
from dualarm_opt.exceptions import UnknownNameError
from dualarm_opt.solvers.base import ArmModel, IKSolver, RawSolution


class QpSolver(IKSolver):
    """Levenberg-Marquardt style QP tracker under the joint limits.

    Parameters
    ----------
    robot
        The robot model.
    damping
        Weight of ``|du|^2``; smaller converges faster near the target.
    max_step_rad
        Largest joint increment per step [rad].
    max_iterations
        Step cap.
    solver
        cvxpy solver name (default ``"CLARABEL"``).
    **tolerances
        ``position_tol_mm``, ``orientation_tol_rad`` of :class:`IKSolver`;
        the iteration stops as soon as both are met.
    """

    name = "qp"
    _normalised_cap = 1e4

    def __init__(
        self,
        robot: ArmModel,
        *,
        damping: float = 1e-4,
        max_step_rad: float = 0.2,
        max_iterations: int = 60,
        solver: str = "CLARABEL",
        **tolerances: float,
    ) -> None:
        super().__init__(robot, **tolerances)
        self.damping = positive_float("damping", damping)
        self.max_step_rad = positive_float("max_step_rad", max_step_rad)
        self.max_iterations = positive_int("max_iterations", max_iterations)
        if solver not in cp.installed_solvers():
            raise UnknownNameError("cvxpy QP back-end", str(solver), cp.installed_solvers())
        self.solver = solver
        n = robot.arm_joints
        self._du = cp.Variable(n)
        self._jacobian = cp.Parameter((6, n))
        self._error = cp.Parameter(6)
        self._lower = cp.Parameter(n)
        self._upper = cp.Parameter(n)
        objective = cp.sum_squares(self._jacobian @ self._du - self._error)
        objective += damping * cp.sum_squares(self._du)
        self._problem = cp.Problem(
            cp.Minimize(objective), [self._du >= self._lower, self._du <= self._upper]
        )
        self._length = robot.characteristic_length_mm

    def options(self) -> dict[str, Any]:
        """Settings for reports."""
        return {**super().options(), "damping": self.damping, "max_step_rad": self.max_step_rad,
                "max_iterations": self.max_iterations, "solver": self.solver}

    def _pose_error(self, q: FloatArray, position_mm: FloatArray,
                    rotation: FloatArray) -> tuple[FloatArray, float, float]:
        p, r = self.robot.arm_fk(q)
        rotvec = Rotation.from_matrix(rotation @ r.T).as_rotvec()
        error = np.concatenate([(position_mm - p) / self._length, rotvec])
        return error, float(np.linalg.norm(position_mm - p)), float(np.linalg.norm(rotvec))

    def _solve(
        self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray, *, seed: int
    ) -> RawSolution:
        lower, upper = self.robot.lower_limits_rad, self.robot.upper_limits_rad
        q = q_ref.copy()
        for step in range(self.max_iterations + 1):
            error, pos_err, rot_err = self._pose_error(q, position_mm, rotation)
            if pos_err <= self.position_tol_mm and rot_err <= self.orientation_tol_rad:
                return RawSolution(q, step, f"converged in {step} steps")
            if step == self.max_iterations:
                break
            jp, jw = self.robot.jacobian_function(q)
            scale = float(np.linalg.norm(error))
            cap = min(self.max_step_rad / scale, self._normalised_cap)
            self._jacobian.value = np.vstack([np.asarray(jp) / self._length, np.asarray(jw)])
            self._error.value = error / scale
            self._lower.value = np.maximum((lower - q) / scale, -cap)
            self._upper.value = np.minimum((upper - q) / scale, cap)
            self._problem.solve(solver=self.solver)
            solved = self._problem.status in ("optimal", "optimal_inaccurate")
            if self._du.value is None or not solved:
                return RawSolution(q, step, f"QP {self._problem.status} at step {step}")
            q = np.clip(q + scale * np.asarray(self._du.value), lower, upper)
        return RawSolution(
            q, self.max_iterations,
            f"no convergence in {self.max_iterations} steps "
            f"(position error {pos_err:.3g} mm, orientation error {rot_err:.3g} rad)",
        )
