"""A serial limb: a chain of joints from a base link to a tip link that holds the platform."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.mechanism.inertia import LinkInertia
from dualarm_opt.mechanism.joint import Joint, rotation_about
from dualarm_opt.mechanism.visual_source import VisualSource

#: Independent joints a limb needs to reach a full 6-D pose.
MIN_INDEPENDENT = 6
#: Most joints (of every kind: fixed and mimic joints count) a limb may have from its base
#: link to its tip link. Far above any arm or leg (the Panda has 8, the paper's arm 11 with
#: its mimic joints); a limb of 64 joints builds its CasADi functions in about 0.5 s and
#: 150 MiB. The bound refuses a runaway file (a chain of 9,999 joints) before any symbolic
#: work. The enumeration of schemes has its own bound,
#: :data:`~dualarm_opt.schemes.enumeration.MAX_PASSIVE_SETS`, which long limbs reach first.
MAX_LIMB_JOINTS = 64


def default_scores(n: int) -> tuple[int, ...]:
    """Base-proximity scores ``2 max(1, 6 - k)`` of the k-th joint from the base (1-based)."""
    return tuple(2 * max(1, 6 - k) for k in range(1, n + 1))


@dataclass(frozen=True, eq=False)
class Limb:
    """One limb of a mechanism.

    Attributes
    ----------
    name
        Limb name (unique in its mechanism).
    joints
        The joints from the base link to the tip link, in order.
    base
        Pose (4, 4) of the base link in the world frame [mm].
    grasp
        Pose (4, 4) of the tip link in the platform frame [mm].
    home
        Home values of the independent joints [rad, or mm for a prismatic
        joint]; default the middle of each joint's limits (0 for a continuous
        joint).
    scores
        Base-proximity score of each independent joint; default
        :func:`default_scores`.
    visuals
        The URDF file its joints were read from and its links there (its
        base link as ``base_link``, each joint's child link as the joint's
        name), if one: a drawing shows their meshes. A limb whose joints
        change needs another (or none).
    """

    name: str
    joints: tuple[Joint, ...]
    base: FloatArray
    grasp: FloatArray
    home: FloatArray | None = None
    scores: tuple[int, ...] | None = None
    visuals: VisualSource | None = None

    def __post_init__(self) -> None:
        """Check the size, names, mimic masters, independent joints, home and scores."""
        if len(self.joints) > MAX_LIMB_JOINTS:
            raise InvalidParameterError(
                f"limb {self.name!r} has {len(self.joints)} joints; a limb may have at most "
                f"{MAX_LIMB_JOINTS} (MAX_LIMB_JOINTS)"
            )
        names = [j.name for j in self.joints]
        if len(set(names)) != len(names):
            raise InvalidParameterError(f"limb {self.name!r}: a joint name appears twice")
        independent = {j.name for j in self.joints if j.independent}
        for joint in self.joints:
            if joint.mimic is not None and joint.mimic.master not in independent:
                raise InvalidParameterError(
                    f"limb {self.name!r}: joint {joint.name!r} mimics {joint.mimic.master!r}, "
                    "which is not an independent joint of this limb"
                )
        n = len(independent)
        if n < MIN_INDEPENDENT:
            raise InvalidParameterError(
                f"limb {self.name!r} has {n} independent joints; a limb needs at least "
                f"{MIN_INDEPENDENT} to reach a full 6-D pose"
            )
        for label in ("base", "grasp"):
            pose = np.asarray(getattr(self, label), dtype=float)
            if pose.shape != (4, 4) or not np.all(np.isfinite(pose)):
                raise InvalidParameterError(f"limb {self.name!r}: {label} must be a finite 4 x 4 "
                                            "transform")
            object.__setattr__(self, label, pose)
        lower, upper = self.lower_limits, self.upper_limits
        finite = np.isfinite(lower) & np.isfinite(upper)  # a continuous joint's home is 0
        middle = np.zeros(n)
        middle[finite] = (lower[finite] + upper[finite]) / 2
        home = middle if self.home is None else np.asarray(self.home, dtype=float)
        if home.shape != (n,) or np.any(home < lower) or np.any(home > upper):
            raise InvalidParameterError(
                f"limb {self.name!r}: home needs {n} values within the joint limits"
            )
        scores = default_scores(n) if self.scores is None else tuple(self.scores)
        if len(scores) != n:
            raise InvalidParameterError(f"limb {self.name!r}: scores needs {n} values")
        object.__setattr__(self, "home", home)
        object.__setattr__(self, "scores", scores)
        own = {"base_link", *names}
        if self.visuals is not None and not (self.visuals.links is not None and all(
                name in own for _, name in self.visuals.links)):
            raise InvalidParameterError(f"limb {self.name!r}: visuals must list the URDF's links "
                                        "as base_link or the limb's joint names")

    @property
    def independent_joints(self) -> tuple[Joint, ...]:
        """The joints with a variable of their own, from the base."""
        return tuple(j for j in self.joints if j.independent)

    @property
    def n_independent(self) -> int:
        """Number of independent joint variables."""
        return len(self.independent_joints)

    @property
    def lower_limits(self) -> FloatArray:
        """Lower limits of the independent joints [rad] or [mm]."""
        return np.array([j.lower for j in self.independent_joints])

    @property
    def upper_limits(self) -> FloatArray:
        """Upper limits of the independent joints [rad] or [mm]."""
        return np.array([j.upper for j in self.independent_joints])

    @property
    def prismatic(self) -> np.ndarray[Any, np.dtype[np.bool_]]:
        """Per independent joint, whether it is prismatic (its values in mm, not rad)."""
        return np.array([j.kind == "prismatic" for j in self.independent_joints], dtype=bool)

    @property
    def joint_units(self) -> tuple[str, ...]:
        """Per independent joint, the unit of its value: ``"rad"``, or ``"mm"`` if prismatic."""
        return tuple(j.unit for j in self.independent_joints)

    @property
    def reach_mm(self) -> float:
        """A bound on the limb's reach [mm]: its joint offsets plus its prismatic strokes."""
        offsets = sum(float(np.linalg.norm(j.origin[:3, 3])) for j in self.joints)
        strokes = sum(max(abs(j.lower), abs(j.upper)) for j in self.joints
                      if j.kind == "prismatic")
        return offsets + float(strokes)

    @property
    def has_inertia(self) -> bool:
        """Whether any link of the limb has a mass or a rotational inertia (``Joint.inertia``)."""
        return any(_massive(j.inertia) is not None for j in self.joints)

    @property
    def total_mass_kg(self) -> float:
        """The summed mass of the limb's links, its base link aside [kg] (0 when massless)."""
        return float(sum(j.inertia.mass_kg for j in self.joints if j.inertia is not None))

    def same_chain(self, other: Limb) -> bool:
        """Whether ``other`` has the same joints (kinds, origins, axes, limits, mimics).

        Such limbs differ only in their base and grasp poses, so one IK solver
        in the limb's base frame serves them all. Kinematics only: the links'
        inertias are not compared (two limbs that differ only in their masses
        have the same chain); anything that depends on the masses compares
        limbs with :meth:`same_dynamics`.
        """
        return len(self.joints) == len(other.joints) and all(
            a.name == b.name and a.kind == b.kind and a.lower == b.lower and a.upper == b.upper
            and a.mimic == b.mimic and np.array_equal(a.origin, b.origin)
            and np.array_equal(a.axis, b.axis)
            for a, b in zip(self.joints, other.joints, strict=True))

    def same_dynamics(self, other: Limb) -> bool:
        """Whether ``other`` has the same chain (:meth:`same_chain`) and the same link inertias.

        A massless link compares equal however it is given (no inertial, or
        one of zero mass and zero tensor, as some URDFs write it). Two such
        limbs have the same equations of motion in their base frames
        (gravity there depends on each base's pose in the world); a cache of
        dynamics keys on this, not on :meth:`same_chain`.
        """
        return self.same_chain(other) and all(
            _massive(a.inertia) == _massive(b.inertia)
            for a, b in zip(self.joints, other.joints, strict=True))

    def frames(self, q: ca.SX, *, in_world: bool = True,
               placement: LimbPlacement | None = None) -> list[ca.SX]:
        """Symbolic poses (4, 4) [mm] of the base link and of every joint's child link.

        ``q`` holds the independent joints in order; a mimic joint's value is
        ``multiplier * q_master + offset``, so derivatives flow to the master
        through the chain rule. The poses are in the world frame, or in the
        limb's base frame when ``in_world`` is False. ``placement`` replaces
        the base position and the joints' origin translations by symbolic
        ones (a design study's parameters); the rotations stay the limb's.

        Consecutive rotations about one axis, with only a translation between
        them, are merged: ``R(a, x) Trans(p) R(a, y) = Trans(R(a, x) p) R(a, x + y)``.
        A parallelogram (a revolute and a mimic of it with multiplier -1) then
        costs one translation instead of two rotations that cancel, and the
        expressions stay about as short as a hand-written closed form.
        """
        index = {j.name: k for k, j in enumerate(self.independent_joints)}
        places = placement or LimbPlacement.of(self)
        transform = _pose(self.base[:3, :3], places.base_mm) if in_world else ca.SX.eye(4)
        out = [transform]
        axis: FloatArray | None = None  # a rotation about ``axis`` by ``angle`` not yet applied
        angle: ca.SX = ca.SX(0)
        for joint, offset in zip(self.joints, places.origins_mm, strict=True):
            value = self._value(joint, q, index)
            turns = joint.kind in ("revolute", "continuous")
            if (axis is not None and turns and np.array_equal(joint.axis, axis)
                    and np.array_equal(joint.origin[:3, :3], np.eye(3))):
                shift = rotation_about(ca.DM(axis), angle) @ offset
                transform = transform @ _translation(shift)
                angle = angle + value
            else:
                if axis is not None:
                    transform = transform @ _rotation(axis, angle)
                    axis = None
                transform = transform @ _pose(joint.origin[:3, :3], offset)
                if turns:
                    axis, angle = joint.axis, value
                else:
                    transform = transform @ joint.motion(value)
            out.append(transform if axis is None else transform @ _rotation(axis, angle))
        return out

    @staticmethod
    def _value(joint: Joint, q: ca.SX, index: dict[str, int]) -> ca.SX:
        """The joint's value: its own variable, its master's through the mimic, or 0."""
        if joint.mimic is not None:
            return joint.mimic.multiplier * q[index[joint.mimic.master]] + joint.mimic.offset
        return q[index[joint.name]] if joint.independent else ca.SX(0)

    def jacobian(self, q: ca.SX, *, in_world: bool = True,
                 placement: LimbPlacement | None = None) -> tuple[ca.SX, ca.SX]:
        """Symbolic tip Jacobians: dp/dq (3 x n) [mm/rad or mm/mm] and the angular one (3 x n).

        Built from the joint frames instead of by differentiation (it is the
        same matrix; the tests check it against ``ca.jacobian`` of the tip
        pose): a revolute joint's column is ``(a x (p - o); a)`` with ``a`` its
        axis and ``o`` its origin, a prismatic joint's ``(a; 0)``, and a mimic
        joint adds ``multiplier`` times its own column to its master's. About
        half the operations of the derivative of the chain. ``placement``: see
        :meth:`frames`.
        """
        frames = self.frames(q, in_world=in_world, placement=placement)
        tip = frames[-1][:3, 3]
        index = {j.name: k for k, j in enumerate(self.independent_joints)}
        linear = [ca.SX.zeros(3, 1) for _ in index]
        angular = [ca.SX.zeros(3, 1) for _ in index]
        for joint, frame in zip(self.joints, frames[1:], strict=True):
            if joint.kind == "fixed":
                continue
            axis = frame[:3, :3] @ ca.DM(joint.axis)
            if joint.mimic is None:
                column, factor = index[joint.name], 1.0
            else:
                column, factor = index[joint.mimic.master], joint.mimic.multiplier
            if joint.kind == "prismatic":
                linear[column] += factor * axis
            else:
                linear[column] += factor * ca.cross(axis, tip - frame[:3, 3])
                angular[column] += factor * axis
        return ca.horzcat(*linear), ca.horzcat(*angular)

    def tip_pose(self, q: ca.SX, *, in_world: bool = True,
                 placement: LimbPlacement | None = None) -> tuple[ca.SX, ca.SX]:
        """Symbolic tip position (3,) [mm] and rotation (3, 3), world or base frame.

        See :meth:`frames`.
        """
        tip = self.frames(q, in_world=in_world, placement=placement)[-1]
        return tip[:3, 3], tip[:3, :3]


@dataclass(frozen=True)
class LimbPlacement:
    """A limb's base position and joint-origin translations, numeric or symbolic [mm].

    Attributes
    ----------
    base_mm
        The base link's position in the world (3, 1).
    origins_mm
        Each joint's origin translation in its parent link (3, 1), in joint order.
    """

    base_mm: ca.SX
    origins_mm: tuple[ca.SX, ...]

    @classmethod
    def of(cls, limb: Limb) -> LimbPlacement:
        """The limb's own, numeric placement."""
        return cls(ca.SX(ca.DM(limb.base[:3, 3])),
                   tuple(ca.SX(ca.DM(j.origin[:3, 3])) for j in limb.joints))


def _pose(rotation: FloatArray, position: ca.SX) -> ca.SX:
    """Symbolic homogeneous transform (4, 4) of a numeric rotation and a position [mm]."""
    out = ca.SX.eye(4)
    out[:3, :3] = ca.DM(rotation)
    out[:3, 3] = position
    return out


def _massive(inertia: LinkInertia | None) -> LinkInertia | None:
    """``inertia``, or None when the link is massless (no inertial, or a zero one)."""
    return None if inertia is None or inertia.is_zero else inertia


def _rotation(axis: FloatArray, angle: ca.SX) -> ca.SX:
    """Symbolic homogeneous rotation (4, 4) by ``angle`` [rad] about the unit ``axis``."""
    out = ca.SX.eye(4)
    out[:3, :3] = rotation_about(ca.DM(axis), angle)
    return out


def _translation(shift: ca.SX) -> ca.SX:
    """Symbolic homogeneous translation (4, 4) by ``shift`` [mm]."""
    out = ca.SX.eye(4)
    out[:3, 3] = shift
    return out
