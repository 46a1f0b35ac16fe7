"""The paper's dual-arm robot as a mechanism described by data.

Each arm is a chain of URDF-like joints: the base revolute t1 about Z; three
parallelograms, each a revolute about -Y by its absolute angle t2, t3 or t4,
a long side l1 along X, and a mimic joint with multiplier -1 that turns the
link back, so the distal link keeps its orientation; the radial offset m;
and the Z-Y-Z wrist t5, t6 (about -Y), t7. That is exactly the closed form of
:class:`~dualarm_opt.model.DualArmRobot`: ``p = (r c1, r s1, h)`` and
``R = Rz(t1 + t5) Ry(-t6) Rz(t7)`` (the tests check it to 1e-9).
"""

from __future__ import annotations

import numpy as np

from dualarm_opt.mechanism.joint import Joint, Mimic, transform_from
from dualarm_opt.mechanism.limb import Limb
from dualarm_opt.mechanism.mechanism import Mechanism
from dualarm_opt.model import DualArmRobot, RobotParameters

#: Base-proximity score of each joint of one arm (paper 2.1.3).
PAPER_JOINT_SCORES: tuple[int, ...] = (10, 8, 6, 4, 2, 2, 2)
#: Actuators per arm of a balanced scheme (paper principle 1).
PAPER_PER_ARM = 4
#: Candidates score at least this much (paper: 26 schemes >= 44).
PAPER_MIN_SCORE = 44

Z = np.array([0.0, 0.0, 1.0])
MINUS_Y = np.array([0.0, -1.0, 0.0])


def _offset(x_mm: float) -> np.ndarray:
    return transform_from(np.array([x_mm, 0.0, 0.0]), np.eye(3))


def paper_arm_joints(parameters: RobotParameters) -> tuple[Joint, ...]:
    """The joints of one arm of the paper's robot, from its base link to the grasp point."""
    lo, hi = parameters.lower_limits_rad, parameters.upper_limits_rad
    l1, m = parameters.l1_mm, parameters.m_mm
    joints = [Joint("t1", "revolute", np.eye(4), Z, lo[0], hi[0])]
    for k in (1, 2, 3):
        name = f"t{k + 1}"
        joints += [Joint(name, "revolute", np.eye(4), MINUS_Y, lo[k], hi[k]),
                   Joint(f"{name}_parallel", "revolute", _offset(l1), MINUS_Y,
                         mimic=Mimic(name, -1.0))]
    joints += [Joint("t5", "revolute", _offset(m), Z, lo[4], hi[4]),
               Joint("t6", "revolute", np.eye(4), MINUS_Y, lo[5], hi[5]),
               Joint("t7", "revolute", np.eye(4), Z, lo[6], hi[6])]
    return tuple(joints)


def paper_mechanism(parameters: RobotParameters | None = None) -> Mechanism:
    """The paper's closed chain (two 7-joint arms) as a :class:`Mechanism`.

    Its named configurations are ``"home"`` (both arms at the documented home
    configuration) and ``"paper-initial"`` (eq. 1-2); the selection defaults
    are 4 actuators per arm and candidates with score >= 44.
    """
    robot = DualArmRobot(parameters)
    grasp_rotation = robot.grasp_rotation
    limbs = [
        Limb(f"arm{arm + 1}", paper_arm_joints(robot.parameters),
             base=transform_from(robot.base_positions_mm[arm], np.eye(3)),
             grasp=transform_from(robot.grasp_offsets_mm[arm], grasp_rotation),
             home_rad=robot.home_configuration, scores=PAPER_JOINT_SCORES)
        for arm in range(2)
    ]
    return Mechanism("paper", limbs, per_limb=PAPER_PER_ARM, min_score=PAPER_MIN_SCORE,
                     configurations={"paper-initial": robot.initial_configuration()},
                     default_trajectory="z0")
