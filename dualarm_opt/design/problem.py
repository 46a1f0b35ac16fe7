"""The design NLP: parameters and every limb's joint paths in one CasADi problem, built once.

Decision variables: the design parameters p within their bounds and every
joint's value at every point of every trajectory, plus an objective's
auxiliary variables (:mod:`~dualarm_opt.design.objectives`). Constraints, at every point:

- the closed chain: every limb's tip pose equals the planned platform pose
  composed with its grasp (both may depend on p); 3 position residuals over
  the reference design's characteristic length and 3 of the rotation,
  ``vee(R_target^T R_tip - R_tip^T R_target) / 2``;
- the joint limits, shrunk by ``limit_margin`` (rad or mm), as bounds, or as
  constraints where a parameter moves them;
- optionally the singularity margin (the smallest scaled singular value of
  the passive block K_P over the largest of K,
  :func:`~dualarm_opt.schemes.screening.conditioning`) at least
  ``min_margin``, through its smooth conservative form
  ``||K_P^-1||_F ||K||_F <= 1 / min_margin`` (``sigma_min(K_P) >= 1 / ||K_P^-1||_F``
  and ``sigma_max(K) <= ||K||_F``): a design that meets it meets the bound on
  the margin the library reports.

The joint paths are free within the closure, so the redundancy of the limbs
(a 7-joint arm holding a 6-D pose) is optimised too. The same NLP solves the
fixed-design problem of a grid point: the parameters' bounds are then equal
(IPOPT makes fixed variables parameters). The NLP is built once per
:class:`.DesignSetup`; every start and grid point is one ``solve``.

The functions of one path point are its parts': the closure residuals, twists
and K (:mod:`~dualarm_opt.design.point`), the loads
(:mod:`~dualarm_opt.design.loads`) and the margin bound
(:mod:`~dualarm_opt.design.margin`); a solve gives a
:class:`~dualarm_opt.design.solution.Solution`, checked into a
:class:`~dualarm_opt.design.solution.Check`.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Sequence
from typing import Any

import casadi as ca
import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.design.loads import LoadFunctions
from dualarm_opt.design.margin import MarginFunctions
from dualarm_opt.design.objectives import DESIGN_OBJECTIVES, PathTerms
from dualarm_opt.design.parametric import DesignParameterError, ParametricMechanism
from dualarm_opt.design.refine import Refiner
from dualarm_opt.design.setup import DesignSetup
from dualarm_opt.design.solution import (
    BOUND_TOL,
    DESIGN_CLOSURE_MM,
    DESIGN_CLOSURE_RAD,
    Check,
    Solution,
)
from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.physics.statics import Payload, scheme_statics
from dualarm_opt.rotations import rotation_angles
from dualarm_opt.schemes import InputScheme, scheme_for

#: IPOPT iterations per solve.
MAX_ITER = 500


class DesignProblem(LoadFunctions, MarginFunctions):
    """The design NLP of a :class:`.DesignSetup`, built once and solved many times."""

    def __init__(self, setup: DesignSetup) -> None:
        self.setup = setup
        self.parametric = ParametricMechanism(setup.mechanism, dict(setup.bounds))
        self.reference: Mechanism = self.parametric.reference
        #: The scheme on the mechanism.
        self.scheme: InputScheme = scheme_for(self.reference, setup.scheme)
        self.objective = DESIGN_OBJECTIVES[setup.objective]
        self._build()

    # ------------------------------------------------------------- build
    def _build(self) -> None:
        m, setup = self.reference, self.setup
        p = ca.SX.sym("p", self.parametric.n_parameters)
        placements = self.parametric.placements(p)
        self._limb_functions(p, placements)
        qs = [ca.SX.sym(f"q_{t.name}", m.n_joints, t.n_points) for t in setup.trajectories]
        g: list[ca.SX] = []
        lbg: list[FloatArray] = []
        ubg: list[FloatArray] = []
        rows: list[int] = []  # indices into g of the design's own rows (not the objective's)
        exact, cost = ca.SX(0), ca.SX(0)
        auxiliary, auxiliary_start = [], []
        for k, (trajectory, q) in enumerate(zip(setup.trajectories, qs, strict=True)):
            c, r = ca.DM(trajectory.centres_mm.T), ca.DM(trajectory.rotations.reshape(-1, 9).T)
            for i, cols in enumerate(m.limb_slices):
                residual = ca.vec(self._closure[i].map(trajectory.n_points)(q[cols, :], p, c, r))
                rows.append(len(g))
                g.append(residual)
                lbg.append(np.zeros(residual.numel()))
                ubg.append(np.zeros(residual.numel()))
            terms = PathTerms(trajectory, q, tuple(self.scheme.positions),
                              self._loads_of(q, p, trajectory), setup.difference)
            nlp_terms = terms
            if self.objective.needs_payload:
                nlp_terms, dual, start_dual, balance = self._linear_loads(terms, p, k)
                auxiliary.append(ca.vec(dual))
                auxiliary_start.append(ca.vec(start_dual))
                g.append(balance)
                lbg.append(np.zeros(balance.numel()))
                ubg.append(np.zeros(balance.numel()))
            extra = ca.SX.sym(f"a_{k}", self.objective.n_auxiliary(terms))
            part = self.objective.formulation(nlp_terms, extra)
            exact += self.objective.value(terms)
            cost += part.cost
            auxiliary.append(extra)
            auxiliary_start.append(self.objective.auxiliary_start(terms))
            g.append(part.constraints)
            lbg.append(np.zeros(part.constraints.numel()))
            ubg.append(np.full(part.constraints.numel(), np.inf))
            if setup.min_margin is not None:
                rows.append(len(g))
                g.append(ca.vec(self._margin_function.map(trajectory.n_points)(q, p, c, r)))
                lbg.append(np.full(trajectory.n_points, -np.inf))
                ubg.append(np.full(trajectory.n_points, 1 / setup.min_margin**2))
            for expr in self._moving_limits(q, p):
                rows.append(len(g))
                g.append(expr)
                lbg.append(np.full(expr.numel(), setup.limit_margin))
                ubg.append(np.full(expr.numel(), np.inf))
        design = ca.vertcat(p, *[ca.vec(q) for q in qs])
        extras = ca.vertcat(*auxiliary)
        self._layout = (p.numel(), [(m.n_joints, t.n_points) for t in setup.trajectories],
                        extras.numel())
        #: The criterion (summed over the trajectories) of the parameters and paths.
        self._value = ca.Function("objective", [design], [exact])
        self._auxiliary_start = ca.Function("auxiliary_start", [design],
                                            [ca.vertcat(*auxiliary_start)])
        self._lbg, self._ubg = np.concatenate(lbg), np.concatenate(ubg)
        #: The closure, margin and moving-limit rows of ``[p; vec(q)]``, with their bounds.
        self._rows = (ca.Function("rows", [design], [ca.vertcat(*[g[i] for i in rows])]),
                      np.concatenate([lbg[i] for i in rows]),
                      np.concatenate([ubg[i] for i in rows]))
        scale = ca.SX.sym("scale")
        nlp = {"x": ca.vertcat(design, extras), "p": scale, "f": cost * scale,
               "g": ca.vertcat(*g)}
        self._solver = ca.nlpsol("design", "ipopt", nlp, _IPOPT_OPTIONS)
        self._x_bounds()

    def _moving_limits(self, q: ca.SX, p: ca.SX) -> list[ca.SX]:
        """Distances (>= the limit margin) to the limits that a parameter moves."""
        lower, upper = self.parametric.limits(p)
        out = []
        for j in np.flatnonzero(self.parametric.moving_limits):
            out += [q[int(j), :].T - lower[int(j)], upper[int(j)] - q[int(j), :].T]
        return out

    def _x_bounds(self) -> None:
        _, sizes, n_aux = self._layout
        low, high = self.parametric.limit_box()
        margin = self.setup.limit_margin
        fixed = ~self.parametric.moving_limits
        low = np.where(fixed, low + margin, low)
        high = np.where(fixed, high - margin, high)
        narrow = np.flatnonzero(low > high)
        if narrow.size:
            raise DesignParameterError(
                f"limit_margin {margin:g} leaves no room for joint {narrow[0] + 1} (limits "
                f"{low[narrow[0]] - margin:g} to {high[narrow[0]] + margin:g})")
        q_low = [np.tile(low, points) for _, points in sizes]
        q_high = [np.tile(high, points) for _, points in sizes]
        self._lbx = np.concatenate([self.parametric.lower, *q_low, np.full(n_aux, -np.inf)])
        self._ubx = np.concatenate([self.parametric.upper, *q_high, np.full(n_aux, np.inf)])

    # ------------------------------------------------------------- solve
    def solve(self, parameters: FloatArray, paths: Sequence[FloatArray], *,
              fixed: bool = False, refine: bool = True) -> Solution:
        """Solve from ``parameters`` and joint ``paths`` (one (n_points, n_joints) per trajectory).

        With ``fixed`` the parameters stay at their start values (the inner
        problem of a grid point); they may then lie outside the bounds. The
        objective enters the NLP divided by its value at the start, so that
        IPOPT's tolerances are relative whatever its unit and magnitude. With
        ``refine`` (default) a criterion that is quadratic in the paths
        (``q_paper``) is refined after IPOPT by second-order steps on the
        closure (:mod:`~dualarm_opt.design.refine`), which escape the saddle
        points IPOPT stalls on; the status then says how many steps were taken.
        """
        n_p = self._layout[0]
        lbx, ubx = self._lbx.copy(), self._ubx.copy()
        design = self._design_vector(parameters, paths)
        if fixed:
            lbx[:n_p] = ubx[:n_p] = design[:n_p]
        design = np.clip(design, lbx[: design.size], ubx[: design.size])
        start_value = abs(float(self._value(design)))
        if not np.isfinite(start_value):
            raise InvalidInputError("the design's criterion is not finite at the start")
        auxiliary = np.asarray(self._auxiliary_start(design), dtype=float).ravel()
        x0 = np.concatenate([design, auxiliary])
        begin = time.perf_counter()
        out = self._solver(x0=x0, p=1 / max(start_value, np.finfo(float).tiny), lbx=lbx,
                           ubx=ubx, lbg=self._lbg, ubg=self._ubg)
        stats = self._solver.stats()
        x = np.asarray(out["x"], dtype=float).ravel()[: design.size]
        status = str(stats["return_status"])
        if refine and self.objective.quadratic:
            x, status = self._refined(x, design, lbx[: x.size], ubx[: x.size], status)
        return Solution(x[:n_p], self._paths(x), float(self._value(x)), status,
                        int(stats.get("iter_count", 0)), time.perf_counter() - begin)

    @functools.cached_property
    def _refiner(self) -> Refiner:
        rows, lower, upper = self._rows
        return Refiner(self._value, rows, lower, upper, self._layout[0])

    def _refined(self, x: FloatArray, start: FloatArray, lower: FloatArray, upper: FloatArray,
                 status: str) -> tuple[FloatArray, str]:
        """IPOPT's solution refined by second-order steps, and its status.

        Where IPOPT's end does not close the chain, or is worse than the start
        (IPOPT wanders on a flat Q), the start is refined instead, so a start
        that closes the chain never ends worse than it began.
        """
        refiner = self._refiner
        ended = refiner.refine(x, lower, upper)
        if not (refiner.closes(x) and ended.objective <= float(self._value(start))):
            again = refiner.refine(start, lower, upper)
            if refiner.closes(start) and (not refiner.closes(x)
                                          or again.objective < ended.objective):
                return again.design, (f"{status}; its end did not close the chain or was "
                                      f"worse than the start: the start refined by "
                                      f"{_steps(again.steps)}")
        if ended.steps == 0:
            return x, status
        return ended.design, f"{status}; refined by {_steps(ended.steps)}"

    def objective_value(self, parameters: FloatArray, paths: Sequence[FloatArray]) -> float:
        """The criterion (summed over the trajectories) at given parameters and paths."""
        return float(self._value(self._design_vector(parameters, paths)))

    def _design_vector(self, parameters: FloatArray, paths: Sequence[FloatArray]) -> FloatArray:
        """``[p; vec(q) per trajectory]`` from parameters and paths (n_points, n_joints)."""
        n_p, sizes, _ = self._layout
        p = np.asarray(parameters, dtype=float).ravel()
        qs = [np.asarray(q, dtype=float) for q in paths]
        if p.size != n_p or len(qs) != len(sizes) or any(
                q.shape != (points, n) for q, (n, points) in zip(qs, sizes, strict=False)):
            raise InvalidInputError(
                f"a design start needs {n_p} parameters and one path (n_points, "
                f"{self.reference.n_joints}) per trajectory")
        return np.concatenate([p, *[q.ravel() for q in qs]])

    def _paths(self, x: FloatArray) -> tuple[FloatArray, ...]:
        n_p, sizes, _ = self._layout
        out, start = [], n_p
        for n, points in sizes:
            out.append(x[start : start + n * points].reshape(points, n))
            start += n * points
        return tuple(out)

    # ------------------------------------------------------------- check
    def check(self, solution: Solution) -> Check:
        """Check ``solution`` on the numeric mechanism built at its parameters."""
        m = self.parametric.build(solution.parameters)
        gap = angle = excess = 0.0
        margin = np.inf
        shrink = self.setup.limit_margin
        for trajectory, q in zip(self.setup.trajectories, solution.paths, strict=True):
            tips_p, tips_r = m.tool_targets(trajectory.centres_mm, trajectory.rotations)
            reached_p, reached_r = _tips(m, q)
            # np.maximum and np.minimum carry a NaN through, so a NaN is never feasible
            gap = float(np.maximum(gap, np.linalg.norm(reached_p - tips_p, axis=-1).max()))
            angle = float(np.maximum(angle, rotation_angles(reached_r.reshape(-1, 3, 3),
                                                            tips_r.reshape(-1, 3, 3)).max()))
            excess = float(np.maximum(excess, np.max(np.concatenate(
                [m.lower_limits + shrink - q, q - m.upper_limits + shrink], axis=1))))
            statics = scheme_statics(m, [self.scheme], q, trajectory.centres_mm,
                                     trajectory.rotations, Payload())[0]
            margin = float(np.minimum(margin, statics.min_singularity_margin))
        bound = self.setup.min_margin
        finite = all(np.isfinite(v) for v in (gap, angle, excess, margin))
        feasible = finite and (gap <= DESIGN_CLOSURE_MM and angle <= DESIGN_CLOSURE_RAD
                               and excess <= BOUND_TOL
                               and (bound is None or margin >= bound - BOUND_TOL))
        return Check(gap, angle, excess, float(margin), feasible)


def _steps(n: int) -> str:
    return f"{n} second-order step{'s' if n != 1 else ''}"


def _tips(mechanism: Mechanism, q: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Every limb's tip pose along a path, (n, k, 3) [mm] and (n, k, 3, 3)."""
    out = mechanism.mapped(mechanism.tip_poses_function, q.shape[0])(q.T)
    positions = np.stack([np.asarray(p).T for p in out[::2]], axis=1)
    rotations = np.stack([np.asarray(r).T.reshape(-1, 3, 3) for r in out[1::2]], axis=1)
    return positions, rotations


_IPOPT_OPTIONS: dict[str, Any] = {
    "print_time": False,
    "ipopt": {
        "print_level": 0,
        "sb": "yes",
        "max_iter": MAX_ITER,
        "tol": 1e-10,
        "acceptable_tol": 1e-8,
        "constr_viol_tol": 1e-12,
        "acceptable_constr_viol_tol": 1e-12,  # an "acceptable" stop must still close the chain
        "bound_relax_factor": 0.0,  # the joint limits hold exactly
        "hessian_approximation": "exact",
        "fixed_variable_treatment": "make_parameter",
    },
}
