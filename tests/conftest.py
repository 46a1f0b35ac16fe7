"""Shared fixtures: one robot per test session (its CasADi functions are built once)."""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import settings
from hypothesis.configuration import set_hypothesis_home_dir

from dualarm_opt.model import DualArmRobot

# The test run leaves nothing behind: no example database, and hypothesis's
# caches (for example of unicode data) in a folder removed when the run ends.
_HYPOTHESIS_HOME = Path(tempfile.mkdtemp(prefix="dualarm-hypothesis-"))
set_hypothesis_home_dir(_HYPOTHESIS_HOME)
settings.register_profile("dualarm", database=None, deadline=None)
settings.load_profile("dualarm")


def pytest_unconfigure(config: pytest.Config) -> None:
    shutil.rmtree(_HYPOTHESIS_HOME, ignore_errors=True)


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
