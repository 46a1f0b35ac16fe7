"""Symbolic kinematics shared by every model: derived angular Jacobians, rotations by rows.

Twists are never typed by hand: the angular velocity of joint j follows from
the symbolic rotation, ``[omega_j]x = (dR/dq_j) R^T``.
"""

from __future__ import annotations

import casadi as ca


def rows(matrix: ca.SX) -> ca.SX:
    """Flatten a 3 x 3 symbolic matrix row by row into a 9 x 1 column."""
    return ca.reshape(matrix.T, 9, 1)


def angular_jacobian(rotation: ca.SX, q: ca.SX) -> ca.SX:
    """The 3 x n angular Jacobian of ``rotation(q)``: column j is vee((dR/dq_j) R^T)."""
    d_rotation = ca.jacobian(ca.vec(rotation), q)
    omegas = []
    for j in range(q.numel()):
        w = ca.reshape(d_rotation[:, j], 3, 3) @ rotation.T
        omegas.append(ca.vertcat(w[2, 1], w[0, 2], w[1, 0]))
    return ca.horzcat(*omegas)
