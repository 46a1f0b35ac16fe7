"""Differential-IK tracker: a QP on joint increments per step, with cvxpy.

Each step solves::

    minimise   |J du - e|^2 + damping |du|^2
    subject to (q_lower - q) / s <= du <= (q_upper - q) / s,  |du_j| <= step_cap_j / s

for the normalised increment du = dq / (s d), where e and J are the pose
problem's log-map error and scaled Jacobian
(:meth:`~dualarm_opt.kinematics.pose_problem.PoseProblem.log_error`:
position scaled by the characteristic length L, rotation vector of
R_target R^T), ``s = |e|`` and d is 1 for a revolute joint [rad] and L for a
prismatic one [mm], so that every column of J has the same scale.
Normalising keeps the QP data of order one however small the error gets, so
the tracker converges to the same tolerance as IPOPT. The problem is a
parametrised cvxpy problem (DPP), built once per limb model and re-solved
with new parameter values.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import positive_float, positive_int
from dualarm_opt.exceptions import UnknownNameError
from dualarm_opt.kinematics import LimbKinematics, pack_targets
from dualarm_opt.solvers.base import IKSolver, RawSolution


class QpSolver(IKSolver):
    """Levenberg-Marquardt style QP tracker under the joint limits.

    Parameters
    ----------
    limb
        The limb's kinematics.
    damping
        Weight of ``|du|^2``; smaller converges faster near the target.
    max_step_rad
        Largest increment of a revolute joint per step [rad].
    max_step_mm
        Largest increment of a prismatic joint per step [mm].
    max_iterations
        Step cap.
    solver
        cvxpy solver name (default ``"CLARABEL"``).
    **tolerances
        ``position_tol_mm``, ``orientation_tol_rad`` of :class:`.IKSolver`;
        the iteration stops as soon as both are met.
    """

    name = "qp"
    _normalised_cap = 1e4

    def __init__(
        self,
        limb: LimbKinematics,
        *,
        damping: float = 1e-4,
        max_step_rad: float = 0.2,
        max_step_mm: float = 50.0,
        max_iterations: int = 60,
        solver: str = "CLARABEL",
        **tolerances: float,
    ) -> None:
        super().__init__(limb, **tolerances)
        self.damping = positive_float("damping", damping)
        self.max_step_rad = positive_float("max_step_rad", max_step_rad)
        self.max_step_mm = positive_float("max_step_mm", max_step_mm)
        #: Per joint, the largest increment per step [rad] or [mm].
        prismatic = np.asarray(limb.prismatic, dtype=bool)
        self._step_caps = np.where(prismatic, self.max_step_mm, self.max_step_rad)
        #: Per joint, the unit of the increment: 1 rad, or L mm for a prismatic joint.
        self._units = self.problem.joint_scales
        self.max_iterations = positive_int("max_iterations", max_iterations)
        import cvxpy as cp  # 0.2 s to import: only when a QP solver is built

        if solver not in cp.installed_solvers():
            raise UnknownNameError("cvxpy QP back-end", str(solver), cp.installed_solvers())
        self.solver = solver
        n = limb.n_joints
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

    def options(self) -> dict[str, Any]:
        """Settings for reports."""
        return {**super().options(), "damping": self.damping, "max_step_rad": self.max_step_rad,
                "max_step_mm": self.max_step_mm, "max_iterations": self.max_iterations,
                "solver": self.solver}

    def _pose_error(self, q: FloatArray,
                    target: FloatArray) -> tuple[FloatArray, FloatArray, float, float]:
        """The pose problem's log-map error, scaled Jacobian, distance [mm] and angle [rad]."""
        error, jacobian, distance, angle = self.problem.log_error_function(q, target)
        return (np.asarray(error, dtype=float).ravel(), np.asarray(jacobian, dtype=float),
                float(distance), float(angle))

    def _solve(
        self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray, *, seed: int
    ) -> RawSolution:
        lower, upper = self.limb.lower_limits, self.limb.upper_limits
        q = q_ref.copy()
        target = pack_targets(position_mm[None], rotation[None])[0]
        for step in range(self.max_iterations + 1):
            error, jacobian, pos_err, rot_err = self._pose_error(q, target)
            if pos_err <= self.position_tol_mm and rot_err <= self.orientation_tol_rad:
                return RawSolution(q, step, f"converged in {step} steps", self.name)
            if step == self.max_iterations:
                break
            scale = float(np.linalg.norm(error))
            units = scale * self._units
            cap = np.minimum(self._step_caps / units, self._normalised_cap)
            self._jacobian.value = jacobian
            self._error.value = error / scale
            self._lower.value = np.maximum((lower - q) / units, -cap)
            self._upper.value = np.minimum((upper - q) / units, cap)
            with warnings.catch_warnings():  # "optimal_inaccurate" is judged below, on the pose
                warnings.filterwarnings("ignore", "Solution may be inaccurate", UserWarning)
                self._problem.solve(solver=self.solver)
            solved = self._problem.status in ("optimal", "optimal_inaccurate")
            if self._du.value is None or not solved:
                return RawSolution(q, step, f"QP {self._problem.status} at step {step}",
                                   self.name)
            q = np.clip(q + units * np.asarray(self._du.value), lower, upper)
        return RawSolution(
            q, self.max_iterations,
            f"no convergence in {self.max_iterations} steps "
            f"(position error {pos_err:.3g} mm, orientation error {rot_err:.3g} rad)",
            self.name,
        )
