"""Trajectories by name: the registry, filled from entry points, and the look-up."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from dualarm_opt.exceptions import UnknownNameError
from dualarm_opt.plugins import Registry, callable_plugin
from dualarm_opt.trajectory.bounds import MIN_POINTS
from dualarm_opt.trajectory.file import load_trajectory
from dualarm_opt.trajectory.trajectory import DEFAULT_SPEED_MM_S, Trajectory

#: Trajectories by name: group ``dualarm_opt.trajectories``'s entry points (the built-ins'
#: defaults, the paper's ``z0`` and ``z1000``), loaded on first read; then those registered.
NAMED_TRAJECTORIES: Registry[Callable[[], Trajectory]] = Registry("trajectory", callable_plugin)


def register_trajectory(name: str, build: Callable[[], Trajectory]) -> None:
    """Make ``build()`` available by ``name`` in this process; a name taken is refused."""
    NAMED_TRAJECTORIES.add(name, build, "register_trajectory")


def get_trajectory(
    spec: str, speed_mm_s: float = DEFAULT_SPEED_MM_S, *, min_points: int = MIN_POINTS
) -> Trajectory:
    """A named trajectory (:data:`~dualarm_opt.trajectory.registry.NAMED_TRAJECTORIES`) or a file.

    ``speed_mm_s`` [mm/s] times one without times of its own (eq. 14).
    ``min_points`` is the fewest points the caller can use (see
    :func:`~dualarm_opt.trajectory.file.load_trajectory`).
    """
    if spec in NAMED_TRAJECTORIES:
        built = NAMED_TRAJECTORIES[spec]()
        return built if built.explicit_times_s is not None else built.with_speed(speed_mm_s)
    if isinstance(spec, str | Path) and Path(spec).suffix.lower() in (".csv", ".json"):
        return load_trajectory(spec, speed_mm_s, min_points=min_points)
    raise UnknownNameError("trajectory", str(spec),
                           [*NAMED_TRAJECTORIES, "FILE.csv", "FILE.json"])
