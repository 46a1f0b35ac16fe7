"""A home found: every limb reaching its grasp of a platform pose, far from limits and singularity.

A mechanism file may give the platform's pose at home (``[platform]``) instead
of every limb's home configuration. :func:`.find_home` then finds, for every
limb on its own (the platform pose fixes each limb's tip target), a
configuration that reaches the target within the joint limits and is as far
as possible from the limits and from singular configurations:

1. **Finds.** :data:`STARTS` seeded random starts within the limits (the
   limb's own home first) take :data:`DLS_STEPS` damped least-squares steps
   together, one CasADi call per step for the whole batch (the step of the
   cold-start IK search, :mod:`dualarm_opt.solvers.restarts`: log-map error,
   clipped to the limits, so a half turn is never taken for the target).
2. **Polish.** The :data:`POLISHED` best distinct finds by the objective
   below are each moved along the limb's solution set by an NLP (CasADi and
   IPOPT, exact derivatives, built once per chain)::

       minimise   -mean_j log(4 s_j (1 - s_j))  -  (log det M / 6 - log(tr M / 6))
       subject to p(q) = p_target,  skew(R_target^T R(q)) = 0,  limits on q

   with ``s_j`` joint ``j``'s place in its range (0 and 1 at the limits, 1/2
   in the middle; continuous joints have no term) and ``M = A A^T``, ``A`` the
   limb's scaled Jacobian at the platform centre (below). Both terms are 0 at
   their best (every joint mid-range; all six singular values of ``A``
   equal) and grow without bound at a limit or a singularity.
3. **Choice.** Per limb, the polished configuration with the smallest
   objective that reaches the target within :data:`POSITION_TOL_MM` and
   :data:`ORIENTATION_TOL_RAD`.

The **conditioning** reported is the limb Jacobian's (not the loop-closure
matrix's, whose rank depends on all limbs together): the tip twists of the
limb's joints taken about the platform centre (so it does not depend on
where the world origin is), scaled as :func:`~dualarm_opt.schemes.screws.scale_twists`
scales every rank test (``(omega; v / L)``, a prismatic column ``(L omega;
v)``), and the smallest of their six singular values over the largest, as
:func:`~dualarm_opt.schemes.screening.conditioning` compares a block with ``K``: 1 for
an isotropic limb, 0 at a singular configuration. A mechanism's figure is its
worst limb's. Everything is seeded (one generator per limb, the caller's
global random state is left alone) and there is no time budget, so the
result is the same on every run and machine load.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import casadi as ca
import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import positive_int
from dualarm_opt.exceptions import DualArmOptError, InvalidInputError, InvalidParameterError
from dualarm_opt.home.result import (
    HomeNotFoundError,
    HomeResult,
    LimbHome,
    limb_conditioning,
    limit_margins,
)
from dualarm_opt.kinematics import TARGET_SIZE, BatchEvaluator, PoseProblem
from dualarm_opt.mechanism import Mechanism, check_mechanism
from dualarm_opt.mechanism.closure import CLOSURE_TOL_MM, CLOSURE_TOL_RAD
from dualarm_opt.mechanism.limb_model import LimbModel
from dualarm_opt.rotations import rotation_angles
from dualarm_opt.solvers.restarts import sampling_bounds, step_function

#: Seeded random starts per limb.
STARTS = 64


#: Most random starts per limb (each takes 40 batched steps; 100,000 take about a minute).
MAX_STARTS = 100_000


#: Damped least-squares steps every start takes.
DLS_STEPS = 40


#: Distinct finds per limb polished by the NLP, best first.
POLISHED = 6


#: Finds closer than this to a better one [rad or mm, Euclidean] are not polished again.
DISTINCT_RAD = 1e-2


#: Largest tip position error [mm] and orientation error [rad] of a home.
POSITION_TOL_MM = 1e-9


#: Largest tip orientation error [rad] of a home.
ORIENTATION_TOL_RAD = 1e-11


#: A damped least-squares find counts when it is this close to the target (then polished).
FIND_TOL_MM = 1e-6


FIND_TOL_RAD = 1e-8


class _LimbSearch:
    """The CasADi functions of one chain's search, built once: the batch step, objective, NLP."""

    def __init__(self, model: LimbModel, starts: int) -> None:
        self.model = model
        self.problem = PoseProblem(model)
        self.starts = starts
        self.step = BatchEvaluator(step_function(self.problem), starts)
        q = ca.SX.sym("q", model.n_joints)
        target = ca.SX.sym("target", TARGET_SIZE + 3)  # the tip's target, the platform centre
        f = _objective(self.problem, q, target[TARGET_SIZE:])
        #: (q, target) -> the objective, for one configuration ...
        self.objective_function = ca.Function("home_objective", [q, target], [f])
        #: ... and for a batch of ``starts``.
        self.objective = BatchEvaluator(self.objective_function, starts)
        self.nlp = _nlp(self.problem, q, target, f, f"home_{model.name}")


def _objective(problem: PoseProblem, q: ca.SX, centre: ca.SX) -> ca.SX:
    """The search's objective (module docstring): limit term plus isotropy term, both >= 0."""
    model = problem.limb
    lower, upper = model.lower_limits, model.upper_limits
    finite = np.flatnonzero(np.isfinite(lower) & np.isfinite(upper))
    limits = ca.SX(0)
    if finite.size:
        s = (q[finite] - ca.DM(lower[finite])) / ca.DM(upper[finite] - lower[finite])
        limits = -ca.sum1(ca.log(4 * s * (1 - s))) / finite.size
    p, _ = model.fk_function(q)
    jp, jw = model.jacobian_function(q)
    arm = centre - p
    linear = jp + ca.vertcat(jw[1, :] * arm[2] - jw[2, :] * arm[1],
                             jw[2, :] * arm[0] - jw[0, :] * arm[2],
                             jw[0, :] * arm[1] - jw[1, :] * arm[0])  # omega x (c - p)
    scaled: ca.SX = problem.scaling.scale(ca.vertcat(jw, linear))
    m = scaled @ scaled.T
    isotropy = ca.log(ca.det(m)) / 6 - ca.log(ca.trace(m) / 6)
    return limits - isotropy


def _nlp(problem: PoseProblem, q: ca.SX, target: ca.SX, f: ca.SX, name: str) -> ca.Function:
    """IPOPT: minimise ``f`` on the limb's solutions reaching the target, within the limits."""
    g = problem.residual(q, target[:TARGET_SIZE])
    options: dict[str, Any] = {
        "print_time": False, "calc_lam_p": False, "show_eval_warnings": False,
        "ipopt": {"print_level": 0, "sb": "yes", "max_iter": 200, "tol": 1e-10,
                  "constr_viol_tol": 1e-14, "bound_relax_factor": 0.0}}
    return ca.nlpsol(name, "ipopt", {"x": q, "p": target, "f": f, "g": g},
                     options)


#: Where the platform pose of a home comes from (:func:`platform_pose_source`), and what it is.
POSE_SOURCES = {
    "platform": "the pose of the [platform] table",
    "limb_homes": "the pose the limbs' homes hold the platform at",
    "platform_and_limb_homes": "the pose of the [platform] table, where the limbs' homes hold "
                               "the platform too (they are the search's first starts)",
}


def platform_pose_source(mechanism: Mechanism) -> str:
    """Which pose a home is searched at: a key of :data:`POSE_SOURCES`.

    ``"platform"`` with a ``[platform]`` pose and no limb homes,
    ``"limb_homes"`` with limb homes and no platform pose, and
    ``"platform_and_limb_homes"`` with both (they must agree:
    :func:`check_platform_agrees`). No pose at all is an error
    (:func:`home_platform_pose`).
    """
    if check_mechanism(mechanism).platform_home is None:
        return "limb_homes"
    return "platform_and_limb_homes" if mechanism.limb_homes_given else "platform"


def check_platform_agrees(mechanism: Mechanism) -> None:
    """Limb homes and a platform pose, both given, must describe one pose.

    Raises
    ------
    ~dualarm_opt.exceptions.InvalidInputError
        When the limbs' homes hold the platform farther than
        :data:`~dualarm_opt.mechanism.closure.CLOSURE_TOL_MM` or
        :data:`~dualarm_opt.mechanism.closure.CLOSURE_TOL_RAD` from the
        ``[platform]`` pose, with both distances.
    """
    centre, rotation = mechanism.closure.closed_pose(mechanism.home_configuration)
    declared = np.asarray(mechanism.platform_home)
    gap = float(np.linalg.norm(centre - declared[:3, 3]))
    angle = float(rotation_angles(rotation[None], declared[None, :3, :3])[0])
    if gap > CLOSURE_TOL_MM or angle > CLOSURE_TOL_RAD:
        raise InvalidInputError(
            f"mechanism {mechanism.name!r}: its limbs' homes hold the platform {gap:.4g} mm "
            f"and {angle:.3g} rad from the pose of its [platform] table; remove the limb homes "
            "(one is then found for that pose) or correct the table")


def home_platform_pose(mechanism: Mechanism) -> tuple[FloatArray, FloatArray]:
    """The platform pose a home is searched at: centre [mm] and rotation.

    The mechanism's ``platform_home`` (a file's ``[platform]`` table), else
    the pose its limbs' given homes hold the platform at. With both, they
    must agree (:func:`check_platform_agrees`); the ``[platform]`` pose is
    used (:func:`platform_pose_source`).

    Raises
    ------
    ~dualarm_opt.home.result.HomeNotFoundError
        When the mechanism has neither, or its homes do not close the loop.
    ~dualarm_opt.exceptions.InvalidInputError
        When it has both and they disagree.
    """
    pose = check_mechanism(mechanism).platform_home
    if pose is not None:
        if mechanism.limb_homes_given:
            check_platform_agrees(mechanism)
        return np.array(pose[:3, 3]), np.array(pose[:3, :3])
    if not mechanism.limb_homes_given:
        raise HomeNotFoundError(
            f"mechanism {mechanism.name!r} has neither limb homes nor a platform pose: add "
            "home = [...] to every limb, or a [platform] table with home_xyz (m) and "
            "home_rpy (rad)")
    try:
        return mechanism.closure.closed_pose(mechanism.home_configuration)
    except DualArmOptError as exc:
        raise HomeNotFoundError(f"mechanism {mechanism.name!r}: its limbs' homes give no "
                                f"platform pose ({exc}); give one in a [platform] table "
                                "(home_xyz, home_rpy)") from None


def find_home(
    mechanism: Mechanism,
    *,
    seed: int = 0,
    starts: int = STARTS,
    progress: Callable[[int], None] | None = None,
) -> HomeResult:
    """Find a home configuration for every limb at the mechanism's platform home pose.

    See the module docstring for the method.

    Parameters
    ----------
    mechanism
        The mechanism; its platform pose comes from :func:`.home_platform_pose`.
    seed
        Seed of the random starts (the caller's global random state is untouched).
    starts
        Random starts per limb.
    progress
        Called with the limb's index after each limb is done.

    Returns
    -------
    HomeResult
        The configuration, per-limb figures and closure errors.

    Raises
    ------
    ~dualarm_opt.home.result.HomeNotFoundError
        When the mechanism has no platform pose and no homes, or a limb
        reaches its target from none of its starts.
    """
    starts = positive_int("starts", starts, maximum=MAX_STARTS)
    seed = positive_int("seed", seed, minimum=0)
    if progress is not None and not callable(progress):
        raise InvalidParameterError(f"progress must be callable, got {type(progress).__name__}")
    centre, rotation = home_platform_pose(mechanism)
    targets_p, targets_r = mechanism.limb_targets(centre[None], rotation[None])
    bases = [limb.base for limb in mechanism.limbs]
    searches: list[_LimbSearch] = []
    homes = []
    for k, limb in enumerate(mechanism.limbs):
        same = next((i for i, other in enumerate(mechanism.limbs[:k]) if other.same_chain(limb)),
                    None)
        search = (searches[same] if same is not None
                  else _LimbSearch(LimbModel(mechanism, k), starts))
        searches.append(search)
        centre_b = bases[k][:3, :3].T @ (centre - bases[k][:3, 3])
        target = np.concatenate([targets_p[0, k], targets_r[0, k].ravel(), centre_b])
        rng = np.random.default_rng([seed, k])
        q = _limb_home(search, np.asarray(limb.home), target, rng)
        if q is None:
            raise HomeNotFoundError(
                f"limb {limb.name!r} of mechanism {mechanism.name!r} cannot reach its grasp of "
                f"the platform pose at ({', '.join(f'{c:.4g}' for c in centre)}) mm within "
                f"its joint limits (none of {starts} starts did)")
        homes.append(_figures(search, limb.name, q, target))
        if progress is not None:
            progress(k)
    q_all = np.concatenate([h.q for h in homes])
    centres, rotations = mechanism.platform_poses(q_all[None])
    gaps = np.linalg.norm(centres[0] - centre, axis=1)
    angles = rotation_angles(rotations[0], np.broadcast_to(rotation, rotations[0].shape))
    return HomeResult(q_all, centre, rotation, tuple(homes), float(gaps.max()),
                      float(angles.max()), seed, platform_pose_source(mechanism))


def _limb_home(
    search: _LimbSearch, own_home: FloatArray, target: FloatArray, rng: np.random.Generator
) -> FloatArray | None:
    """The best home of one limb reaching ``target`` (module docstring), or None."""
    model = search.model
    n = model.n_joints
    lower, upper = sampling_bounds(model.lower_limits, model.upper_limits)
    q = rng.uniform(lower, upper, (search.starts, n))
    q[0] = own_home
    state = np.concatenate([q, np.zeros_like(q)], axis=1)  # joints, then held-at-limit flags
    pose = target[:TARGET_SIZE]
    for _ in range(DLS_STEPS):
        state = search.step(state, pose).reshape(search.starts, 2 * n + 2)[:, : 2 * n]
    errors = search.step(state, pose).reshape(search.starts, 2 * n + 2)[:, 2 * n:]
    finds = state[:, :n][(errors[:, 0] <= FIND_TOL_MM) & (errors[:, 1] <= FIND_TOL_RAD)]
    if not len(finds):
        return None
    values = search.objective(_padded(finds, search.starts), target)[: len(finds)]
    order = np.argsort(np.where(np.isfinite(values), values, np.inf), kind="stable")
    chosen: list[FloatArray] = []
    for i in order:
        if all(np.linalg.norm(finds[i] - c) > DISTINCT_RAD for c in chosen):
            chosen.append(finds[i])
        if len(chosen) == POLISHED:
            break
    best, best_value = None, np.inf
    for start in chosen:  # the polished configuration first: it wins a tie with its start
        for candidate in (_polish(search, start, target), start):
            value = _value_if_reached(search, candidate, target)
            if value < best_value:
                best, best_value = candidate, value
    return best


def _padded(rows: FloatArray, size: int) -> FloatArray:
    """``rows`` repeated to ``size`` rows (the batch evaluators have a fixed size)."""
    return np.asarray(rows[np.arange(size) % len(rows)])


def _objective_at(search: _LimbSearch, q: FloatArray, target: FloatArray) -> float:
    """The objective at one configuration."""
    return float(search.objective_function(q, target))


def _polish(search: _LimbSearch, start: FloatArray, target: FloatArray) -> FloatArray:
    """The NLP from ``start``: nearer the objective's minimum on the limb's solution set."""
    model = search.model
    out = search.nlp(x0=start, p=target, lbx=model.lower_limits, ubx=model.upper_limits,
                     lbg=0.0, ubg=0.0)
    q = np.asarray(out["x"]).ravel()
    return np.asarray(np.clip(q, model.lower_limits, model.upper_limits))


def _errors(search: _LimbSearch, q: FloatArray, target: FloatArray) -> tuple[float, float]:
    """Tip position error [mm] and orientation error [rad] of ``q`` (the pose problem's)."""
    errors = search.problem.error_function(np.concatenate([q, target[:TARGET_SIZE]]))
    return float(errors[0]), float(errors[1])


def _value_if_reached(search: _LimbSearch, q: FloatArray, target: FloatArray) -> float:
    """The objective at ``q`` if it reaches the target within the tolerances, else infinity.

    A configuration that reaches the target where the objective is not finite
    (at a limit or a singular configuration) gets the largest float: chosen
    only when nothing else reaches the target.
    """
    position, angle = _errors(search, q, target)
    if position > POSITION_TOL_MM or angle > ORIENTATION_TOL_RAD:
        return np.inf
    value = _objective_at(search, q, target)
    return value if np.isfinite(value) else float(np.finfo(float).max)  # at a limit, singular


def _figures(search: _LimbSearch, name: str, q: FloatArray, target: FloatArray) -> LimbHome:
    """A limb's home with its margins, errors, conditioning and objective."""
    model = search.model
    position, angle = _errors(search, q, target)
    value = _objective_at(search, q, target)
    return LimbHome(name, q, limit_margins(q, model.lower_limits, model.upper_limits),
                    position, angle, limb_conditioning(model, q, target[12:]), value)

