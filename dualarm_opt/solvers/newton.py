"""Exact tracking: Newton's method on the optimality conditions of the ``ipopt`` problem, compiled.

The problem is the one :class:`~dualarm_opt.solvers.exact.ExactSolver` gives
IPOPT, for a warm start ``q_ref`` near the solution::

    minimise   |q - q_ref|^2 / 2
    subject to c(q) = [(p(q) - p_t) / L; skew(R_t^T R(q))] = 0,  lower <= q <= upper

Its solution satisfies the Karush-Kuhn-Tucker conditions ``q - q_ref + J^T
lambda - nu = 0``, ``c(q) = 0``, with bound multipliers ``nu`` of the right
sign on the joints at a limit. Each iteration solves the Newton system of
those conditions on the free joints,

    [ H   J^T ] [ dq     ]   [ -(q - q_ref) ]
    [ J   0   ] [ lambda ] = [ -c(q)        ],   H = I + sum_i lambda_i d2c_i/dq2,

with the joints at a limit held there (their rows and columns replaced by the
identity): an active set. A joint that the step pushes past a limit is put
at it and held; a held joint whose multiplier has the wrong sign is
released. The iteration has converged when the step is below
:data:`STEP_TOL` with the active set unchanged and the pose within the
tolerances.

Every iteration up to :data:`MAX_ITERATIONS` and the test that ends them
early are one CasADi function (the skipped iterations are not computed),
compiled to C once per limb chain when the machine has a C compiler. From a
warm start a point converges in 3-5 iterations, at a small fraction of an
IPOPT call's fixed cost; where it does not converge (a singular Newton
system, a start too far away), the caller falls back to IPOPT.
"""

from __future__ import annotations

from functools import cached_property

import casadi as ca
import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.kinematics import TARGET_SIZE, BatchEvaluator, PoseProblem

#: Newton iterations per point at most.
MAX_ITERATIONS = 12
#: A step this small (infinity norm [rad], or [mm] over the characteristic length) with
#: an unchanged active set ends the iteration.
STEP_TOL = 1e-10


class NewtonTracker:
    """The compiled Newton iteration of one limb's pose problem, built at its first use.

    Parameters
    ----------
    problem
        The limb's pose problem.
    position_tol_mm, orientation_tol_rad
        The pose a converged point must reach (the solver's acceptance tolerances).
    """

    def __init__(self, problem: PoseProblem, position_tol_mm: float,
                 orientation_tol_rad: float) -> None:
        self.problem = problem
        self.tolerances = np.array([position_tol_mm, orientation_tol_rad])

    @cached_property
    def _point(self) -> BatchEvaluator:
        return BatchEvaluator(point_function(self.problem), 1, compile=True)

    @property
    def compiled(self) -> bool:
        """Whether the iteration runs as compiled C rather than in CasADi's interpreter."""
        return self._point.compiled

    def solve(self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray,
              q_start: FloatArray | None = None) -> tuple[FloatArray, bool, int]:
        """The solution nearest to ``q_ref``, from ``q_start`` (default ``q_ref``).

        Returns the joints, whether the iteration converged, and its iterations.
        """
        n = self.problem.n_joints
        start = q_ref if q_start is None else q_start
        out = self._point(np.concatenate([start, q_ref, position_mm, rotation.ravel()]),
                          self.tolerances)
        return out[:n], bool(out[n] > 0), int(out[n + 1])


def point_function(problem: PoseProblem) -> ca.Function:
    """[q_start; q_ref (n each); packed target (12)], tolerances -> [q; converged; its].

    Newton's iteration from ``q_start`` (module docstring), at most
    :data:`MAX_ITERATIONS` times; ``converged`` is 1 or 0. The tolerances are
    ``[position_mm, orientation_rad]``.
    """
    n = problem.n_joints
    given, tolerances = ca.MX.sym("given", 2 * n + TARGET_SIZE), ca.MX.sym("tolerances", 2)
    target = ca.MX.sym("target", n + TARGET_SIZE)  # q_ref, then the pose: given[n:]
    # The state: joints, constraint multipliers (6), held flags (n: -1 lower, +1 upper,
    # 0 free), then [iterations, converged, finished].
    state = ca.MX.sym("state", 2 * n + 9)
    arguments = [state, target, tolerances]
    step = ca.Function("newton_body", arguments, [_iteration(problem, state, target, tolerances)])
    # A switch on the finished flag (its inputs explicit, as in the restart search).
    step_or_keep = ca.Function.conditional("newton_step_or_keep", [step],
                                           ca.Function("newton_keep", arguments, [state]))
    current = ca.vertcat(given[:n], ca.MX.zeros(6 + n), 0, 0, 0)
    for _ in range(MAX_ITERATIONS):
        current = step_or_keep(current[-1], current, given[n:], tolerances)
    return ca.Function("newton_point", [given, tolerances],
                       [ca.vertcat(current[:n], current[-2], current[-3])])


def _iteration(problem: PoseProblem, state: ca.MX, target: ca.MX, tolerances: ca.MX) -> ca.MX:
    """One Newton iteration of :func:`point_function`'s state, through an SX function."""
    n = problem.n_joints
    sx_state = ca.SX.sym("state", 2 * n + 9)
    sx_target = ca.SX.sym("target", n + TARGET_SIZE)
    sx_tolerances = ca.SX.sym("tolerances", 2)
    update = ca.Function("newton_iteration", [sx_state, sx_target, sx_tolerances],
                         [_newton_update(problem, sx_state, sx_target, sx_tolerances)])
    return update(state, target, tolerances)


def _newton_update(problem: PoseProblem, state: ca.SX, target: ca.SX,
                   tolerances: ca.SX) -> ca.SX:
    """The next state: the Newton step on the free joints, then the active set's update."""
    n, limb = problem.n_joints, problem.limb
    q, lam, held = state[:n], state[n:n + 6], state[n + 6:2 * n + 6]
    iterations = state[2 * n + 6]
    q_ref, pose = target[:n], target[n:]
    c = problem.residual(q, pose)
    jacobian = ca.jacobian(c, q)
    hessian = ca.SX.eye(n) + ca.hessian(ca.dot(lam, c), q)[0]
    free = 1 - held * held  # held is -1, 0 or +1
    # The Newton system by elimination (range space): with H_f the Hessian on the free
    # joints (the identity on the held ones) and J_f the free joints' columns,
    # S lambda = c - J_f H_f^-1 g and dq = -H_f^-1 (g + J_f^T lambda), S = J_f H_f^-1 J_f^T.
    # Both systems are symmetric and positive definite near a minimum.
    masked_j = jacobian @ ca.diag(free)
    h_free = ca.diag(free) @ hessian @ ca.diag(free) + ca.diag(1 - free)
    solved = ca.solve(h_free, ca.horzcat((q - q_ref) * free, masked_j.T))
    lam_next = ca.solve(masked_j @ solved[:, 1:], c - masked_j @ solved[:, 0])
    dq = -solved[:, 0] - solved[:, 1:] @ lam_next
    solution = ca.vertcat(dq, lam_next)
    lower, upper = ca.DM(limb.lower_limits), ca.DM(limb.upper_limits)
    stepped = q + dq
    q_next = ca.fmin(ca.fmax(stepped, lower), upper)
    # Held where a limit stopped the step; released where the multiplier's sign says so.
    gradient = (q_next - q_ref) + jacobian.T @ lam_next
    stay_lower = ca.logic_and(held < 0, gradient >= 0)
    stay_upper = ca.logic_and(held > 0, gradient <= 0)
    held_next = ca.if_else(stepped < lower, -1, ca.if_else(stepped > upper, 1,
                           ca.if_else(stay_lower, -1, ca.if_else(stay_upper, 1, 0))))
    small = ca.mmax(ca.fabs(dq) / ca.DM(problem.joint_scales)) <= STEP_TOL
    unchanged = ca.sumsqr(held_next - held) == 0
    errors = problem.errors(q, pose)
    reached = ca.logic_and(errors[0] <= tolerances[0], errors[1] <= tolerances[1])
    converged = ca.logic_and(ca.logic_and(small, unchanged), reached)
    finite = ca.sumsqr(solution) < 1e300  # false for NaN and infinity: a singular system
    finished = ca.logic_or(converged, ca.logic_not(finite))
    return ca.vertcat(q_next, lam_next, held_next, iterations + 1, converged, finished)
