"""Cold-start search: damped least squares from seeded random in-limit starts, batched.

In the spirit of TRAC-IK: when no good start is known, many starts are tried
until one reaches the pose or a time budget runs out. The reference
configuration is tried first, alone (it reaches more than half of random
Panda targets, at a fifth of a batch's cost); then batches of seeded random
configurations drawn uniformly within the limits, all of which take damped
least-squares (Levenberg-Marquardt) steps together. The error is the
position error over the characteristic length and the rotation vector (log
map) of ``R_target R^T``: unlike the skew part of ``R_target^T R``, it
vanishes only at the target orientation, never at a half turn. The steps
are damped (``lambda = 0.002 |e|^2 + 1e-9``), clipped to the joint limits,
and a joint at a limit that the step would push out is held there (an
active set), so that the others take over.

A whole batch, every step of it up to the cap and the test that ends it
early, is one CasADi function (:func:`batch_function`), compiled to C once
per limb chain when the machine has a C compiler
(:func:`~dualarm_opt.compiled.compiled`: the same bits as the interpreted
function, which stays the fallback). One call then runs a batch with no
Python between the steps. The reference's try, with the pose errors of its
find and the test that the target rotation is one, is a single such call
(:func:`first_try_function`): a cold start it settles needs no other.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np

from dualarm_opt.arrays import ROTATION_TOL, FloatArray
from dualarm_opt.kinematics import TARGET_SIZE, BatchEvaluator, PoseProblem, unpack_target

#: Damping ``lambda = DAMPING_SCALE |e|^2 + DAMPING_BIAS`` of the least-squares steps
#: (e: the scaled pose error): about 1e-9 near a solution, where the steps are Gauss-Newton
#: steps, and large enough far from it to keep them bounded. Larger values (Sugihara's 0.5
#: and 1e-3) miss 11 % of the Panda's targets within 50 ms; a larger bias makes
#: near-singular targets (a paper wrist at t6 = 0) converge only linearly.
DAMPING_SCALE = 0.002
#: The bias of that damping (see :data:`DAMPING_SCALE`).
DAMPING_BIAS = 1e-9
#: Steps a batch goes on after its first start reaches the pose, so others can too.
EXTRA_STEPS = 3


@dataclass(frozen=True)
class FirstTry:
    """The reference configuration's own try, checked, from one compiled call.

    Attributes
    ----------
    find
        Where it ended, clipped into the limits: the solution when ``reached``.
    reached
        Whether it reached the pose within the tolerances.
    steps
        Least-squares steps taken.
    position_error_mm, orientation_error_rad
        The pose errors of ``find`` on the limb's FK (as
        :attr:`~dualarm_opt.kinematics.pose_problem.PoseProblem.error_function`).
    rotation_valid
        Whether the target rotation passed the test of
        :func:`~dualarm_opt.arrays.checked_rotations` (orthonormal to 1e-9,
        determinant +1).
    """

    find: FloatArray
    reached: bool
    steps: int
    position_error_mm: float
    orientation_error_rad: float
    rotation_valid: bool


@dataclass(frozen=True)
class SearchResult:
    """What a restart search found.

    Attributes
    ----------
    solutions
        Configurations that reach the pose within the tolerances, nearest to
        the reference first [rad] or [mm].
    starts
        Starts tried.
    batches
        Batches run.
    steps
        Least-squares steps taken (each for a whole batch).
    """

    solutions: tuple[FloatArray, ...]
    starts: int
    batches: int
    steps: int


def sampling_bounds(lower: FloatArray, upper: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Bounds to draw random joint values from: the limits, with -pi, pi for infinite ones.

    A continuous joint has infinite limits; one turn covers all its values.
    """
    return (np.where(np.isfinite(lower), lower, -np.pi),
            np.where(np.isfinite(upper), upper, np.pi))


class RestartSearch:
    """Batched damped least squares on one limb's pose problem, built once, run many times.

    Parameters
    ----------
    problem
        The limb's pose problem.
    batch_size
        Starts per batch.
    max_steps
        Steps per batch.
    """

    def __init__(self, problem: PoseProblem, *, batch_size: int = 8,
                 max_steps: int = 20) -> None:
        self.problem = problem
        self.batch_size = batch_size
        self.max_steps = max_steps

    @cached_property
    def _batch(self) -> BatchEvaluator:
        """The batch function, built (and compiled, about 0.5 s) at its first use."""
        return BatchEvaluator(batch_function(self.problem, self.batch_size, self.max_steps), 1,
                              compile=True)

    @cached_property
    def _first(self) -> BatchEvaluator:
        """The reference configuration's search alone, checked (:func:`first_try_function`)."""
        return BatchEvaluator(first_try_function(self.problem, self.max_steps), 1, compile=True)

    @property
    def compiled(self) -> bool:
        """Whether a batch runs as compiled C rather than in CasADi's interpreter."""
        return self._batch.compiled and self._first.compiled

    def first_try(self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray,
                  position_tol_mm: float, orientation_tol_rad: float) -> FirstTry:
        """The search from ``q_ref`` alone (clipped into the limits), checked: one compiled call.

        With the find's pose errors and the target rotation's validity, and no
        other Python around it.
        """
        n = self.problem.n_joints
        out = self._first(q_ref, np.concatenate([position_mm, rotation.ravel()]),
                          np.array([position_tol_mm, orientation_tol_rad]))
        return FirstTry(out[:n], bool(out[n] > 0), int(out[n + 1]), float(out[n + 2]),
                        float(out[n + 3]), bool(out[n + 4] <= ROTATION_TOL and out[n + 5] > 0))

    def search(
        self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray, seed: int,
        deadline_s: float, position_tol_mm: float, orientation_tol_rad: float,
        first: FirstTry | None = None,
    ) -> SearchResult:
        """Run batches until one reaches the pose or ``time.perf_counter()`` passes the deadline.

        ``q_ref`` is tried alone first (:meth:`first_try`, unless ``first``
        is that try, made already); then batches of random starts drawn
        from ``seed`` (at least one, whatever the deadline). The batch in which
        the first solution appears runs :data:`EXTRA_STEPS` more steps, so that
        the starts of it that are about to converge are compared too; the
        solutions are returned nearest to ``q_ref`` first.
        """
        n, size = self.problem.n_joints, self.batch_size
        tolerances = np.array([position_tol_mm, orientation_tol_rad])
        if first is None:
            first = self.first_try(position_mm, rotation, q_ref, position_tol_mm,
                                   orientation_tol_rad)
        steps = first.steps
        if first.reached:
            return SearchResult((first.find,), 1, 1, steps)
        limb = self.problem.limb
        lower, upper = sampling_bounds(limb.lower_limits, limb.upper_limits)
        rng = np.random.default_rng(seed)
        starts = batches = 1
        while True:
            q = rng.uniform(lower, upper, (size, n))
            batches += 1
            starts += size
            out = self._batch(q, np.concatenate([position_mm, rotation.ravel()]), tolerances)
            found, reached = out[: size * n].reshape(size, n), out[size * n: size * (n + 1)] > 0
            steps += int(out[-1])
            if reached.any():
                found = found[reached]
                order = np.argsort(np.linalg.norm(found - q_ref, axis=1), kind="stable")
                return SearchResult(tuple(found[order]), starts, batches, steps)
            if time.perf_counter() >= deadline_s:
                return SearchResult((), starts, batches, steps)


def first_try_function(problem: PoseProblem, max_steps: int) -> ca.Function:
    """The reference configuration's try, checked: [q_ref, packed target, tolerances].

    ``q_ref`` is clipped into the limits and searched from alone
    (:func:`batch_function` of one start); the output, one column: the find
    clipped into the limits (n), 1 or 0 for whether it reached the pose, the
    steps, its position error [mm] and orientation error [rad]
    (:attr:`~dualarm_opt.kinematics.pose_problem.PoseProblem.error_function`), and the largest
    entry of ``|R_t R_t^T - I|`` and ``det R_t`` (the test of
    :func:`~dualarm_opt.arrays.checked_rotations`).
    """
    n = problem.n_joints
    q_ref, target = ca.MX.sym("q_ref", n), ca.MX.sym("target", TARGET_SIZE)
    tolerances = ca.MX.sym("tolerances", 2)
    lower, upper = ca.DM(problem.limb.lower_limits), ca.DM(problem.limb.upper_limits)
    out = batch_function(problem, 1, max_steps)(ca.fmin(ca.fmax(q_ref, lower), upper), target,
                                                tolerances)
    find = ca.fmin(ca.fmax(out[:n], lower), upper)
    errors = problem.error_function(ca.vertcat(find, target))
    _, rotation = unpack_target(target)
    gram = rotation @ rotation.T - ca.DM.eye(3)
    return ca.Function("first_try", [q_ref, target, tolerances],
                       [ca.vertcat(find, out[n], out[n + 1], errors, ca.mmax(ca.fabs(gram)),
                                   ca.det(rotation))])


def batch_function(problem: PoseProblem, batch_size: int, max_steps: int) -> ca.Function:
    """One batch of the search: starts (batch_size x n, row by row), target, tolerances -> finds.

    Inputs: the starts, the packed target (position [mm], rotation row by
    row) and the tolerances ``[position_mm, orientation_rad]``. Every start
    takes :func:`step_function` steps together until every start has reached
    the pose, or :data:`EXTRA_STEPS` steps after the first one has, or after
    ``max_steps`` steps; a start's find is its configuration at the step its
    errors were first within the tolerances. The output, one column: the
    finds (batch_size x n, row by row; a start's own values where it found
    nothing), 1 or 0 per start for whether it reached the pose, and the
    steps taken. The steps after the end are skipped, not computed
    (short-circuiting conditionals).
    """
    n = problem.n_joints
    step = step_function(problem).map(batch_size)
    starts = ca.MX.sym("starts", n * batch_size)
    target, tolerances = ca.MX.sym("target", TARGET_SIZE), ca.MX.sym("tolerances", 2)
    # The state: joints and held flags (2n x batch), finds (n x batch), reached (1 x batch),
    # then [steps left after the first find (-1: none yet), steps taken after the first
    # (the count the search reports), finished].
    state = ca.MX.sym("state", 3 * n * batch_size + batch_size + 3)
    arguments = [state, target, tolerances]
    body = ca.Function("restart_body", arguments,
                       [_batch_step(step, state, target, tolerances, n, batch_size)])
    # A switch on the finished flag: the step while it is 0, else the state as it is. (Its
    # inputs are explicit: an if_else of expressions would nest every earlier step in it.)
    step_or_keep = ca.Function.conditional("restart_step_or_keep", [body],
                                           ca.Function("restart_keep", arguments, [state]))
    q0 = ca.reshape(starts, n, batch_size)
    current = ca.vertcat(ca.vec(ca.vertcat(q0, ca.MX.zeros(n, batch_size))), ca.vec(q0),
                         ca.MX.zeros(batch_size), -1, -1, 0)
    for _ in range(max_steps + 1):
        current = step_or_keep(current[-1], current, target, tolerances)
    finds = current[2 * n * batch_size: 3 * n * batch_size]
    reached = current[3 * n * batch_size: 3 * n * batch_size + batch_size]
    return ca.Function("restart_batch", [starts, target, tolerances],
                       [ca.vertcat(finds, reached, current[-2])])


def _batch_step(step: ca.Function, state: ca.MX, target: ca.MX, tolerances: ca.MX, n: int,
                size: int) -> ca.MX:
    """One step of every start and the bookkeeping of :func:`batch_function`'s state."""
    joints = ca.reshape(state[: 2 * n * size], 2 * n, size)
    finds = ca.reshape(state[2 * n * size: 3 * n * size], n, size)
    reached = state[3 * n * size: 3 * n * size + size].T
    extra, taken = state[-3], state[-2]
    out = step(joints, target)
    now = ca.logic_and(ca.logic_and(out[2 * n, :] <= tolerances[0],
                                    out[2 * n + 1, :] <= tolerances[1]), 1 - reached)
    finds = ca.if_else(ca.repmat(now, n, 1), joints[:n, :], finds)  # exact: no arithmetic
    reached = ca.logic_or(reached, now)
    extra = ca.if_else(ca.logic_and(extra < 0, ca.sum2(reached) > 0), EXTRA_STEPS, extra)
    finished = ca.logic_or(ca.sum2(reached) >= size, extra == 0)
    extra = ca.if_else(extra > 0, extra - 1, extra)
    return ca.vertcat(ca.vec(out[: 2 * n, :]), ca.vec(finds), reached.T, extra, taken + 1,
                      finished)


def step_function(problem: PoseProblem) -> ca.Function:
    """(q, held), packed target -> next (q, held), errors.

    One damped least-squares step ``dq = D A^T (A A^T + lambda I)^-1 e`` (the
    6 x 6 form, regular for a redundant limb too) on the pose problem's
    log-map error ``e`` and scaled Jacobian ``J``
    (:meth:`~dualarm_opt.kinematics.pose_problem.PoseProblem.log_error`), with
    ``A = J H``, ``lambda`` (:data:`DAMPING_SCALE`, :data:`DAMPING_BIAS`), ``D``
    the joint units (1, or L for a prismatic joint) and ``H`` zero for the
    joints held at a limit (their columns drop out, so their step is zero).
    The next q is clipped to the limits, and a joint ends up held when it is
    at a limit and the descent direction ``D J^T e`` points out of the
    limits. The errors are those of the input q: position [mm] and angle
    [rad] (pi, not 0, at a half turn).
    """
    n, limb = problem.n_joints, problem.limb
    state = ca.SX.sym("state", 2 * n)  # the joints, then 1 for each joint held at its limit
    q, held = state[:n], state[n:]
    target = ca.SX.sym("target", TARGET_SIZE)
    pose = problem.log_error(q, target)
    error, scaled = pose.error, pose.jacobian
    descent = scaled.T @ error
    jacobian = scaled @ ca.diag(1 - held)
    damping = DAMPING_SCALE * ca.sumsqr(error) + DAMPING_BIAS
    step = jacobian.T @ ca.solve(jacobian @ jacobian.T + damping * ca.SX.eye(6), error)
    lower, upper = ca.DM(limb.lower_limits), ca.DM(limb.upper_limits)
    q_next = ca.fmin(ca.fmax(q + ca.DM(problem.joint_scales) * step, lower), upper)
    # Active set: a joint at a limit whose descent direction points out of the limits is
    # held there at the next step, so the other joints take over its share.
    held_next = ca.logic_or(ca.logic_and(q_next <= lower, descent < 0),
                            ca.logic_and(q_next >= upper, descent > 0))
    out = ca.vertcat(q_next, held_next, pose.distance_mm, pose.angle_rad)
    return ca.Function("restart_step", [state, target], [out])
