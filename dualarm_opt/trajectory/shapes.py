"""Trajectories made from their shape, an arc or a straight line, or from given poses."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.checks import is_integer, is_real
from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.rotations import matrices_from_rotvecs
from dualarm_opt.trajectory.bounds import (
    MIN_POINTS,
    _centres,
    _check_point_count,
    _float_times,
    _rotation_vectors,
)
from dualarm_opt.trajectory.trajectory import DEFAULT_SPEED_MM_S, Trajectory

#: Default number of points of a built trajectory (as the paper's arcs).
DEFAULT_POINTS = 91


def _builder_points(n_points: object) -> int:
    """A builder's ``n_points``: an integer in [:data:`MIN_POINTS`, :data:`MAX_POINTS`]."""
    if not is_integer(n_points):
        raise InvalidParameterError(f"n_points must be an integer, got {n_points!r}")
    _check_point_count(int(n_points), "n_points")
    if n_points < MIN_POINTS:
        raise InvalidParameterError(f"n_points must be >= {MIN_POINTS}, got {n_points}")
    return int(n_points)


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

    ``times_s`` are optional arrival times (n,) [s] (see
    :mod:`~dualarm_opt.trajectory.trajectory`); without them the path speed
    ``speed_mm_s`` [mm/s] times the poses (eq. 14).
    """
    points = _centres(points_mm, f"trajectory {name!r}")
    if rotvecs_rad is None:
        rotations = _constant_rotations(points.shape[0], None)
    else:
        rotvecs = _rotation_vectors(rotvecs_rad, points.shape[0], f"trajectory {name!r}")
        rotations = matrices_from_rotvecs(rotvecs)
    times = None if times_s is None else _float_times(times_s, f"trajectory {name!r}")
    return Trajectory(name, points, rotations, speed_mm_s, times)

