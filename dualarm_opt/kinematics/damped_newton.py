"""Damped least-norm Newton steps (Levenberg-Marquardt) on a residual, in the joints' units.

The closures of a tree with loops are solved three ways, all with this one
iteration: the assembly from a file's pose, the closed-loop IK of an output
path and the forward kinematics from a scheme's motors. Each step is

    dq = -D V diag(s / (s^2 + lambda^2)) U^T F

from the SVD ``U diag(s) V^T`` of the Jacobian in scaled joints (``J D``,
``D`` the joints' units: 1 rad, or the characteristic length for a
prismatic joint), so the step is the least-norm Newton step where the
singular values exceed the damping ``lambda`` (relative to the largest) and
dependent rows (loops that repeat constraints) never make it singular. A
step is kept only when it lowers ``|F|``; the damping then falls tenfold (to
its floor), else rises tenfold until it exceeds its ceiling. An optional
trust region bounds the scaled step's length, and joints may be held (only
the ``free`` ones move). Every step is clipped into the joint limits.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from dualarm_opt.arrays import FloatArray

#: A residual and its Jacobian (rows, n) at a configuration (n,).
Residual = Callable[[FloatArray], tuple[FloatArray, FloatArray]]


@dataclass(frozen=True)
class NewtonSettings:
    """How the iteration runs.

    Attributes
    ----------
    max_steps
        Most steps.
    tol
        The iteration stops once ``|F|`` is below this.
    damping, min_damping, max_damping
        The first damping, its floor and its ceiling, relative to the largest
        singular value of the scaled Jacobian.
    max_step
        The longest scaled step (a trust region), or None.
    additive
        The damping is added to the squared singular values as it is
        (``s / (s^2 + damping)``), not relative to the largest.
    """

    max_steps: int
    tol: float
    damping: float = 1e-6
    min_damping: float = 1e-10
    max_damping: float = 1.0
    max_step: float | None = None
    additive: bool = False


@dataclass(frozen=True)
class NewtonResult:
    """Where the iteration ended.

    Attributes
    ----------
    q
        The configuration.
    norm
        ``|F|`` there.
    steps
        Steps taken (``max_steps`` where it did not reach ``tol``).
    """

    q: FloatArray
    norm: float
    steps: int


def damped_newton(residual: Residual, start: FloatArray, settings: NewtonSettings, *,
                  units: FloatArray, lower: FloatArray, upper: FloatArray,
                  free: np.ndarray | None = None) -> NewtonResult:
    """Damped least-norm Newton steps from ``start`` (module docstring)."""
    moving = np.arange(start.size) if free is None else np.asarray(free)
    q = start.copy()
    q[moving] = np.clip(q[moving], lower[moving], upper[moving])
    f, jac = residual(q)
    norm, damping = float(np.linalg.norm(f)), settings.damping
    for step in range(settings.max_steps):
        if norm < settings.tol:
            return NewtonResult(q, norm, step)
        u, s, vt = np.linalg.svd(jac[:, moving] * units[moving], full_matrices=False)
        largest = s[0] if s.size else 0.0
        added = damping if settings.additive else (damping * largest) ** 2
        gains = np.divide(s, s * s + added, out=np.zeros_like(s), where=s > 1e-12 * largest)
        scaled = vt.T @ (gains * (u.T @ f))
        size = float(np.linalg.norm(scaled))
        if settings.max_step is not None and size > settings.max_step:
            scaled *= settings.max_step / size
        trial = q.copy()
        trial[moving] = np.clip(q[moving] - units[moving] * scaled, lower[moving],
                                upper[moving])
        f_trial, jac_trial = residual(trial)
        trial_norm = float(np.linalg.norm(f_trial))
        if trial_norm < norm:
            q, f, jac, norm = trial, f_trial, jac_trial, trial_norm
            damping = max(damping / 10.0, settings.min_damping)
        else:
            damping *= 10.0
            if damping > settings.max_damping:
                break
    return NewtonResult(q, norm, settings.max_steps)
