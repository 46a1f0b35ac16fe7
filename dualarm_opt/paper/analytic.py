"""Exact IK of the paper robot's arm in closed form, nearest to a reference configuration.

The solver runs the closed form of :mod:`~dualarm_opt.paper.closed_form`
(:func:`~dualarm_opt.paper.closed_form.closed_form_ik`), compiled to C when a
C compiler is present (:mod:`dualarm_opt.compiled`). It applies only to a
chain with the paper arm's kinematics, which it checks when built. Along a
trajectory the solver follows the points itself
(``AnalyticSolver._solve_sequence``): one call of the function accumulated
over the points (``mapaccum``), each solved from the previous solution.
"""

from __future__ import annotations

import time
from typing import Any

import casadi as ca
import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.compiled import compiled
from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.kinematics import BatchEvaluator, LimbKinematics
from dualarm_opt.paper.closed_form import closed_form_ik
from dualarm_opt.rotations import rot_y, rot_z
from dualarm_opt.solvers.base import IKSolver, RawSolution

_SOLVED = "closed form"
_UNSOLVED = "no solution within the joint limits"


class AnalyticSolver(IKSolver):
    """Closed-form IK of the paper robot's arm, nearest to ``q_ref``.

    Raises :class:`~dualarm_opt.exceptions.InvalidParameterError` when the
    robot's FK is not the paper arm's.
    """

    name = "analytic"
    default_position_tol_mm = 1e-6
    default_orientation_tol_rad = 1e-9

    def __init__(self, limb: LimbKinematics, **tolerances: float) -> None:
        super().__init__(limb, **tolerances)
        if limb.n_joints != 7:
            raise InvalidParameterError("the analytic solver needs the paper robot's 7-joint arm")
        zero = np.zeros(7)
        raised = np.array([0.0, np.pi / 2, 0.0, 0.0, 0.0, 0.0, 0.0])
        self.l1_mm = float(limb.arm_fk(raised)[0][2])
        self.m_mm = float(limb.arm_fk(zero)[0][0] - 3 * self.l1_mm)
        rng = np.random.default_rng(0)
        for q in rng.uniform(-np.pi, np.pi, size=(5, 7)):
            p, r = limb.arm_fk(q)
            p_model, r_model = self.fk(q)
            if not (np.allclose(p, p_model, atol=1e-9 * max(self.l1_mm, 1.0))
                    and np.allclose(r, r_model, atol=1e-12)):
                raise InvalidParameterError(
                    "the analytic solver needs the paper robot's arm; this chain's FK differs")
        kernel = closed_form_ik(self.l1_mm, self.m_mm, limb.lower_limits,
                                limb.upper_limits)
        machine_code = compiled(kernel)
        #: Whether the kernel runs compiled C rather than CasADi's interpreter.
        self.compiled = machine_code is not None
        self._kernel = kernel if machine_code is None else machine_code
        self._ik = BatchEvaluator(self._kernel, 1)
        self._trackers: dict[int, ca.Function] = {}

    def options(self) -> dict[str, Any]:
        """Settings for reports."""
        return {**super().options(), "compiled": self.compiled}

    def fk(self, q: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The closed-form FK: tip position [mm] and rotation."""
        r = self.l1_mm * (np.cos(q[1]) + np.cos(q[2]) + np.cos(q[3])) + self.m_mm
        h = self.l1_mm * (np.sin(q[1]) + np.sin(q[2]) + np.sin(q[3]))
        rotation = rot_z(q[0] + q[4]) @ rot_y(-q[5]) @ rot_z(q[6])
        return np.array([r * np.cos(q[0]), r * np.sin(q[0]), h]), rotation

    def _solve(
        self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray, *, seed: int
    ) -> RawSolution:
        out = self._ik(q_ref, position_mm, rotation)
        if out[7] == 0.0:
            return RawSolution(q_ref.copy(), 0, _UNSOLVED, self.name)
        return RawSolution(out[:7], 1, _SOLVED, self.name)

    def _tracker(self, m: int) -> ca.Function:
        """``(q_start, p (3, m), R (9, m)) -> (q (7, m), found (1, m))``, built once per ``m``."""
        if m not in self._trackers:
            q_ref, p, r = ca.MX.sym("q_ref", 7), ca.MX.sym("p", 3), ca.MX.sym("r", 9)
            out = self._kernel(q_ref, p, r)
            step = ca.Function("paper_arm_ik_step", [q_ref, p, r], [out[:7], out[7]])
            self._trackers[m] = step.mapaccum(f"paper_arm_ik_track_{m}", m)
        return self._trackers[m]

    def _solve_sequence(self, positions_mm: FloatArray, rotations: FloatArray,
                        q_start: FloatArray) -> tuple[list[RawSolution], float]:
        """Each target nearest the previous solution, the first nearest ``q_start``.

        Where no solution lies within the limits, the previous solution is
        kept, and the next target starts from it.
        """
        m = positions_mm.shape[0]
        if m == 0:
            return [], 0.0
        start = time.perf_counter()
        q, found = self._tracker(m)(q_start, positions_mm.T, rotations.reshape(m, 9).T)
        elapsed = time.perf_counter() - start
        qs, solved = np.asarray(q).T, np.asarray(found).ravel() != 0.0
        return [RawSolution(q_i, int(ok), _SOLVED if ok else _UNSOLVED, self.name)
                for q_i, ok in zip(qs, solved, strict=True)], elapsed
