"""Actuation singularities of schemes along a sampled path: margins, singular points, crossings.

Where the passive block ``K_P`` of a scheme is singular the scheme does not
control the chain and its forces are unbounded. Each result of the dynamics
carries its :class:`PathSingularity`: the smallest singularity
margin along the path (the statics' and the selection's margin, from
:func:`~dualarm_opt.schemes.path_check.check_schemes_along`), the points
where the margin is below :data:`NEAR_SINGULARITY_MARGIN`, the points where
it is at most ``rtol`` (singular: the forces are infinite there) and the
**crossings**: consecutive points between which ``det K_P`` changes sign,
so the path passes through a singular configuration between the samples
even where the margin at both samples is not small. The sign is that of
``det B_A`` with ``B`` oriented so that ``det [K; B^T] > 0`` at every
point (``det K_P`` and ``det B_A`` differ by a factor of constant sign
along the path). A scheme with a singular point or a crossing is not
:attr:`~dualarm_opt.physics.dynamics.SchemeDynamics.bounded`: its sampled
forces are not its peak, and the dynamic criteria of a selection rank it last.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.schemes import CHUNK, InputScheme, check_schemes_along, conditioning
from dualarm_opt.schemes.screening import secular_factors_if_cheaper
from dualarm_opt.schemes.secular import complement_sets, exceeds

#: Below this singularity margin (the smallest scaled singular value of the passive block
#: over the largest of the loop-closure matrix, as in the statics and the selection) a
#: scheme is near an actuation singularity: its forces are amplified roughly 1 / margin
#: times over a well-conditioned scheme's, a thousandfold here.
NEAR_SINGULARITY_MARGIN = 1e-3


@dataclass(frozen=True)
class PathSingularity:
    """Where a scheme meets an actuation singularity along a sampled path.

    Attributes
    ----------
    min_margin
        The smallest singularity margin along the path (dimensionless).
    min_margin_point
        The 0-based index of the point where it occurs.
    low_margin_points
        The points whose margin is below ``threshold``, ascending.
    singular_points
        The points whose margin is at most the rank tolerance ``rtol``: the
        scheme is singular there, its forces infinite.
    crossings
        Each ``i`` where ``det K_P`` changes sign between points ``i`` and
        ``i + 1`` (neither singular): the path crosses a singular
        configuration between them, where the forces are unbounded.
    threshold
        The margin below which a point is listed in ``low_margin_points``.
    """

    min_margin: float
    min_margin_point: int
    low_margin_points: tuple[int, ...] = ()
    singular_points: tuple[int, ...] = ()
    crossings: tuple[int, ...] = ()
    threshold: float = NEAR_SINGULARITY_MARGIN

    @property
    def bounded(self) -> bool:
        """Whether the forces stay bounded along the path: no singular point, no crossing."""
        return not (self.singular_points or self.crossings)


def oriented_null_basis(scaled: FloatArray) -> FloatArray:
    """An orthonormal basis (n, N, n_A) of the null space of each scaled K (n, r, N).

    Oriented so that ``det [K; B^T] > 0`` at every point: as K moves
    continuously (keeping its rank), the basis then does too, up to a change
    of basis of positive determinant.
    """
    rows = scaled.shape[1]
    _, _, vt = np.linalg.svd(scaled, full_matrices=True)
    basis = np.swapaxes(vt[:, rows:, :], 1, 2).copy()
    sign = np.sign(np.linalg.det(np.concatenate([scaled, vt[:, rows:, :]], axis=1)))
    basis[:, :, -1] *= np.where(sign < 0, -1.0, 1.0)[:, None]
    return np.asarray(basis, dtype=float)


def path_singularities(mechanism: Mechanism, schemes: Sequence[InputScheme], qs: FloatArray,
                       scaled: FloatArray, passive: np.ndarray,
                       rtol: float) -> list[tuple[float, int, FloatArray | None]]:
    """Per scheme: its smallest margin, where, and its margins below the threshold, if any.

    The smallest margin is :func:`~dualarm_opt.schemes.path_check.check_schemes_along`'s;
    the schemes for which it falls below :data:`NEAR_SINGULARITY_MARGIN` get
    their margin at every point below it (``_low_margins``), the others
    need none (all their points are above it).
    """
    checks = check_schemes_along(mechanism, schemes, qs, rtol=rtol)
    out: list[tuple[float, int, FloatArray | None]] = [
        (c.worst_conditioning, c.worst_index, None) for c in checks]
    low = np.array([i for i, c in enumerate(checks)
                    if c.worst_conditioning < NEAR_SINGULARITY_MARGIN], dtype=np.intp)
    if low.size:
        margins = _low_margins(scaled, passive[low])
        for column, i in enumerate(low):
            out[i] = (out[i][0], out[i][1], margins[:, column])
    return out


def _low_margins(scaled: FloatArray, passive: np.ndarray) -> FloatArray:
    """The margin (n, m) of each passive set at each point where it is below the threshold.

    Infinite where it is not. Where the blocks are larger than the secular
    test's (the Stewart platform), :func:`~dualarm_opt.schemes.secular.exceeds`
    clears the points certainly above :data:`NEAR_SINGULARITY_MARGIN` first;
    the others get the margin by SVD
    (:func:`~dualarm_opt.schemes.screening.conditioning`), :data:`CHUNK` sets at a time.
    """
    out = np.full((scaled.shape[0], passive.shape[0]), np.inf)
    for point, k in enumerate(scaled):
        factors = secular_factors_if_cheaper(k, passive.shape[1])
        rows = np.arange(passive.shape[0])
        if factors is not None:
            lam = np.full(rows.size, (NEAR_SINGULARITY_MARGIN * factors.largest) ** 2)
            rows = rows[~exceeds(factors, complement_sets(passive, k.shape[1]), lam)]
        for start in range(0, rows.size, CHUNK):
            chosen = rows[start:start + CHUNK]
            out[point, chosen] = conditioning(k[None], passive[chosen])[0]
    return np.where(out < NEAR_SINGULARITY_MARGIN, out, np.inf)


def path_singularity(found: tuple[float, int, FloatArray | None], crossing: np.ndarray,
                     rtol: float) -> PathSingularity:
    """A scheme's :class:`PathSingularity` from its margins and its crossings mask (n - 1,)."""
    least, where, margins = found
    crossings = tuple(np.flatnonzero(crossing).tolist()) if crossing.any() else ()
    if margins is None:
        return PathSingularity(least, where, crossings=crossings)
    return PathSingularity(least, where, tuple(np.flatnonzero(margins < NEAR_SINGULARITY_MARGIN)
                                               .tolist()),
                           tuple(np.flatnonzero(margins <= rtol).tolist()), crossings)
