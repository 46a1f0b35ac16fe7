"""The pose problem of one limb: reach a tip pose, near a reference configuration.

One :class:`PoseProblem` per limb, built once, holds what every IK method
needs, so that none writes it again:

- the packing of a target: :data:`TARGET_SIZE` numbers, the position
  ``p_t`` [mm] then the rotation ``R_t`` row by row, then (for the methods
  that stay near one) the reference configuration ``q_ref``
  (:func:`pack_targets`, :func:`unpack_target`);
- the scaled residual ``c(q) = [(p(q) - p_t) / L; vee(R_t^T R(q) - R(q)^T R_t) / 2]``
  (:func:`pose_residual`) and its Jacobian, which vanish at the target (and
  at half turns from it): the equality constraints of the IPOPT, Newton,
  home and design problems;
- the log-map error ``e(q) = [(p_t - p(q)) / L; log(R_t R(q)^T)]``, which
  vanishes at the target only, with its scaled Jacobian
  ``[J_p / L; J_w] D`` (``D`` the joint units of
  :func:`~dualarm_opt.kinematics.scaling.twist_scaling`): the descent
  direction of the restart search and the QP tracker;
- the true pose error, ``|p(q) - p_t|`` [mm] and the geodesic angle
  [rad], on which every solver's success is decided.

L is the limb's characteristic length [mm], which puts position and
orientation errors on one scale.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any, Protocol, runtime_checkable

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray
from dualarm_opt.kinematics.scaling import TwistScaling, twist_scaling

#: Numbers of a packed target: the position [mm] (3), then the rotation row by row (9).
TARGET_SIZE = 12


@runtime_checkable
class LimbKinematics(Protocol):
    """What a pose problem needs of its limb: a serial chain, in its base frame.

    :class:`~dualarm_opt.mechanism.limb_model.LimbModel` is the library's
    (one limb of any mechanism); any object with these members will do.
    """

    @property
    def n_joints(self) -> int:
        """Independent joints of the chain."""

    @property
    def lower_limits(self) -> FloatArray:
        """Lower joint limits [rad, or mm for a prismatic joint], shape (n_joints,)."""

    @property
    def upper_limits(self) -> FloatArray:
        """Upper joint limits [rad, or mm for a prismatic joint], shape (n_joints,)."""

    @property
    def prismatic(self) -> np.ndarray[Any, np.dtype[np.bool_]]:
        """Per joint, whether it is prismatic (its values in mm, not rad)."""

    @property
    def characteristic_length_mm(self) -> float:
        """Length that scales position errors against orientation errors [mm]."""

    @property
    def fk_function(self) -> Any:
        """CasADi function q -> tip position (3) [mm] and rotation (9, row by row)."""

    @property
    def jacobian_function(self) -> Any:
        """CasADi function q -> dp/dq (3 x n) and the angular Jacobian (3 x n)."""

    def arm_fk(self, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Numeric tip position (3,) [mm] and rotation (3, 3)."""


def pack_targets(positions_mm: FloatArray, rotations: FloatArray,
                 q_refs: FloatArray | None = None) -> FloatArray:
    """Targets (k, 12), or (k, 12 + n) with their references: one row per target.

    ``positions_mm`` (k, 3) [mm], ``rotations`` (k, 3, 3), ``q_refs`` (k, n).
    """
    k = positions_mm.shape[0]
    parts = [positions_mm, rotations.reshape(k, 9)]
    if q_refs is not None:
        parts.append(q_refs)
    return np.concatenate(parts, axis=1)


def unpack_target(target: Any) -> tuple[Any, Any]:
    """The position (3) [mm] and rotation (3 x 3) of a packed target (a CasADi column)."""
    return target[:3], ca.reshape(target[3:TARGET_SIZE], 3, 3).T  # rows: the transpose


def _vee(matrix: Any) -> Any:
    """The axial vector of ``M - M^T`` of a 3 x 3 matrix."""
    return ca.vertcat(matrix[2, 1] - matrix[1, 2], matrix[0, 2] - matrix[2, 0],
                      matrix[1, 0] - matrix[0, 1])


def pose_residual(position_mm: Any, rotation: Any, target_position_mm: Any,
                  target_rotation: Any, length_mm: Any) -> Any:
    """``[(p - p_t) / L; vee(R_t^T R - R^T R_t) / 2]`` of a tip pose (p, R), symbolic.

    Zero at the target pose and at half turns from it. The one expression of
    the pose constraint: a limb's (:meth:`PoseProblem.residual`) and any
    other tip pose's (a limb placed by design variables, a loop closure).
    """
    relative = target_rotation.T @ rotation
    return ca.vertcat((position_mm - target_position_mm) / length_mm, _vee(relative) / 2)


#: Below this sine of the angle, :func:`rotation_vector` takes the axis from the symmetric part.
HALF_TURN_SINE = 1e-4


def rotation_vector(matrix: Any) -> Any:
    """The rotation vector ``theta u`` of a rotation matrix (3 x 3), symbolic; 0 only at I.

    ``theta`` from ``atan2`` of the skew part's norm and ``(trace - 1) / 2``,
    ``u`` the skew part's direction; near a half turn (sine below
    :data:`HALF_TURN_SINE`), where the skew part vanishes, ``u`` is the
    largest column of the symmetric part ``(M + M^T) / 2 - cos(theta) I =
    (1 - cos(theta)) u u^T``, signed along the skew part (Pinocchio's
    ``log3`` does the same), so a half turn is pi u, never 0.
    """
    skew = _vee(matrix) / 2
    sine = ca.norm_2(skew)
    cosine = (ca.trace(matrix) - 1) / 2
    angle = ca.atan2(sine, cosine)
    symmetric = (matrix + matrix.T) / 2 - cosine * ca.SX.eye(3)
    diagonal = [symmetric[i, i] for i in range(3)]
    column = ca.if_else(diagonal[0] >= ca.fmax(diagonal[1], diagonal[2]), symmetric[:, 0],
                        ca.if_else(diagonal[1] >= diagonal[2], symmetric[:, 1], symmetric[:, 2]))
    axis = column / ca.fmax(ca.norm_2(column), 1e-300)
    axis = ca.if_else(ca.dot(axis, skew) < 0, -axis, axis)
    near_half_turn = ca.logic_and(sine < HALF_TURN_SINE, cosine < 0)
    return ca.if_else(near_half_turn, angle * axis, skew * angle / ca.fmax(sine, 1e-300))


def log_jacobian_inverse(rotvec: Any) -> Any:
    """``J_l^-1(phi)``: how the rotation vector phi of M moves as M turns by ``delta`` (left).

    ``d phi = J_l^-1(phi) delta`` for ``M' = exp([delta]) M``:
    ``I - [phi] / 2 + (1 - theta sin(theta) / (2 (1 - cos(theta)))) [phi]^2 / theta^2``,
    with theta the norm of phi (its series ``I - [phi] / 2 + [phi]^2 / 12`` below 1e-4 rad).
    """
    theta = ca.norm_2(rotvec)
    cross = ca.skew(rotvec)
    safe = ca.fmax(theta, 1e-4)
    factor = ca.if_else(theta < 1e-4, 1.0 / 12,
                        (1 - safe * ca.sin(safe) / (2 * (1 - ca.cos(safe)))) / safe**2)
    return ca.SX.eye(3) - cross / 2 + factor * (cross @ cross)


def geodesic_angle(rotation: Any, target_rotation: Any) -> Any:
    """The angle [rad] of ``R^T R_t``: ``atan2(|vee(M - M^T)| / 2, (trace M - 1) / 2)``.

    As :func:`~dualarm_opt.rotations.rotation_angles`: pi, not 0, at a half turn.
    """
    m = rotation.T @ target_rotation
    return ca.atan2(ca.sqrt(ca.sumsqr(_vee(m))) / 2, (ca.trace(m) - 1) / 2)


@dataclass(frozen=True)
class LogError:
    """The log-map pose error of a configuration and its scaled Jacobian (CasADi expressions).

    Attributes
    ----------
    error
        ``e = [(p_t - p) / L; theta u]`` (6), ``theta u`` the rotation vector of
        ``R_t R^T``: zero at the target orientation only, never at a half turn.
    jacobian
        ``[J_p / L; J_w] D`` (6 x n): it maps scaled joint steps ``dq / D`` to
        the change of the scaled tip pose, so ``D J^T e`` is the descent direction.
    distance_mm
        ``|p_t - p|`` [mm].
    angle_rad
        ``theta``, from ``atan2`` of the skew part's norm and ``(trace - 1) / 2``:
        pi, not 0, at a half turn.
    """

    error: Any
    jacobian: Any
    distance_mm: Any
    angle_rad: Any


class PoseProblem:
    """The pose problem of one limb (module docstring): built once, solved by every method.

    Parameters
    ----------
    limb
        The limb's kinematics.
    """

    def __init__(self, limb: LimbKinematics) -> None:
        #: The limb whose tip is placed.
        self.limb = limb
        #: Its characteristic length L [mm].
        self.length_mm = float(limb.characteristic_length_mm)
        #: Its joints' twist scaling (the units ``D`` of the scaled Jacobian).
        self.scaling: TwistScaling = twist_scaling(self.length_mm, limb.prismatic)

    @property
    def n_joints(self) -> int:
        """Independent joints of the limb."""
        return self.limb.n_joints

    @property
    def joint_scales(self) -> FloatArray:
        """Per joint, the unit its scaled variable counts in: 1 [rad], or L [mm] if prismatic."""
        return np.asarray(self.scaling.units, dtype=float)

    def tip(self, q: Any) -> tuple[Any, Any]:
        """The tip position (3) [mm] and rotation (3 x 3) at ``q``, symbolic."""
        p, r_rows = self.limb.fk_function(q)
        return p, ca.reshape(r_rows, 3, 3).T

    def residual(self, q: Any, target: Any) -> Any:
        """The scaled residual ``c(q)`` (6) of a packed target (:func:`pose_residual`)."""
        p_t, r_t = unpack_target(target)
        p, r = self.tip(q)
        return pose_residual(p, r, p_t, r_t, self.length_mm)

    def errors(self, q: Any, target: Any) -> Any:
        """The true pose error: ``[|p(q) - p_t| [mm]; geodesic angle [rad]]``, symbolic."""
        p_t, r_t = unpack_target(target)
        p, r = self.tip(q)
        return ca.vertcat(ca.sqrt(ca.sumsqr(p - p_t)), geodesic_angle(r, r_t))

    def log_error(self, q: Any, target: Any) -> LogError:
        """The log-map error at ``q``, with its scaled Jacobian (:class:`LogError`), symbolic."""
        p_t, r_t = unpack_target(target)
        p, r = self.tip(q)
        e_r = r_t @ r.T
        angle = ca.atan2(ca.norm_2(_vee(e_r) / 2), (ca.trace(e_r) - 1) / 2)
        rotvec = rotation_vector(e_r)
        jp, jw = self.limb.jacobian_function(q)
        twist = self.scaling.scale(ca.vertcat(jw, jp))
        return LogError(ca.vertcat((p_t - p) / self.length_mm, rotvec),
                        ca.vertcat(twist[3:, :], twist[:3, :]), ca.norm_2(p_t - p), angle)

    @cached_property
    def error_function(self) -> ca.Function:
        """[q (n); packed target (12)] -> [position error [mm]; angle [rad]] (:meth:`errors`)."""
        given = ca.SX.sym("given", self.n_joints + TARGET_SIZE)
        return ca.Function("pose_errors", [given],
                           [self.errors(given[:self.n_joints], given[self.n_joints:])])

    @cached_property
    def log_error_function(self) -> ca.Function:
        """(q, packed target) -> the fields of :meth:`log_error`, in their order."""
        q, target = ca.SX.sym("q", self.n_joints), ca.SX.sym("target", TARGET_SIZE)
        error = self.log_error(q, target)
        return ca.Function("log_error", [q, target], [error.error, error.jacobian,
                                                      error.distance_mm, error.angle_rad])
