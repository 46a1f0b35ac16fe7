"""What a trajectory may hold, and the checks of its values.

Bounds, whatever the timing: every time step lasts at least
:data:`MIN_TIME_STEP_S` (1 us, the time resolution), the whole trajectory at
most :data:`MAX_DURATION_S` (1e8 s, about 3.2 years); every centre
coordinate lies within :data:`MAX_COORDINATE_MM` (1 km) of the origin and
every rotation-vector component within :data:`MAX_ROTATION_VECTOR_RAD`. A
file's points are counted before they are parsed (:data:`MAX_POINTS`,
:data:`~dualarm_opt.trajectory.file.MAX_FILE_BYTES`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.checks import positive_float
from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError
from dualarm_opt.units import MAX_DISTANCE_MM

#: Fewest points of any trajectory: two forward differences give one acceleration.
MIN_POINTS = 3
#: Most points of any trajectory: 100,000 poses (about 2 minutes of exact IK per
#: limb; the paper's trajectories have 91). More is refused before any array is made.
MAX_POINTS = 100_000
#: Time resolution [s]: the shortest time step between two points, 1 us (a robot
#: controller's cycle is 0.1 to 10 ms). Accelerations divide by a step squared, so a
#: shorter step (1e-300 s made a singular difference matrix) gives no usable rates.
MIN_TIME_STEP_S = 1e-6
#: Longest trajectory [s]: 1e8 s, about 3.2 years, from its first time to its last
#: (and the longest duration of a retiming). Longer is a unit mistake: at 1e300 s every
#: acceleration underflows and every scheme ties.
MAX_DURATION_S = 1e8
#: Largest magnitude of a platform centre's coordinate [mm]: 1 km, as a mechanism's
#: lengths (:data:`~dualarm_opt.units.MAX_DISTANCE_MM`); larger is a unit mistake (and
#: 1e306 mm overflows the kinematics).
MAX_COORDINATE_MM = MAX_DISTANCE_MM
#: Largest magnitude of a rotation-vector component [rad]: 1,000 rad (159 turns; a
#: rotation needs at most pi rad, an unwrapped log a few turns).
MAX_ROTATION_VECTOR_RAD = 1e3
#: Column names of a trajectory CSV, found in any order: the centre [mm] (required).
CENTRE_COLUMNS = ("x", "y", "z")
#: The rotation vector's columns [rad] (optional: all three or none).
ROTATION_COLUMNS = ("rx", "ry", "rz")


def check_bounded(values: FloatArray, bound: float, unit: str, kind: str,
                  where: Callable[[int, int], str]) -> None:
    """Refuse the first entry of ``values`` (n, k) that is not finite or beyond ``bound``.

    Parameters
    ----------
    values
        The numbers, shape (n, k) [``unit``].
    bound
        Largest magnitude accepted [``unit``].
    unit
        Their unit, for the message (``"mm"``, ``"rad"``).
    kind
        What they are, plural, for the message (``"centre coordinates"``).
    where
        Names entry (i, j) in the message (a file's line and column, a point).

    Raises
    ------
    ~dualarm_opt.exceptions.InvalidInputError
        On NaN, an infinity or a magnitude above ``bound``; one line naming the entry.
    """
    bad = np.argwhere(~(np.abs(values) <= bound))  # NaN compares False: it is bad too
    if not bad.size:
        return
    i, j = (int(k) for k in bad[0])
    value = float(values[i, j])
    if not np.isfinite(value):
        raise InvalidInputError(f"{where(i, j)} is {value}; {kind} must be finite numbers "
                                f"(not NaN or infinite) [{unit}]")
    raise InvalidInputError(f"{where(i, j)} is {value:g} {unit}; {kind} lie within "
                            f"+-{bound:,.0f} {unit}")


def _numeric(values: ArrayLike) -> FloatArray | None:
    """``values`` as a float array, or None if not numbers (then ``as_array`` says so)."""
    try:
        return np.asarray(values, dtype=float)
    except (TypeError, ValueError, OverflowError):
        return None


def _centres(values: ArrayLike, what: str) -> FloatArray:
    """``values`` as centres (n, 3) [mm], each coordinate within :data:`MAX_COORDINATE_MM`."""
    raw = _numeric(values)
    if raw is not None and raw.ndim == 2 and raw.shape[1] == 3:
        check_bounded(raw, MAX_COORDINATE_MM, "mm", "centre coordinates",
                      lambda i, j: f"{what}: point {i} {CENTRE_COLUMNS[j]}")
    return as_array(values if raw is None else raw, (-1, 3), "trajectory points")


def _rotation_vectors(values: ArrayLike, n: int, what: str) -> FloatArray:
    """``values`` as rotation vectors (n, 3) [rad], each within :data:`MAX_ROTATION_VECTOR_RAD`."""
    raw = _numeric(values)
    if raw is not None and raw.shape == (n, 3):
        check_bounded(raw, MAX_ROTATION_VECTOR_RAD, "rad", "rotation-vector components",
                      lambda i, j: f"{what}: rotation vector {i} {ROTATION_COLUMNS[j]}")
    return as_array(values if raw is None else raw, (n, 3), "rotation vectors")


def _check_segment_times(durations_s: FloatArray, speed_mm_s: float, what: str) -> None:
    """Check eq. (14)'s segment times [s] at the path speed ``speed_mm_s`` [mm/s].

    Each lasts at least :data:`MIN_TIME_STEP_S`, all together at most
    :data:`MAX_DURATION_S`; else :class:`.InvalidInputError` naming the points
    (or the total) and the speed.
    """
    short = np.flatnonzero(durations_s < MIN_TIME_STEP_S)
    if short.size:
        i = int(short[0])
        raise InvalidInputError(
            f"{what} at {speed_mm_s:g} mm/s: points {i} and {i + 1} are {durations_s[i]:.3g} s "
            f"apart; time steps must be at least {MIN_TIME_STEP_S:g} s (the time resolution)")
    total = float(np.sum(durations_s))
    if total > MAX_DURATION_S:
        raise InvalidInputError(
            f"{what} at {speed_mm_s:g} mm/s lasts {total:.3g} s; a trajectory lasts at most "
            f"{MAX_DURATION_S:g} s (about 3.2 years)")


def check_duration(name: str, value: object) -> float:
    """``value`` as a duration [s] in [:data:`MIN_TIME_STEP_S`, :data:`MAX_DURATION_S`].

    Raises
    ------
    ~dualarm_opt.exceptions.InvalidParameterError
        Naming ``name``: on a value that is not a finite number > 0, or one
        outside [1e-6 s, 1e8 s] (the time resolution; about 3.2 years).
    """
    duration = positive_float(name, value)
    if duration < MIN_TIME_STEP_S:
        raise InvalidParameterError(f"{name} must be at least {MIN_TIME_STEP_S:g} s (the time "
                                    f"resolution), got {value!r}")
    if duration > MAX_DURATION_S:
        raise InvalidParameterError(f"{name} must be at most {MAX_DURATION_S:g} s (about 3.2 "
                                    f"years), got {value!r}")
    return duration


def _float_times(times_s: ArrayLike, what: str) -> FloatArray:
    """``times_s`` as a float array, or :class:`.InvalidInputError` naming ``what``."""
    try:
        return np.asarray(times_s, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(f"{what}: the times must be numbers [s]") from None


def check_times(times_s: ArrayLike, n_points: int, where: Callable[[int], str],
                what: str) -> FloatArray:
    """``times_s`` as arrival times of ``n_points`` points [s], or an error naming the culprit.

    Parameters
    ----------
    times_s
        The times [s]: n_points finite numbers, the first >= 0, each at
        least :data:`MIN_TIME_STEP_S` after the one before, the last at most
        :data:`MAX_DURATION_S` after the first.
    n_points
        The number of points they time.
    where
        Names the time of point ``i`` in a message (a file's line, a key).
    what
        Names the whole list in a message on its length.

    Raises
    ------
    ~dualarm_opt.exceptions.InvalidInputError
        On a wrong count, a time that is not finite, a negative first time,
        a time not after the one before or less than the time resolution
        after it, or a span beyond the longest duration; one message, naming
        the first such time.
    """
    t = _float_times(times_s, what)
    if t.shape != (n_points,):
        count = t.size if t.ndim == 1 else f"an array of shape {t.shape} of"
        raise InvalidInputError(f"{what}: {count} times for {n_points} points")
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise InvalidInputError(f"{where(int(bad[0]))} is {t[bad[0]]}; times must be finite [s]")
    if not t.size:  # no points: the caller counts them
        return t
    if t[0] < 0:
        raise InvalidInputError(f"{where(0)} is {t[0]:g} s; times start at 0 or later")
    late = np.flatnonzero(np.diff(t) <= 0)
    if late.size:
        i = int(late[0]) + 1
        raise InvalidInputError(f"{where(i)} ({t[i]:.17g} s) is not after the one before "
                                f"({t[i - 1]:.17g} s); times must increase strictly")
    short = np.flatnonzero(np.diff(t) < MIN_TIME_STEP_S)
    if short.size:
        i = int(short[0]) + 1
        raise InvalidInputError(f"{where(i)} ({t[i]:.17g} s) is {t[i] - t[i - 1]:.3g} s after "
                                f"the one before; time steps must be at least "
                                f"{MIN_TIME_STEP_S:g} s (the time resolution)")
    if t[-1] - t[0] > MAX_DURATION_S:
        raise InvalidInputError(f"{where(n_points - 1)} ({t[-1]:.6g} s) is {t[-1] - t[0]:.3g} s "
                                f"after the first; a trajectory lasts at most "
                                f"{MAX_DURATION_S:g} s (about 3.2 years)")
    return t


def _check_point_count(n: int, what: str) -> None:
    if n > MAX_POINTS:
        raise InvalidParameterError(f"{what}: {n:,} points; at most {MAX_POINTS:,} are accepted")


def _check_min_points(n: int, min_points: int, what: str) -> None:
    if n < min_points:
        raise InvalidInputError(
            f"{what} has {n} points; this needs at least {min_points} "
            f"({min_points - 2} accelerations for a sample variance)"
            if min_points > MIN_POINTS else
            f"{what} has {n} points; a trajectory needs at least {min_points} for accelerations"
        )
