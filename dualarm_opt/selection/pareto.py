"""The Pareto set of schemes under several criteria, and one recommended scheme.

A scheme is in the **Pareto set** when no other scheme is at least as good on
every criterion and better on one (values within the tie tolerance count as
equal). The recommended scheme follows a documented rule: lexicographic (the
first criterion decides, ties within a relative tolerance go to the next) or,
with weights, the smallest weighted sum of the criteria normalised to [0, 1]
over the candidates (0 the best value, 1 the worst). Criteria are named as in
:data:`~dualarm_opt.selection.criteria.CRITERION_REGISTRY`, which says which
are maximised.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray
from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.selection.criteria import CRITERIA, check_criteria, check_weights
from dualarm_opt.selection.ranking import DEFAULT_TIE_RTOL, strictly_less, tie_groups


def costs(values: ArrayLike, criteria: Sequence[str]) -> FloatArray:
    """The criteria as costs to minimise, shape (m schemes, k criteria): maximised ones negated."""
    v = np.array(values, dtype=float)
    if v.ndim != 2 or v.shape[1] != len(criteria):
        raise InvalidInputError(f"values must have shape (schemes, {len(criteria)}), "
                                f"got {v.shape}")
    if np.any(np.isnan(v)):
        raise InvalidInputError("values contain NaN")
    signs = np.array([-1.0 if CRITERIA[c] else 1.0 for c in check_criteria(criteria)])
    return np.asarray(v * signs, dtype=float)


#: Pairwise comparisons per block of :func:`pareto_set` (bounds its memory: about 8 bytes each).
PARETO_PAIRS = 1 << 22


def pareto_set(values: ArrayLike, criteria: Sequence[str],
               tie_rtol: float = DEFAULT_TIE_RTOL) -> np.ndarray:
    """Indices (ascending) of the schemes no other scheme dominates.

    ``values`` holds each scheme's criteria (m, k) in the order of
    ``criteria``. Scheme ``j`` dominates ``i`` when it is at least as good on
    every criterion and strictly better on one. Two values within
    ``tie_rtol`` times the larger magnitude tie, as in the rankings: a
    round-off difference (two schemes sharing a load, say) never decides
    dominance. Equal or tied schemes do not dominate each other, so both stay.

    With one criterion a scheme is dominated exactly when the best value is
    strictly less than its own (O(m)); with several, the schemes are compared
    pairwise in blocks of :data:`PARETO_PAIRS` comparisons, so the memory
    stays bounded whatever the number of schemes (the Stewart platform has
    44,868 candidates: one all-pairs array would take 15 GiB).
    """
    c = costs(values, criteria)
    m, k = c.shape
    if k == 1:
        return np.flatnonzero(~strictly_less(c[:, 0].min(initial=np.inf), c[:, 0], tie_rtol))
    dominated = np.zeros(m, dtype=bool)
    step = max(1, PARETO_PAIRS // max(m * k, 1))
    for a in range(0, m, step):
        block = c[a : a + step][None, :, :]
        better = strictly_less(c[:, None, :], block, tie_rtol).any(axis=2)  # [j, i]: j beats i
        worse = strictly_less(block, c[:, None, :], tie_rtol).any(axis=2)  # [j, i]: i beats j
        dominated[a : a + step] = (better & ~worse).any(axis=0)
    return np.flatnonzero(~dominated)


@dataclass(frozen=True)
class Recommendation:
    """The recommended scheme and how it was chosen.

    Attributes
    ----------
    index
        Index of the recommended scheme among the candidates.
    rule
        ``"lexicographic"`` or ``"weighted"``.
    scores
        For the weighted rule, every scheme's weighted normalised sum (0 best);
        for the lexicographic rule, None.
    """

    index: int
    rule: str
    scores: FloatArray | None


def recommend(
    values: ArrayLike, criteria: Sequence[str], *, weights: Mapping[str, float] | None = None,
    tie_rtol: float = DEFAULT_TIE_RTOL,
) -> Recommendation:
    """One scheme by a documented rule.

    Without ``weights``: lexicographic in the order of ``criteria``; two values
    within ``tie_rtol`` times the larger tie, and the next criterion decides
    (then the scheme's order among the candidates). With ``weights`` (a
    non-negative weight per criterion, at least one positive): each criterion
    is normalised to [0, 1] over the candidates' finite values, 0 the best (a
    criterion equal for all counts 0, an infinite one 1), and the smallest
    weighted sum wins; a scheme infinite on a criterion of positive weight
    (singular, or unbounded forces) only if every scheme is.
    """
    names = check_criteria(criteria)
    c = costs(values, names)
    if weights is None:
        keep = np.arange(c.shape[0])
        for column in c.T:
            first = tie_groups(column[keep].tolist(), keep.tolist(), tie_rtol)[0]
            keep = keep[np.sort(first)]
        return Recommendation(int(keep[0]), "lexicographic", None)
    w = check_weights(weights, names)
    scores = _normalised(c) @ w
    unbounded = (np.isposinf(c) & (w > 0)).any(axis=1)  # infinite on a weighted criterion
    return Recommendation(int(np.lexsort((scores, unbounded))[0]), "weighted", scores)


def _normalised(c: FloatArray) -> FloatArray:
    """Each cost column mapped to [0, 1] over its finite values: 0 the best, 1 the worst.

    An infinite cost (a singular scheme's load, an unbounded scheme's dynamic
    criterion) counts 1, the worst, and does not stretch the scale of the
    others; a column whose finite values are all equal counts 0.
    """
    finite = np.isfinite(c)
    lo = np.where(finite, c, np.inf).min(axis=0)
    hi = np.where(finite, c, -np.inf).max(axis=0)
    with np.errstate(invalid="ignore"):  # a column without finite values: every cost 1
        span = np.where(hi > lo, hi - lo, 1.0)
        scaled = np.where(hi > lo, (np.where(finite, c, lo) - lo) / span, 0.0)
    return np.asarray(np.where(finite, scaled, np.where(c > 0, 1.0, 0.0)), dtype=float)
