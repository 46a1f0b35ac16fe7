"""Retiming a trajectory over a duration with a quintic time law (issue 22).

The poses stay where they are; only their times change. Along the path's
progress ``s`` (the cumulative arc length of the platform centres, total
``L``), the quintic time law::

    s(t) = L (10 tau^3 - 15 tau^4 + 6 tau^5),    tau = t / D,

starts and stops with zero speed and zero acceleration and peaks at the
speed ``15 L / (8 D)`` halfway. Point i, at progress ``s_i``, is reached at
``t_i = D tau(s_i / L)``, with ``tau`` the inverse of the quintic (monotone on
[0, 1]), found to machine precision; the times run from exactly 0 to exactly D.

A path whose centre does not move (a pure rotation) takes the platform's
cumulative rotation angle [rad] as its progress instead. A path on which some
step does not advance that progress (a dwell, or a rotation in place within
a path that also moves) cannot be timed by the law: that is refused, naming
the points; give such a path its times in a ``t_s`` column instead.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray
from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError
from dualarm_opt.rotations import rotation_angles
from dualarm_opt.trajectory import MIN_TIME_STEP_S, Trajectory, check_duration

#: Peak speed of the quintic law, as a multiple of the mean speed L / D (at tau = 1/2).
QUINTIC_PEAK_SPEED = 15.0 / 8.0
#: Bisection steps of the inverse: the bracket, at most 0.54 tau wide, shrinks by 2^-64.
_BISECTIONS = 64


def quintic_progress(tau: ArrayLike) -> FloatArray:
    """The quintic time law's progress ``10 tau^3 - 15 tau^4 + 6 tau^5`` at ``tau`` in [0, 1]."""
    t = np.asarray(tau, dtype=float)
    return np.asarray(t**3 * (10.0 + t * (-15.0 + 6.0 * t)))


def quintic_inverse(progress: ArrayLike) -> FloatArray:
    """The ``tau`` in [0, 1] at which :func:`quintic_progress` reaches ``progress`` in [0, 1].

    Above 1/2 through the symmetry ``tau(p) = 1 - tau(1 - p)`` (``1 - p`` is
    exact there), so the quintic is only evaluated where it is well
    conditioned; at or below 1/2 by vectorised bisection in the bracket
    ``[cbrt(p / 10), cbrt(p)]`` (the quintic lies between ``tau^3`` and
    ``10 tau^3`` on [0, 1]), so that tau is found to its last bits however
    small (down to a progress of 1e-300, below which tau^3 is a subnormal
    float). 0 and 1 map to exactly 0 and 1.

    Raises
    ------
    ~dualarm_opt.exceptions.InvalidInputError
        On a progress outside [0, 1] or not finite.
    """
    p = np.asarray(progress, dtype=float)
    if not np.all((p >= 0.0) & (p <= 1.0)):
        raise InvalidInputError("the quintic's progress must lie in [0, 1]")
    upper = p > 0.5
    q = np.where(upper, 1.0 - p, p)
    # The bracket is widened by a few rounding errors: for a tiny progress the root is
    # cbrt(p / 10) to the last bits, and the rounded cube root can lie above it.
    low, high = np.cbrt(q / 10.0) * (1 - 1e-14), np.cbrt(q) * (1 + 1e-14)
    for _ in range(_BISECTIONS):
        middle = (low + high) / 2
        below = quintic_progress(middle) < q
        low, high = np.where(below, middle, low), np.where(below, high, middle)
    tau = (low + high) / 2
    return np.asarray(np.where(upper, 1.0 - tau, tau))


def path_progress(trajectory: Trajectory) -> tuple[FloatArray, str]:
    """Each step's advance along the path and its unit: the centres' [mm], else the angle's [rad].

    The centres' distances when the centre moves at all, else (a pure
    rotation) the angles between consecutive rotations.

    Raises
    ------
    ~dualarm_opt.exceptions.InvalidInputError
        When the platform does not move, or a step does not advance the
        progress (the message names its points).
    """
    steps, unit = trajectory.segment_lengths_mm, "mm"
    if not np.any(steps > 0):
        steps, unit = rotation_angles(trajectory.rotations[:-1], trajectory.rotations[1:]), "rad"
    if not np.any(steps > 0):
        raise InvalidInputError(f"trajectory {trajectory.name!r} does not move the platform; "
                                "a time law needs a path to time")
    still = np.flatnonzero(steps == 0)
    if still.size:
        what = "centre" if unit == "mm" else "pose"
        raise InvalidInputError(
            f"trajectory {trajectory.name!r}: points {still[0]} and {still[0] + 1} have the same "
            f"{what}, so a time law along the path gives them no time; give every point its "
            "time (a t_s column) instead")
    return steps, unit


def retimed(trajectory: Trajectory, duration_s: float) -> Trajectory:
    """The same poses over ``duration_s`` [s] with the quintic time law (see the module).

    The times start at 0 and end at exactly ``duration_s``; any times the
    trajectory had are replaced.

    Parameters
    ----------
    trajectory
        The poses (a :class:`~dualarm_opt.trajectory.trajectory.Trajectory`;
        :func:`~dualarm_opt.trajectory.get_trajectory` gives one by name).
    duration_s
        The duration [s], from
        :data:`~dualarm_opt.trajectory.bounds.MIN_TIME_STEP_S` (1e-6 s) to
        :data:`~dualarm_opt.trajectory.bounds.MAX_DURATION_S` (1e8 s, about
        3.2 years), and long enough that every time step lasts at least 1e-6 s
        (the time resolution).

    Raises
    ------
    ~dualarm_opt.exceptions.InvalidInputError
        On a ``trajectory`` that is not a Trajectory, or a path the law
        cannot time (:func:`path_progress`).
    ~dualarm_opt.exceptions.InvalidParameterError
        On a duration that is not a finite number > 0, lies outside its
        range, or is too short for the time resolution at some step.
    """
    if not isinstance(trajectory, Trajectory):
        raise InvalidInputError(f"retimed needs a Trajectory, got {type(trajectory).__name__} "
                                f"{str(trajectory)[:40]!r}; get_trajectory(name) gives a named "
                                "one")
    duration = check_duration("duration_s", duration_s)
    steps, _ = path_progress(trajectory)
    done = np.concatenate([[0.0], np.cumsum(steps)])
    left = np.concatenate([np.cumsum(steps[::-1])[::-1], [0.0]])
    # Each point's tau from the nearer end (tau(1 - p) = 1 - tau(p)): the progress
    # left, summed from the end, keeps its precision where 1 - done / total would not.
    early = done <= left
    tau = np.empty_like(done)
    tau[early] = quintic_inverse(done[early] / done[-1])
    tau[~early] = 1.0 - quintic_inverse(left[~early] / done[-1])
    times = duration * tau
    _check_resolution(times, duration, trajectory)
    return trajectory.with_times(times)


def _check_resolution(times_s: FloatArray, duration_s: float, trajectory: Trajectory) -> None:
    """Refuse a retiming whose shortest step [s] is below the time resolution, naming it."""
    steps = np.diff(times_s)
    i = int(np.argmin(steps))
    if steps[i] < MIN_TIME_STEP_S:
        raise InvalidParameterError(
            f"a duration of {duration_s:g} s is too short for the {trajectory.n_points} points "
            f"of trajectory {trajectory.name!r}: points {i} and {i + 1} would be "
            f"{steps[i]:.3g} s apart; time steps must be at least {MIN_TIME_STEP_S:g} s (the "
            "time resolution)")
