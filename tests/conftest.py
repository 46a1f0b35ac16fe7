"""Shared fixtures: one robot per test session (its CasADi functions are built once)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import settings

from dualarm_opt.model import DualArmRobot

# No example database: the test run leaves no .hypothesis/ folder in the tree.
settings.register_profile("dualarm", database=None, deadline=None)
settings.load_profile("dualarm")


@pytest.fixture(scope="session")
def robot() -> DualArmRobot:
    return DualArmRobot()


@pytest.fixture(scope="session")
def random_configurations(robot: DualArmRobot) -> np.ndarray:
    """Five random 14-joint configurations inside the joint limits [rad]."""
    rng = np.random.default_rng(20261214)
    lower = np.tile(robot.lower_limits_rad, 2)
    upper = np.tile(robot.upper_limits_rad, 2)
    return rng.uniform(lower, upper, size=(5, 14))
