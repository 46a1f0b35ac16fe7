"""Validated numeric input: finite float arrays of a given shape, rotation matrices."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualarm_opt.exceptions import InvalidInputError

#: A numpy array of float64 values (the library's numeric arrays: joints, poses, loads).
FloatArray = NDArray[np.float64]
#: Orthonormality tolerance of a rotation matrix: the largest entry of ``|R R^T - I|``.
ROTATION_TOL = 1e-9

_IDENTITY = np.eye(3)


def as_array(values: ArrayLike, shape: tuple[int, ...], name: str) -> FloatArray:
    """Convert ``values`` to a finite float array of exactly ``shape``.

    ``-1`` in ``shape`` matches any length. Raises :class:`.InvalidInputError`
    naming ``name`` on a wrong shape, NaN or infinity.
    """
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError, OverflowError) as exc:
        raise InvalidInputError(f"{name} is not numeric: {exc}") from exc
    if array.shape != shape and (array.ndim != len(shape) or any(
        want not in (-1, got) for want, got in zip(shape, array.shape, strict=True)
    )):
        want_text = "x".join("N" if s == -1 else str(s) for s in shape)
        raise InvalidInputError(
            f"{name} must have shape ({want_text}), got {array.shape}"
        )
    if not np.isfinite(array).all():
        raise InvalidInputError(f"{name} contains NaN or infinite values")
    return array


def as_rotations(values: ArrayLike, n: int, name: str) -> FloatArray:
    """Convert ``values`` to ``n`` rotation matrices, shape (n, 3, 3).

    Raises :class:`.InvalidInputError` naming ``name`` and the first bad index
    when a matrix is not orthonormal with determinant +1 (tolerance 1e-9).
    """
    return checked_rotations(as_array(values, (n, 3, 3), name), name)


def checked_rotations(r: FloatArray, name: str) -> FloatArray:
    """``r`` (n, 3, 3), a finite float array, if every matrix in it is a rotation.

    Raises :class:`.InvalidInputError` as :func:`as_rotations` does.
    """
    gram = r @ np.swapaxes(r, 1, 2)
    gram -= _IDENTITY
    error = np.abs(gram).reshape(r.shape[0], 9).max(axis=1, initial=0.0)
    bad = np.flatnonzero((error > ROTATION_TOL) | (np.linalg.det(r) <= 0))
    if bad.size:
        raise InvalidInputError(f"{name} {bad[0]} is not a rotation matrix")
    return r
