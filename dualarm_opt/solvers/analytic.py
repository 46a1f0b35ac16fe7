"""Exact IK of the paper robot's arm in closed form, nearest to a reference configuration.

The arm's forward kinematics (``docs/model.md``)::

    p = (r cos t1, r sin t1, h),  r = l1 (cos t2 + cos t3 + cos t4) + m,
    h = l1 (sin t2 + sin t3 + sin t4),  R = Rz(t1 + t5) Ry(-t6) Rz(t7)

decouple: the azimuth ``t1`` is the target's ``atan2(y, x)`` (or that plus a
half turn, with ``r < 0``); the wrist then follows from a Z-Y-Z
decomposition of ``Rz(-t1) R`` (two branches); and the three parallelogram
angles must put the end of three unit links at ``((r - m) / l1, h / l1)``,
one redundant degree of freedom. Like the ``ipopt`` solver, this one returns
the solution nearest to ``q_ref`` (smallest ``|q - q_ref|^2``): over the
azimuth and wrist branches, and for the links by Newton's method on the
optimality conditions of the planar problem started at ``q_ref``; where that
minimiser leaves the joint limits, the link at its bound and the other two
in closed form (the two-link solution nearest ``q_ref``). It applies only to
a chain with the paper arm's kinematics, which it checks when built.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.solvers.base import ArmModel, IKSolver, RawSolution

#: Newton iterations of the planar problem, and its tolerance on the step [rad].
MAX_NEWTON = 30
NEWTON_TOL_RAD = 1e-15


def _rz(angle: float) -> FloatArray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _ry(angle: float) -> FloatArray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _nearest(angle: float, reference: float) -> float:
    """``angle`` plus the multiple of a turn that brings it nearest ``reference``."""
    return float(angle + 2 * math.pi * round((reference - angle) / (2 * math.pi)))


class AnalyticSolver(IKSolver):
    """Closed-form IK of the paper robot's arm, nearest to ``q_ref``.

    Raises :class:`~dualarm_opt.exceptions.InvalidParameterError` when the
    robot's FK is not the paper arm's.
    """

    name = "analytic"
    default_position_tol_mm = 1e-6
    default_orientation_tol_rad = 1e-9

    def __init__(self, robot: ArmModel, **tolerances: float) -> None:
        super().__init__(robot, **tolerances)
        if robot.arm_joints != 7:
            raise InvalidParameterError("the analytic solver needs the paper robot's 7-joint arm")
        zero = np.zeros(7)
        raised = np.array([0.0, np.pi / 2, 0.0, 0.0, 0.0, 0.0, 0.0])
        self.l1_mm = float(robot.arm_fk(raised)[0][2])
        self.m_mm = float(robot.arm_fk(zero)[0][0] - 3 * self.l1_mm)
        rng = np.random.default_rng(0)
        for q in rng.uniform(-np.pi, np.pi, size=(5, 7)):
            p, r = robot.arm_fk(q)
            p_model, r_model = self.fk(q)
            if not (np.allclose(p, p_model, atol=1e-9 * max(self.l1_mm, 1.0))
                    and np.allclose(r, r_model, atol=1e-12)):
                raise InvalidParameterError(
                    "the analytic solver needs the paper robot's arm; this chain's FK differs")

    def fk(self, q: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The closed-form FK: tip position [mm] and rotation."""
        r = self.l1_mm * (np.cos(q[1]) + np.cos(q[2]) + np.cos(q[3])) + self.m_mm
        h = self.l1_mm * (np.sin(q[1]) + np.sin(q[2]) + np.sin(q[3]))
        rotation = _rz(q[0] + q[4]) @ _ry(-q[5]) @ _rz(q[6])
        return np.array([r * np.cos(q[0]), r * np.sin(q[0]), h]), rotation

    def _solve(
        self, position_mm: FloatArray, rotation: FloatArray, q_ref: FloatArray, *, seed: int
    ) -> RawSolution:
        lower, upper = self.robot.lower_limits_rad, self.robot.upper_limits_rad
        best: tuple[float, FloatArray] | None = None
        for t1, radius in self._azimuths(position_mm, q_ref[0]):
            if not lower[0] <= t1 <= upper[0]:
                continue
            links = self._links((radius - self.m_mm) / self.l1_mm,
                                position_mm[2] / self.l1_mm, q_ref[1:4], lower[1:4], upper[1:4])
            if links is None:
                continue
            for wrist in self._wrists(rotation, t1, q_ref[4:], lower[4:], upper[4:]):
                q = np.concatenate([[t1], links, wrist])
                cost = float(np.sum((q - q_ref) ** 2))
                if best is None or cost < best[0]:
                    best = (cost, q)
        if best is None:
            return RawSolution(q_ref.copy(), 0, "no solution within the joint limits")
        return RawSolution(best[1], 1, "closed form")

    @staticmethod
    def _azimuths(position_mm: FloatArray, reference: float) -> Iterator[tuple[float, float]]:
        """Each azimuth ``t1`` with its signed radius ``r`` [mm]."""
        x, y = float(position_mm[0]), float(position_mm[1])
        rho = math.hypot(x, y)
        if rho == 0.0:  # on the axis: any azimuth; the reference's is nearest
            yield reference, 0.0
            return
        theta = math.atan2(y, x)
        yield _nearest(theta, reference), rho
        yield _nearest(theta + np.pi, reference), -rho

    @staticmethod
    def _wrists(rotation: FloatArray, t1: float, reference: FloatArray, lower: FloatArray,
                upper: FloatArray) -> Iterator[FloatArray]:
        """``(t5, t6, t7)`` with ``Rz(t5) Ry(-t6) Rz(t7) = Rz(-t1) R``, both branches, in limits."""
        c1, s1 = math.cos(t1), math.sin(t1)
        row0 = c1 * rotation[0] + s1 * rotation[1]  # rows of Rz(-t1) R
        row1 = -s1 * rotation[0] + c1 * rotation[1]
        row2 = rotation[2]
        cos_b = min(1.0, max(-1.0, float(row2[2])))
        for sign in (1.0, -1.0):
            sin_b = sign * math.sqrt(max(0.0, 1.0 - cos_b * cos_b))
            b = math.atan2(sin_b, cos_b)
            if abs(sin_b) < 1e-12:  # Y turn of 0 or pi: only t5 + t7 (or t5 - t7) is fixed
                sign_c = 1.0 if cos_b > 0 else -1.0
                total = math.atan2(sign_c * float(row1[0]), sign_c * float(row0[0]))
                mean = reference[0] + sign_c * reference[2]
                shift = _nearest(total, mean) - mean
                a, c = reference[0] + shift / 2, reference[2] + sign_c * shift / 2
            else:
                a = math.atan2(float(row1[2]) / sin_b, float(row0[2]) / sin_b)
                c = math.atan2(float(row2[1]) / sin_b, -float(row2[0]) / sin_b)
            wrist = np.array([_nearest(a, reference[0]), _nearest(-b, reference[1]),
                              _nearest(c, reference[2])])
            if np.all(wrist >= lower - 1e-12) and np.all(wrist <= upper + 1e-12):
                yield np.clip(wrist, lower, upper)

    @staticmethod
    def _links(a: float, b: float, reference: FloatArray, lower: FloatArray,
               upper: FloatArray) -> FloatArray | None:
        """``t2, t3, t4`` with ``sum(cos) = a``, ``sum(sin) = b``, nearest ``reference``.

        Newton's method on the optimality conditions ``t - t_ref + J^T lam = 0``,
        ``(sum cos t, sum sin t) = (a, b)``. The Hessian of the Lagrangian is
        diagonal, ``h_j = 1 - lam_1 cos t_j - lam_2 sin t_j``, so each step
        solves a 2 x 2 system for the multipliers in closed form.
        """
        if math.hypot(a, b) > 3.0:
            return None
        ref = [float(v) for v in reference]
        t = [min(max(ref[j], float(lower[j])), float(upper[j])) for j in range(3)]
        l1 = l2 = 0.0
        for _ in range(MAX_NEWTON):
            c = [math.cos(v) for v in t]
            s = [math.sin(v) for v in t]
            h = [1.0 - l1 * c[j] - l2 * s[j] for j in range(3)]
            if min(abs(v) for v in h) < 1e-12:
                return None
            # residuals: stationarity g_j and feasibility e
            g = [t[j] - ref[j] - l1 * s[j] + l2 * c[j] for j in range(3)]
            e1, e2 = sum(c) - a, sum(s) - b
            # J = [[-s], [c]]; M = J H^-1 J^T; rhs = e - J H^-1 g
            m11 = sum(s[j] * s[j] / h[j] for j in range(3))
            m12 = -sum(s[j] * c[j] / h[j] for j in range(3))
            m22 = sum(c[j] * c[j] / h[j] for j in range(3))
            r1 = e1 - sum(-s[j] * g[j] / h[j] for j in range(3))
            r2 = e2 - sum(c[j] * g[j] / h[j] for j in range(3))
            det = m11 * m22 - m12 * m12
            if det == 0.0:
                return None
            d1 = (m22 * r1 - m12 * r2) / det
            d2 = (m11 * r2 - m12 * r1) / det
            step = [(-g[j] - (-s[j] * d1 + c[j] * d2)) / h[j] for j in range(3)]
            t = [t[j] + step[j] for j in range(3)]
            l1, l2 = l1 + d1, l2 + d2
            if max(abs(v) for v in step) < NEWTON_TOL_RAD:
                break
        if abs(sum(math.cos(v) for v in t) - a) > 1e-12 or abs(
                sum(math.sin(v) for v in t) - b) > 1e-12:
            return None
        links = np.array(t)
        if np.all(links >= lower) and np.all(links <= upper):
            return links
        return AnalyticSolver._links_at_bound(a, b, links, reference, lower, upper)

    @staticmethod
    def _links_at_bound(a: float, b: float, free: FloatArray, reference: FloatArray,
                        lower: FloatArray, upper: FloatArray) -> FloatArray | None:
        """The links with one at a bound it crossed, the other two in closed form."""
        best: tuple[float, FloatArray] | None = None
        for j in range(3):
            for bound in (lower[j], upper[j]):
                if lower[j] <= free[j] <= upper[j]:
                    continue
                i, k = [n for n in range(3) if n != j]
                vx, vy = a - np.cos(bound), b - np.sin(bound)
                d = float(np.hypot(vx, vy))
                if d > 2.0 or d == 0.0:
                    continue
                phi, delta = float(np.arctan2(vy, vx)), float(np.arccos(d / 2))
                for first, second in ((phi + delta, phi - delta), (phi - delta, phi + delta)):
                    t = np.empty(3)
                    t[j] = bound
                    t[i], t[k] = _nearest(first, reference[i]), _nearest(second, reference[k])
                    if np.all(t >= lower) and np.all(t <= upper):
                        cost = float(np.sum((t - reference) ** 2))
                        if best is None or cost < best[0]:
                            best = (cost, t)
        return None if best is None else best[1]
