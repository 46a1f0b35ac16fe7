"""Two Franka Emika Panda arms holding a 0.4 m wide box: a built-in mechanism file.

The arms are the kinematic URDF ``data/panda_arm.urdf`` (the manufacturer's
published joint origins and limits); the mechanism file
``data/dual_panda.toml`` places them 0.7 m apart and grasps the box by its
side faces. The home configuration holds the box at :data:`HOME_PLATFORM_MM`.
"""

from __future__ import annotations

from collections.abc import Mapping
from contextlib import AbstractContextManager
from importlib import resources
from pathlib import Path

import numpy as np

from dualarm_opt.mechanism.builtins.registry import BuiltinMechanism
from dualarm_opt.mechanism.file import file_parameters, load_mechanism
from dualarm_opt.mechanism.mechanism import Mechanism
from dualarm_opt.mechanism.study_defaults import StudyDefaults

#: Box centre at the home configuration [mm]; the box is level (rotation identity).
HOME_PLATFORM_MM = np.array([500.0, 0.0, 400.0])


def dual_panda_file() -> AbstractContextManager[Path]:
    """The shipped mechanism file, as a context giving its path."""
    return resources.as_file(resources.files("dualarm_opt") / "data" / "dual_panda.toml")


def dual_panda_mechanism(overrides: Mapping[str, float] | None = None) -> Mechanism:
    """The dual-Panda mechanism (14 joints, mobility 8), read from its shipped file.

    ``overrides`` moves limb bases or grasps (see
    :func:`~dualarm_opt.mechanism.file.file_parameters`).
    """
    with dual_panda_file() as path:
        return load_mechanism(path, overrides)


def _parameters() -> dict[str, float]:
    with dual_panda_file() as path:
        return file_parameters(path)


#: The dual Panda as a built-in: the entry point ``dual-panda`` of group
#: ``dualarm_opt.mechanisms`` names it. Its studies follow the trajectory ``panda-arc``.
#:
#: :meta hide-value:
DUAL_PANDA_PLUGIN = BuiltinMechanism("dual-panda", dual_panda_mechanism, _parameters,
                                     defaults=StudyDefaults(trajectory="panda-arc"))
