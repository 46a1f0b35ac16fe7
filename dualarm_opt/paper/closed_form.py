"""The paper arm's IK in closed form, nearest to a reference configuration: one CasADi function.

The arm's forward kinematics (``docs/model.md``)::

    p = (r cos t1, r sin t1, h),  r = l1 (cos t2 + cos t3 + cos t4) + m,
    h = l1 (sin t2 + sin t3 + sin t4),  R = Rz(t1 + t5) Ry(-t6) Rz(t7)

decouple: the azimuth ``t1`` is the target's ``atan2(y, x)`` (or that plus a
half turn, with ``r < 0``); the wrist then follows from a Z-Y-Z
decomposition of ``Rz(-t1) R`` (two branches); and the three parallelogram
angles must put the end of three unit links at ``((r - m) / l1, h / l1)``,
one redundant degree of freedom. Like the ``ipopt`` solver, the closed form
returns the solution nearest to ``q_ref`` (smallest ``|q - q_ref|^2``): over the
azimuth and wrist branches, and for the links by Newton's method on the
optimality conditions of the planar problem started at ``q_ref``; where that
minimiser leaves the joint limits, the link at its bound and the other two
in closed form (the two-link solution nearest ``q_ref``). Where Newton's
method diverges (a reference far from every solution) it restarts from two
configurations that reach the target, and where that fails too, a sampled
search of the solution set is polished.

The whole solution is one CasADi function, :func:`closed_form_ik` (every
branch computed, the nearest valid one selected; at most 30 Newton steps; the
fallbacks are conditionals, computed only where needed), which
:class:`~dualarm_opt.paper.analytic.AnalyticSolver` runs.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import casadi as ca
import numpy as np

from dualarm_opt.arrays import FloatArray

#: Most Newton steps of the planar problem, and the step [rad] below which they stop.
NEWTON_STEPS = 30
NEWTON_TOL_RAD = 1e-15
#: Tolerances of the closed form: a vanishing curvature or wrist sine, the link residual,
#: and how far outside its limits [rad] a wrist angle may fall before it is clipped.
SINGULAR_TOL = 1e-12
RESIDUAL_TOL = 1e-12
LIMIT_SLACK_RAD = 1e-12
#: Samples of the first link's range when the links find no solution otherwise.
SAMPLES = 16

_TWO_PI = 2 * math.pi
_INF = math.inf

Symbolic = Any  # a CasADi SX or MX expression


def _nearest(angle: Symbolic, reference: Symbolic) -> Symbolic:
    """``angle`` plus the multiple of a turn that brings it nearest ``reference``."""
    return angle + _TWO_PI * ca.floor((reference - angle) / _TWO_PI + 0.5)


def _nearest_within(angle: Symbolic, reference: Symbolic, lower: float,
                    upper: float) -> Symbolic:
    """The turn of ``angle`` nearest ``reference`` within the limits, if one is.

    That is the nearest turn, or, where it leaves the limits, a turn more or
    less: a joint whose range spans more than a half turn (the paper wrist's
    t6) can hold the angle on the reference's far side.
    """
    nearest = _nearest(angle, reference)
    if upper - lower < math.pi:  # a turn within the limits is then the nearest one
        return nearest

    def inside(value: Symbolic) -> Symbolic:
        return ca.logic_and(value >= lower - LIMIT_SLACK_RAD, value <= upper + LIMIT_SLACK_RAD)

    chosen, found = nearest, inside(nearest)
    for other in (nearest + _TWO_PI, nearest - _TWO_PI):
        take = ca.logic_and(inside(other), ca.logic_not(found))
        chosen, found = ca.if_else(take, other, chosen), ca.logic_or(found, take)
    return chosen


def _all(flags: Sequence[Symbolic]) -> Symbolic:
    out = flags[0]
    for flag in flags[1:]:
        out = ca.logic_and(out, flag)
    return out


def _any(flags: Sequence[Symbolic]) -> Symbolic:
    out = flags[0]
    for flag in flags[1:]:
        out = ca.logic_or(out, flag)
    return out


def _within(values: Sequence[Symbolic], lower: Sequence[float], upper: Sequence[float],
            slack: float = 0.0) -> Symbolic:
    return _all([ca.logic_and(v >= lo - slack, v <= hi + slack)
                 for v, lo, hi in zip(values, lower, upper, strict=True)])


def _pick(take: Symbolic, candidate: Symbolic, cost: Symbolic, best: Symbolic,
          best_cost: Symbolic) -> tuple[Symbolic, Symbolic]:
    """The candidate and its cost where ``take``, else the best so far."""
    return ca.if_else(take, candidate, best), ca.if_else(take, cost, best_cost)


def _closures(vx: Symbolic, vy: Symbolic) -> tuple[Symbolic, list[tuple[Symbolic, Symbolic]]]:
    """Two unit links from the origin to ``(vx, vy)``: the distance and both angle pairs.

    The pairs (one elbow, then the other) are angles, not yet nearest any
    reference; they exist where ``0 < d <= 2``.
    """
    d = ca.hypot(vx, vy)
    phi, delta = ca.atan2(vy, vx), ca.acos(ca.fmin(d / 2, 1.0))
    return d, [(phi + delta, phi - delta), (phi - delta, phi + delta)]


def _newton_step() -> ca.Function:
    """One Newton step on the optimality conditions of the planar problem.

    ``t - t_ref + J^T lam = 0`` and ``(sum cos t, sum sin t) = (a, b)``: the
    Hessian of the Lagrangian is diagonal, ``h_j = 1 - lam_1 cos t_j -
    lam_2 sin t_j``, so the step solves a 2 x 2 system for the multipliers in
    closed form. The state is ``(t (3), lam (2), ok, done)``: ``ok`` turns
    false where a curvature or that system is singular, ``done`` true once a
    step is below :data:`NEWTON_TOL_RAD` (or ``ok`` is false). The function's
    first input is ``done``: when it is set, the state is returned as it is.
    """
    state, ab, ref_in = ca.SX.sym("state", 7), ca.SX.sym("ab", 2), ca.SX.sym("ref", 3)
    t, lam, ref = [state[j] for j in range(3)], state[3:5], [ref_in[j] for j in range(3)]
    c, s = [ca.cos(v) for v in t], [ca.sin(v) for v in t]
    h = [1.0 - lam[0] * c[j] - lam[1] * s[j] for j in range(3)]
    small = [ca.fabs(v) < SINGULAR_TOL for v in h]
    h = [ca.if_else(small[j], 1.0, h[j]) for j in range(3)]
    g = [t[j] - ref[j] - lam[0] * s[j] + lam[1] * c[j] for j in range(3)]
    e1, e2 = c[0] + c[1] + c[2] - ab[0], s[0] + s[1] + s[2] - ab[1]
    # J = [[-s], [c]]; M = J H^-1 J^T; rhs = e - J H^-1 g
    m11 = sum(s[j] * s[j] / h[j] for j in range(3))
    m12 = -sum(s[j] * c[j] / h[j] for j in range(3))
    m22 = sum(c[j] * c[j] / h[j] for j in range(3))
    r1 = e1 - sum(-s[j] * g[j] / h[j] for j in range(3))
    r2 = e2 - sum(c[j] * g[j] / h[j] for j in range(3))
    det = m11 * m22 - m12 * m12
    ok = ca.logic_and(state[5], ca.logic_not(_any([*small, det == 0.0])))
    det = ca.if_else(det == 0.0, 1.0, det)
    d1, d2 = (m22 * r1 - m12 * r2) / det, (m11 * r2 - m12 * r1) / det
    step = [(-g[j] - (-s[j] * d1 + c[j] * d2)) / h[j] for j in range(3)]
    done = ca.logic_or(ca.logic_not(ok), ca.mmax(ca.fabs(ca.vertcat(*step))) < NEWTON_TOL_RAD)
    stepped = ca.Function("planar_newton_step", [state, ab, ref_in],
                          [ca.vertcat(*[t[j] + step[j] for j in range(3)], lam[0] + d1,
                                      lam[1] + d2, ok, done)])
    kept = ca.Function("planar_newton_done", [state, ab, ref_in], [state])
    return ca.Function.conditional("planar_newton", [stepped], kept)


def _converged(state: Symbolic, ab: Symbolic) -> Symbolic:
    """Whether a Newton state is regular and its links reach ``(a, b)`` (residual tolerance)."""
    t = [state[j] for j in range(3)]
    return _all([state[5], ca.fabs(sum(ca.cos(v) for v in t) - ab[0]) <= RESIDUAL_TOL,
                 ca.fabs(sum(ca.sin(v) for v in t) - ab[1]) <= RESIDUAL_TOL])


def _newton(step: ca.Function) -> ca.Function:
    """Newton's method on the planar problem from ``t0``: ``(t0, ab, ref) -> state``."""
    t0, ab, ref = ca.MX.sym("t0", 3), ca.MX.sym("ab", 2), ca.MX.sym("ref", 3)
    reachable = ca.hypot(ab[0], ab[1]) <= 3.0
    state = ca.vertcat(t0, 0.0, 0.0, reachable, ca.logic_not(reachable))
    for _ in range(NEWTON_STEPS):  # done: the step is skipped, the state kept
        state = step(state[6], state, ab, ref)
    return ca.Function("planar_newton", [t0, ab, ref], [state])


def _retry(newton: ca.Function) -> ca.Function:
    """Newton's method again from the two starts that reach the target, where it failed.

    From a reference far from every solution Newton's method can diverge.
    The first link pointing at the target, ``t2 = atan2(b, a)``, leaves the
    other two a reachable remainder, so both two-link closures of it are
    solutions; Newton's method from each (nearest the reference in turns)
    moves along the solution set to a stationary point, and the nearer
    regular one is kept. A converged state is returned as it is (the first
    input says whether it converged).
    """
    state, ab, ref = ca.MX.sym("state", 7), ca.MX.sym("ab", 2), ca.MX.sym("ref", 3)
    t2 = ca.atan2(ab[1], ab[0])
    _, pairs = _closures(ab[0] - ca.cos(t2), ab[1] - ca.sin(t2))
    best, best_cost = state, ca.MX(_INF)
    for first, second in pairs:
        start = ca.vertcat(_nearest(t2, ref[0]), _nearest(first, ref[1]),
                           _nearest(second, ref[2]))
        solved = newton(start, ab, ref)
        cost = ca.sumsqr(solved[:3] - ref)
        best, best_cost = _pick(ca.logic_and(_converged(solved, ab), cost < best_cost), solved,
                                cost, best, best_cost)
    retried = ca.Function("planar_newton_retried", [state, ab, ref], [best])
    kept = ca.Function("planar_newton_converged", [state, ab, ref], [state])
    return ca.Function.conditional("planar_newton_retry", [retried], kept)


def _links_in_limits(lower: Sequence[float], upper: Sequence[float]) -> ca.Function:
    """The Newton solution if it is within the limits, else the nearest with one link at a bound.

    With link ``j`` at a bound it crossed, the other two reach the rest of
    the target in closed form (two branches); the nearest to the reference of
    those in the limits is taken. ``ok`` also checks the Newton residual. The
    function's first input says whether the Newton solution is within the
    limits; then the bound candidates are skipped.
    """
    t_in, ab, ref_in, ok_in = (ca.SX.sym("t", 3), ca.SX.sym("ab", 2), ca.SX.sym("ref", 3),
                               ca.SX.sym("ok"))
    t, ref, (a, b) = [t_in[j] for j in range(3)], [ref_in[j] for j in range(3)], (ab[0], ab[1])
    ok = _converged(ca.vertcat(t_in, 0.0, 0.0, ok_in), ab)
    best, best_cost = ca.vertcat(*t), ca.SX(_INF)
    for j in range(3):
        i, k = (n for n in range(3) if n != j)
        crossed = ca.logic_not(ca.logic_and(t[j] >= lower[j], t[j] <= upper[j]))
        for bound in (lower[j], upper[j]):
            d, pairs = _closures(a - math.cos(bound), b - math.sin(bound))
            valid = _all([crossed, d <= 2.0, d != 0.0])
            for first, second in pairs:
                candidate: list[Symbolic] = [ca.SX(bound)] * 3
                candidate[i], candidate[k] = _nearest(first, ref[i]), _nearest(second, ref[k])
                cost = sum((candidate[n] - ref[n]) ** 2 for n in range(3))
                take = _all([valid, _within(candidate, lower, upper), cost < best_cost])
                best, best_cost = _pick(take, ca.vertcat(*candidate), cost, best, best_cost)
    inputs = [t_in, ab, ref_in, ok_in]
    at_bound = ca.Function("links_at_bound", inputs, [best, ca.logic_and(ok, best_cost < _INF)])
    free = ca.Function("links_free", inputs, [t_in, ok])
    return ca.Function.conditional("links_in_limits", [at_bound], free)


def _sampled_links(lower: Sequence[float], upper: Sequence[float],
                   newton: ca.Function) -> ca.Function:
    """Where the links found no solution in the limits: the nearest of a sampled solution set.

    The solution set is one-dimensional: for each of :data:`SAMPLES` values
    of the first link across its limits, the other two close the loop in
    closed form (two branches). The nearest sample within the limits is then
    polished by Newton's method, kept if that stays within the limits and
    comes nearer. The first input says whether a solution was found already
    (then the links and the last input, their flag, are returned as they are).
    """
    t2, ab_s, ref_s = ca.SX.sym("t2"), ca.SX.sym("ab", 2), ca.SX.sym("ref", 3)
    d, pairs = _closures(ab_s[0] - ca.cos(t2), ab_s[1] - ca.sin(t2))
    closures = []
    for first, second in pairs:
        candidate = ca.vertcat(t2, _nearest(first, ref_s[1]), _nearest(second, ref_s[2]))
        valid = _all([d <= 2.0, d != 0.0, _within([candidate[1], candidate[2]], lower[1:],
                                                  upper[1:])])
        closures += [candidate, ca.if_else(valid, ca.sumsqr(candidate - ref_s), _INF)]
    closure = ca.Function("links_closures", [t2, ab_s, ref_s], closures)
    grid = np.linspace(lower[0], upper[0], SAMPLES)[None, :]
    links, ab, ref, ok = (ca.MX.sym("links", 3), ca.MX.sym("ab", 2), ca.MX.sym("ref", 3),
                          ca.MX.sym("ok"))
    outputs = closure.map(SAMPLES)(grid, ca.repmat(ab, 1, SAMPLES), ca.repmat(ref, 1, SAMPLES))
    best, best_cost = links, ca.MX(_INF)
    for k in range(SAMPLES):
        for closed, closed_cost in ((outputs[0], outputs[1]), (outputs[2], outputs[3])):
            best, best_cost = _pick(closed_cost[k] < best_cost, closed[:, k], closed_cost[k],
                                    best, best_cost)
    polished = newton(best, ab, ref)
    nearer = _all([_converged(polished, ab), _within([polished[j] for j in range(3)], lower, upper),
                   ca.sumsqr(polished[:3] - ref) < best_cost])
    best = ca.if_else(nearer, polished[:3], best)
    inputs = [links, ab, ref, ok]
    sampled = ca.Function("links_sampled", inputs, [best, best_cost < _INF])
    kept = ca.Function("links_found", inputs, [links, ok])
    return ca.Function.conditional("links_or_sampled", [sampled], kept)


def _wrists(lower: Sequence[float], upper: Sequence[float]) -> ca.Function:
    """Both wrists ``(t5, t6, t7)`` with ``Rz(t5) Ry(-t6) Rz(t7) = Rz(-t1) R``, each with a flag.

    The flag tells whether the wrist lies within the limits (which it is clipped to).

    At a Y turn of 0 or pi only ``t5 + t7`` (or ``t5 - t7``) is fixed; it is
    shared between them so that they stay nearest the reference.
    """
    r, t1, ref = ca.SX.sym("r", 9), ca.SX.sym("t1"), ca.SX.sym("ref", 3)
    c1, s1 = ca.cos(t1), ca.sin(t1)
    row0 = [c1 * r[n] + s1 * r[3 + n] for n in range(3)]  # rows of Rz(-t1) R
    row1 = [-s1 * r[n] + c1 * r[3 + n] for n in range(3)]
    row2 = [r[6 + n] for n in range(3)]
    cos_b = ca.fmin(1.0, ca.fmax(-1.0, row2[2]))
    outputs = []
    for sign in (1.0, -1.0):
        sin_b = sign * ca.sqrt(ca.fmax(0.0, 1.0 - cos_b * cos_b))
        b = ca.atan2(sin_b, cos_b)
        degenerate = ca.fabs(sin_b) < SINGULAR_TOL
        sign_c = ca.if_else(cos_b > 0, 1.0, -1.0)
        mean = ref[0] + sign_c * ref[2]
        shift = _nearest(ca.atan2(sign_c * row1[0], sign_c * row0[0]), mean) - mean
        safe = ca.if_else(degenerate, 1.0, sin_b)
        a = ca.if_else(degenerate, ref[0] + shift / 2, ca.atan2(row1[2] / safe, row0[2] / safe))
        c = ca.if_else(degenerate, ref[2] + sign_c * shift / 2,
                       ca.atan2(row2[1] / safe, -row2[0] / safe))
        wrist = [_nearest_within(angle, ref[j], lower[j], upper[j])
                 for j, angle in enumerate((a, -b, c))]
        outputs += [ca.vertcat(*[ca.fmin(ca.fmax(w, lo), hi)
                                 for w, lo, hi in zip(wrist, lower, upper, strict=True)]),
                    _within(wrist, lower, upper, LIMIT_SLACK_RAD)]
    return ca.Function("wrists", [r, t1, ref], outputs)


def _links(lower: Sequence[float], upper: Sequence[float]) -> ca.Function:
    """The three parallelogram links nearest the reference: ``(ab, ref) -> (links, found)``.

    Newton's method from the reference (clipped into the limits), restarted
    where it fails (:func:`_retry`), the limits applied
    (:func:`_links_in_limits`), and a sampled search where none of that
    found a solution (:func:`_sampled_links`). The function's first input
    says whether the azimuth is in its limits at all; where it is not, the
    links are not solved (``found`` 0).
    """
    ab, ref = ca.MX.sym("ab", 2), ca.MX.sym("ref", 3)
    newton = _newton(_newton_step())
    retry, links_in_limits = _retry(newton), _links_in_limits(lower, upper)
    sampled = _sampled_links(lower, upper, newton)
    state = newton(ca.fmin(ca.fmax(ref, lower), upper), ab, ref)
    reachable = ca.hypot(ab[0], ab[1]) <= 3.0
    state = retry(ca.logic_or(_converged(state, ab), ca.logic_not(reachable)), state, ab, ref)
    free_in = _within([state[j] for j in range(3)], lower, upper)
    links, links_ok = links_in_limits(free_in, state[:3], ab, ref, state[5])
    links, links_ok = sampled(ca.logic_or(links_ok, ca.logic_not(reachable)), links, ab, ref,
                              links_ok)
    solved = ca.Function("links_solved", [ab, ref], [links, links_ok])
    skipped = ca.Function("links_skipped", [ab, ref], [ref, 0])
    return ca.Function.conditional("links", [skipped], solved)


def closed_form_ik(l1_mm: float, m_mm: float, lower: FloatArray, upper: FloatArray) -> ca.Function:
    """The arm's IK nearest ``q_ref``: ``(q_ref (7), p (3) [mm], R (9, row-major)) -> (q, found)``.

    The output is one column of 8: ``q`` [rad], then ``found`` (1, or 0 with
    ``q = q_ref`` where no solution lies within the limits).
    """
    q_ref, p, r = ca.MX.sym("q_ref", 7), ca.MX.sym("p", 3), ca.MX.sym("r", 9)
    lo, hi = [float(v) for v in lower], [float(v) for v in upper]
    links_for, wrists = _links(lo[1:4], hi[1:4]), _wrists(lo[4:], hi[4:])
    rho = ca.hypot(p[0], p[1])
    on_axis = rho == 0.0  # any azimuth: the reference's is nearest
    theta = ca.atan2(p[1], p[0])
    best, best_cost = q_ref, ca.MX(_INF)
    for azimuth, radius, exists in ((theta, rho, ca.MX(1)),
                                    (theta + math.pi, -rho, ca.logic_not(on_axis))):
        t1 = ca.if_else(on_axis, q_ref[0], _nearest(azimuth, q_ref[0]))
        azimuth_ok = _all([exists, t1 >= lo[0], t1 <= hi[0]])
        ab = ca.vertcat((radius - m_mm) / l1_mm, p[2] / l1_mm)
        links, links_ok = links_for(azimuth_ok, ab, q_ref[1:4])
        wrist_a, wrist_a_ok, wrist_b, wrist_b_ok = wrists(r, t1, q_ref[4:])
        for wrist, wrist_ok in ((wrist_a, wrist_a_ok), (wrist_b, wrist_b_ok)):
            q = ca.vertcat(t1, links, wrist)
            cost = ca.sumsqr(q - q_ref)
            take = _all([azimuth_ok, links_ok, wrist_ok, cost < best_cost])
            best, best_cost = _pick(take, q, cost, best, best_cost)
    return ca.Function("paper_arm_ik", [q_ref, p, r], [ca.vertcat(best, best_cost < _INF)])
