"""One limb of a mechanism as the IK solvers see it: its FK and Jacobian in its base frame."""

from __future__ import annotations

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.kinematics import rows
from dualarm_opt.mechanism.mechanism import Mechanism


class LimbModel:
    """Limb ``index`` of ``mechanism``, compiled into the functions an IK solver needs.

    It satisfies :class:`~dualarm_opt.kinematics.pose_problem.LimbKinematics`: the tip pose in
    the limb's base frame as a CasADi function of the limb's independent
    joints, its position and angular Jacobians, the limits and the
    mechanism's characteristic length. Working in the base frame lets limbs
    with the same chain (:meth:`~dualarm_opt.mechanism.limb.Limb.same_chain`,
    the paper's two arms) share one model and one solver.
    """

    def __init__(self, mechanism: Mechanism, index: int) -> None:
        limb = mechanism.limbs[index]
        self.name = limb.name
        self.index = index
        #: Independent joints of the limb.
        self.n_joints = limb.n_independent
        #: Lower joint limits [rad, or mm for a prismatic joint], shape (n_joints,).
        self.lower_limits = limb.lower_limits
        #: Upper joint limits [rad, or mm for a prismatic joint], shape (n_joints,).
        self.upper_limits = limb.upper_limits
        self.home_configuration = np.asarray(limb.home, dtype=float)
        #: Per independent joint, whether it is prismatic.
        self.prismatic = limb.prismatic
        #: Per independent joint, the unit of its value: ``"rad"``, or ``"mm"`` if prismatic.
        self.joint_units = limb.joint_units
        self.characteristic_length_mm = mechanism.characteristic_length_mm
        q = ca.SX.sym("q", self.n_joints)
        p, r = limb.tip_pose(q, in_world=False)
        #: q -> tip position (3) [mm] and rotation (9, row by row), base frame.
        self.fk_function = ca.Function(f"{limb.name}_fk", [q], [p, rows(r)], ["q"], ["p", "R"])
        #: q -> dp/dq (3 x n) [mm/rad] and the angular Jacobian (3 x n), from the joint
        #: frames (:meth:`~dualarm_opt.mechanism.limb.Limb.jacobian`).
        self.jacobian_function = ca.Function(
            f"{limb.name}_jacobian", [q], list(limb.jacobian(q, in_world=False)),
            ["q"], ["Jp", "Jw"])

    def arm_fk(self, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Tip position (3,) [mm] and rotation (3, 3) in the limb's base frame."""
        p, r = self.fk_function(as_array(q, (self.n_joints,), "q"))
        return np.asarray(p).ravel(), np.asarray(r).reshape(3, 3)
