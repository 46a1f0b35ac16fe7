"""Kinematics shared by every model: symbolic Jacobians, batched evaluation, the pose problem.

- :mod:`~dualarm_opt.kinematics.symbolic`: angular Jacobians derived from rotations;
- :mod:`~dualarm_opt.kinematics.batch`: CasADi functions mapped over many columns;
- :mod:`~dualarm_opt.kinematics.scaling`: the rad/mm twist scaling;
- :mod:`~dualarm_opt.kinematics.pose_problem`: one limb's pose problem, which every
  IK method consumes;
- :mod:`~dualarm_opt.kinematics.damped_newton`: the damped least-norm Newton
  iteration of the closures of a tree with loops.
"""

from dualarm_opt.kinematics.batch import BatchEvaluator, MappedFunctions
from dualarm_opt.kinematics.pose_problem import (
    TARGET_SIZE,
    LimbKinematics,
    PoseProblem,
    geodesic_angle,
    pack_targets,
    pose_residual,
    unpack_target,
)
from dualarm_opt.kinematics.scaling import TwistScaling, twist_scaling
from dualarm_opt.kinematics.symbolic import angular_jacobian, rows

__all__ = [
    "TARGET_SIZE",
    "BatchEvaluator",
    "LimbKinematics",
    "MappedFunctions",
    "PoseProblem",
    "TwistScaling",
    "angular_jacobian",
    "geodesic_angle",
    "pack_targets",
    "pose_residual",
    "rows",
    "twist_scaling",
    "unpack_target",
]
