"""Several criteria per scheme: their directions, the Pareto set, and one recommended scheme.

Every criterion is a number per candidate scheme; some are minimised (the
paper's Q, loads, speeds, power) and some maximised (the singularity margin
and the transmission). A scheme is in the **Pareto set** when no other scheme
is at least as good on every criterion and better on one. The recommended
scheme follows a documented rule: lexicographic (the first criterion decides,
ties within a relative tolerance go to the next) or, with weights, the
smallest weighted sum of the criteria normalised to [0, 1] over the
candidates (0 the best value, 1 the worst).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import registered_names
from dualarm_opt.exceptions import InvalidInputError

#: Every criterion and whether it is maximised (True) or minimised (False).
CRITERIA: dict[str, bool] = {
    "q_paper": False,
    "singularity_margin": True,
    "transmission": True,
    "peak_torque": False,
    "rms_torque": False,
    "peak_speed": False,
    "peak_power": False,
}


def check_criteria(criteria: Sequence[str]) -> tuple[str, ...]:
    """At least one registered criterion, none twice."""
    return registered_names("criterion", criteria, CRITERIA)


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


def pareto_set(values: ArrayLike, criteria: Sequence[str]) -> np.ndarray:
    """Indices (ascending) of the schemes no other scheme dominates.

    ``values`` holds each scheme's criteria (m, k) in the order of
    ``criteria``. Scheme ``j`` dominates ``i`` when it is at least as good on
    every criterion and strictly better on one; equal schemes do not
    dominate each other, so both stay.
    """
    c = costs(values, criteria)
    order = np.lexsort(c.T[::-1])  # by the first criterion, then the next ones
    front: list[int] = []
    for i in order:
        if front:
            members = c[front]
            dominated = np.all(members <= c[i], axis=1) & np.any(members < c[i], axis=1)
            if dominated.any():
                continue
        front.append(int(i))
    return np.sort(np.array(front, dtype=int))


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
    tie_rtol: float = 1e-6,
) -> Recommendation:
    """One scheme by a documented rule.

    Without ``weights``: lexicographic in the order of ``criteria``; two values
    within ``tie_rtol`` times the larger tie, and the next criterion decides
    (then the scheme's order among the candidates). With ``weights`` (a
    non-negative weight per criterion, at least one positive): each criterion
    is normalised to [0, 1] over the candidates, 0 the best (a criterion equal
    for all counts 0), and the smallest weighted sum wins.
    """
    names = check_criteria(criteria)
    c = costs(values, names)
    if weights is None:
        keep = np.arange(c.shape[0])
        for column in c.T:
            best = column[keep].min()
            keep = keep[column[keep] - best <= tie_rtol * max(abs(best), 1e-300)]
        return Recommendation(int(keep[0]), "lexicographic", None)
    unknown = sorted(set(weights) - set(names))
    if unknown:
        raise InvalidInputError(f"weights: {unknown[0]!r} is not one of the criteria "
                                f"{', '.join(names)}")
    w = np.array([float(weights.get(n, 0.0)) for n in names])
    if np.any(~np.isfinite(w)) or np.any(w < 0) or not np.any(w > 0):
        raise InvalidInputError("weights must be finite, non-negative, and one of them positive")
    lo, hi = c.min(axis=0), c.max(axis=0)
    span = np.where(hi > lo, hi - lo, 1.0)
    with np.errstate(invalid="ignore"):
        normalised = np.where(hi > lo, (c - lo) / span, 0.0)
    normalised = np.where(np.isnan(normalised), 1.0, normalised)  # infinite costs: worst
    scores = normalised @ w
    return Recommendation(int(np.argmin(scores)), "weighted", scores)
