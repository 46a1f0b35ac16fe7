"""Shared fixtures: the paper mechanism, its closed-form reference and one arm's model.

Each is built once per test session (their CasADi functions are compiled once).

Every session has a temporary folder of its own, ``dualarm-pytest-*`` in the
system's temporary directory, made when the session starts and removed when it
ends: pytest's base temp (``tmp_path``; unless ``--basetemp`` is given),
hypothesis's caches, Dask's ``dask-scratch-space``, the compiled-code cache
(:mod:`dualarm_opt.compiled`, builds waited for) and whatever the tests and
their subprocesses put in the temporary directory (``TMPDIR``). A second
session of the same user (an IDE's runner, another terminal) has its own and
never removes this one's; the run leaves nothing behind.
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import settings
from hypothesis.configuration import set_hypothesis_home_dir
from reference_model import DualArmRobot

from dualarm_opt.mechanism import Mechanism
from dualarm_opt.mechanism.limb_model import LimbModel
from dualarm_opt.paper import paper_mechanism

#: Prefix of every session's temporary folder in the system's temporary directory.
SESSION_PREFIX = "dualarm-pytest-"
#: This session's temporary folder (removed in :func:`pytest_unconfigure`).
SESSION_TEMP = Path(tempfile.mkdtemp(prefix=SESSION_PREFIX))
(SESSION_TEMP / "pid").write_text(str(os.getpid()))


def _remove_folders_of_ended_sessions() -> None:
    """Remove the folders of sessions that were killed (no ``pytest_unconfigure`` ran).

    A folder is removed only when its ``pid`` file names a process that no
    longer exists; a running session's, or one still being made, stays.
    """
    for folder in SESSION_TEMP.parent.glob(f"{SESSION_PREFIX}*"):
        try:
            pid = int((folder / "pid").read_text())
            os.kill(pid, 0)
        except ProcessLookupError:
            shutil.rmtree(folder, ignore_errors=True)
        except (OSError, ValueError):  # no pid file yet, another user's process: keep it
            continue


_remove_folders_of_ended_sessions()

#: The user's temporary directory, for a test that starts a second session as the user would.
USER_TEMP_VARIABLE = "DUALARM_TEST_USER_TMPDIR"
os.environ.setdefault(USER_TEMP_VARIABLE, str(SESSION_TEMP.parent))

# No example database; hypothesis's caches (for example of unicode data) in the session's folder.
set_hypothesis_home_dir(SESSION_TEMP / "hypothesis")
settings.register_profile("dualarm", database=None, deadline=None)
settings.load_profile("dualarm")


@pytest.hookimpl(tryfirst=True)
def pytest_configure(config: pytest.Config) -> None:
    """Point pytest's base temp, Dask's scratch space and ``TMPDIR`` into the session's folder.

    pytest empties a given base temp and makes it anew when a test first asks
    for ``tmp_path``, so it is a subfolder that nothing else uses.
    """
    if config.option.basetemp is None:  # the user's own --basetemp is theirs to keep
        config.option.basetemp = str(SESSION_TEMP / "pytest")
    scratch = SESSION_TEMP / "tmp"
    scratch.mkdir()
    os.environ["TMPDIR"] = str(scratch)  # the CLI subprocesses and their Dask workers
    os.environ["DASK_TEMPORARY_DIRECTORY"] = str(scratch)
    # Compiled functions: the session's own cache, filled by the first test that builds one
    # (the build waited for, so that a test sees the compiled function) and read by the rest,
    # the CLI subprocesses included.
    os.environ["DUALARM_OPT_CACHE_DIR"] = str(SESSION_TEMP / "compiled")
    os.environ["DUALARM_OPT_COMPILE"] = "wait"
    tempfile.tempdir = str(scratch)
    if "dask" in sys.modules:  # imported before the variable was set: tell it directly
        import dask

        dask.config.set({"temporary-directory": str(scratch)})


def pytest_unconfigure(config: pytest.Config) -> None:
    tempfile.tempdir = None
    shutil.rmtree(SESSION_TEMP, ignore_errors=True)


@pytest.fixture(scope="session")
def paper() -> Mechanism:
    """The package's paper robot, built as data."""
    return paper_mechanism()


@pytest.fixture(scope="session")
def reference() -> DualArmRobot:
    """The closed-form model of the paper robot, written independently in the tests."""
    return DualArmRobot()


@pytest.fixture(scope="session")
def arm(paper: Mechanism) -> LimbModel:
    """Arm 1 of the paper robot as the IK solvers see it (in its base frame)."""
    return LimbModel(paper, 0)


@pytest.fixture(scope="session")
def random_configurations(paper: Mechanism) -> np.ndarray:
    """Five random 14-joint configurations inside the joint limits [rad]."""
    rng = np.random.default_rng(20261214)
    return rng.uniform(paper.lower_limits, paper.upper_limits, size=(5, 14))
