"""The symbolic kinematics of a tree with loops: link poses, frame Jacobians, closure residual.

Built once per :class:`~dualarm_opt.mechanism.tree.model.TreeMechanism` (its
CasADi functions): every link's pose from the joints in tree order, each
named frame's twist Jacobian from the joint frames (``(a; p x a)`` columns,
not by differentiating the poses: about half the operations), and the
closure residual of the loops with its Jacobian assembled from those.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import casadi as ca

from dualarm_opt.kinematics.pose_problem import log_jacobian_inverse, rotation_vector
from dualarm_opt.mechanism.joint import Joint
from dualarm_opt.mechanism.tree.parts import LoopClosure, TreeFrame
from dualarm_opt.mechanism.urdf import TreeJoint


class TreeData(Protocol):
    """What the symbolic kinematics reads of a tree (a :class:`.TreeMechanism`)."""

    root: str
    tree_joints: tuple[TreeJoint, ...]
    link_index: dict[str, int]
    loops: tuple[LoopClosure, ...]

    @property
    def joints(self) -> tuple[Joint, ...]:
        """The independent joints, in order."""

    @property
    def n_joints(self) -> int:
        """Number of independent joints."""

    @property
    def kinematic_frames(self) -> tuple[str, ...]:
        """The frames the functions evaluate."""

    @property
    def characteristic_length_mm(self) -> float:
        """The length that scales positions against angles [mm]."""


def link_poses(tree: TreeData, q: ca.SX) -> dict[str, ca.SX]:
    """Symbolic pose (4, 4) [mm] of every link in the root frame."""
    index = {j.name: k for k, j in enumerate(tree.joints)}
    poses: dict[str, ca.SX] = {tree.root: ca.SX.eye(4)}
    for tj in tree.tree_joints:
        joint = tj.joint
        if joint.mimic is not None:
            value = joint.mimic.multiplier * q[index[joint.mimic.master]] + joint.mimic.offset
        else:
            value = q[index[joint.name]] if joint.independent else ca.SX(0)
        poses[tj.child] = poses[tj.parent] @ joint.transform(value)
    return poses


def frame_jacobian(tree: TreeData, frame: TreeFrame, poses: dict[str, ca.SX]) -> ca.SX:
    """Symbolic twist Jacobian (6 x n) of a frame: ``(omega; v)`` of its origin."""
    index = {j.name: k for k, j in enumerate(tree.joints)}
    point = (poses[frame.link] @ ca.DM(frame.offset))[:3, 3]
    columns = [ca.SX.zeros(6, 1) for _ in range(tree.n_joints)]
    link = frame.link
    while link != tree.root:
        tj = tree.tree_joints[tree.link_index[link]]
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


def closure_residual(tree: TreeData, placements: Sequence[ca.SX],
                     jacobians: Sequence[ca.SX]) -> tuple[ca.SX, ca.SX]:
    """The residual and its Jacobian (in the joints' own units) of every loop, symbolic.

    The Jacobian is assembled from the frames' twist Jacobians, not by
    differentiation: the rotation vector's norm has no derivative at 0,
    where every closed loop sits.
    """
    where = {n: k for k, n in enumerate(tree.kinematic_frames)}
    length = tree.characteristic_length_mm
    values, rows = [], []
    for loop in tree.loops:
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
        return ca.SX.zeros(0, 1), ca.SX.zeros(0, tree.n_joints)
    return ca.vertcat(*values), ca.vertcat(*rows)
