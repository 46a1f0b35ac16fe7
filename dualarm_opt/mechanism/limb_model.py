"""One limb of a mechanism as the IK solvers see it: its FK and Jacobian in the world frame."""

from __future__ import annotations

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.kinematics import angular_jacobian, rows
from dualarm_opt.mechanism.mechanism import Mechanism
from dualarm_opt.model import FloatArray, as_array


class LimbModel:
    """Limb ``index`` of ``mechanism``, compiled into the functions an IK solver needs.

    It satisfies :class:`~dualarm_opt.solvers.base.ArmModel`: the tip pose in
    the world frame as a CasADi function of the limb's independent joints, its
    position and angular Jacobians, the limits and the mechanism's
    characteristic length.
    """

    def __init__(self, mechanism: Mechanism, index: int) -> None:
        limb = mechanism.limbs[index]
        self.name = limb.name
        self.index = index
        self.arm_joints = limb.n_independent
        self.lower_limits_rad = limb.lower_limits
        self.upper_limits_rad = limb.upper_limits
        self.home_configuration = np.asarray(limb.home_rad, dtype=float)
        self.characteristic_length_mm = mechanism.characteristic_length_mm
        q = ca.SX.sym("q", self.arm_joints)
        p, r = limb.tip_pose(q)
        #: q -> tip position (3) [mm] and rotation (9, row by row), world frame.
        self.fk_function = ca.Function(f"{limb.name}_fk", [q], [p, rows(r)], ["q"], ["p", "R"])
        #: q -> dp/dq (3 x n) [mm/rad] and the angular Jacobian (3 x n).
        self.jacobian_function = ca.Function(
            f"{limb.name}_jacobian", [q], [ca.jacobian(p, q), angular_jacobian(r, q)],
            ["q"], ["Jp", "Jw"])

    def arm_fk(self, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Tip position (3,) [mm] and rotation (3, 3) in the world frame."""
        p, r = self.fk_function(as_array(q, (self.arm_joints,), "q"))
        return np.asarray(p).ravel(), np.asarray(r).reshape(3, 3)
