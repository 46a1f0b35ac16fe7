"""The design NLP's singularity-margin bound at one path point.

``||K_P^-1||_F^2 ||K||_F^2``, its twists scaled by the longest limb's reach at the
parameters p; the NLP holds it at most ``1 / min_margin^2``
(:mod:`~dualarm_opt.design.problem`).
"""

from __future__ import annotations

import functools
from typing import Any

import casadi as ca

from dualarm_opt.design.point import PointFunctions
from dualarm_opt.kinematics import twist_scaling
from dualarm_opt.schemes import scheme_joint_sets


class MarginFunctions(PointFunctions):
    """The singularity-margin bound of one path point, a part of the design NLP.

    See :class:`~dualarm_opt.design.problem.DesignProblem`.
    """

    @functools.cached_property
    def _margin_function(self) -> ca.Function:
        """The margin bound ``||K_P^-1||_F^2 ||K||_F^2`` at one point (built when needed)."""
        m, (q, p, c, r_rows, _, k_matrix, placements) = self.reference, self._point
        length = self._characteristic_length(p, placements)
        scaled = twist_scaling(length, m.prismatic).scale(k_matrix)
        _, passive = (list(a[0]) for a in scheme_joint_sets(m, [self.scheme]))
        inverse = ca.inv(scaled[:, passive])
        bound = ca.sumsqr(inverse) * ca.sumsqr(scaled)
        return ca.Function("margin_bound", [q, p, c, r_rows], [bound])

    def _characteristic_length(self, p: ca.SX, placements: list[Any]) -> ca.SX:
        """The longest limb's reach [mm] (:attr:`~dualarm_opt.mechanism.Limb.reach_mm`) at p."""
        lower, upper = self.parametric.limits(p)
        reaches, start = [], 0
        for limb, (placement, _) in zip(self.reference.limbs, placements, strict=True):
            reach = sum((ca.norm_2(o) for o in placement.origins_mm), ca.SX(0))
            for k, joint in enumerate(limb.independent_joints):
                if joint.kind == "prismatic":
                    reach += ca.fmax(ca.fabs(lower[start + k]), ca.fabs(upper[start + k]))
            start += limb.n_independent
            reaches.append(reach)
        longest = reaches[0]
        for reach in reaches[1:]:
            longest = ca.fmax(longest, reach)
        return longest
