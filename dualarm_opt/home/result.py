"""What a home search finds: each limb's configuration and figures, and the whole home."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.exceptions import DualArmOptError
from dualarm_opt.mechanism.limb_model import LimbModel
from dualarm_opt.schemes import scale_twists


class HomeNotFoundError(DualArmOptError):
    """No home configuration can be found: no platform pose, or a limb cannot reach it."""


@dataclass(frozen=True)
class LimbHome:
    """One limb's home configuration and its figures.

    Attributes
    ----------
    name
        The limb's name.
    q
        Its independent joints [rad] or [mm].
    limit_margins
        Per joint, the distance to the nearer limit as a fraction of the
        joint's range (0 at a limit, 0.5 mid-range; 0.5 for a continuous joint).
    position_error_mm
        Distance of the tip from its target [mm].
    orientation_error_rad
        Angle between the tip's rotation and its target [rad].
    conditioning
        Smallest over largest singular value of the limb's scaled Jacobian at
        the platform centre (see the module docstring).
    objective
        The value of the objective the search minimised.
    """

    name: str
    q: FloatArray
    limit_margins: FloatArray
    position_error_mm: float
    orientation_error_rad: float
    conditioning: float
    objective: float

    @property
    def min_limit_margin(self) -> float:
        """The smallest of :attr:`limit_margins`."""
        return float(self.limit_margins.min())


@dataclass(frozen=True)
class HomeResult:
    """A home configuration found for a mechanism at a platform pose.

    Attributes
    ----------
    q
        Every limb's joints, limb after limb [rad] or [mm].
    platform_centre_mm
        The platform pose searched for: centre (3,) [mm] ...
    platform_rotation
        ... and rotation (3, 3), world frame.
    limbs
        Each limb's home and figures.
    closure_error_mm
        Largest distance between the platform centre a limb implies (its
        world forward kinematics times its grasp inverse) and the one
        searched for [mm].
    closure_error_rad
        Largest angle between the platform rotations they imply and the one
        searched for [rad].
    seed
        The seed of the search.
    pose_source
        Where the platform pose comes from: ``"platform"`` (the
        ``[platform]`` table), ``"limb_homes"`` (the pose the limbs' homes
        hold the platform at) or ``"platform_and_limb_homes"`` (both, in
        agreement; see :data:`~dualarm_opt.home.search.POSE_SOURCES`).
    """

    q: FloatArray
    platform_centre_mm: FloatArray
    platform_rotation: FloatArray
    limbs: tuple[LimbHome, ...]
    closure_error_mm: float
    closure_error_rad: float
    seed: int
    pose_source: str

    @property
    def min_limit_margin(self) -> float:
        """The smallest limit margin over every joint (fraction of its range)."""
        return min(limb.min_limit_margin for limb in self.limbs)

    @property
    def conditioning(self) -> float:
        """The worst limb's conditioning."""
        return min(limb.conditioning for limb in self.limbs)

    def as_json(self) -> dict[str, Any]:
        """``{"q": [...], "closure_error_mm", "closure_error_rad", "min_limit_margin", ...}``."""
        return {"q": self.q.tolist(), "closure_error_mm": self.closure_error_mm,
                "closure_error_rad": self.closure_error_rad,
                "min_limit_margin": self.min_limit_margin, "conditioning": self.conditioning,
                "platform_centre_mm": self.platform_centre_mm.tolist(),
                "platform_rotation": self.platform_rotation.tolist(), "seed": self.seed,
                "platform_pose_from": self.pose_source,
                "limbs": {limb.name: {"q": limb.q.tolist(),
                                      "limit_margins": limb.limit_margins.tolist(),
                                      "min_limit_margin": limb.min_limit_margin,
                                      "position_error_mm": limb.position_error_mm,
                                      "orientation_error_rad": limb.orientation_error_rad,
                                      "conditioning": limb.conditioning}
                          for limb in self.limbs}}


def limit_margins(q: FloatArray, lower: FloatArray, upper: FloatArray) -> FloatArray:
    """Per joint, the distance to the nearer limit over the range (0.5 when unlimited).

    Examples
    --------
    >>> limit_margins(np.array([0.0, 0.9]), np.array([-1.0, -1.0]), np.array([1.0, 1.0]))
    array([0.5 , 0.05])
    """
    finite = np.isfinite(lower) & np.isfinite(upper)
    span = np.where(finite, upper - lower, 1.0)
    nearer = np.minimum(q - np.where(finite, lower, 0.0), np.where(finite, upper, 0.0) - q)
    return np.asarray(np.where(finite, nearer / span, 0.5))


def limb_conditioning(
    model: LimbModel, q: FloatArray, centre_mm: FloatArray
) -> float:
    """Smallest over largest singular value of the limb's scaled Jacobian at ``centre_mm``.

    ``centre_mm`` is the platform centre in the limb's base frame; the
    Jacobian's columns are the joints' tip twists about it, scaled by
    :func:`~dualarm_opt.schemes.screws.scale_twists` with the mechanism's
    characteristic length.
    """
    p, _ = model.arm_fk(q)
    jp, jw = (np.asarray(m) for m in model.jacobian_function(q))
    twists = np.vstack([jw, jp + np.cross(jw.T, centre_mm - p).T])
    scaled = scale_twists(twists, model.characteristic_length_mm, model.prismatic)
    s = np.linalg.svd(scaled, compute_uv=False)
    return float(s[-1] / s[0]) if s[0] > 0 else 0.0

