"""Gradient-based IK: CasADi ``nlpsol`` with IPOPT, built once per robot.

The problem::

    minimise   |q - q_ref|^2
    subject to p(q) = p_target,  skew(R_target^T R(q)) = 0,  limits on q

The target and ``q_ref`` are parameters of one NLP, so every solve reuses the
same compiled problem with exact derivatives, warm-started from ``q_ref``.
The skew-part constraint vanishes at the target and at half-turns from it;
the true geodesic error is checked after every solve, so a half-turn is
reported as a failure, never returned as a solution.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import casadi as ca
import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import positive_float, positive_int
from dualarm_opt.solvers.base import ArmModel, IKSolver, RawSolution


class IpoptSolver(IKSolver):
    """Exact-pose IK nearest to ``q_ref`` (one arm has one redundant DoF).

    Parameters
    ----------
    robot
        The robot model.
    max_iter
        IPOPT iteration cap.
    tol
        IPOPT convergence tolerance.
    verbose
        Print IPOPT's log.
    **tolerances
        ``position_tol_mm``, ``orientation_tol_rad`` of :class:`IKSolver`.
    """

    name = "ipopt"

    def __init__(
        self,
        robot: ArmModel,
        *,
        max_iter: int = 200,
        tol: float = 1e-14,
        verbose: bool = False,
        **tolerances: float,
    ) -> None:
        super().__init__(robot, **tolerances)
        self.max_iter = positive_int("max_iter", max_iter)
        self.tol = positive_float("tol", tol)
        self.verbose = bool(verbose)
        self._nlps: dict[int, ca.Function] = {}
        self._nlp_for(1)  # problems of several limbs of this chain are built when first used

    def _nlp_for(self, n_arms: int) -> ca.Function:
        """The NLP of ``n_arms`` independent arms, built once and cached."""
        if n_arms in self._nlps:
            return self._nlps[n_arms]
        robot = self.robot
        length = robot.characteristic_length_mm
        n = robot.arm_joints
        qs, params, costs, constraints = [], [], [], []
        for _ in range(n_arms):
            q = ca.SX.sym("q", n)
            target = ca.SX.sym("target", 3 + 9 + n)
            p_t, r_t, q_ref = target[:3], ca.reshape(target[3:12], 3, 3).T, target[12:]
            p, r_rows = robot.fk_function(q)
            relative = r_t.T @ ca.reshape(r_rows, 3, 3).T
            skew = ca.vertcat(relative[2, 1] - relative[1, 2], relative[0, 2] - relative[2, 0],
                              relative[1, 0] - relative[0, 1]) / 2
            qs.append(q)
            params.append(target)
            costs.append(ca.sumsqr(q - q_ref))
            constraints += [(p - p_t) / length, skew]
        nlp = {"x": ca.vertcat(*qs), "p": ca.vertcat(*params), "f": sum(costs),
               "g": ca.vertcat(*constraints)}
        options: dict[str, Any] = {
            "print_time": False,
            "calc_lam_p": False,  # multipliers of the parameters are not needed
            "ipopt": {
                "print_level": 5 if self.verbose else 0,
                "sb": "yes",
                "max_iter": self.max_iter,
                "tol": self.tol,
                "constr_viol_tol": 1e-14,
                "hessian_approximation": "exact",
                # Warm start from q_ref: start close to the central path.
                "mu_strategy": "monotone",
                "mu_init": 1e-8,
                "warm_start_init_point": "yes",
                "warm_start_bound_push": 1e-10,
                "warm_start_mult_bound_push": 1e-10,
                "bound_push": 1e-10,
                "bound_frac": 1e-10,
            },
        }
        self._nlps[n_arms] = ca.nlpsol(f"dualarm_ik_{n_arms}", "ipopt", nlp, options)
        return self._nlps[n_arms]

    def options(self) -> dict[str, Any]:
        """Settings for reports."""
        return {**super().options(), "max_iter": self.max_iter, "tol": self.tol}

    def _solve(
        self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray, *, seed: int
    ) -> RawSolution:
        raws, _ = self._solve_many(position_mm[None], rotation[None], q_ref[None], [seed])
        return raws[0]

    def _solve_many(
        self, positions_mm: FloatArray, rotations: FloatArray, q_refs: FloatArray,
        seeds: Sequence[int],
    ) -> tuple[list[RawSolution], float]:
        """Solve all arms in one NLP: the problems are independent, the call is shared.

        If the joint NLP fails, each arm is solved on its own, so that one arm's
        unreachable target does not mark the other arm as failed.
        """
        k = positions_mm.shape[0]
        nlp = self._nlp_for(k)
        params = np.concatenate(
            [np.concatenate([p, r.ravel(), q]) for p, r, q in
             zip(positions_mm, rotations, q_refs, strict=True)]
        )
        start = time.perf_counter()
        out = nlp(x0=q_refs.ravel(), p=params, lbx=np.tile(self.robot.lower_limits_rad, k),
                  ubx=np.tile(self.robot.upper_limits_rad, k), lbg=0.0, ubg=0.0)
        elapsed = time.perf_counter() - start
        stats = nlp.stats()
        if k > 1 and not stats["success"]:
            separate = [self._solve_many(p[None], r[None], q[None], [s])
                        for p, r, q, s in zip(positions_mm, rotations, q_refs, seeds, strict=True)]
            return [raws[0] for raws, _ in separate], elapsed + sum(t for _, t in separate)
        q = np.asarray(out["x"]).reshape(k, self.robot.arm_joints)
        raw = [
            RawSolution(q_i, int(stats.get("iter_count", 0)),
                        str(stats["return_status"]))
            for q_i in q
        ]
        return raw, elapsed
