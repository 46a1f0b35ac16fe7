"""A home found for a mechanism: every limb reaching its grasp of a platform pose.

- :mod:`~dualarm_opt.home.search`: :func:`.find_home`, the seeded search far from the
  joint limits and from singularity, for the platform pose :func:`.home_platform_pose`
  (a ``[platform]`` pose or the limbs' homes; both must agree, :func:`.check_platform_agrees`,
  and :func:`.platform_pose_source` says which is used);
- :mod:`~dualarm_opt.home.result`: what it finds (:class:`.HomeResult`, :class:`.LimbHome`);
- :mod:`~dualarm_opt.home.at_home`: a mechanism at its home (:func:`.with_home`,
  :func:`.at_found_home`).
"""

from dualarm_opt.home.at_home import at_found_home, with_home
from dualarm_opt.home.result import (
    HomeNotFoundError,
    HomeResult,
    LimbHome,
    limb_conditioning,
    limit_margins,
)
from dualarm_opt.home.search import (
    POSE_SOURCES,
    check_platform_agrees,
    find_home,
    home_platform_pose,
    platform_pose_source,
)

__all__ = [
    "POSE_SOURCES",
    "HomeNotFoundError",
    "HomeResult",
    "LimbHome",
    "at_found_home",
    "check_platform_agrees",
    "find_home",
    "home_platform_pose",
    "limb_conditioning",
    "limit_margins",
    "platform_pose_source",
    "with_home",
]
