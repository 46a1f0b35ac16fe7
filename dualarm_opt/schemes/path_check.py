"""Whether input schemes stay valid along a path of configurations.

A scheme valid at one configuration can meet a singular pose further along
a trajectory: :func:`check_schemes_along` finds each scheme's worst
conditioning over the configurations and where it occurs
(:class:`.SchemePathCheck`), exactly, but with its exact value at few of
them. Where the actuated joints are fewer than the passive ones (the
Stewart platform: 6 against 30), the secular test of
:mod:`~dualarm_opt.schemes.secular` screens the configurations: a scheme's
value is found at the configuration with the smallest block volume
(:func:`~dualarm_opt.schemes.secular.log_volumes`); then, round by round,
a configuration its singular vector shows lower is evaluated next (the
farthest first), or, where none is, every other one is tested against it
(:func:`~dualarm_opt.schemes.secular.exceeds`, a 6 x 6 factorisation) and
only those the test cannot clear are, until none is left. Otherwise every
block gets its SVD, which is then as cheap.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.schemes.scheme import InputScheme, scheme_joint_sets
from dualarm_opt.schemes.screening import (
    CHUNK,
    SECULAR_BATCH,
    batches,
    conditioning,
    on_threads,
    secular_factors_if_cheaper,
)
from dualarm_opt.schemes.screws import DEFAULT_RTOL, reference_twists, scale_twists
from dualarm_opt.schemes.secular import (
    IndexArray,
    SecularFactors,
    exceeds,
    log_volumes,
    rayleigh_bounds,
    smallest_singular_values,
)

#: A configuration is cleared only where a scheme's conditioning there exceeds its worst
#: so far by this relative margin; nearer ones get their exact value (ties: the first).
TIE_RTOL = 1e-9


@dataclass(frozen=True)
class SchemePathCheck:
    """Validity of one scheme along a list of configurations.

    Attributes
    ----------
    scheme
        The scheme checked.
    worst_conditioning
        Smallest relative scaled singular value over all configurations.
    worst_index
        0-based index of the configuration where it occurs.
    valid_everywhere
        Whether the scheme stays valid (above ``rtol``) at every configuration.
    """

    scheme: InputScheme
    worst_conditioning: float
    worst_index: int
    valid_everywhere: bool


def check_schemes_along(
    mechanism: Mechanism,
    schemes: Iterable[InputScheme],
    configurations: ArrayLike,
    *,
    rtol: float = DEFAULT_RTOL,
) -> list[SchemePathCheck]:
    """Check schemes along configurations of ``mechanism``, shape (n, n_joints), at once."""
    qs = as_array(configurations, (-1, mechanism.n_joints), "configurations")
    if qs.shape[0] == 0:
        raise InvalidInputError("configurations: at least one configuration is needed")
    scheme_list = list(schemes)
    if not scheme_list:
        return []
    twists = reference_twists(mechanism, qs)
    k = mechanism.closure.matrix(twists)
    scaled = scale_twists(k, mechanism.characteristic_length_mm, mechanism.prismatic)
    actuated, passive = scheme_joint_sets(mechanism, scheme_list)
    worst = _worst_along(scaled, actuated, passive)
    return [
        SchemePathCheck(s, float(worst.value[i]), int(worst.where[i]), bool(worst.value[i] > rtol))
        for i, s in enumerate(scheme_list)
    ]


@dataclass
class _Worst:
    """Each scheme's smallest conditioning along the path and its configuration index."""

    value: FloatArray
    where: IndexArray


@dataclass
class _Search(_Worst):
    """The smallest conditioning found so far, with the block's singular vector there."""

    vector: FloatArray  # right singular vector in joint space, (m, n)

    @classmethod
    def empty(cls, m: int, n_joints: int) -> _Search:
        """Nothing found yet for ``m`` schemes."""
        return cls(np.full(m, np.inf), np.zeros(m, dtype=np.intp), np.zeros((m, n_joints)))

    def update(self, point: int, schemes: IndexArray, value: FloatArray,
               vector: FloatArray) -> None:
        """Keep ``value`` at configuration ``point`` where it is lower (ties: the first point)."""
        old, at = self.value[schemes], self.where[schemes]
        lower = (value < old) | ((value == old) & (point < at))
        self.value[schemes[lower]] = value[lower]
        self.where[schemes[lower]] = point
        self.vector[schemes[lower]] = vector[lower]


def _worst_along(scaled: FloatArray, actuated: IndexArray, passive: IndexArray) -> _Worst:
    """Each scheme's worst conditioning over the configurations of ``scaled`` (n, rows, joints)."""
    found = [secular_factors_if_cheaper(k, passive.shape[1]) for k in scaled]
    factors = [f for f in found if f is not None]
    if len(factors) < len(found):  # the blocks are small, or K loses rank somewhere
        return _svd_worst(scaled, passive)
    parts = on_threads(lambda rows: _screened_worst(scaled, factors, actuated[rows],
                                                    passive[rows]),
                       batches(passive.shape[0], SECULAR_BATCH))
    return _Worst(np.concatenate([p.value for p in parts]),
                  np.concatenate([p.where for p in parts]))


def _svd_worst(scaled: FloatArray, passive: IndexArray) -> _Worst:
    """The worst conditioning from every block's SVD, on threads."""
    step = max(1, CHUNK // scaled.shape[0])  # at most about CHUNK blocks in memory at once
    parts = on_threads(lambda chunk: conditioning(scaled, chunk),
                       [passive[a : a + step] for a in range(0, passive.shape[0], step)])
    cond = np.concatenate(parts, axis=1)  # (n configurations, m schemes)
    where = np.argmin(cond, axis=0)
    return _Worst(cond[where, np.arange(cond.shape[1])], where)


def _screened_worst(scaled: FloatArray, factors: Sequence[SecularFactors],
                    actuated: IndexArray, passive: IndexArray) -> _Worst:
    """:func:`_worst_along` by the secular screen, for one batch of schemes.

    Each round finds the value of every scheme still in doubt at one
    configuration, warm-started from the singular vector of its worst so
    far, until every other configuration is cleared (:func:`_next`).
    """
    proxy = np.stack([log_volumes(f, actuated) for f in factors])  # (n, m)
    worst = _Search.empty(actuated.shape[0], scaled.shape[2])
    open_ = np.ones(proxy.shape, dtype=bool)  # configurations not yet cleared, per scheme
    schemes, points = np.arange(actuated.shape[0]), np.argmin(proxy, axis=0)
    warm = False
    while schemes.size:
        for point in np.unique(points):
            rows = schemes[points == point]
            minima = smallest_singular_values(scaled[point], factors[point], actuated[rows],
                                              passive[rows], worst.vector[rows] if warm else None)
            worst.update(int(point), rows, minima.value / factors[point].largest, minima.vector)
        open_[points, schemes] = False
        schemes, points = _next(factors, actuated, worst, open_)
        warm = True
    return worst


def _next(factors: Sequence[SecularFactors], actuated: IndexArray, worst: _Search,
          open_: np.ndarray[Any, np.dtype[np.bool_]]) -> tuple[IndexArray, IndexArray]:
    """The schemes still in doubt and, for each, the configuration to evaluate next.

    At every open configuration the worst's singular vector gives an upper
    bound of the scheme's conditioning there
    (:func:`~dualarm_opt.schemes.secular.rayleigh_bounds`): below the worst,
    that configuration is lower for certain. A scheme with none such has its
    open configurations tested (:func:`~dualarm_opt.schemes.secular.exceeds`)
    against its worst raised by :data:`TIE_RTOL`; those that pass are cleared
    (``open_`` set False). The next configuration is the farthest from the
    worst among those lower for certain or not cleared: conditioning mostly
    runs monotone between a path's ends, and the configurations between are
    then cleared by the test.
    """
    bound = np.full(open_.shape, np.inf)
    for point, f in enumerate(factors):
        rows = np.flatnonzero(open_[point])
        bound[point, rows] = rayleigh_bounds(f, worst.vector[rows]) / f.largest
    doubtful = bound < worst.value
    sure = doubtful.any(axis=0)
    for point, f in enumerate(factors):
        rows = np.flatnonzero(open_[point] & ~sure)
        if rows.size:
            threshold = (worst.value[rows] * f.largest) ** 2 * (1.0 + TIE_RTOL)
            above = exceeds(f, actuated[rows], threshold)
            open_[point, rows[above]] = False
            doubtful[point, rows[~above]] = True
    schemes = np.flatnonzero(doubtful.any(axis=0))
    distance = np.abs(np.arange(open_.shape[0])[:, None] - worst.where[schemes])
    points = np.argmax(np.where(doubtful[:, schemes], distance, -1), axis=0)
    return schemes, points
