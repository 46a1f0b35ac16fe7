"""Conversions between rotation matrices, rotation vectors and angles (scipy's ``Rotation``).

``scipy.spatial`` takes about 0.4 s to import, longer than the rest of the
library, and most uses of ``dualarm_opt`` (an enumeration, a statics
table) never convert a rotation; so it is imported on first use here, the
one place that calls it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray


def _rotation() -> Any:
    from scipy.spatial.transform import Rotation

    return Rotation


def rotvecs_from_matrices(matrices: ArrayLike) -> FloatArray:
    """Rotation vectors (..., 3) [rad] of rotation matrices (..., 3, 3)."""
    return np.asarray(_rotation().from_matrix(matrices).as_rotvec(), dtype=float)


def matrices_from_rotvecs(rotvecs: ArrayLike) -> FloatArray:
    """Rotation matrices (..., 3, 3) of rotation vectors (..., 3) [rad]."""
    return np.asarray(_rotation().from_rotvec(rotvecs).as_matrix(), dtype=float)


def rot_z(angle_rad: float) -> FloatArray:
    """The rotation by ``angle_rad`` about Z, (3, 3)."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_y(angle_rad: float) -> FloatArray:
    """The rotation by ``angle_rad`` about Y, (3, 3)."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def matrix_from_rpy(rpy_rad: ArrayLike) -> FloatArray:
    """The rotation of URDF roll, pitch, yaw [rad]: about fixed X, then Y, then Z."""
    return np.asarray(_rotation().from_euler("xyz", rpy_rad).as_matrix(), dtype=float)


def rotation_magnitudes(matrices: ArrayLike) -> FloatArray:
    """Angles [rad] in [0, pi] of rotation matrices (..., 3, 3)."""
    return np.asarray(_rotation().from_matrix(matrices).magnitude(), dtype=float)


def rotation_angles(rotations_a: FloatArray, rotations_b: FloatArray) -> FloatArray:
    """Geodesic angles between two stacks of rotation matrices (n, 3, 3) [rad], in [0, pi].

    ``atan2(|vee(M - M^T)| / 2, (trace M - 1) / 2)`` of ``M = A^T B``: the sine
    from the skew part keeps small angles exact (no arccos near 1), the
    cosine keeps angles near pi; numpy alone, about ten times faster than
    scipy's quaternion conversion for one pair (the IK checks every solution).
    """
    m = np.swapaxes(rotations_a, 1, 2) @ rotations_b
    skew = np.stack([m[:, 2, 1] - m[:, 1, 2], m[:, 0, 2] - m[:, 2, 0],
                     m[:, 1, 0] - m[:, 0, 1]], axis=1)
    cosine = (np.trace(m, axis1=1, axis2=2) - 1.0) / 2.0
    return np.asarray(np.arctan2(np.sqrt(np.sum(skew * skew, axis=1)) / 2.0, cosine))
