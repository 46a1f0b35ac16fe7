"""One joint of a serial limb, as in URDF: an origin, a motion about an axis, limits, mimic.

Lengths are in mm (a URDF's metres are converted when it is read), angles in
rad. The joint's transform from its parent link to its child link is
``origin @ motion(value)``: a rotation about ``axis`` by the value for a
revolute or continuous joint, a translation along ``axis`` by it [mm] for a
prismatic one, nothing for a fixed one. A mimic joint has no variable of its
own: its value is ``multiplier * q_master + offset``. A joint may carry the
inertial of its child link (:class:`~dualarm_opt.mechanism.inertia.LinkInertia`,
in the child link's frame: the frame after ``origin @ motion(value)``).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import is_real
from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.mechanism.inertia import LinkInertia
from dualarm_opt.units import joint_unit

#: Joint kinds the model supports (URDF's ``floating`` and ``planar`` are not).
KINDS = ("revolute", "continuous", "prismatic", "fixed")


@dataclass(frozen=True)
class Mimic:
    """A joint driven by another joint of the same limb: ``multiplier * q_master + offset``.

    Attributes
    ----------
    master
        Name of the independent joint it follows.
    multiplier
        Factor on the master's value.
    offset
        Offset [rad] or [mm].
    """

    master: str
    multiplier: float = 1.0
    offset: float = 0.0


@dataclass(frozen=True, eq=False)
class Joint:
    """A joint: its kind, its origin in the parent link, its axis, limits and mimic.

    Attributes
    ----------
    name
        Joint name (unique in its limb).
    kind
        One of :data:`KINDS`.
    origin
        Homogeneous transform (4, 4) from the parent link to the joint frame,
        translation in mm.
    axis
        Unit axis (3,) in the joint frame.
    lower, upper
        Limits [rad] or [mm]; infinite for a continuous joint.
    mimic
        The master joint, when this joint follows one.
    inertia
        The inertial of the joint's child link, in the child link's frame
        (centre of mass [mm], tensor about it [kg m^2]); None: massless.
        Kinematics ignore it (:meth:`~dualarm_opt.mechanism.limb.Limb.same_chain`
        too); :meth:`~dualarm_opt.mechanism.limb.Limb.same_dynamics` compares it.
    """

    name: str
    kind: str
    origin: FloatArray
    axis: FloatArray
    lower: float = -np.inf
    upper: float = np.inf
    mimic: Mimic | None = None
    inertia: LinkInertia | None = None

    def __post_init__(self) -> None:
        """Check the kind, the transform, the axis, the limits and the inertia's type."""
        if self.kind not in KINDS:
            raise InvalidParameterError(
                f"joint {self.name!r}: type {self.kind!r} is not supported; supported: "
                f"{', '.join(KINDS)}"
            )
        origin = np.asarray(self.origin, dtype=float)
        if origin.shape != (4, 4) or not np.all(np.isfinite(origin)):
            raise InvalidParameterError(f"joint {self.name!r}: origin must be a finite 4 x 4 "
                                        "transform")
        axis = np.asarray(self.axis, dtype=float)
        norm = float(np.linalg.norm(axis)) if axis.shape == (3,) else 0.0
        if self.kind != "fixed" and not (np.isfinite(norm) and norm > 0):
            raise InvalidParameterError(f"joint {self.name!r}: axis must be 3 finite numbers, "
                                        "not all zero")
        if self.mimic is not None:
            for label in ("multiplier", "offset"):
                value = getattr(self.mimic, label)
                if not (is_real(value) and np.isfinite(value)):
                    raise InvalidParameterError(f"joint {self.name!r}: mimic {label} must be a "
                                                f"finite number, got {value!r}")
        if self.inertia is not None and not isinstance(self.inertia, LinkInertia):
            raise InvalidParameterError(f"joint {self.name!r}: inertia must be a LinkInertia or "
                                        f"None, got {type(self.inertia).__name__}")
        if self.independent and not self.lower < self.upper:
            raise InvalidParameterError(
                f"joint {self.name!r}: lower limit {self.lower} must be below upper {self.upper}"
            )
        object.__setattr__(self, "origin", _snapped(origin))
        object.__setattr__(self, "axis", axis / norm if norm > 0 else np.zeros(3))

    @property
    def independent(self) -> bool:
        """Whether the joint has a variable of its own (not fixed, not a mimic)."""
        return self.kind != "fixed" and self.mimic is None

    @property
    def unit(self) -> str:
        """The unit of the joint's value: ``"mm"`` for a prismatic joint, else ``"rad"``."""
        return joint_unit(self.kind == "prismatic")

    def transform(self, value: ca.SX) -> ca.SX:
        """Symbolic transform (4, 4) from the parent link to the child link at ``value``."""
        origin = ca.SX(ca.DM(self.origin))
        return origin if self.kind == "fixed" else origin @ self.motion(value)

    def motion(self, value: ca.SX) -> ca.SX:
        """Symbolic motion (4, 4) of the joint frame at ``value`` (identity for a fixed joint)."""
        motion = ca.SX.eye(4)
        axis = ca.DM(self.axis)
        if self.kind == "prismatic":
            motion[:3, 3] = axis * value
        elif self.kind != "fixed":
            motion[:3, :3] = rotation_about(axis, value)
        return motion


#: Rotation entries this close to 0 or +-1 are taken as exact.
SNAP_TOL = 1e-12


def _snapped(origin: FloatArray) -> FloatArray:
    """``origin`` with rotation entries within :data:`SNAP_TOL` of 0 or +-1 made exact.

    URDF's roll-pitch-yaw of multiples of pi/2 give entries such as 6e-17
    instead of 0; exact zeros and ones drop out of the symbolic products, so
    the Panda's FK, for one, has 30 % fewer operations. The pose changes
    by less than 1e-12.
    """
    out: FloatArray = np.array(origin, dtype=float)
    rotation = out[:3, :3]
    rotation[np.abs(rotation) < SNAP_TOL] = 0.0
    ones = np.abs(np.abs(rotation) - 1.0) < SNAP_TOL
    rotation[ones] = np.sign(rotation[ones])
    return out


def rotation_about(axis: ca.DM, angle: ca.SX) -> ca.SX:
    """The rotation by ``angle`` [rad] about the unit ``axis``: ``c I + s [a]x + (1 - c) a a^T``.

    Written entry by entry so that the numeric zeros and ones of the axis drop
    out: about a coordinate axis it is the elementary rotation, with exact
    ones and ``cos``/``sin`` entries and no ``1 - (1 - c)`` terms.
    """
    a = np.asarray(ca.DM(axis), dtype=float).ravel()
    c, s = ca.cos(angle), ca.sin(angle)
    cross = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    out = ca.SX.zeros(3, 3)
    for i in range(3):
        for j in range(3):
            outer = a[i] * a[j]
            if i == j and outer == 1.0:
                out[i, j] = 1.0
                continue
            entry = c if i == j else ca.SX(0)
            if cross[i, j] != 0.0:
                entry = entry + cross[i, j] * s
            if outer != 0.0:
                entry = entry + outer * (1 - c)
            out[i, j] = entry
    return out


def transform_from(xyz: FloatArray, rotation: FloatArray) -> FloatArray:
    """Homogeneous transform (4, 4) from a translation and a rotation matrix."""
    out = np.eye(4)
    out[:3, :3] = rotation
    out[:3, 3] = xyz
    return out
