"""Gradient-based IK by IPOPT: every point it reports is IPOPT's.

The ``ipopt`` solver: the problem of :mod:`~dualarm_opt.solvers.exact`,
``minimise |q - q_ref|^2`` on the pose problem's constraint ``c(q) = 0``
within the joint limits, solved by IPOPT (CasADi ``nlpsol``, one NLP per
limb chain with the target and ``q_ref`` as parameters, exact derivatives).
This is the gradient-based NLP that cross-checks the particle swarm, as the
paper does.

IPOPT needs a start on the right branch: the skew-part constraint also
vanishes at half turns from the target. The start is the ``exact`` solver's
answer (the restart search for a cold start, Newton's method from the
previous point for a warm one), and IPOPT then solves the NLP from it. Where
that start is IPOPT's own minimiser already (Newton converges to the same
KKT point), IPOPT confirms it in a few iterations; a restart find far from
``q_ref`` is moved to the local minimiser nearest to ``q_ref``. A point whose
IPOPT solve does not reach the pose keeps its start, and records the method
that produced it (:attr:`~dualarm_opt.solvers.base.IKResult.method`), so a
path labelled ``ipopt`` says point by point whether IPOPT produced it.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.kinematics import pack_targets
from dualarm_opt.solvers.base import IKResult, IKSolver, RawSolution
from dualarm_opt.solvers.exact import ExactSolver


class IpoptSolver(ExactSolver):
    """Exact-pose IK nearest to ``q_ref``, every point solved by IPOPT (module docstring).

    The parameters are :class:`~dualarm_opt.solvers.exact.ExactSolver`'s,
    which finds the starts.
    """

    name = "ipopt"

    def _solve_many(
        self, positions_mm: FloatArray, rotations: FloatArray, q_refs: FloatArray,
        seeds: Sequence[int], *, cold: bool = False, newton: bool | None = None,
    ) -> tuple[list[RawSolution], float]:
        """The starts of :class:`~dualarm_opt.solvers.exact.ExactSolver`, each solved by IPOPT."""
        starts, elapsed = super()._solve_many(positions_mm, rotations, q_refs, seeds, cold=cold,
                                              newton=newton)
        begin = time.perf_counter()
        raws = [self._by_ipopt(p, r, q_ref, start) for p, r, q_ref, start
                in zip(positions_mm, rotations, q_refs, starts, strict=True)]
        return raws, elapsed + time.perf_counter() - begin

    def _by_ipopt(self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray,
                  start: RawSolution) -> RawSolution:
        """IPOPT's solution from ``start`` (itself if IPOPT produced it, or reached no pose)."""
        if start.method == "ipopt":
            return start
        solved = self._ipopt_from(position_mm, rotation, q_ref, self.clip(start.q))
        if solved.reached:
            return RawSolution(solved.q, start.iterations + solved.iterations,
                               f"{start.status}; then {solved.how}", "ipopt")
        return replace(start, status=f"{start.status}; IPOPT from it did not reach the pose "
                                     f"({solved.how})")

    def _solve_sequence(self, positions_mm: FloatArray, rotations: FloatArray,
                        q_start: FloatArray) -> tuple[list[RawSolution], float] | None:
        """Newton's iteration along the points, then IPOPT on all of them in one NLP.

        Each point's reference is the previous point's start (the first's,
        ``q_start``), so the NLP's blocks are the points' own problems, and
        one IPOPT call solves them all. A point it leaves short of its pose
        is solved by IPOPT alone, from its start.
        """
        sequence = super()._solve_sequence(positions_mm, rotations, q_start)
        if sequence is None or not sequence[0]:
            return sequence
        starts, elapsed = sequence
        begin = time.perf_counter()
        q0 = self.clip(np.array([raw.q for raw in starts]))
        q_refs = np.vstack([q_start[None], q0[:-1]])
        q, stats = self._run(pack_targets(positions_mm, rotations, q_refs).ravel(), q0, len(q0))
        q = self.clip(q)
        errors = self.pose_errors(q, positions_mm, rotations)
        how = f"IPOPT on the whole path: {stats['return_status']}"
        raws = [RawSolution(q_i, raw.iterations + int(stats.get("iter_count", 0)),
                            f"{raw.status}; then {how}", "ipopt")
                if pos <= self.position_tol_mm and angle <= self.orientation_tol_rad
                else self._by_ipopt(p, r, q_ref, raw)
                for q_i, (pos, angle), p, r, q_ref, raw
                in zip(q, errors, positions_mm, rotations, q_refs, starts, strict=True)]
        return raws, elapsed + time.perf_counter() - begin

    def _solve_one(self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray,
                   seed: int) -> IKResult:
        """The common path of :class:`~dualarm_opt.solvers.base.IKSolver` (through IPOPT)."""
        return IKSolver._solve_one(self, position_mm, rotation, q_ref, seed)
