"""The loop closures of a mechanism: every limb holds the platform where limb 1 holds it.

k limbs that hold one rigid platform close k - 1 loops: limb ``i + 1``'s tip
must be at its grasp of the platform pose that limb 1 implies, for
i = 1 .. k - 1. :class:`Closure` states these constraints once for a
mechanism, in the three forms its users need:

- **position** (:meth:`Closure.grasp_residual`): a limb's tip against its
  grasp of a platform pose, the pose problem's scaled residual
  (:func:`~dualarm_opt.kinematics.pose_problem.pose_residual`), symbolic, so
  that an NLP can hold the chain closed (the design NLP);
- **velocity** (:meth:`Closure.matrix`): the loop-closure matrix ``K`` with
  ``K qdot = 0``, the closure's Jacobian in twist form, from the joint
  twists (numeric along a path, or symbolic); block row i is
  ``[J_1, 0, ..., -J_{i+1}, ..., 0]``: the screw-theory enumeration, statics
  and dynamics all take their ranks, solves and margins of it;
- **measured** (:func:`closure_gaps`, :meth:`Closure.closed_pose`): how far
  each limb puts the platform from where limb 1 does, in mm and rad, and the
  platform pose of a configuration that closes the chain.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray
from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.kinematics import pose_residual
from dualarm_opt.mechanism.limb import Limb
from dualarm_opt.rotations import rotation_angles

#: A configuration closes the chain when every limb puts the platform within this
#: distance [mm] of where limb 1 does ...
CLOSURE_TOL_MM = 1e-3
#: ... and within this angle [rad] of its orientation.
CLOSURE_TOL_RAD = 1e-6


def loop_closure(limbs: Sequence[Any]) -> Any:
    """The loop-closure matrix of limbs that move one platform, from their twists.

    Parameters
    ----------
    limbs
        The joint twists of each limb: numpy arrays of shape (..., 6, n_i)
        whose leading axes (one per configuration, say) broadcast, or CasADi
        matrices (6 x n_i).

    Returns
    -------
    K of shape (..., 6 (k - 1), sum n_i): block row i states
    ``J_1 qdot_1 = J_{i+1} qdot_{i+1}``, so for two limbs ``K = [J1, -J2]``.
    """
    if all(isinstance(limb, ca.SX | ca.MX | ca.DM) for limb in limbs):
        return _symbolic_loop_closure(limbs)
    arrays = [np.asarray(limb, dtype=float) for limb in limbs]
    k = len(arrays)
    batch = np.broadcast_shapes(*(a.shape[:-2] for a in arrays))
    starts = np.cumsum((0, *(a.shape[-1] for a in arrays)))
    matrix = np.zeros((*batch, 6 * (k - 1), int(starts[-1])))
    for i in range(1, k):
        rows = slice(6 * (i - 1), 6 * i)
        matrix[..., rows, : starts[1]] = arrays[0]
        matrix[..., rows, starts[i] : starts[i + 1]] = -arrays[i]
    return matrix


def _symbolic_loop_closure(limbs: Sequence[Any]) -> Any:
    """:func:`loop_closure` of CasADi twist matrices (6 x n_i)."""
    rows = []
    for i in range(1, len(limbs)):
        row = [limbs[0]] + [(-limbs[j] if j == i else ca.SX.zeros(6, limbs[j].shape[1]))
                            for j in range(1, len(limbs))]
        rows.append(ca.horzcat(*row))
    return ca.vertcat(*rows)


@dataclass(frozen=True)
class ClosureGaps:
    """How far each limb after the first puts the platform from where limb 1 does.

    Attributes
    ----------
    gap_mm
        Distances between the platform centres, shape (m, k - 1) [mm].
    angle_rad
        Angles between the platform orientations, shape (m, k - 1) [rad].
    """

    gap_mm: FloatArray
    angle_rad: FloatArray


def closure_gaps(centres_mm: ArrayLike, rotations: ArrayLike) -> ClosureGaps:
    """The gaps between the platform poses each limb implies: (m, k, 3) [mm], (m, k, 3, 3).

    As :meth:`~dualarm_opt.mechanism.mechanism.Mechanism.platform_poses`
    gives them (or a solver's tip poses times the grasps).
    """
    c, r = np.asarray(centres_mm, dtype=float), np.asarray(rotations, dtype=float)
    gap = np.linalg.norm(c[:, 1:] - c[:, :1], axis=2)
    angle = np.stack([rotation_angles(r[:, 0], r[:, a]) for a in range(1, r.shape[1])], axis=1)
    return ClosureGaps(gap, angle)


class ClosedMechanism(Protocol):
    """What a closure needs of its mechanism (a :class:`~.mechanism.Mechanism`)."""

    @property
    def limbs(self) -> tuple[Limb, ...]:
        """The limbs, limb 1 first."""

    @property
    def limb_slices(self) -> tuple[slice, ...]:
        """Where each limb's joints sit in the joint vector."""

    @property
    def characteristic_length_mm(self) -> float:
        """The length that scales position errors against angles [mm]."""

    def check_configuration(self, q: ArrayLike) -> FloatArray:
        """A valid configuration of every joint."""

    def platform_poses(self, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The platform pose each limb implies at many configurations."""


class Closure:
    """The loop-closure constraints of one mechanism (module docstring).

    Parameters
    ----------
    mechanism
        The mechanism whose limbs hold the platform.
    """

    def __init__(self, mechanism: ClosedMechanism) -> None:
        self.mechanism = mechanism

    @property
    def n_loops(self) -> int:
        """Independent loops: one per limb after the first."""
        return len(self.mechanism.limbs) - 1

    @property
    def n_constraints(self) -> int:
        """Constraints on the joints: six per loop (the rows of :meth:`matrix`)."""
        return 6 * self.n_loops

    def grasp_residual(self, limb: int, tip_position_mm: Any, tip_rotation: Any,
                       centre_mm: Any, rotation: Any, *, grasp_mm: Any = None) -> Any:
        """The scaled residual (6) of limb ``limb``'s tip against its grasp of a platform pose.

        All symbolic: the tip pose (position [mm], rotation) in the world frame
        and the platform pose (centre [mm], rotation). Zero where the limb
        holds the platform there; the position error is scaled by the
        mechanism's characteristic length. ``grasp_mm``: the grasp point in
        the platform frame [mm] (default the limb's; a design variable in a
        design NLP).
        """
        grasp = self.mechanism.limbs[limb].grasp
        offset = ca.DM(grasp[:3, 3]) if grasp_mm is None else grasp_mm
        return pose_residual(tip_position_mm, tip_rotation, centre_mm + rotation @ offset,
                             rotation @ ca.DM(grasp[:3, :3]),
                             self.mechanism.characteristic_length_mm)

    def matrix(self, twists: Any) -> Any:
        """The loop-closure matrix ``K`` (..., 6 (k - 1), n_joints) of every joint's twists.

        ``twists``: a numpy array (..., 6, n_joints), limb after limb, or a
        sequence of CasADi twist columns (one per joint).
        """
        slices = self.mechanism.limb_slices
        if isinstance(twists, np.ndarray):
            return loop_closure([twists[..., cols] for cols in slices])
        return loop_closure([ca.horzcat(*twists[cols]) for cols in slices])

    def closed_pose(self, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The platform pose (centre [mm], rotation) at a configuration that closes the chain.

        Raises
        ------
        ~dualarm_opt.exceptions.InvalidInputError
            When a limb puts the platform farther than :data:`CLOSURE_TOL_MM`
            or :data:`CLOSURE_TOL_RAD` from where limb 1 does: loads at such a
            configuration would be those of a mechanism that does not exist.
            The message names the limb and both distances.
        """
        mechanism = self.mechanism
        centres, rotations = mechanism.platform_poses(mechanism.check_configuration(q)[None])
        gaps = closure_gaps(centres, rotations)
        for loop in range(self.n_loops):
            gap, angle = float(gaps.gap_mm[0, loop]), float(gaps.angle_rad[0, loop])
            if gap > CLOSURE_TOL_MM or angle > CLOSURE_TOL_RAD:
                raise InvalidInputError(
                    f"the configuration does not close the loop: limb "
                    f"{mechanism.limbs[loop + 1].name!r} puts the platform {gap:.4g} mm and "
                    f"{angle:.3g} rad from where limb {mechanism.limbs[0].name!r} does")
        return centres[0, 0], rotations[0, 0]
