"""A closed-loop mechanism as a kinematic tree plus loop closures, built once in CasADi.

The links form one tree rooted at the fixed base; each joint moves its child
link (:class:`~dualarm_opt.mechanism.urdf.TreeJoint`). A loop closure
(:class:`LoopClosure`) holds two frames together: ``6d`` their placements,
``3d`` their origins only (a ball joint between them). An optional output
frame is what the mechanism moves (a foot, an effector, a platform).

The independent joints (neither fixed nor a mimic) are numbered depth first
from the root, each link's children in file order, as Pinocchio numbers a
URDF's joints; they are grouped by the root's branches (a leg, an arm), each
group's joints consecutive. From this data alone the mechanism builds,
symbolically: every named frame's pose, its Jacobian in twist form
``(omega; v)`` with ``v`` the velocity of the frame's origin [mm/rad or
mm/mm], and the closure residual whose zeros are the closed configurations.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Literal

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.exceptions import InvalidParameterError, UnknownNameError
from dualarm_opt.kinematics import twist_scaling
from dualarm_opt.kinematics.pose_problem import log_jacobian_inverse, rotation_vector
from dualarm_opt.mechanism.joint import Joint
from dualarm_opt.mechanism.limb import default_scores
from dualarm_opt.mechanism.urdf import TreeJoint

#: The kinds of loop closure: a placement (6 constraints) or a position (3).
LOOP_KINDS = ("6d", "3d")


@dataclass(frozen=True)
class LoopClosure:
    """Two frames of the tree held together.

    Attributes
    ----------
    frame_a, frame_b
        The frames' names (links, joints or named frames of the tree).
    kind
        ``"6d"``: the placements coincide; ``"3d"``: the origins coincide.
    """

    frame_a: str
    frame_b: str
    kind: Literal["6d", "3d"] = "6d"

    def __post_init__(self) -> None:
        """Check the kind and that the two frames differ."""
        if self.kind not in LOOP_KINDS:
            raise InvalidParameterError(f"loop {self.frame_a!r}-{self.frame_b!r}: type "
                                        f"{self.kind!r} is not one of {', '.join(LOOP_KINDS)}")
        if self.frame_a == self.frame_b:
            raise InvalidParameterError(f"loop {self.frame_a!r}: a loop holds two different "
                                        "frames together")

    @property
    def n_rows(self) -> int:
        """Constraints of the closure: 6 or 3."""
        return 6 if self.kind == "6d" else 3

    @property
    def name(self) -> str:
        """``"A-B"``, the frames it holds together."""
        return f"{self.frame_a}-{self.frame_b}"


@dataclass(frozen=True)
class TreeFrame:
    """A named frame fixed to a link: ``link``'s frame composed with ``offset``.

    Attributes
    ----------
    link
        The link it is fixed to.
    offset
        Its pose (4, 4) in the link frame [mm].
    """

    link: str
    offset: FloatArray = field(default_factory=lambda: np.eye(4))


class TreeMechanism:
    """A kinematic tree with loop closures and an optional output frame.

    Parameters
    ----------
    name
        Mechanism name.
    root
        The root link (fixed base).
    joints
        Every joint, parents before children (:func:`~dualarm_opt.mechanism.urdf.urdf_tree`).
    loops
        The loop closures.
    output_frames
        The frames the mechanism moves (a foot, or both feet of a biped), if any.
    motors
        The independent joints its designers actuate (names), if known.
    actuatable
        The joints a motor may go on (names); default every independent joint.
    frames
        Named frames besides the links (their own frames) and the joints
        (their child links' frames).
    scores
        A weight per independent joint; default the base-proximity scores of
        each joint's depth (independent joints from the root to it).
    length_mm
        The characteristic length of the rank tests [mm]; default the longest
        sum of joint offsets from the root to a leaf.
    configurations
        Named configurations, each a value per independent joint [rad or mm].
    """

    def __init__(self, name: str, root: str, joints: Sequence[TreeJoint],
                 loops: Sequence[LoopClosure], *, output_frames: Sequence[str] = (),
                 motors: Sequence[str] = (), actuatable: Sequence[str] | None = None,
                 frames: Mapping[str, TreeFrame] | None = None,
                 scores: Sequence[float] | None = None, length_mm: float | None = None,
                 configurations: Mapping[str, ArrayLike] | None = None) -> None:
        self.name = name
        self.root = root
        self.tree_joints = tuple(joints)
        self.loops = tuple(loops)
        self.output_frames = tuple(output_frames)
        self._links = {root: -1, **{tj.child: k for k, tj in enumerate(self.tree_joints)}}
        self.frames = self._frames(frames or {})
        for frame in [f for loop in self.loops for f in (loop.frame_a, loop.frame_b)] + list(
                self.output_frames):
            self.frame(frame)
        names = [j.name for j in self.joints]
        self.motors = self.joint_indices(motors, "motors")
        self.actuatable = tuple(range(len(names))) if actuatable is None else (
            self.joint_indices(actuatable, "actuatable"))
        self._scores = self._checked_scores(scores)
        self._length_mm = length_mm
        self.configurations = {"home": self.home_configuration}
        for key, q in (configurations or {}).items():
            self.configurations[key] = as_array(q, (self.n_joints,), f"configuration {key!r}")
        self._build()

    # ------------------------------------------------------------- layout
    def _frames(self, extra: Mapping[str, TreeFrame]) -> dict[str, TreeFrame]:
        """Every named frame: the links', the joints' (their child links) and ``extra``."""
        out = {link: TreeFrame(link) for link in self._links}
        out.update({tj.joint.name: TreeFrame(tj.child) for tj in self.tree_joints})
        for key, frame in extra.items():
            if frame.link not in self._links:
                raise InvalidParameterError(f"frame {key!r}: link {frame.link!r} is not a link "
                                            f"of {self.name!r}")
            out[key] = frame
        return out

    @property
    def output_frame(self) -> str | None:
        """The output frames' names joined by ``+`` (``foot_frame+foot_left_frame``), or None."""
        return "+".join(self.output_frames) or None

    def frame(self, name: str) -> TreeFrame:
        """The frame ``name``; an unknown one is an error naming the mechanism."""
        if name not in self.frames:
            raise UnknownNameError(f"frame of {self.name!r}", name, sorted(self.frames)[:12])
        return self.frames[name]

    @cached_property
    def joints(self) -> tuple[Joint, ...]:
        """The independent joints, in order."""
        return tuple(tj.joint for tj in self.tree_joints if tj.joint.independent)

    @property
    def n_joints(self) -> int:
        """Number of independent joints."""
        return len(self.joints)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The independent joints' names."""
        return tuple(j.name for j in self.joints)

    def joint_indices(self, names: Sequence[str], what: str) -> tuple[int, ...]:
        """0-based positions of the independent joints ``names``; others are an error."""
        index = {n: k for k, n in enumerate(self.joint_names)}
        missing = [n for n in names if n not in index]
        if missing:
            raise InvalidParameterError(f"{what}: {missing[0]!r} is not an independent joint of "
                                        f"{self.name!r}", parameter=what)
        return tuple(sorted({index[n] for n in names}))

    @cached_property
    def groups(self) -> tuple[str, ...]:
        """The name of each independent joint's group: the root's branch it lies on."""
        branch: dict[str, str] = {self.root: ""}
        out = []
        for tj in self.tree_joints:
            top = branch[tj.parent] or tj.joint.name
            branch[tj.child] = top
            if tj.joint.independent:
                out.append(top)
        return tuple(out)

    @property
    def group_sizes(self) -> tuple[int, ...]:
        """Independent joints per group, in order (each group's joints are consecutive)."""
        names = list(dict.fromkeys(self.groups))
        return tuple(self.groups.count(n) for n in names)

    @cached_property
    def depths(self) -> tuple[int, ...]:
        """Each independent joint's depth: independent joints from the root to it, itself too."""
        depth: dict[str, int] = {self.root: 0}
        out = []
        for tj in self.tree_joints:
            depth[tj.child] = depth[tj.parent] + int(tj.joint.independent)
            if tj.joint.independent:
                out.append(depth[tj.child])
        return tuple(out)

    def _checked_scores(self, scores: Sequence[float] | None) -> tuple[float, ...]:
        if scores is None:
            table = default_scores(max(self.depths, default=0))
            return tuple(float(table[d - 1]) for d in self.depths)
        values = tuple(float(s) for s in scores)
        if len(values) != self.n_joints or not all(np.isfinite(values)):
            raise InvalidParameterError(f"scores of {self.name!r}: {self.n_joints} finite "
                                        "numbers are needed, one per independent joint")
        return values

    @property
    def joint_scores(self) -> tuple[float, ...]:
        """The weight of every independent joint (default: its base-proximity score)."""
        return self._scores

    @property
    def lower_limits(self) -> FloatArray:
        """Lower limits [rad, or mm for a prismatic joint]; -inf without one."""
        return np.array([j.lower for j in self.joints])

    @property
    def upper_limits(self) -> FloatArray:
        """Upper limits [rad, or mm for a prismatic joint]; inf without one."""
        return np.array([j.upper for j in self.joints])

    @property
    def prismatic(self) -> np.ndarray[Any, np.dtype[np.bool_]]:
        """Per independent joint, whether it is prismatic."""
        return np.array([j.kind == "prismatic" for j in self.joints], dtype=bool)

    @property
    def joint_units(self) -> tuple[str, ...]:
        """Per independent joint, the unit of its value: ``"rad"`` or ``"mm"``."""
        return tuple(j.unit for j in self.joints)

    @property
    def home_configuration(self) -> FloatArray:
        """The file's pose: every joint at 0, moved into its limits where 0 lies outside."""
        return np.clip(np.zeros(self.n_joints), self.lower_limits, self.upper_limits)

    @cached_property
    def characteristic_length_mm(self) -> float:
        """The rank tests' length [mm]: the given one, else the longest root-to-leaf offsets."""
        if self._length_mm is not None:
            return float(self._length_mm)
        reach: dict[str, float] = {self.root: 0.0}
        for tj in self.tree_joints:
            reach[tj.child] = reach[tj.parent] + float(np.linalg.norm(tj.joint.origin[:3, 3]))
        return max(max(reach.values()), 1.0)

    @property
    def n_closure_rows(self) -> int:
        """Rows of the closure: 6 per ``6d`` loop, 3 per ``3d`` loop."""
        return sum(loop.n_rows for loop in self.loops)

    # -------------------------------------------------------------- build
    def _link_poses(self, q: ca.SX) -> dict[str, ca.SX]:
        """Symbolic pose (4, 4) [mm] of every link in the root frame."""
        index = {j.name: k for k, j in enumerate(self.joints)}
        poses: dict[str, ca.SX] = {self.root: ca.SX.eye(4)}
        for tj in self.tree_joints:
            joint = tj.joint
            if joint.mimic is not None:
                value = joint.mimic.multiplier * q[index[joint.mimic.master]] + joint.mimic.offset
            else:
                value = q[index[joint.name]] if joint.independent else ca.SX(0)
            poses[tj.child] = poses[tj.parent] @ joint.transform(value)
        return poses

    def _frame_jacobian(self, frame: TreeFrame, poses: dict[str, ca.SX]) -> ca.SX:
        """Symbolic twist Jacobian (6 x n) of a frame: ``(omega; v)`` of its origin."""
        index = {j.name: k for k, j in enumerate(self.joints)}
        point = (poses[frame.link] @ ca.DM(frame.offset))[:3, 3]
        columns = [ca.SX.zeros(6, 1) for _ in range(self.n_joints)]
        link = frame.link
        while link != self.root:
            tj = self.tree_joints[self._links[link]]
            joint, child = tj.joint, poses[tj.child]
            link = tj.parent
            if joint.kind == "fixed":
                continue
            axis = child[:3, :3] @ ca.DM(joint.axis)
            column, factor = ((index[joint.name], 1.0) if joint.mimic is None
                              else (index[joint.mimic.master], joint.mimic.multiplier))
            if joint.kind == "prismatic":
                columns[column] += factor * ca.vertcat(ca.SX.zeros(3, 1), axis)
            else:
                columns[column] += factor * ca.vertcat(axis,
                                                       ca.cross(axis, point - child[:3, 3]))
        return ca.horzcat(*columns)

    def _build(self) -> None:
        q = ca.SX.sym("q", self.n_joints)
        poses = self._link_poses(q)
        named = [self.frame(n) for n in self.kinematic_frames]
        placements = [poses[f.link] @ ca.DM(f.offset) for f in named]
        jacobians = [self._frame_jacobian(f, poses) for f in named]
        #: q -> the pose (4, 4) [mm] of every frame of a loop or the output, in order.
        self.frame_poses_function = ca.Function("frame_poses", [q], placements)
        #: q -> the twist Jacobian (6 x n) of each of those frames.
        self.frame_jacobians_function = ca.Function("frame_jacobians", [q], jacobians)
        #: q -> the scaled closure residual and its Jacobian (:meth:`closure_residual`).
        self.closure_residual_function = ca.Function(
            "closure_residual", [q], list(self._closure_residual(placements, jacobians)))
        #: q -> every link's pose (4, 4) [mm], the root first, then each joint's child.
        self.link_poses_function = ca.Function(
            "link_poses", [q], [poses[self.root]] + [poses[tj.child] for tj in self.tree_joints])

    @cached_property
    def kinematic_frames(self) -> tuple[str, ...]:
        """The frames the functions evaluate, in their order: loop frames, then the outputs."""
        names = [f for loop in self.loops for f in (loop.frame_a, loop.frame_b)]
        names += self.output_frames
        return tuple(dict.fromkeys(names))

    def _closure_residual(self, placements: Sequence[ca.SX],
                          jacobians: Sequence[ca.SX]) -> tuple[ca.SX, ca.SX]:
        """The residual and its Jacobian (in the joints' own units) of every loop, symbolic.

        The Jacobian is assembled from the frames' twist Jacobians, not by
        differentiation: the rotation vector's norm has no derivative at 0,
        where every closed loop sits.
        """
        where = {n: k for k, n in enumerate(self.kinematic_frames)}
        length = self.characteristic_length_mm
        values, rows = [], []
        for loop in self.loops:
            a, b = (where[loop.frame_a], where[loop.frame_b])
            pa, pb = placements[a], placements[b]
            relative = jacobians[a] - jacobians[b]
            values.append((pa[:3, 3] - pb[:3, 3]) / length)
            rows.append(relative[3:, :] / length)
            if loop.kind == "6d":
                phi = rotation_vector(pb[:3, :3].T @ pa[:3, :3])
                values.append(phi)
                rows.append(log_jacobian_inverse(phi) @ pb[:3, :3].T @ relative[:3, :])
        if not values:
            return ca.SX.zeros(0, 1), ca.SX.zeros(0, self.n_joints)
        return ca.vertcat(*values), ca.vertcat(*rows)

    # ------------------------------------------------------------ numeric
    def check_configuration(self, q: ArrayLike, name: str = "q") -> FloatArray:
        """Validate a value per independent joint and return them as an array."""
        return as_array(q, (self.n_joints,), name)

    def frame_pose(self, name: str, q: ArrayLike) -> FloatArray:
        """The pose (4, 4) [mm] of the frame ``name`` in the root frame at ``q``."""
        frame = self.frame(name)
        poses = self.link_poses(q)
        return np.asarray(poses[self._links[frame.link] + 1] @ frame.offset)

    def loop_frame_poses(self, q: ArrayLike) -> dict[str, FloatArray]:
        """The pose (4, 4) [mm] of every loop frame and of the output frame, by name."""
        given = self.frame_poses_function(self.check_configuration(q))
        out = [given] if isinstance(given, ca.DM) else given
        return {n: np.asarray(p) for n, p in zip(self.kinematic_frames, out, strict=True)}

    def link_poses(self, q: ArrayLike) -> FloatArray:
        """Every link's pose (m + 1, 4, 4) [mm]: the root's, then each joint's child link's."""
        out = self.link_poses_function(self.check_configuration(q))
        return np.array([np.asarray(p) for p in out])

    def closure_residual(self, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The scaled closure residual (rows,) and its Jacobian (rows, n) at ``q``.

        Per loop, the offset of frame a's origin from frame b's over L, and
        for a ``6d`` loop the rotation vector of ``R_b^T R_a``: zero exactly
        at the closed configurations, never at a half turn. The Jacobian is
        per unit of each joint's value (rad, or mm).
        """
        value, jacobian = self.closure_residual_function(self.check_configuration(q))
        return np.asarray(value).ravel(), np.asarray(jacobian)

    def _jacobians(self, q: ArrayLike) -> dict[str, FloatArray]:
        given = self.frame_jacobians_function(self.check_configuration(q))
        out = [given] if isinstance(given, ca.DM) else given
        return {n: np.asarray(j) for n, j in zip(self.kinematic_frames, out, strict=True)}

    def _relative_twists(self, q: ArrayLike) -> list[FloatArray]:
        """Per loop, frame a's twist Jacobian less frame b's, both about frame a's origin."""
        jac = self._jacobians(q)
        poses = self.loop_frame_poses(q)
        out = []
        for loop in self.loops:
            b = jac[loop.frame_b].copy()
            arm = poses[loop.frame_a][:3, 3] - poses[loop.frame_b][:3, 3]
            b[3:] += np.cross(b[:3].T, arm).T  # v at a's origin: v_b + omega_b x (p_a - p_b)
            out.append(jac[loop.frame_a] - b)
        return out

    def _closure_rows(self, twists: list[FloatArray]) -> FloatArray:
        blocks = [t if loop.kind == "6d" else t[3:] for loop, t in zip(self.loops, twists,
                                                                         strict=True)]
        return np.vstack(blocks) if blocks else np.zeros((0, self.n_joints))

    def closure_matrix(self, q: ArrayLike) -> FloatArray:
        """The closure matrix K (rows, n) with ``K qdot = 0`` at a closed ``q``, twist form.

        A ``6d`` loop's rows are the relative twist ``(omega_a - omega_b;
        v_a - v_b)`` of its frames [rad/rad; mm/rad or per mm], a ``3d``
        loop's the relative velocity of their origins, both taken at frame
        a's origin (where frame b's is too when the loop is closed; for a
        limbs-and-platform tree, the platform point limb 1 implies, as the
        enumeration takes its twists). Unscaled.
        """
        return self._closure_rows(self._relative_twists(q))

    def scaled_closure_matrix(self, q: ArrayLike) -> FloatArray:
        """K made dimensionless by the characteristic length: the matrix of every rank test."""
        scaling = twist_scaling(self.characteristic_length_mm, self.prismatic)
        return self._closure_rows([np.asarray(scaling.scale(t))
                                   for t in self._relative_twists(q)])

    def scaled_output_jacobian(self, q: ArrayLike) -> FloatArray | None:
        """The output frames' twist Jacobians (6 per frame, n), dimensionless; None without one."""
        if not self.output_frames:
            return None
        scaling = twist_scaling(self.characteristic_length_mm, self.prismatic)
        jac = self._jacobians(q)
        return np.vstack([np.asarray(scaling.scale(jac[f])) for f in self.output_frames])

