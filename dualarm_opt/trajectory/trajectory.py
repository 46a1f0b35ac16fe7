"""A platform trajectory: its poses and their timing (paper 3.1.1, eq. 14).

A trajectory is a list of platform poses: centre C [mm] in the world frame and
rotation R_C. Timing follows eq. (14) unless the trajectory carries its own
times: the platform moves at constant path speed v [mm/s], so segment i lasts
``t_i = |P_{i+1} - P_i| / v`` [s], and consecutive centres must differ.

Explicit times (``Trajectory.explicit_times_s``, a file's ``t_s`` column, or
:func:`~dualarm_opt.timing.retimed`) are arrival times [s], finite, the first
>= 0 and kept as given (a path cut from a longer recording keeps its clock),
each later than the one before. With them, consecutive equal poses are
allowed: the platform dwells there.

Its values lie within the bounds of :mod:`~dualarm_opt.trajectory.bounds`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_rotations
from dualarm_opt.checks import is_real
from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError
from dualarm_opt.trajectory.bounds import (
    MIN_POINTS,
    _centres,
    _check_min_points,
    _check_point_count,
    _check_segment_times,
    _float_times,
    check_times,
)

#: Default path speed of the paper, v = 0.1 m/s [mm/s].
DEFAULT_SPEED_MM_S = 100.0


@dataclass(frozen=True)
class Trajectory:
    """Platform poses along a path, with their timing.

    Attributes
    ----------
    name
        Short name used in reports and file names.
    centres_mm
        Platform centres, shape (n, 3) [mm].
    rotations
        Platform rotations R_C, shape (n, 3, 3).
    speed_mm_s
        Constant path speed v [mm/s] of eq. (14); unused when
        ``explicit_times_s`` is given.
    explicit_times_s
        Arrival time at each point, shape (n,) [s] (see the module), or None
        for the constant path speed of eq. (14).
    """

    name: str
    centres_mm: FloatArray
    rotations: FloatArray
    speed_mm_s: float = DEFAULT_SPEED_MM_S
    explicit_times_s: FloatArray | None = None

    def __post_init__(self) -> None:
        """Validate shapes, bounds, rotations, speed, times, and distinct points without times."""
        what = f"trajectory {self.name!r}"
        c = _centres(self.centres_mm, what)
        _check_min_points(c.shape[0], MIN_POINTS, what)
        _check_point_count(c.shape[0], what)
        r = as_rotations(self.rotations, c.shape[0], "trajectory rotation")
        if not (is_real(self.speed_mm_s) and np.isfinite(self.speed_mm_s)
                and self.speed_mm_s > 0):
            raise InvalidParameterError(
                f"path speed must be finite and positive [mm/s], got {self.speed_mm_s}"
            )
        if self.explicit_times_s is None:
            lengths = np.linalg.norm(np.diff(c, axis=0), axis=1)
            same = np.flatnonzero(lengths == 0)
            if same.size:
                raise InvalidInputError(
                    f"trajectory points {same[0]} and {same[0] + 1} coincide: eq. (14) needs "
                    "distinct consecutive points (or times for each point, to dwell there)"
                )
            _check_segment_times(lengths / float(self.speed_mm_s), float(self.speed_mm_s), what)
        else:
            times = check_times(self.explicit_times_s, c.shape[0],
                                lambda i: f"trajectory {self.name!r}: time {i}",
                                f"trajectory {self.name!r}")
            object.__setattr__(self, "explicit_times_s", times)
        object.__setattr__(self, "centres_mm", c)
        object.__setattr__(self, "rotations", r)

    @property
    def n_points(self) -> int:
        """Number of poses."""
        return int(self.centres_mm.shape[0])

    @property
    def segment_lengths_mm(self) -> FloatArray:
        """Distances ``|P_{i+1} - P_i|`` between consecutive centres, shape (n - 1,) [mm]."""
        return np.asarray(np.linalg.norm(np.diff(self.centres_mm, axis=0), axis=1))

    @property
    def durations_s(self) -> FloatArray:
        """Segment times t_i, shape (n - 1,) [s]: of eq. (14), or between the explicit times."""
        if self.explicit_times_s is not None:
            return np.diff(self.explicit_times_s)
        return self.segment_lengths_mm / self.speed_mm_s

    @property
    def times_s(self) -> FloatArray:
        """Arrival time at each point, shape (n,) [s]: the explicit ones, else eq. (14) from 0."""
        if self.explicit_times_s is not None:
            return np.array(self.explicit_times_s, dtype=float)
        return np.concatenate([[0.0], np.cumsum(self.durations_s)])

    def with_speed(self, speed_mm_s: float) -> Trajectory:
        """The same poses at a constant path speed [mm/s] (eq. 14); explicit times are dropped."""
        return Trajectory(self.name, self.centres_mm, self.rotations, speed_mm_s)

    def with_times(self, times_s: ArrayLike) -> Trajectory:
        """The same poses at the arrival times ``times_s``, shape (n,) [s] (see the module)."""
        return Trajectory(self.name, self.centres_mm, self.rotations, self.speed_mm_s,
                          _float_times(times_s, f"trajectory {self.name!r}"))
