"""Exact-pose IK, fast: the restart search, Newton's method, and IPOPT where Newton stops.

The ``exact`` solver. Its problem is the pose problem's
(:class:`~dualarm_opt.kinematics.pose_problem.PoseProblem`)::

    minimise   |q - q_ref|^2
    subject to p(q) = p_target,  skew(R_target^T R(q)) = 0,  limits on q

The target and ``q_ref`` are parameters of one IPOPT NLP (CasADi
``nlpsol``), so every solve reuses the same problem with exact derivatives.
Along a trajectory each point is warm-started from ``q_ref``, the previous
point's solution. The skew-part
constraint vanishes at the target and at half-turns from it, so a cold start
(a single pose, or a trajectory's first point) first searches for a start on
the right branch: batched damped least squares on the log-map error from
``q_ref`` and seeded random in-limit starts
(:class:`~dualarm_opt.solvers.restarts.RestartSearch`), within a time
budget. The start that reached the pose nearest to ``q_ref`` is then polished
(by the Newton iteration below, else the NLP) from that start, which moves it
along the solution set to a local minimiser of ``|q - q_ref|``. The true
geodesic error is checked after every solve, so a half turn is never returned
as a solution.

A warm start (every trajectory point) is first solved by Newton's method on
the same problem's optimality conditions, compiled
(:class:`~dualarm_opt.solvers.newton.NewtonTracker`): the same solution to
round-off, in a few hundredths of the time of an IPOPT call. A point where it
does not converge is solved by IPOPT; ``newton=False`` uses IPOPT alone.

Every point records the method that produced it (``newton``, ``restarts``
or ``ipopt``, :attr:`~dualarm_opt.solvers.base.IKResult.method`). The
``ipopt`` solver (:mod:`~dualarm_opt.solvers.ipopt`) polishes every point
with IPOPT.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import casadi as ca
import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import positive_float, positive_int
from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.kinematics import TARGET_SIZE, LimbKinematics, pack_targets
from dualarm_opt.solvers.base import IKResult, IKSolver, RawSolution
from dualarm_opt.solvers.newton import NewtonTracker
from dualarm_opt.solvers.restarts import FirstTry, RestartSearch

#: A cold-start find this close to ``q_ref`` [rad] is always polished (a few iterations
#: from there), so that a target near the reference gets the local nearest
#: solution, as a warm start would.
NEAR_RAD = 0.5


@dataclass(frozen=True)
class Polished:
    """A find moved along the solution set towards ``q_ref``, by Newton's method or IPOPT.

    Attributes
    ----------
    q
        Where the polish ended [rad] or [mm], within the limits.
    iterations
        Its iterations.
    how
        What ran, for the status text.
    reached
        Whether ``q`` reaches the pose within the tolerances.
    method
        ``"newton"`` or ``"ipopt"``.
    """

    q: FloatArray
    iterations: int
    how: str
    reached: bool
    method: str


class ExactSolver(IKSolver):
    """Exact-pose IK nearest to ``q_ref`` (one arm has one redundant DoF), fast.

    Parameters
    ----------
    limb
        The limb's kinematics.
    max_iter
        IPOPT iteration cap.
    tol
        IPOPT convergence tolerance.
    verbose
        Print IPOPT's log.
    budget_ms
        Time budget of a cold start [ms]: the restart search stops when it
        runs out, and a target with no solution found fails then.
    batch_size
        Starts per batch of the restart search.
    polish
        After a cold start, always move the solution found along the solution
        set to a local minimiser of ``|q - q_ref|`` (Newton's iteration, else
        the NLP); without it, only finds within :data:`NEAR_RAD` of ``q_ref`` are.
    newton
        Solve warm starts by the compiled Newton iteration first, IPOPT only
        where it does not converge (default); False: IPOPT always.
    **tolerances
        ``position_tol_mm``, ``orientation_tol_rad`` of :class:`.IKSolver`.
    """

    name = "exact"
    searches = True

    def __init__(
        self,
        limb: LimbKinematics,
        *,
        max_iter: int = 200,
        tol: float = 1e-14,
        verbose: bool = False,
        budget_ms: float = 50.0,
        batch_size: int = 8,
        polish: bool = False,
        newton: bool = True,
        **tolerances: float,
    ) -> None:
        super().__init__(limb, **tolerances)
        self.max_iter = positive_int("max_iter", max_iter)
        self.tol = positive_float("tol", tol)
        self.verbose = bool(verbose)
        self.budget_ms = positive_float("budget_ms", budget_ms)
        self.polish = bool(polish)
        self.newton = bool(newton)
        self._newton = NewtonTracker(self.problem, self.position_tol_mm, self.orientation_tol_rad)
        self._search = RestartSearch(self.problem,
                                     batch_size=positive_int("batch_size", batch_size))
        # Built (and compiled to C, about a second once per process and chain) now, so that
        # no solve's time includes it.
        self._search.compiled, self._newton.compiled  # noqa: B018
        self._nlps: dict[int, ca.Function] = {}
        self._nlp_for(1)  # problems of several limbs of this chain are built when first used

    def _nlp_for(self, n_arms: int) -> ca.Function:
        """The NLP of ``n_arms`` independent arms, built once and cached."""
        if n_arms in self._nlps:
            return self._nlps[n_arms]
        n = self.problem.n_joints
        qs, params, costs, constraints = [], [], [], []
        for _ in range(n_arms):
            q = ca.SX.sym("q", n)
            target = ca.SX.sym("target", TARGET_SIZE + n)  # the pose, then q_ref
            qs.append(q)
            params.append(target)
            costs.append(ca.sumsqr(q - target[TARGET_SIZE:]))
            constraints.append(self.problem.residual(q, target[:TARGET_SIZE]))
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
        return {**super().options(), "max_iter": self.max_iter, "tol": self.tol,
                "budget_ms": self.budget_ms, "batch_size": self._search.batch_size,
                "polish": self.polish, "newton": self.newton}

    def _solve(
        self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray, *, seed: int
    ) -> RawSolution:
        raws, _ = self._solve_many(position_mm[None], rotation[None], q_ref[None], [seed])
        return raws[0]

    def _run(self, params: FloatArray, x0: FloatArray, k: int) -> tuple[FloatArray, Any]:
        """One call of the NLP of ``k`` limbs from ``x0``: the joints (k, n) and the stats."""
        nlp = self._nlp_for(k)
        out = nlp(x0=x0.ravel(), p=params, lbx=np.tile(self.limb.lower_limits, k),
                  ubx=np.tile(self.limb.upper_limits, k), lbg=0.0, ubg=0.0)
        return np.asarray(out["x"]).reshape(k, self.limb.n_joints), nlp.stats()

    def _solve_many(
        self, positions_mm: FloatArray, rotations: FloatArray, q_refs: FloatArray,
        seeds: Sequence[int], *, cold: bool = False, newton: bool | None = None,
    ) -> tuple[list[RawSolution], float]:
        """Solve all limbs in one NLP warm-started from ``q_refs``, or each from a cold start.

        Warm starts go to :meth:`_tracked` first unless ``newton`` (default:
        the solver's setting) is False.

        If the joint NLP fails, each limb is solved on its own, so that one
        limb's unreachable target does not mark the other limbs as failed.
        """
        if cold:
            start = time.perf_counter()
            raws = [self._cold(p, r, q, s)
                    for p, r, q, s in zip(positions_mm, rotations, q_refs, seeds, strict=True)]
            return raws, time.perf_counter() - start
        if self.newton if newton is None else newton:
            return self._tracked(positions_mm, rotations, q_refs, seeds)
        k = positions_mm.shape[0]
        self._nlp_for(k)  # built before the clock starts
        params = pack_targets(positions_mm, rotations, q_refs).ravel()
        start = time.perf_counter()
        q, stats = self._run(params, q_refs, k)
        elapsed = time.perf_counter() - start
        if k > 1 and not stats["success"]:
            separate = [self._solve_many(p[None], r[None], q_ref[None], [s], newton=False)
                        for p, r, q_ref, s in zip(positions_mm, rotations, q_refs, seeds,
                                                  strict=True)]
            return [raws[0] for raws, _ in separate], elapsed + sum(t for _, t in separate)
        raw = [RawSolution(q_i, int(stats.get("iter_count", 0)), str(stats["return_status"]),
                           "ipopt") for q_i in q]
        return raw, elapsed

    def _tracked(
        self, positions_mm: FloatArray, rotations: FloatArray, q_refs: FloatArray,
        seeds: Sequence[int],
    ) -> tuple[list[RawSolution], float]:
        """Warm starts by the Newton iteration; IPOPT (one NLP) for those it leaves."""
        start = time.perf_counter()
        raws: list[RawSolution | None] = []
        for p, r, q_ref in zip(positions_mm, rotations, q_refs, strict=True):
            q, converged, iterations = self._newton.solve(p, r, q_ref)
            raws.append(RawSolution(q, iterations, f"Newton: converged in {iterations} "
                                    "iterations", "newton") if converged else None)
        elapsed = time.perf_counter() - start
        left = [i for i, raw in enumerate(raws) if raw is None]
        if left:
            ipopt, taken = self._solve_many(positions_mm[left], rotations[left], q_refs[left],
                                            [seeds[i] for i in left], newton=False)
            for i, raw in zip(left, ipopt, strict=True):
                raws[i] = replace(raw, status=f"Newton did not converge; IPOPT: {raw.status}")
            elapsed += taken
        return [raw for raw in raws if raw is not None], elapsed

    def _solve_sequence(self, positions_mm: FloatArray, rotations: FloatArray,
                        q_start: FloatArray) -> tuple[list[RawSolution], float] | None:
        """One limb's points in order, each from the previous solution (:meth:`_tracked`)."""
        if not self.newton:
            return None
        raws, elapsed = [], 0.0
        q_ref = q_start
        for p, r in zip(positions_mm, rotations, strict=True):
            solved, taken = self._tracked(p[None], r[None], q_ref[None], [0])
            raws.append(solved[0])
            elapsed += taken
            q_ref = np.clip(solved[0].q, self.limb.lower_limits,
                            self.limb.upper_limits)
        return raws, elapsed

    def _solve_one(self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray,
                   seed: int) -> IKResult:
        """One cold start, from the search's first try (:meth:`.RestartSearch.first_try`).

        That one compiled call also checks the rotation and measures its find.
        Where the find settles the target far from ``q_ref`` (no polish, see
        :data:`NEAR_RAD`), it is the answer as it stands; otherwise :meth:`_cold`
        goes on from it and the common checks follow, as in :meth:`.solve_many`.
        """
        start = time.perf_counter()
        first = self._search.first_try(position_mm, rotation, q_ref, self.position_tol_mm,
                                       self.orientation_tol_rad)
        if not first.rotation_valid:
            raise InvalidInputError("target rotation 0 is not a rotation matrix")
        if first.reached and not self.polish and np.linalg.norm(first.find - q_ref) > NEAR_RAD:
            raw = RawSolution(first.find, first.steps, _search_head(1, 1, first.steps),
                              "restarts")
            return self.result(first.find, raw,
                               (first.position_error_mm, first.orientation_error_rad),
                               time.perf_counter() - start)
        raw = self._cold(position_mm, rotation, q_ref, seed, first)
        return self._measured([raw], time.perf_counter() - start, position_mm[None],
                              rotation[None])[0]

    def _cold(
        self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray, seed: int,
        first: FirstTry | None = None,
    ) -> RawSolution:
        """Restart search within the budget; with ``polish``, the NLP from the nearest find.

        ``first``: the search's first try, when it has been made already.
        """
        deadline = time.perf_counter() + self.budget_ms / 1e3
        found = self._search.search(position_mm, rotation, q_ref, seed, deadline,
                                    self.position_tol_mm, self.orientation_tol_rad, first)
        if not found.solutions:
            return RawSolution(q_ref, found.steps, "no solution within the joint limits found "
                               f"in {self.budget_ms:g} ms ({found.starts} starts)", "restarts")
        best = found.solutions[0]
        head = _search_head(len(found.solutions), found.starts, found.steps)
        near = np.linalg.norm(best - q_ref) <= NEAR_RAD
        if not (self.polish or near) or time.perf_counter() >= deadline:
            return RawSolution(best, found.steps, head, "restarts")
        polished = self._polished(position_mm, rotation, q_ref, best)
        steps = found.steps + polished.iterations
        if polished.reached and (np.linalg.norm(polished.q - q_ref)
                                 < np.linalg.norm(best - q_ref)):
            return RawSolution(polished.q, steps, f"{head}; polished ({polished.how})",
                               polished.method)
        return RawSolution(best, steps, f"{head}; polishing brought it no nearer "
                           f"({polished.how})", "restarts")

    def _polished(self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray,
                  start: FloatArray) -> Polished:
        """From a find ``start``, the solution nearest to ``q_ref``: Newton's, else IPOPT's.

        Newton's convergence test includes the pose within the tolerances;
        IPOPT's end is measured.
        """
        if self.newton:
            q, converged, iterations = self._newton.solve(position_mm, rotation, q_ref, start)
            if converged:
                return Polished(q, iterations, f"Newton, {iterations} iterations", True,
                                "newton")
        return self._ipopt_from(position_mm, rotation, q_ref, start)

    def _ipopt_from(self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray,
                    start: FloatArray) -> Polished:
        """IPOPT from ``start``: the local solution nearest to ``q_ref``, measured."""
        params = pack_targets(position_mm[None], rotation[None], q_ref[None]).ravel()
        polished, stats = self._run(params, start, 1)
        q = self.clip(polished[0])
        position_error, angle = self.pose_errors(q[None], position_mm[None], rotation[None])[0]
        reached = position_error <= self.position_tol_mm and angle <= self.orientation_tol_rad
        return Polished(q, int(stats.get("iter_count", 0)), f"IPOPT: {stats['return_status']}",
                        reached, "ipopt")


def _search_head(found: int, starts: int, steps: int) -> str:
    """The status of a cold start's search: how many of its starts reached the pose."""
    return f"restart search: {found} of {starts} starts reached the pose in {steps} steps"
