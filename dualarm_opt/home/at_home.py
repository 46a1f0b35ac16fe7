"""A mechanism at its home: a home set for it, or found for it when it needs one."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.home.search import check_platform_agrees, find_home
from dualarm_opt.mechanism import Mechanism, check_mechanism


def with_home(mechanism: Mechanism, q: FloatArray) -> Mechanism:
    """The mechanism with ``q`` (every limb's joints) as its limbs' home configuration."""
    q = check_mechanism(mechanism).check_configuration(q)
    limbs = [replace(limb, home=np.clip(q[cols], limb.lower_limits, limb.upper_limits))
             for limb, cols in zip(mechanism.limbs, mechanism.limb_slices, strict=True)]
    return mechanism.with_limbs(limbs, limb_homes_given=True)


def at_found_home(mechanism: Mechanism,
                  progress: Callable[[int], None] | None = None) -> Mechanism:
    """The mechanism as it is, or at a found home when it needs one.

    A mechanism with a platform pose (a file's ``[platform]`` table) and no
    limb homes gets the home :func:`.find_home` finds (seed 0); every other
    one is returned unchanged. The command line and the sweep workers use it.
    """
    if check_mechanism(mechanism).platform_home is None:
        return mechanism
    if mechanism.limb_homes_given:
        check_platform_agrees(mechanism)
        return mechanism
    return with_home(mechanism, find_home(mechanism, progress=progress).q)
