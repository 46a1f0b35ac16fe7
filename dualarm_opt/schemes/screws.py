"""Screw algebra of the closed chain: twists, the loop-closure matrix, mobility.

A closed chain is given as limbs of joint twists that all move one platform
with 6 DoF (:class:`.ClosedChain`, :func:`mechanism_chain`). Its loop-closure
matrix K (:func:`~dualarm_opt.mechanism.closure.loop_closure`) has 6 (k - 1)
rows for k limbs, the number of passive joints a scheme leaves
(:func:`passive_count`). The twists are made dimensionless with a
characteristic length L (:func:`scale_twists`): a revolute joint's column
``(omega; v)`` [rad/rad; mm/rad] becomes ``(omega; v / L)``, a prismatic
joint's, whose variable is then counted in units of L, ``(L omega; v)``, for
a pure translation ``(0; d)`` with d its unit direction. The singular values
then compare rotations and translations on one scale, and do not depend on
the unit of length.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError
from dualarm_opt.kinematics import twist_scaling
from dualarm_opt.mechanism import Mechanism, check_mechanism
from dualarm_opt.mechanism.closure import loop_closure

#: Default relative tolerance of the rank test (smallest / largest singular value).
DEFAULT_RTOL = 1e-8


def reciprocal_product(a: ArrayLike, b: ArrayLike) -> FloatArray:
    """Reciprocal product of screws ``(omega; v)``: ``a_w . b_v + a_v . b_w``.

    Works along the last axis, so stacks of screws broadcast.

    Examples
    --------
    >>> float(reciprocal_product([0, 0, 1, 0, 0, 0], [0, 0, 0, 0, 0, 1]))
    1.0
    """
    a_arr = np.asarray(a, dtype=float)
    b_arr = np.asarray(b, dtype=float)
    return np.asarray(
        np.sum(a_arr[..., :3] * b_arr[..., 3:] + a_arr[..., 3:] * b_arr[..., :3], axis=-1)
    )


def reciprocal_screws(twists: ArrayLike, rtol: float = DEFAULT_RTOL) -> FloatArray:
    """Basis of the screws reciprocal to every column of ``twists`` (6 x n).

    Returns an array of shape (6, k); k = 0 means the twist system spans all
    six dimensions and imposes no constraint on the platform (paper eq. 4).
    """
    t = as_array(twists, (6, -1), "twists")
    swapped = np.vstack([t[3:], t[:3]]).T  # rows a with a . r == a o r
    _, s, vt = np.linalg.svd(swapped, full_matrices=True)
    rank = int(np.sum(s > rtol * max(s.max(initial=0.0), 1.0)))
    return np.asarray(vt[rank:].T)


def scale_twists(
    twists: ArrayLike, length_mm: float, prismatic: ArrayLike | None = None
) -> FloatArray:
    """Make twist columns dimensionless with the characteristic length ``length_mm`` [mm].

    Works on twists (..., 6, n) and on loop-closure matrices (..., 6 (k - 1), n)
    alike: every block of six rows ``(omega; v)`` is scaled. A revolute
    joint's column (omega [rad/rad]; v [mm/rad]) becomes ``(omega; v / L)``. A
    prismatic joint's (``prismatic`` True; omega [rad/mm], v [mm/mm]) is
    taken per unit L of its variable, ``L (omega; v)``, and its linear part
    then divided like the others: ``(L omega; v)``, for a pure translation
    ``(0; d)`` with ``d`` its unit direction. Both are then dimensionless, so
    conditioning values compare across mechanisms and do not change when
    every length is given in another unit. Without ``prismatic`` every column
    is taken as revolute.

    Examples
    --------
    >>> scale_twists([[0, 0], [0, 0], [1, 0], [500, 0], [0, 0], [0, 1]], 1000.0, [False, True])
    array([[0. , 0. ],
           [0. , 0. ],
           [1. , 0. ],
           [0.5, 0. ],
           [0. , 0. ],
           [0. , 1. ]])
    """
    t = np.asarray(twists, dtype=float)
    if t.ndim < 2 or t.shape[-2] % 6:
        raise InvalidInputError(f"twists need 6 (k - 1) rows, got shape {t.shape}")
    mask = np.zeros(t.shape[-1], dtype=bool) if prismatic is None else np.asarray(
        prismatic, dtype=bool)
    if mask.shape != (t.shape[-1],):
        raise InvalidInputError(f"prismatic needs one flag per column ({t.shape[-1]}), got "
                                f"shape {mask.shape}")
    return np.asarray(twist_scaling(length_mm, mask).scale(t))


def shift_twists(twists: ArrayLike, points_mm: ArrayLike) -> FloatArray:
    """Twists (omega; v) about the world origin taken about ``points_mm`` instead.

    ``twists`` has shape (m, 6, n) and ``points_mm`` (m, 3), one point per
    stack: ``v_p = v + omega x p`` [mm/rad], the velocity of the body point at
    p. A prismatic column (omega = 0) is unchanged.

    Examples
    --------
    >>> shift_twists([[[0.0], [0.0], [1.0], [0.0], [0.0], [0.0]]], [[100.0, 0.0, 0.0]])[0, :, 0]
    array([  0.,   0.,   1.,   0., 100.,   0.])
    """
    t = np.array(twists, dtype=float)
    p = np.asarray(points_mm, dtype=float)[:, :, None]
    t[:, 3:] += np.cross(t[:, :3], np.broadcast_to(p, t[:, :3].shape), axis=1)
    return t


def reference_twists(mechanism: Mechanism, configurations: ArrayLike) -> FloatArray:
    """Joint twists about the platform's reference point at each configuration, (m, 6, n).

    The point is the platform centre that the first limb implies at the
    configuration (:meth:`~dualarm_opt.mechanism.mechanism.Mechanism.platform_poses`).
    Ranks do not depend on the point a twist is taken about, but the scaled
    conditioning does: taken about a point of the mechanism, the counts,
    conditioning values, margins and transmission stay the same when the
    whole mechanism is moved or turned in the world.
    """
    qs = as_array(configurations, (-1, mechanism.n_joints), "configurations")
    points = mechanism.platform_poses(qs)[0][:, 0]
    return shift_twists(mechanism.twists_many(qs), points)


def passive_count(chain: Mechanism | ClosedChain) -> int:
    """Passive joints of a valid scheme: 6 (k - 1) for k limbs on one 6-DoF platform.

    It is the number of rows of the loop-closure matrix, and the rank a valid
    passive set has (6 for two limbs, 30 for a Stewart platform).
    """
    return 6 * (len(chain.limbs) - 1)


@dataclass(frozen=True)
class ClosedChain:
    """Limbs of joint twists that all move one 6-DoF platform.

    Parameters
    ----------
    limbs
        One array per limb of shape (6, n_i): the joint twists ``(omega; v)``
        with v in mm.
    length_mm
        Characteristic length that makes the twists dimensionless [mm]
        (:func:`scale_twists`).
    prismatic : numpy.ndarray of bool, optional
        Per joint, limb after limb, whether it is prismatic (its variable in
        mm); default none is.
    """

    limbs: tuple[FloatArray, ...]
    length_mm: float
    prismatic: np.ndarray[Any, np.dtype[np.bool_]] | None = None

    def __post_init__(self) -> None:
        """Validate the limbs and the prismatic flags."""
        if len(self.limbs) < 2:
            raise InvalidInputError("a closed chain needs at least two limbs")
        for i, limb in enumerate(self.limbs):
            as_array(limb, (6, -1), f"limb {i + 1} twists")
        if not (np.isfinite(self.length_mm) and self.length_mm > 0):
            raise InvalidParameterError("length_mm must be finite and positive")
        flags = np.zeros(self.n_joints, dtype=bool) if self.prismatic is None else np.array(
            self.prismatic, dtype=bool)
        if flags.shape != (self.n_joints,):
            raise InvalidInputError(f"prismatic needs one flag per joint ({self.n_joints}), got "
                                    f"shape {flags.shape}")
        flags.setflags(write=False)
        object.__setattr__(self, "prismatic", flags)

    @property
    def limb_sizes(self) -> tuple[int, ...]:
        """Number of joints of each limb."""
        return tuple(int(np.shape(limb)[1]) for limb in self.limbs)

    @property
    def n_joints(self) -> int:
        """Total number of joints."""
        return sum(self.limb_sizes)

    @cached_property
    def loop_closure_matrix(self) -> FloatArray:
        """Loop-closure matrix K with K qdot = 0 (see the module docstring)."""
        return np.asarray(loop_closure(self.limbs))

    @property
    def n_passive(self) -> int:
        """Number of passive joints of a scheme: the rows of K."""
        return passive_count(self)

    @cached_property
    def scaled_loop_closure_matrix(self) -> FloatArray:
        """K made dimensionless (:func:`scale_twists`): the matrix of every rank test."""
        return scale_twists(self.loop_closure_matrix, self.length_mm, self.prismatic)

    @property
    def mobility(self) -> int:
        """Degrees of freedom of the chain: joints minus the rank of K."""
        return self.n_joints - int(np.linalg.matrix_rank(self.scaled_loop_closure_matrix))


def mechanism_chain(mechanism: Mechanism, configuration: ArrayLike) -> ClosedChain:
    """The closed chain of a :class:`~dualarm_opt.mechanism.mechanism.Mechanism`.

    Its twists are taken about the platform's reference point
    (:func:`reference_twists`).
    """
    q = check_mechanism(mechanism).check_configuration(configuration, "configuration")
    twists = reference_twists(mechanism, q[None])[0]
    return ClosedChain(tuple(twists[:, cols] for cols in mechanism.limb_slices),
                       mechanism.characteristic_length_mm, mechanism.prismatic)


def mobility(mechanism: Mechanism, configuration: ArrayLike | None = None) -> int:
    """Degrees of freedom: independent joints minus the rank of the loop-closure matrix.

    Computed at ``configuration`` (default the mechanism's home configuration).
    """
    q = check_mechanism(mechanism).home_configuration if configuration is None else configuration
    return mechanism_chain(mechanism, q).mobility
