"""The design NLP at one path point: every limb's closure residual, the chain's twists and K.

:class:`PointFunctions` is the part of
:class:`~dualarm_opt.design.problem.DesignProblem` that holds the symbols of one
point (the joints q, the parameters p, the platform's centre c and rotation rows r);
the loads (:mod:`~dualarm_opt.design.loads`) and the margin bound
(:mod:`~dualarm_opt.design.margin`) are functions of them.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import casadi as ca

from dualarm_opt.design.parametric import ParametricMechanism
from dualarm_opt.design.setup import DesignSetup
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.schemes import InputScheme


class _PointSymbols(NamedTuple):
    """The symbols of one path point and the chain's twists and K there."""

    q: ca.SX
    p: ca.SX
    c: ca.SX
    r_rows: ca.SX
    twists: list[ca.SX]
    k_matrix: ca.SX
    placements: list[Any]


class PointFunctions:
    """The design NLP's functions of one path point.

    A part of :class:`~dualarm_opt.design.problem.DesignProblem`, which sets
    its setup, parametric mechanism, reference mechanism and scheme.
    ``_limb_functions`` builds, on the parameters' symbols, every limb's
    closure residual and the symbols of one point that the loads and the
    margin bound take.
    """

    # Set by the problem.
    setup: DesignSetup
    parametric: ParametricMechanism
    reference: Mechanism
    scheme: InputScheme
    # Set by _limb_functions.
    _closure: list[ca.Function]
    _point: _PointSymbols

    def _limb_functions(self, p: ca.SX, placements: list[Any]) -> None:
        """Per limb its closure residual, and the loads and margin functions of one point."""
        m = self.reference
        c, r_rows, q = ca.SX.sym("c", 3), ca.SX.sym("r", 9), ca.SX.sym("q", m.n_joints)
        rotation = ca.reshape(r_rows, 3, 3).T
        self._closure = []
        twists = []
        for index, (limb, cols, (placement, grasp_mm)) in enumerate(
                zip(m.limbs, m.limb_slices, placements, strict=True)):
            qi = ca.SX.sym("qi", limb.n_independent)
            tip_p, tip_r = limb.tip_pose(qi, placement=placement)
            residual = m.closure.grasp_residual(index, tip_p, tip_r, c, rotation,
                                                grasp_mm=grasp_mm)
            self._closure.append(ca.Function(f"closure_{limb.name}", [qi, p, c, r_rows],
                                             [residual]))
            linear, angular = limb.jacobian(q[cols], placement=placement)
            offset = -(rotation @ grasp_mm)  # centre minus tip at the closed pose [mm]
            for j in range(limb.n_independent):
                omega = angular[:, j]
                twists.append(ca.vertcat(omega, linear[:, j] + ca.cross(omega, offset)))
        self._point = _PointSymbols(q, p, c, r_rows, twists, m.closure.matrix(twists),
                                    placements)
