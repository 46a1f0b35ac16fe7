"""Paths of a tree's output frames around its assembled pose: a line, an arc, given poses.

A robot file names no trajectory, so the paths are made from the assembled
pose of the first output frame (its origin ``p0`` [mm] and orientation), by
a spec the command line takes as ``--trajectory``:

- ``line:DX,DY,DZ[,N]``: the origin moves straight to ``p0 + (DX, DY, DZ)``
  [mm] in ``N`` evenly spaced points (default :data:`DEFAULT_OUTPUT_POINTS`);
- ``arc:OX,OY,OZ,DEG[,AX,AY,AZ[,N]]``: the origin turns by ``DEG`` degrees
  about the axis ``(AX, AY, AZ)`` (default vertical, z) through the centre
  ``p0 + (OX, OY, OZ)`` [mm];
- a trajectory file (CSV or JSON of poses,
  :func:`~dualarm_opt.trajectory.file.load_trajectory`) or a named
  trajectory (``z0``, ``panda-arc``: a platform's path, for a
  limbs-and-platform mechanism whose output is its platform): the first
  output frame's poses in the root frame (``from_poses``).

Along a line or an arc every output frame keeps its orientation and its
origin moves as the first one's does; along given poses every output frame
follows the first one's rigid displacement from its assembled pose. The
path's timing is the trajectory's (path speed, or the file's times).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.mechanism.tree import TreeMechanism
from dualarm_opt.rotations import matrices_from_rotvecs
from dualarm_opt.trajectory.registry import NAMED_TRAJECTORIES, get_trajectory
from dualarm_opt.trajectory.trajectory import Trajectory

#: Points of a line or an arc by default.
DEFAULT_OUTPUT_POINTS = 21


@dataclass(frozen=True)
class OutputPathTargets:
    """An output path: its trajectory (the first output frame's) and every frame's targets.

    Attributes
    ----------
    trajectory
        The first output frame's poses and the timing.
    targets
        Every output frame's target pose at every point, (m, frames, 4, 4) [mm].
    """

    trajectory: Trajectory
    targets: FloatArray


def _numbers(spec: str, text: str, counts: tuple[int, ...]) -> list[float]:
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) not in counts or not np.all(np.isfinite(values)):
        raise InvalidParameterError(f"trajectory {spec!r}: {' or '.join(map(str, counts))} "
                                    "comma-separated finite numbers are needed",
                                    parameter="trajectory")
    return values


def _points(spec: str, value: float | None) -> int:
    n = DEFAULT_OUTPUT_POINTS if value is None else value
    if n != int(n) or not 2 <= n <= 10_000:
        raise InvalidParameterError(f"trajectory {spec!r}: the number of points must be an "
                                    f"integer in 2-10000, got {n:g}", parameter="trajectory")
    return int(n)


def _origins(spec: str, p0: FloatArray) -> tuple[FloatArray, str]:
    """The first output frame's origins (m, 3) [mm] along a line or arc spec, and its name."""
    kind, _, text = spec.partition(":")
    if kind == "line":
        values = _numbers(spec, text, (3, 4))
        s = np.linspace(0.0, 1.0, _points(spec, values[3] if len(values) == 4 else None))
        return p0 + s[:, None] * np.array(values[:3]), "line"
    values = _numbers(spec, text, (4, 7, 8))
    axis = np.array(values[4:7] if len(values) >= 7 else [0.0, 0.0, 1.0])
    if not np.linalg.norm(axis) > 0:
        raise InvalidParameterError(f"trajectory {spec!r}: the axis must not be zero",
                                    parameter="trajectory")
    centre = p0 + np.array(values[:3])
    angles = np.radians(values[3]) * np.linspace(0.0, 1.0, _points(
        spec, values[7] if len(values) == 8 else None))
    turns = matrices_from_rotvecs(angles[:, None] * axis / np.linalg.norm(axis))
    return centre + (turns @ (p0 - centre)), "arc"


def output_path(tree: TreeMechanism, assembled: FloatArray, spec: str) -> OutputPathTargets:
    """The output path ``spec`` names around the assembled configuration (module docstring)."""
    if not tree.output_frames:
        raise InvalidParameterError(f"{tree.name}: a path of the output needs an output frame "
                                    "(output_frame=...)", parameter="output_frame")
    poses = tree.loop_frame_poses(assembled)
    start = np.array([poses[f] for f in tree.output_frames])  # (k, 4, 4)
    first = start[0]
    if spec.split(":", 1)[0] in ("line", "arc"):
        origins, name = _origins(spec, first[:3, 3])
        shift = origins - first[:3, 3]
        targets = np.repeat(start[None], origins.shape[0], axis=0)
        targets[:, :, :3, 3] += shift[:, None, :]
        trajectory = Trajectory(name, origins, np.repeat(first[None, :3, :3], len(origins), 0))
    elif Path(spec).suffix in (".csv", ".json") or spec in NAMED_TRAJECTORIES:
        trajectory = get_trajectory(spec)
        moved = np.tile(np.eye(4), (trajectory.n_points, 1, 1))
        moved[:, :3, :3], moved[:, :3, 3] = trajectory.rotations, trajectory.centres_mm
        displacement = moved @ np.linalg.inv(first)
        targets = np.einsum("mij,kjl->mkil", displacement, start)
    else:
        raise InvalidParameterError(f"trajectory {spec!r}: line:DX,DY,DZ[,N], "
                                    "arc:OX,OY,OZ,DEG[,AX,AY,AZ[,N]], a named trajectory or a "
                                    "CSV or JSON file of poses", parameter="trajectory")
    return OutputPathTargets(trajectory, targets)
