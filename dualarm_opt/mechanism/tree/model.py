"""A closed-loop mechanism as a kinematic tree plus loop closures, built once in CasADi.

The links form one tree rooted at the fixed base; each joint moves its child
link (:class:`~dualarm_opt.mechanism.urdf.TreeJoint`). A loop closure
(:class:`~dualarm_opt.mechanism.tree.parts.LoopClosure`) holds two frames
together: ``6d`` their placements, ``3d`` their origins only (a ball joint
between them). An optional output
frame is what the mechanism moves (a foot, an effector, a platform).

The independent joints (neither fixed nor a mimic) are numbered depth first
from the root, each link's children in file order, as Pinocchio numbers a
URDF's joints; they are grouped by the branches from the base (a leg, an
arm), each group's joints consecutive. From this data alone the mechanism builds,
symbolically: every named frame's pose, its Jacobian in twist form
``(omega; v)`` with ``v`` the velocity of the frame's origin [mm/rad or
mm/mm], and the closure residual whose zeros are the closed configurations.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from functools import cached_property
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.exceptions import InvalidParameterError, UnknownNameError
from dualarm_opt.kinematics import twist_scaling
from dualarm_opt.mechanism.joint import Joint
from dualarm_opt.mechanism.limb import default_scores
from dualarm_opt.mechanism.tree.parts import LoopClosure, TreeFrame
from dualarm_opt.mechanism.tree.symbolic import closure_residual, frame_jacobian, link_poses
from dualarm_opt.mechanism.urdf import TreeJoint
from dualarm_opt.mechanism.visual_source import VisualSource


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
    visuals
        The URDF files its links were read from, if any (a drawing shows their
        meshes).
    """

    def __init__(self, name: str, root: str, joints: Sequence[TreeJoint],
                 loops: Sequence[LoopClosure], *, output_frames: Sequence[str] = (),
                 motors: Sequence[str] = (), actuatable: Sequence[str] | None = None,
                 frames: Mapping[str, TreeFrame] | None = None,
                 scores: Sequence[float] | None = None, length_mm: float | None = None,
                 configurations: Mapping[str, ArrayLike] | None = None,
                 visuals: Sequence[VisualSource] = ()) -> None:
        self.name = name
        self.visuals = tuple(visuals)
        self.root = root
        self.tree_joints = tuple(joints)
        self.loops = tuple(loops)
        self.output_frames = tuple(output_frames)
        #: Every link's joint, by name: its parent joint's position in ``tree_joints``
        #: (-1 for the root).
        self.link_index = {root: -1, **{tj.child: k for k, tj in enumerate(self.tree_joints)}}
        self.frames = self._frames(frames or {})
        for frame in [f for loop in self.loops for f in (loop.frame_a, loop.frame_b)] + list(
                self.output_frames):
            self.frame(frame)
        self._check_mimics()
        self.motors = self.joint_indices(motors, "motors")
        self.actuatable = tuple(range(self.n_joints)) if actuatable is None else (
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
        out = {link: TreeFrame(link) for link in self.link_index}
        out.update({tj.joint.name: TreeFrame(tj.child) for tj in self.tree_joints})
        for key, frame in extra.items():
            if frame.link not in self.link_index:
                raise InvalidParameterError(f"frame {key!r}: link {frame.link!r} is not a link "
                                            f"of {self.name!r}")
            out[key] = frame
        return out

    @property
    def output_frame(self) -> str | None:
        """The output frames' names joined by ``+`` (``foot_frame+foot_left_frame``), or None."""
        return "+".join(self.output_frames) or None

    def _check_mimics(self) -> None:
        """Every mimic joint follows another, independent joint of the tree."""
        independent = {j.name for j in self.joints}
        for tj in self.tree_joints:
            mimic = tj.joint.mimic
            if mimic is not None and (mimic.master not in independent
                                      or mimic.master == tj.joint.name):
                raise InvalidParameterError(
                    f"{self.name}: joint {tj.joint.name!r} mimics {mimic.master!r}, which is "
                    "not an independent joint of the tree (a mimic joint follows another, "
                    "independent joint: not fixed, not a mimic, not re-typed)")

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

    def with_motors(self, motors: Sequence[int]) -> TreeMechanism:
        """The same tree with the designers' motors on the joints ``motors`` (0-based).

        Everything built is shared (the kinematics do not depend on the motors).
        """
        chosen = tuple(sorted({int(j) for j in motors}))
        if any(not 0 <= j < self.n_joints for j in chosen):
            raise InvalidParameterError(f"motors: joints are 0-{self.n_joints - 1}, got "
                                        f"{list(chosen)}", parameter="motors")
        out = copy.copy(self)
        out.motors = chosen
        return out

    def joint_indices(self, names: Sequence[str], what: str) -> tuple[int, ...]:
        """0-based positions of the independent joints ``names``; others are an error."""
        index = {n: k for k, n in enumerate(self.joint_names)}
        missing = [n for n in names if n not in index]
        if missing:
            raise InvalidParameterError(f"{what}: {missing[0]!r} is not an independent joint of "
                                        f"{self.name!r}", parameter=what)
        return tuple(sorted({index[n] for n in names}))

    @cached_property
    def base_link(self) -> str:
        """The link the branches leave from: the root, or the end of its chain of fixed joints."""
        children: dict[str, list[TreeJoint]] = {}
        for tj in self.tree_joints:
            children.setdefault(tj.parent, []).append(tj)
        link = self.root
        while len(children.get(link, [])) == 1 and children[link][0].joint.kind == "fixed":
            link = children[link][0].child
        return link

    @cached_property
    def groups(self) -> tuple[str, ...]:
        """The name of each independent joint's group: the branch from :attr:`base_link` it is on.

        A fixed joint between the root and where the tree branches (a world
        link above the base) does not change the groups.
        """
        branch: dict[str, str] = {self.base_link: ""}
        out = []
        for tj in self.tree_joints:
            if tj.parent not in branch:
                continue  # the fixed chain above the base link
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
        """The rank tests' length [mm]: the given one, else the tree's size at its file's pose.

        The size is the largest distance between two links' origins at
        :attr:`home_configuration` (1 mm at least), the links of the fixed chain
        above :attr:`base_link` aside: it does not depend on where the robot
        stands in the world, on the order of the joints nor on the unit.
        """
        if self._length_mm is not None:
            return float(self._length_mm)
        above, link = set(), self.base_link
        while link != self.root:
            link = self.tree_joints[self.link_index[link]].parent
            above.add(link)
        keep = [k for k, name in enumerate([self.root, *(tj.child for tj in self.tree_joints)])
                if name not in above]
        origins = self._numeric_link_poses(self.home_configuration)[keep, :3, 3]
        spread = origins[:, None, :] - origins[None, :, :]
        return max(float(np.sqrt(np.max(np.sum(spread * spread, axis=2)))), 1.0)

    @property
    def n_closure_rows(self) -> int:
        """Rows of the closure: 6 per ``6d`` loop, 3 per ``3d`` loop."""
        return sum(loop.n_rows for loop in self.loops)

    # -------------------------------------------------------------- build
    def _build(self) -> None:
        q = ca.SX.sym("q", self.n_joints)
        poses = link_poses(self, q)
        #: q -> every link's pose (4, 4) [mm], the root first, then each joint's child.
        self.link_poses_function = ca.Function(
            "link_poses", [q], [poses[self.root]] + [poses[tj.child] for tj in self.tree_joints])
        named = [self.frame(n) for n in self.kinematic_frames]
        placements = [poses[f.link] @ ca.DM(f.offset) for f in named]
        jacobians = [frame_jacobian(self, f, poses) for f in named]
        #: q -> the pose (4, 4) [mm] of every frame of a loop or the output, in order.
        self.frame_poses_function = ca.Function("frame_poses", [q], placements)
        #: q -> the twist Jacobian (6 x n) of each of those frames.
        self.frame_jacobians_function = ca.Function("frame_jacobians", [q], jacobians)
        #: q -> the scaled closure residual and its Jacobian (:meth:`closure_residual`).
        self.closure_residual_function = ca.Function(
            "closure_residual", [q], list(closure_residual(self, placements, jacobians)))

    @cached_property
    def kinematic_frames(self) -> tuple[str, ...]:
        """The frames the functions evaluate, in their order: loop frames, then the outputs."""
        names = [f for loop in self.loops for f in (loop.frame_a, loop.frame_b)]
        names += self.output_frames
        return tuple(dict.fromkeys(names))

    def symbolic_frames(self, q: ca.SX) -> tuple[list[ca.SX], list[ca.SX]]:
        """The poses (4, 4) and twist Jacobians (6 x n) of :attr:`kinematic_frames`, symbolic."""
        poses, jacobians = self.frame_poses_function(q), self.frame_jacobians_function(q)
        return ([poses] if isinstance(poses, ca.SX) else list(poses),
                [jacobians] if isinstance(jacobians, ca.SX) else list(jacobians))

    # ------------------------------------------------------------ numeric
    def check_configuration(self, q: ArrayLike, name: str = "q") -> FloatArray:
        """Validate a value per independent joint and return them as an array."""
        return as_array(q, (self.n_joints,), name)

    def loop_frame_poses(self, q: ArrayLike) -> dict[str, FloatArray]:
        """The pose (4, 4) [mm] of every loop frame and of the output frame, by name."""
        given = self.frame_poses_function(self.check_configuration(q))
        out = [given] if isinstance(given, ca.DM) else given
        return {n: np.asarray(p) for n, p in zip(self.kinematic_frames, out, strict=True)}

    def link_poses(self, q: ArrayLike) -> FloatArray:
        """Every link's pose (m + 1, 4, 4) [mm]: the root's, then each joint's child link's."""
        return self._numeric_link_poses(self.check_configuration(q))

    def _numeric_link_poses(self, q: FloatArray) -> FloatArray:
        out = self.link_poses_function(q)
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

    def scaled_closure_matrix(self, q: ArrayLike, length_mm: float | None = None) -> FloatArray:
        """K made dimensionless by the characteristic length: the matrix of every rank test.

        ``length_mm``: another length; 1000 mm gives K in SI units (m, rad).
        """
        scaling = twist_scaling(length_mm or self.characteristic_length_mm, self.prismatic)
        return self._closure_rows([np.asarray(scaling.scale(t))
                                   for t in self._relative_twists(q)])

    def scaled_output_jacobian(self, q: ArrayLike) -> FloatArray | None:
        """The output frames' twist Jacobians (6 per frame, n), dimensionless; None without one."""
        if not self.output_frames:
            return None
        scaling = twist_scaling(self.characteristic_length_mm, self.prismatic)
        jac = self._jacobians(q)
        return np.vstack([np.asarray(scaling.scale(jac[f])) for f in self.output_frames])

