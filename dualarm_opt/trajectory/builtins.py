"""The built-in mechanisms' default trajectories.

Each is an entry point of group ``dualarm_opt.trajectories``
(:data:`~dualarm_opt.trajectory.registry.NAMED_TRAJECTORIES`), under the name it
carries; the paper's ``z0`` and ``z1000`` are :mod:`dualarm_opt.paper`'s.
"""

from __future__ import annotations

import numpy as np

from dualarm_opt.trajectory.shapes import arc, line
from dualarm_opt.trajectory.trajectory import Trajectory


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
