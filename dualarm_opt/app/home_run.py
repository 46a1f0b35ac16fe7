"""The ``home`` workflow: a home configuration found for a mechanism's platform pose."""

from __future__ import annotations

from dataclasses import dataclass

from dualarm_opt.app.progress import Progress, no_progress
from dualarm_opt.home import HomeResult, find_home, home_platform_pose
from dualarm_opt.mechanism import Mechanism, get_mechanism


@dataclass(frozen=True)
class HomeRun:
    """The mechanism as named (before the search) and the home found for it.

    Attributes
    ----------
    mechanism
        The mechanism ``spec`` names.
    result
        The home: every limb's configuration and its figures.
    """

    mechanism: Mechanism
    result: HomeResult


def run_home(spec: str, seed: int = 0, progress: Progress = no_progress) -> HomeRun:
    """Find a home for the mechanism ``spec`` names (a built-in or ``FILE.toml``).

    A mechanism with neither limb homes nor a platform pose is refused
    before any search; one ``progress`` step per limb.
    """
    mechanism = get_mechanism(spec)
    home_platform_pose(mechanism)
    with progress(len(mechanism.limbs), "home search", "limb") as step:
        return HomeRun(mechanism, find_home(mechanism, seed=seed, progress=step))
