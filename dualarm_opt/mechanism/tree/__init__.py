"""Closed-loop mechanisms as kinematic trees with loop closures.

- :mod:`~dualarm_opt.mechanism.tree.model`: the tree, its loops and output
  frames, and its kinematics (:class:`.TreeMechanism`), built from
  :mod:`~dualarm_opt.mechanism.tree.parts` (loop closures, named frames) and
  :mod:`~dualarm_opt.mechanism.tree.symbolic` (its symbolic kinematics);
- :mod:`~dualarm_opt.mechanism.tree.robot_folder`: a robot folder of the
  Pinocchio ecosystem, ``robot.urdf`` and ``robot.yaml`` (:func:`.load_robot_folder`);
- :mod:`~dualarm_opt.mechanism.tree.tree_file`: the same in our TOML format,
  a URDF and ``[[loops]]`` (:func:`.load_tree_file`); :func:`.load_tree` reads
  either;
- :mod:`~dualarm_opt.mechanism.tree.from_limbs`: a limbs-and-platform
  mechanism as a tree (:func:`.limbs_tree`).
"""

from dualarm_opt.mechanism.tree.from_limbs import limbs_tree
from dualarm_opt.mechanism.tree.model import TreeMechanism
from dualarm_opt.mechanism.tree.parts import LOOP_KINDS, LoopClosure, TreeFrame
from dualarm_opt.mechanism.tree.robot_folder import (
    OUTPUT_FRAMES,
    is_robot_folder,
    load_robot_folder,
)
from dualarm_opt.mechanism.tree.tree_file import (
    is_tree_file,
    is_tree_spec,
    load_tree,
    load_tree_file,
)

__all__ = [
    "LOOP_KINDS",
    "OUTPUT_FRAMES",
    "LoopClosure",
    "TreeFrame",
    "TreeMechanism",
    "is_robot_folder",
    "is_tree_file",
    "is_tree_spec",
    "limbs_tree",
    "load_robot_folder",
    "load_tree",
    "load_tree_file",
]
