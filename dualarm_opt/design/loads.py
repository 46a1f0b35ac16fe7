"""The actuator loads in the design NLP: at one point, along a path, or through the dual.

The load objectives (:mod:`~dualarm_opt.design.objectives`) take the loads that
hold the payload's wrench: through a symbolic inverse of K_P, or, in the NLP,
linear in auxiliary variables y, the passive joints' dual (``K_P^T y = J_P^T w``).
"""

from __future__ import annotations

import functools
from typing import Any

import casadi as ca
import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.design.objectives import PathTerms
from dualarm_opt.design.point import PointFunctions
from dualarm_opt.kinematics import twist_scaling
from dualarm_opt.schemes import scheme_joint_sets
from dualarm_opt.trajectory import Trajectory
from dualarm_opt.units import MM_PER_M


class LoadFunctions(PointFunctions):
    """The actuator loads of the design NLP, of one point and along a path.

    See :class:`~dualarm_opt.design.problem.DesignProblem`.
    """

    @functools.cached_property
    def _loads(self) -> ca.Function:
        """The actuator loads [N m] or [N] at one point holding a wrench (built when needed)."""
        m, (q, p, c, r_rows, twists, k_matrix, _) = self.reference, self._point
        actuated, passive = (list(a[0]) for a in scheme_joint_sets(m, [self.scheme]))
        rates = -ca.solve(k_matrix[:, passive], k_matrix[:, actuated])
        limb1 = m.limb_slices[0]
        j1 = ca.horzcat(*[t if limb1.start <= i < limb1.stop else ca.SX.zeros(6)
                          for i, t in enumerate(twists)])
        g_native = j1[:, actuated] + j1[:, passive] @ rates
        g_si = twist_scaling(MM_PER_M, m.prismatic[actuated]).scale(g_native)
        wrench = ca.SX.sym("w", 6)
        return ca.Function("loads", [q, p, c, r_rows, wrench], [-g_si.T @ wrench])

    def _wrenches(self, trajectory: Trajectory) -> FloatArray:
        """The payload's wrench (6, n_points) along ``trajectory``, moment about the centre."""
        wrench = self.setup.payload.wrenches(trajectory.centres_mm, trajectory.rotations)
        wrench[:, :3] -= np.cross(trajectory.centres_mm / MM_PER_M, wrench[:, 3:])
        return np.asarray(wrench.T)

    def _loads_of(self, q: ca.SX, p: ca.SX, trajectory: Trajectory) -> Any:
        """A function giving the loads (n_A, n_points) along ``trajectory``, built when asked."""
        def loads() -> ca.SX:
            c = ca.DM(trajectory.centres_mm.T)
            r = ca.DM(trajectory.rotations.reshape(-1, 9).T)
            return self._loads.map(trajectory.n_points)(q, p, c, r,
                                                        ca.DM(self._wrenches(trajectory)))
        return loads

    def _linear_loads(self, terms: PathTerms, p: ca.SX,
                      k: int) -> tuple[PathTerms, ca.SX, ca.SX, ca.SX]:
        """The loads through auxiliary variables instead of a symbolic inverse of K_P.

        With ``K_P^T y = J_P^T w`` at every point (y: n_P per point, the
        passive joints' dual), the loads are ``-(J_A^T w - K_A^T y)`` in SI
        units: linear in y, so the NLP's derivatives stay short. The wrench
        enters divided by its largest entry along the path, so y is of order
        one. Returns the NLP's terms, y, y's value at given paths, and the
        balance residuals (= 0).
        """
        trajectory, q = terms.trajectory, terms.q
        wrench = self._wrenches(trajectory)
        size = max(float(np.abs(wrench).max()), 1.0)
        c, r = ca.DM(trajectory.centres_mm.T), ca.DM(trajectory.rotations.reshape(-1, 9).T)
        balance, loads, start = self._dual_functions
        n = trajectory.n_points
        dual = ca.SX.sym(f"y_{k}", balance.size1_in(5), n)
        w_hat = ca.DM(wrench / size)
        nlp_loads = size * loads.map(n)(q, p, c, r, w_hat, dual)
        nlp = PathTerms(trajectory, q, terms.actuated, lambda: nlp_loads, terms.difference)
        return (nlp, dual, start.map(n)(q, p, c, r, w_hat),
                ca.vec(balance.map(n)(q, p, c, r, w_hat, dual)))

    @functools.cached_property
    def _dual_functions(self) -> tuple[ca.Function, ca.Function, ca.Function]:
        """Per point: the balance ``K_P^T y - J_P^T w``, the loads of y, and y itself."""
        m, (q, p, c, r_rows, twists, k_matrix, _) = self.reference, self._point
        actuated, passive = (list(a[0]) for a in scheme_joint_sets(m, [self.scheme]))
        limb1 = m.limb_slices[0]
        j1 = ca.horzcat(*[t if limb1.start <= i < limb1.stop else ca.SX.zeros(6)
                          for i, t in enumerate(twists)])
        rows_si = ca.DM([1.0, 1.0, 1.0, 1 / MM_PER_M, 1 / MM_PER_M, 1 / MM_PER_M])
        cols_si = ca.DM(np.where(m.prismatic[actuated], MM_PER_M, 1.0))
        wrench, dual = ca.SX.sym("w", 6), ca.SX.sym("y", len(passive))
        pulled = j1.T @ (rows_si * wrench)  # J^T w in native units, every joint
        balance = k_matrix[:, passive].T @ dual - pulled[passive]
        loads = -cols_si * (pulled[actuated] - k_matrix[:, actuated].T @ dual)
        inputs = [q, p, c, r_rows, wrench]
        return (ca.Function("balance", [*inputs, dual], [balance]),
                ca.Function("dual_loads", [*inputs, dual], [loads]),
                ca.Function("dual", inputs, [ca.solve(k_matrix[:, passive].T, pulled[passive])]))
