"""Platform trajectories: their poses and timing (paper 3.1.1, eq. 14), files and names.

- :mod:`~dualarm_opt.trajectory.trajectory`: a trajectory, its poses and their timing;
- :mod:`~dualarm_opt.trajectory.bounds`: what a trajectory may hold (its points,
  coordinates, rotation vectors and times) and the checks of its values;
- :mod:`~dualarm_opt.trajectory.shapes`: an arc, a straight line, or given poses;
- :mod:`~dualarm_opt.trajectory.file`: poses read from a CSV or JSON file;
- :mod:`~dualarm_opt.trajectory.registry`: trajectories by name, from entry points or
  registered; :func:`get_trajectory` gives one by name or from a file;
- :mod:`~dualarm_opt.trajectory.builtins`: the built-in mechanisms' default trajectories.
"""

from dualarm_opt.trajectory.bounds import (
    CENTRE_COLUMNS,
    MAX_COORDINATE_MM,
    MAX_DURATION_S,
    MAX_POINTS,
    MAX_ROTATION_VECTOR_RAD,
    MIN_POINTS,
    MIN_TIME_STEP_S,
    ROTATION_COLUMNS,
    check_bounded,
    check_duration,
    check_times,
)
from dualarm_opt.trajectory.builtins import panda_arc, stewart_lift
from dualarm_opt.trajectory.file import (
    MAX_FILE_BYTES,
    TIME_COLUMN,
    check_file_size,
    csv_columns,
    load_trajectory,
)
from dualarm_opt.trajectory.registry import (
    NAMED_TRAJECTORIES,
    get_trajectory,
    register_trajectory,
)
from dualarm_opt.trajectory.shapes import DEFAULT_POINTS, arc, from_poses, line
from dualarm_opt.trajectory.trajectory import DEFAULT_SPEED_MM_S, Trajectory

__all__ = [
    "CENTRE_COLUMNS",
    "DEFAULT_POINTS",
    "DEFAULT_SPEED_MM_S",
    "MAX_COORDINATE_MM",
    "MAX_DURATION_S",
    "MAX_FILE_BYTES",
    "MAX_POINTS",
    "MAX_ROTATION_VECTOR_RAD",
    "MIN_POINTS",
    "MIN_TIME_STEP_S",
    "NAMED_TRAJECTORIES",
    "ROTATION_COLUMNS",
    "TIME_COLUMN",
    "Trajectory",
    "arc",
    "check_bounded",
    "check_duration",
    "check_file_size",
    "check_times",
    "csv_columns",
    "from_poses",
    "get_trajectory",
    "line",
    "load_trajectory",
    "panda_arc",
    "register_trajectory",
    "stewart_lift",
]
