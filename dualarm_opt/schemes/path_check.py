"""Whether input schemes stay valid along a path of configurations.

A scheme valid at one configuration can meet a singular pose further along
a trajectory: :func:`check_schemes_along` computes each scheme's
conditioning at every configuration at once and reports the worst
(:class:`.SchemePathCheck`).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import as_array
from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.schemes.scheme import InputScheme, scheme_joint_sets
from dualarm_opt.schemes.screening import CHUNK, conditioning, on_threads
from dualarm_opt.schemes.screws import DEFAULT_RTOL, loop_closure, reference_twists, scale_twists


@dataclass(frozen=True)
class SchemePathCheck:
    """Validity of one scheme along a list of configurations.

    Attributes
    ----------
    scheme
        The scheme checked.
    worst_conditioning
        Smallest relative scaled singular value over all configurations.
    worst_index
        0-based index of the configuration where it occurs.
    valid_everywhere
        Whether the scheme stays valid (above ``rtol``) at every configuration.
    """

    scheme: InputScheme
    worst_conditioning: float
    worst_index: int
    valid_everywhere: bool


def check_schemes_along(
    mechanism: Mechanism,
    schemes: Iterable[InputScheme],
    configurations: ArrayLike,
    *,
    rtol: float = DEFAULT_RTOL,
) -> list[SchemePathCheck]:
    """Check schemes along configurations of ``mechanism``, shape (n, n_joints), at once."""
    qs = as_array(configurations, (-1, mechanism.n_joints), "configurations")
    if qs.shape[0] == 0:
        raise InvalidInputError("configurations: at least one configuration is needed")
    scheme_list = list(schemes)
    if not scheme_list:
        return []
    twists = reference_twists(mechanism, qs)
    k = loop_closure([twists[:, :, cols] for cols in mechanism.limb_slices])
    scaled = scale_twists(k, mechanism.characteristic_length_mm, mechanism.prismatic)
    _, sets = scheme_joint_sets(mechanism, scheme_list)
    step = max(1, CHUNK // qs.shape[0])  # at most about CHUNK blocks in memory at once
    parts = on_threads(lambda chunk: conditioning(scaled, chunk),
                       [sets[a : a + step] for a in range(0, sets.shape[0], step)])
    cond = np.concatenate(parts, axis=1)  # (n configurations, m schemes)
    worst = np.argmin(cond, axis=0)
    return [
        SchemePathCheck(s, float(cond[w, k]), int(w), bool(cond[w, k] > rtol))
        for k, (s, w) in enumerate(zip(scheme_list, worst, strict=True))
    ]
