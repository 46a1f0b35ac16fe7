"""Platform trajectories and their timing (paper 3.1.1, eq. 14).

A trajectory is a list of platform poses: centre C [mm] in the world frame and
rotation R_C. Timing follows eq. (14) unless the trajectory carries its own
times: the platform moves at constant path speed v [mm/s], so segment i lasts
``t_i = |P_{i+1} - P_i| / v`` [s], and consecutive centres must differ.

Explicit times (``Trajectory.explicit_times_s``, a file's ``t_s`` column, or
:func:`~dualarm_opt.timing.retimed`) are arrival times [s], finite, the first
>= 0 and kept as given (a path cut from a longer recording keeps its clock),
each later than the one before. With them, consecutive equal poses are
allowed: the platform dwells there.

Bounds, whatever the timing: every time step lasts at least
:data:`MIN_TIME_STEP_S` (1 us, the time resolution), the whole trajectory at
most :data:`MAX_DURATION_S` (1e8 s, about 3.2 years); every centre
coordinate lies within :data:`MAX_COORDINATE_MM` (1 km) of the origin and
every rotation-vector component within :data:`MAX_ROTATION_VECTOR_RAD`. A
file's points are counted before they are parsed (:data:`MAX_POINTS`,
:data:`MAX_FILE_BYTES`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array, as_rotations
from dualarm_opt.checks import is_integer, is_real, positive_float
from dualarm_opt.exceptions import (
    InputFileError,
    InvalidInputError,
    InvalidParameterError,
    UnknownNameError,
)
from dualarm_opt.files import number_array, read_csv_rows, read_json
from dualarm_opt.plugins import Registry, callable_plugin
from dualarm_opt.rotations import matrices_from_rotvecs
from dualarm_opt.units import MAX_DISTANCE_MM

#: Default path speed of the paper, v = 0.1 m/s [mm/s].
DEFAULT_SPEED_MM_S = 100.0
#: Default number of points of a built trajectory (as the paper's arcs).
DEFAULT_POINTS = 91
#: Fewest points of any trajectory: two forward differences give one acceleration.
MIN_POINTS = 3
#: Most points of any trajectory: 100,000 poses (about 2 minutes of exact IK per
#: limb; the paper's trajectories have 91). More is refused before any array is made.
MAX_POINTS = 100_000
#: Largest trajectory file [bytes]: 640 bytes for each of :data:`MAX_POINTS` points (a CSV
#: row of seven numbers at full precision has 175; indented JSON about 300). A larger
#: file is refused before it is read.
MAX_FILE_BYTES = 640 * MAX_POINTS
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
#: The arrival time's column [s] (optional).
TIME_COLUMN = "t_s"
_COLUMNS_HINT = ("a trajectory CSV has the columns x, y, z [mm], optionally rx, ry, rz [rad] "
                 "and t_s [s], in any order")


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


def _builder_points(n_points: object) -> int:
    """A builder's ``n_points``: an integer in [:data:`MIN_POINTS`, :data:`MAX_POINTS`]."""
    if not is_integer(n_points):
        raise InvalidParameterError(f"n_points must be an integer, got {n_points!r}")
    _check_point_count(int(n_points), "n_points")
    if n_points < MIN_POINTS:
        raise InvalidParameterError(f"n_points must be >= {MIN_POINTS}, got {n_points}")
    return int(n_points)


def _check_point_count(n: int, what: str) -> None:
    if n > MAX_POINTS:
        raise InvalidParameterError(f"{what}: {n:,} points; at most {MAX_POINTS:,} are accepted")


def _finite(name: str, value: object, unit: str) -> float:
    """``value`` as a finite float [``unit``], or an error naming ``name``."""
    if not (is_real(value) and np.isfinite(float(value))):
        raise InvalidParameterError(f"{name} must be a finite number [{unit}], got {value!r}")
    return float(value)


def _constant_rotations(n: int, rotation: ArrayLike | None) -> FloatArray:
    r = np.eye(3) if rotation is None else as_array(rotation, (3, 3), "rotation")
    return np.repeat(r[None], n, axis=0)


def arc(
    *,
    centre_mm: tuple[float, float] = (0.0, 400.0),
    start_mm: tuple[float, float] = (3000.0, 400.0),
    angle_rad: float = np.pi / 6,
    z_mm: float = 0.0,
    n_points: int = DEFAULT_POINTS,
    rotation: ArrayLike | None = None,
    speed_mm_s: float = DEFAULT_SPEED_MM_S,
    name: str = "arc",
) -> Trajectory:
    """Arc of the platform centre in the horizontal plane Z = ``z_mm``.

    Parameters
    ----------
    centre_mm, start_mm
        Arc centre and start point (x, y) [mm].
    angle_rad
        Swept angle, counter-clockwise when positive [rad].
    z_mm
        Height of the plane [mm].
    n_points
        Evenly spaced points, both ends included.
    rotation
        Constant platform rotation (default identity).
    speed_mm_s
        Path speed v [mm/s].
    name
        Trajectory name.
    """
    n_points = _builder_points(n_points)
    cx, cy = as_array(centre_mm, (2,), "centre_mm")
    sx, sy = as_array(start_mm, (2,), "start_mm")
    angle_rad = _finite("angle_rad", angle_rad, "rad")
    z_mm = _finite("z_mm", z_mm, "mm")
    radius = float(np.hypot(sx - cx, sy - cy))
    phase = float(np.arctan2(sy - cy, sx - cx))
    s = phase + np.linspace(0.0, angle_rad, n_points)
    centres = np.column_stack(
        [cx + radius * np.cos(s), cy + radius * np.sin(s), np.full(n_points, z_mm)]
    )
    return Trajectory(name, centres, _constant_rotations(n_points, rotation), speed_mm_s)


def line(
    start_mm: ArrayLike,
    end_mm: ArrayLike,
    *,
    n_points: int = DEFAULT_POINTS,
    rotation: ArrayLike | None = None,
    speed_mm_s: float = DEFAULT_SPEED_MM_S,
    name: str = "line",
) -> Trajectory:
    """Straight segment of the platform centre from ``start_mm`` to ``end_mm`` [mm]."""
    n_points = _builder_points(n_points)
    a = as_array(start_mm, (3,), "start_mm")
    b = as_array(end_mm, (3,), "end_mm")
    centres = a + np.linspace(0.0, 1.0, n_points)[:, None] * (b - a)
    return Trajectory(name, centres, _constant_rotations(n_points, rotation), speed_mm_s)


def from_poses(
    points_mm: ArrayLike,
    rotvecs_rad: ArrayLike | None = None,
    *,
    speed_mm_s: float = DEFAULT_SPEED_MM_S,
    times_s: ArrayLike | None = None,
    name: str = "poses",
) -> Trajectory:
    """Trajectory from platform centres (n, 3) [mm] and optional rotation vectors (n, 3) [rad].

    ``times_s`` are optional arrival times (n,) [s] (see the module); without
    them the path speed ``speed_mm_s`` [mm/s] times the poses (eq. 14).
    """
    points = _centres(points_mm, f"trajectory {name!r}")
    if rotvecs_rad is None:
        rotations = _constant_rotations(points.shape[0], None)
    else:
        rotvecs = _rotation_vectors(rotvecs_rad, points.shape[0], f"trajectory {name!r}")
        rotations = matrices_from_rotvecs(rotvecs)
    times = None if times_s is None else _float_times(times_s, f"trajectory {name!r}")
    return Trajectory(name, points, rotations, speed_mm_s, times)


def panda_arc() -> Trajectory:
    """The dual Panda's default: the box centre on a quarter circle of radius 100 mm.

    From the dual Panda's home box pose (500, 0, 400) mm, counter-clockwise
    about (400, 0) in the plane Z = 400 mm, 61 points, the box level.
    """
    return arc(centre_mm=(400.0, 0.0), start_mm=(500.0, 0.0), angle_rad=np.pi / 2, z_mm=400.0,
               n_points=61, name="panda-arc")


def stewart_lift() -> Trajectory:
    """The Stewart platform's default: a straight 71 mm move up and sideways, 21 points."""
    return line([0.0, 0.0, 600.0], [50.0, 30.0, 640.0], n_points=21, name="stewart-lift")


#: Trajectories by name: group ``dualarm_opt.trajectories``'s entry points (the built-ins'
#: defaults, the paper's ``z0`` and ``z1000``), loaded on first read; then those registered.
NAMED_TRAJECTORIES: Registry[Callable[[], Trajectory]] = Registry("trajectory", callable_plugin)


def register_trajectory(name: str, build: Callable[[], Trajectory]) -> None:
    """Make ``build()`` available by ``name`` in this process; a name taken is refused."""
    NAMED_TRAJECTORIES.add(name, build, "register_trajectory")


#: What a trajectory file holds: centres (n, 3) [mm], rotation vectors (n, 3) [rad] or
#: None, arrival times (n,) [s] or None.
_Poses = tuple[FloatArray, FloatArray | None, FloatArray | None]


def _shown(text: str, limit: int = 40) -> str:
    """``text`` for a one-line message: at most ``limit`` characters, non-ASCII escaped."""
    return text[:limit].encode("ascii", "backslashreplace").decode()


def csv_columns(fields: list[str], file: Path) -> dict[str, int]:
    """Each known column's index in a trajectory CSV header, found by name in any order.

    Parameters
    ----------
    fields
        The header's names (stripped).
    file
        The file, for the messages.

    Returns
    -------
    dict
        Column name (:data:`CENTRE_COLUMNS`, :data:`ROTATION_COLUMNS`,
        :data:`TIME_COLUMN`) to its 0-based index; only those present.

    Raises
    ------
    ~dualarm_opt.exceptions.InputFileError
        One line naming the file, on an unknown, a repeated or a missing
        column (x, y and z are required; rx, ry, rz come all three or none).
    """
    known = (*CENTRE_COLUMNS, *ROTATION_COLUMNS, TIME_COLUMN)
    got = f"got {_shown(','.join(fields), 80)}"
    index: dict[str, int] = {}
    for k, name in enumerate(fields):
        if name not in known:
            raise InputFileError(f"{file}: unknown column {_shown(name)!r} in the header (column "
                                 f"{k + 1}); {_COLUMNS_HINT}, {got}")
        if name in index:
            raise InputFileError(f"{file}: column {name!r} appears twice in the header (columns "
                                 f"{index[name] + 1} and {k + 1}), {got}")
        index[name] = k
    missing = [c for c in CENTRE_COLUMNS if c not in index]
    rotation = [c for c in ROTATION_COLUMNS if c in index]
    if rotation and len(rotation) < len(ROTATION_COLUMNS):
        missing += [c for c in ROTATION_COLUMNS if c not in index]
    if missing:
        raise InputFileError(f"{file}: the header has no column {missing[0]!r}; {_COLUMNS_HINT}, "
                             f"{got}")
    return index


def _read_csv(file: Path) -> _Poses:
    fields, rows = read_csv_rows(file, "trajectory")
    index = csv_columns(fields, file)
    values = []
    for line_no, row in rows:
        try:
            values.append([float(v) for v in row])
        except ValueError:
            bad = next(v for v in row if not _is_float(v))
            raise InputFileError(f"{file}, line {line_no}: not a number: {bad[:40]!r}") from None
    data = np.array(values, dtype=float).reshape(-1, len(fields))
    lines = [line_no for line_no, _ in rows]
    centres = data[:, [index[c] for c in CENTRE_COLUMNS]]
    check_bounded(centres, MAX_COORDINATE_MM, "mm", "centre coordinates",
                  lambda i, j: f"{file}, line {lines[i]}: {CENTRE_COLUMNS[j]}")
    rotvecs = None
    if ROTATION_COLUMNS[0] in index:
        rotvecs = data[:, [index[c] for c in ROTATION_COLUMNS]]
        check_bounded(rotvecs, MAX_ROTATION_VECTOR_RAD, "rad", "rotation-vector components",
                      lambda i, j: f"{file}, line {lines[i]}: {ROTATION_COLUMNS[j]}")
    times = None
    if TIME_COLUMN in index:
        times = check_times(data[:, index[TIME_COLUMN]], len(rows),
                            lambda i: f"{file}, line {lines[i]}: t_s", f"{file}: t_s")
    return centres, rotvecs, times


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _read_json(file: Path) -> _Poses:
    data = read_json(file, "trajectory")
    if not isinstance(data, dict) or "points" not in data:
        raise InputFileError(f"{file}: needs a key 'points' with [[x, y, z], ...] [mm]")
    points = number_array(data["points"], f"'points' in {file}", 2)
    if points.ndim == 2 and points.shape[1] == 3:
        check_bounded(points, MAX_COORDINATE_MM, "mm", "centre coordinates",
                      lambda i, j: f"{file}: 'points'[{i}][{j}]")
    rotvecs = data.get("rotvecs")
    if rotvecs is not None:
        rotvecs = number_array(rotvecs, f"'rotvecs' in {file}", 2)
        if rotvecs.ndim == 2 and rotvecs.shape[1] == 3:
            check_bounded(rotvecs, MAX_ROTATION_VECTOR_RAD, "rad", "rotation-vector components",
                          lambda i, j: f"{file}: 'rotvecs'[{i}][{j}]")
    times = data.get("t_s")
    if times is not None:
        times = check_times(number_array(times, f"'t_s' in {file}", 1),
                            points.shape[0] if points.ndim else 0,
                            lambda i: f"{file}: 't_s'[{i}]", f"'t_s' in {file}")
    return points, rotvecs, times


def _lines_at_most(handle: BinaryIO, limit: int) -> bool:
    """Whether the file holds at most ``limit`` non-blank lines; reads no further than that."""
    count = 0
    for raw in handle:
        if raw.strip():
            count += 1
            if count > limit:
                return False
    return True


def _brackets_at_most(handle: BinaryIO, limit: int) -> bool:
    """Whether the file holds at most ``limit`` ``[``; reads 1 MiB at a time, stops past it."""
    count = 0
    while chunk := handle.read(1 << 20):
        count += chunk.count(b"[")
        if count > limit:
            return False
    return True


def check_file_size(file: Path) -> None:
    """Refuse a trajectory file with too many points before it is parsed.

    The size first (at most :data:`MAX_FILE_BYTES`), then, streaming and
    stopping at the limit, a CSV's non-blank lines (a header and at most
    :data:`MAX_POINTS` points) or a JSON file's ``[`` (each point and each
    rotation vector opens one list, with three more for the lists of
    ``points``, ``rotvecs`` and ``t_s``). A file that cannot be read is left
    to the reader, which says why.

    Raises
    ------
    ~dualarm_opt.exceptions.InputFileError
        One line naming the file and the limit.
    """
    try:
        size = file.stat().st_size if file.is_file() else None
    except OSError:
        return
    if size is None:
        return
    if size > MAX_FILE_BYTES:
        raise InputFileError(f"{file}: {size:,} bytes; a trajectory file has at most "
                             f"{MAX_POINTS:,} points and {MAX_FILE_BYTES:,} bytes")
    is_csv = file.suffix.lower() == ".csv"
    try:
        with file.open("rb") as handle:
            fits = (_lines_at_most(handle, MAX_POINTS + 1) if is_csv
                    else _brackets_at_most(handle, 2 * MAX_POINTS + 3))
    except OSError:
        return
    if not fits:
        counted = (f"more than {MAX_POINTS + 1:,} lines" if is_csv
                   else f"more than {2 * MAX_POINTS + 3:,} lists")
        raise InputFileError(f"{file}: {counted}; a trajectory file has at most "
                             f"{MAX_POINTS:,} points")


def load_trajectory(
    path: str | Path, speed_mm_s: float = DEFAULT_SPEED_MM_S, *, min_points: int = MIN_POINTS
) -> Trajectory:
    """Read platform poses from a CSV or JSON file.

    Parameters
    ----------
    path
        A ``.csv`` file whose header names its columns, in any order: ``x``,
        ``y``, ``z`` [mm], optionally ``rx``, ``ry``, ``rz`` (rotation vector
        [rad]) and ``t_s`` (arrival time [s]); or a ``.json`` file with the
        keys ``points`` (a list of [x, y, z] [mm]) and optional ``rotvecs``
        and ``t_s`` (a list of times [s]). Times are finite, the first >= 0,
        each at least :data:`MIN_TIME_STEP_S` after the one before, the last
        at most :data:`MAX_DURATION_S` after the first; with them,
        consecutive equal poses (a dwell) are allowed. Coordinates lie within
        :data:`MAX_COORDINATE_MM`, rotation-vector components within
        :data:`MAX_ROTATION_VECTOR_RAD`.
    speed_mm_s
        Path speed v [mm/s] of a file without times.
    min_points
        Fewest points the caller can use (for example 4 for a selection with
        forward differences); fewer is an error saying so.

    Raises
    ------
    ~dualarm_opt.exceptions.InputFileError
        On a missing or malformed file: an unknown, repeated or missing CSV
        column, or more than :data:`MAX_POINTS` points (counted before the
        file is parsed, :func:`check_file_size`).
    ~dualarm_opt.exceptions.InvalidInputError
        On bad values (NaN, infinity or a coordinate beyond its bound, wrong
        shape, repeated points without times, times that do not increase by
        the time resolution, too few points), naming the file and the line or key.
    """
    file = Path(path)
    suffix = file.suffix.lower()
    if suffix not in (".csv", ".json"):
        raise InputFileError(f"{file}: trajectory files must end in .csv or .json")
    check_file_size(file)
    points, rotvecs, times = _read_csv(file) if suffix == ".csv" else _read_json(file)
    _check_min_points(points.shape[0] if points.ndim else 0, min_points, str(file))
    _check_point_count(points.shape[0], str(file))
    try:
        return from_poses(points, rotvecs, speed_mm_s=speed_mm_s, times_s=times, name=file.stem)
    except InvalidInputError as exc:  # coinciding points, eq. (14)'s steps: name the file
        raise InvalidInputError(f"{file}: {exc}") from None


def _check_min_points(n: int, min_points: int, what: str) -> None:
    if n < min_points:
        raise InvalidInputError(
            f"{what} has {n} points; this needs at least {min_points} "
            f"({min_points - 2} accelerations for a sample variance)"
            if min_points > MIN_POINTS else
            f"{what} has {n} points; a trajectory needs at least {min_points} for accelerations"
        )


def get_trajectory(
    spec: str, speed_mm_s: float = DEFAULT_SPEED_MM_S, *, min_points: int = MIN_POINTS
) -> Trajectory:
    """A named trajectory (:data:`NAMED_TRAJECTORIES`) or a file.

    ``speed_mm_s`` [mm/s] times one without times of its own (eq. 14).
    ``min_points`` is the fewest points the caller can use (see
    :func:`load_trajectory`).
    """
    if spec in NAMED_TRAJECTORIES:
        built = NAMED_TRAJECTORIES[spec]()
        return built if built.explicit_times_s is not None else built.with_speed(speed_mm_s)
    if isinstance(spec, str | Path) and Path(spec).suffix.lower() in (".csv", ".json"):
        return load_trajectory(spec, speed_mm_s, min_points=min_points)
    raise UnknownNameError("trajectory", str(spec),
                           [*NAMED_TRAJECTORIES, "FILE.csv", "FILE.json"])
