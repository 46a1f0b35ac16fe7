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
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array, as_rotations
from dualarm_opt.checks import is_integer, is_real
from dualarm_opt.exceptions import (
    InputFileError,
    InvalidInputError,
    InvalidParameterError,
    UnknownNameError,
)
from dualarm_opt.files import number_array, read_csv_rows, read_json
from dualarm_opt.rotations import matrices_from_rotvecs

#: Default path speed of the paper, v = 0.1 m/s [mm/s].
DEFAULT_SPEED_MM_S = 100.0
#: Default number of points of a built trajectory (as the paper's arcs).
DEFAULT_POINTS = 91
#: Fewest points of any trajectory: two forward differences give one acceleration.
MIN_POINTS = 3
#: Most points of any trajectory: 100,000 poses (about 2 minutes of exact IK per
#: limb; the paper's trajectories have 91). More is refused before any array is made.
MAX_POINTS = 100_000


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
        """Validate shapes, rotations, speed, times, and distinct points without times."""
        c = as_array(self.centres_mm, (-1, 3), "trajectory points")
        _check_min_points(c.shape[0], MIN_POINTS, f"trajectory {self.name!r}")
        _check_point_count(c.shape[0], f"trajectory {self.name!r}")
        r = as_rotations(self.rotations, c.shape[0], "trajectory rotation")
        if not (is_real(self.speed_mm_s) and np.isfinite(self.speed_mm_s)
                and self.speed_mm_s > 0):
            raise InvalidParameterError(
                f"path speed must be finite and positive [mm/s], got {self.speed_mm_s}"
            )
        if self.explicit_times_s is None:
            same = np.flatnonzero(np.linalg.norm(np.diff(c, axis=0), axis=1) == 0)
            if same.size:
                raise InvalidInputError(
                    f"trajectory points {same[0]} and {same[0] + 1} coincide: eq. (14) needs "
                    "distinct consecutive points (or times for each point, to dwell there)"
                )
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
        The times [s]: n_points finite numbers, the first >= 0, each later
        than the one before.
    n_points
        The number of points they time.
    where
        Names the time of point ``i`` in a message (a file's line, a key).
    what
        Names the whole list in a message on its length.

    Raises
    ------
    ~dualarm_opt.exceptions.InvalidInputError
        On a wrong count, a time that is not finite, a negative first time
        or a time not after the one before; one message, naming the first.
    """
    t = _float_times(times_s, what)
    if t.shape != (n_points,):
        count = t.size if t.ndim == 1 else f"an array of shape {t.shape} of"
        raise InvalidInputError(f"{what}: {count} times for {n_points} points")
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise InvalidInputError(f"{where(int(bad[0]))} is {t[bad[0]]}; times must be finite [s]")
    if t[0] < 0:
        raise InvalidInputError(f"{where(0)} is {t[0]:g} s; times start at 0 or later")
    late = np.flatnonzero(np.diff(t) <= 0)
    if late.size:
        i = int(late[0]) + 1
        raise InvalidInputError(f"{where(i)} ({t[i]:.17g} s) is not after the one before "
                                f"({t[i - 1]:.17g} s); times must increase strictly")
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
        raise InvalidParameterError(f"{what}: {n} points; at most {MAX_POINTS:,} are accepted")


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
    points = as_array(points_mm, (-1, 3), "points")
    if rotvecs_rad is None:
        rotations = _constant_rotations(points.shape[0], None)
    else:
        rotvecs = as_array(rotvecs_rad, (points.shape[0], 3), "rotation vectors")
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


#: Trajectories by name: the built-in mechanisms' defaults and those registered
#: (:func:`register_trajectory`; the paper's arcs ``z0`` and ``z1000``).
NAMED_TRAJECTORIES: dict[str, Callable[[], Trajectory]] = {
    "panda-arc": panda_arc, "stewart-lift": stewart_lift}


def register_trajectory(name: str, build: Callable[[], Trajectory]) -> None:
    """Make the trajectory ``build()`` available by ``name`` (:func:`get_trajectory`)."""
    NAMED_TRAJECTORIES[name] = build


#: What a trajectory file holds: centres (n, 3) [mm], rotation vectors (n, 3) [rad] or
#: None, arrival times (n,) [s] or None.
_Poses = tuple[FloatArray, FloatArray | None, FloatArray | None]


def _read_csv(file: Path) -> _Poses:
    fields, rows = read_csv_rows(file, "trajectory")
    timed = fields[-1:] == ["t_s"]
    poses = fields[:-1] if timed else fields
    if poses[:3] != ["x", "y", "z"] or poses[3:] not in ([], ["rx", "ry", "rz"]):
        shown = ",".join(fields).encode("ascii", "backslashreplace").decode()
        raise InputFileError(
            f"{file}: the CSV header must be x,y,z [mm] with optional rx,ry,rz [rad], then "
            f"optional t_s [s], got {shown}"
        )
    values = []
    for line_no, row in rows:
        try:
            values.append([float(v) for v in row])
        except ValueError:
            bad = next(v for v in row if not _is_float(v))
            raise InputFileError(f"{file}, line {line_no}: not a number: {bad[:40]!r}") from None
    data = np.array(values, dtype=float).reshape(-1, len(fields))
    times = None
    if timed:
        lines = [line_no for line_no, _ in rows]
        times = check_times(data[:, -1], len(rows), lambda i: f"{file}, line {lines[i]}: t_s",
                            f"{file}: t_s")
    return data[:, :3], (data[:, 3:6] if len(poses) == 6 else None), times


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
    rotvecs = data.get("rotvecs")
    times = data.get("t_s")
    if times is not None:
        times = check_times(number_array(times, f"'t_s' in {file}", 1),
                            points.shape[0] if points.ndim else 0,
                            lambda i: f"{file}: 't_s'[{i}]", f"'t_s' in {file}")
    return (points, (None if rotvecs is None else number_array(rotvecs, f"'rotvecs' in {file}", 2)),
            times)


def load_trajectory(
    path: str | Path, speed_mm_s: float = DEFAULT_SPEED_MM_S, *, min_points: int = MIN_POINTS
) -> Trajectory:
    """Read platform poses from a CSV (``x,y,z[,rx,ry,rz][,t_s]``) or JSON file.

    Parameters
    ----------
    path
        A ``.csv`` file with the header ``x,y,z`` [mm], optional
        ``rx,ry,rz`` (rotation vector [rad]) and optional last ``t_s``
        (arrival time [s]), or a ``.json`` file with the keys ``points`` (a
        list of [x, y, z] [mm]) and optional ``rotvecs`` and ``t_s`` (a list
        of times [s]). Times are finite, the first >= 0, each later than the
        one before; with them, consecutive equal poses (a dwell) are allowed.
    speed_mm_s
        Path speed v [mm/s] of a file without times.
    min_points
        Fewest points the caller can use (for example 4 for a selection with
        forward differences); fewer is an error saying so.

    Raises
    ------
    ~dualarm_opt.exceptions.InputFileError
        On a missing or malformed file.
    ~dualarm_opt.exceptions.InvalidInputError
        On bad values (NaN, wrong shape, repeated points without times, times
        that do not increase, too few points), naming the file and the line or key.
    """
    file = Path(path)
    suffix = file.suffix.lower()
    if suffix == ".csv":
        points, rotvecs, times = _read_csv(file)
    elif suffix == ".json":
        points, rotvecs, times = _read_json(file)
    else:
        raise InputFileError(f"{file}: trajectory files must end in .csv or .json")
    _check_min_points(points.shape[0] if points.ndim else 0, min_points, str(file))
    return from_poses(points, rotvecs, speed_mm_s=speed_mm_s, times_s=times, name=file.stem)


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
