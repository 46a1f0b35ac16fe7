"""A limbs-and-platform mechanism as a tree with loop closures.

Each limb is a branch from the world: a fixed joint ``LIMB/base`` at its
base pose, then its joints, each child link named ``LIMB/JOINT``. The frame
``LIMB/platform`` on its tip link is the platform pose the limb implies (its
grasp undone); limb i's is held onto limb 1's by a ``6d`` loop, for
i = 2 .. k, as :class:`~dualarm_opt.mechanism.closure.Closure` closes them.
The joints, their order, the scores and the characteristic length are the
mechanism's, so the tree's closure matrix has the null space of the
mechanism's and its valid schemes are the enumeration's.
"""

from __future__ import annotations

import numpy as np

from dualarm_opt.mechanism.joint import Joint
from dualarm_opt.mechanism.mechanism import Mechanism
from dualarm_opt.mechanism.tree.model import TreeMechanism
from dualarm_opt.mechanism.tree.parts import LoopClosure, TreeFrame
from dualarm_opt.mechanism.urdf import TreeJoint
from dualarm_opt.mechanism.visual_source import VisualSource

#: The root link of a limbs-and-platform mechanism's tree.
WORLD = "world"


def limbs_tree(mechanism: Mechanism, *, platform_output: bool = False) -> TreeMechanism:
    """The tree with loop closures of ``mechanism`` (module docstring).

    ``platform_output``: the platform pose limb 1 implies (``LIMB/platform``)
    is the output frame; by default there is none (validity mode ``all``).
    """
    joints: list[TreeJoint] = []
    frames: dict[str, TreeFrame] = {}
    for limb in mechanism.limbs:
        parent = f"{limb.name}/base_link"
        joints.append(TreeJoint(Joint(f"{limb.name}/base", "fixed", limb.base, np.zeros(3)),
                                WORLD, parent))
        for joint in limb.joints:
            child = f"{limb.name}/{joint.name}"
            mimic = joint.mimic
            if mimic is not None:
                mimic = type(mimic)(f"{limb.name}/{mimic.master}", mimic.multiplier,
                                    mimic.offset)
            joints.append(TreeJoint(Joint(child, joint.kind, joint.origin, joint.axis,
                                          joint.lower, joint.upper, mimic, joint.inertia),
                                    parent, child))
            parent = child
        undone = np.asarray(np.linalg.inv(limb.grasp), dtype=float)
        frames[f"{limb.name}/platform"] = TreeFrame(parent, undone)
    first = mechanism.limbs[0].name
    loops = [LoopClosure(f"{first}/platform", f"{limb.name}/platform")
             for limb in mechanism.limbs[1:]]
    outputs = [f"{first}/platform"] if platform_output else []
    return TreeMechanism(mechanism.name, WORLD, joints, loops, frames=frames,
                         output_frames=outputs,
                         scores=mechanism.joint_scores,
                         length_mm=mechanism.characteristic_length_mm,
                         configurations=mechanism.configurations,
                         visuals=[_renamed(limb.name, limb.visuals) for limb in mechanism.limbs
                                  if limb.visuals is not None])


def _renamed(limb: str, source: VisualSource) -> VisualSource:
    """The limb's meshes on its links in the tree (each named ``LIMB/...``)."""
    return VisualSource(source.urdf, tuple((urdf, f"{limb}/{name}")
                                           for urdf, name in source.links or ()))
