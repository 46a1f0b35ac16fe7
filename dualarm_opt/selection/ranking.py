"""Ranking candidates by one number each, with ties: the one score type of Q and every criterion.

Two values tie when they are equal or differ by at most a relative tolerance
times the larger magnitude; ties are grouped transitively along the sorted
order. Tied schemes share a competition rank and are reported together,
never as a winner and a loser.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import is_real
from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError
from dualarm_opt.physics.motion import scheme_indices
from dualarm_opt.schemes import InputScheme
from dualarm_opt.schemes.scheme import table_order

#: Default relative tolerance under which two values (Q or a criterion) tie.
DEFAULT_TIE_RTOL = 1e-6


def check_tie_rtol(rtol: object, name: str = "tie tolerance") -> float:
    """``rtol`` as a float in [0, 1), or :class:`.InvalidParameterError` naming ``name``."""
    if not (is_real(rtol) and 0 <= rtol < 1):
        raise InvalidParameterError(f"{name} must lie in [0, 1), got {rtol!r}")
    return float(rtol)


@dataclass(frozen=True)
class SchemeScore:
    """One candidate's value and rank under one ranking: Q (eq. 15) or a criterion.

    Attributes
    ----------
    scheme
        The input scheme.
    value
        The ranked value: Q of eq. (15) [rad^2/s^4, plus mm^2/s^4 for
        prismatic joints] in a Q ranking, else the criterion's value in the
        units of :data:`~dualarm_opt.selection.criteria.CRITERION_UNITS`.
    rank
        1-based competition rank (1 the best); tied schemes share the rank.
    tie_group
        Every scheme of this one's tie group, this one included, best first;
        one tuple shared by the whole group (so a ranking of g tied schemes
        holds g entries, not g squared).
    """

    scheme: InputScheme
    value: float
    rank: int
    tie_group: tuple[InputScheme, ...]

    @property
    def q_index(self) -> float:
        """The value under its name in a Q ranking: Q of eq. (15) [rad^2/s^4, mm^2/s^4]."""
        return self.value

    @property
    def tied_with(self) -> tuple[InputScheme, ...]:
        """The other schemes within the tie tolerance of this one."""
        return tuple(s for s in self.tie_group if s != self.scheme)


def _ties(a: ArrayLike, b: ArrayLike, rtol: float) -> np.ndarray:
    """Whether sorted costs ``a <= b`` tie, elementwise: equal, or within ``rtol`` of the larger."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    with np.errstate(invalid="ignore", over="ignore"):  # inf - inf; a difference beyond 1e308
        near = b - a <= rtol * np.maximum(np.maximum(np.abs(a), np.abs(b)), 1e-300)
    return np.asarray((a == b) | (np.isfinite(a) & np.isfinite(b) & near), dtype=bool)


def strictly_less(a: FloatArray, b: FloatArray, rtol: float) -> np.ndarray:
    """Elementwise ``a < b`` beyond a tie: ``_ties`` does not hold (broadcasting)."""
    return np.asarray((np.asarray(a) < np.asarray(b)) & ~_ties(a, b, rtol), dtype=bool)


def tie_groups(costs: Sequence[float], keys: Sequence[Any] | np.ndarray,
               rtol: float) -> list[list[int]]:
    """Indices sorted by cost (then ``keys``), best first, grouped into ties.

    Neighbours in the sorted order tie when ``_ties`` says so; groups are
    transitive along that order. ``keys`` are any comparable objects (sorted
    by Python), or numbers in a numpy array (such as :func:`table_positions`);
    the rest is vectorised.
    """
    values = np.asarray(costs, dtype=float).reshape(-1)
    if values.size == 0:
        return []
    if isinstance(keys, np.ndarray):
        by_key = keys
    else:
        by_key = np.empty(values.size, dtype=np.intp)
        by_key[sorted(range(values.size), key=keys.__getitem__)] = np.arange(values.size)
    order = np.lexsort((by_key, values))
    sorted_values = values[order]
    starts = np.flatnonzero(~_ties(sorted_values[:-1], sorted_values[1:], rtol)) + 1
    return [group.tolist() for group in np.split(order, starts)]


def table_positions(candidates: Sequence[InputScheme]) -> np.ndarray:
    """Each candidate's position in Table 2 order (:meth:`.InputScheme.table_key`), shape (m,).

    Sorted by numpy where the schemes actuate equally many joints (a
    mechanism's candidates do), else by their keys.
    """
    sizes = {len(c.joints) for c in candidates}
    if len(sizes) > 1:
        keys = [c.table_key() for c in candidates]
        order = np.array(sorted(range(len(keys)), key=keys.__getitem__), dtype=np.intp)
    else:
        joints = np.array([c.joints for c in candidates], dtype=np.intp).reshape(
            len(candidates), -1)
        order = table_order(joints, np.array([c.score for c in candidates]))
    positions = np.empty(len(candidates), dtype=np.intp)
    positions[order] = np.arange(len(candidates))
    return positions


def ranked(costs: Sequence[float], candidates: Sequence[InputScheme],
           rtol: float) -> list[tuple[int, int, tuple[InputScheme, ...]]]:
    """Competition ranking, best (smallest cost) first: each candidate's index, rank, tie group.

    Tied candidates (:func:`tie_groups`, ordered by Table 2 order within a
    tie) share the rank and one tuple of the group's schemes.
    """
    out: list[tuple[int, int, tuple[InputScheme, ...]]] = []
    rank = 1
    for group in tie_groups(costs, table_positions(candidates), rtol):
        members = tuple(candidates[j] for j in group)
        out.extend((k, rank, members) for k in group)
        rank += len(group)
    return out


def rank_values(values: Sequence[float], candidates: Sequence[InputScheme], rtol: float,
                *, maximised: bool = False) -> tuple[SchemeScore, ...]:
    """Rank the candidates by their ``values``, best first (the largest when ``maximised``).

    Values within ``rtol`` of each other (relative to the larger) tie and
    share a rank; equal infinite values tie too.
    """
    sign = -1.0 if maximised else 1.0
    return tuple(SchemeScore(candidates[k], float(values[k]), rank, group)
                 for k, rank, group in ranked([sign * v for v in values], candidates, rtol))


def rank_schemes(
    variances: ArrayLike, candidates: Sequence[InputScheme], rtol: float = DEFAULT_TIE_RTOL
) -> tuple[SchemeScore, ...]:
    """Rank candidates by Q, smallest first, grouping ties.

    Two schemes tie when their Q differ by at most ``rtol`` times the larger
    (ties are grouped transitively along the sorted order).

    Examples
    --------
    Joints 12 and 13 have equal variance, so two schemes that differ only
    there tie:

    >>> a = InputScheme((1, 2, 3, 4, 8, 9, 10, 12), 0, (7, 7))
    >>> b = InputScheme((1, 2, 3, 4, 8, 9, 10, 13), 0, (7, 7))
    >>> [s.rank for s in rank_schemes([1.0] * 11 + [0.0, 0.0, 1.0], [a, b])]
    [1, 1]
    """
    if not candidates:
        raise InvalidInputError("no candidate schemes to rank")
    check_tie_rtol(rtol)
    return rank_values(scheme_indices(variances, candidates), candidates, rtol)


def score_in(index: Mapping[InputScheme, SchemeScore], scheme: InputScheme) -> SchemeScore:
    """The entry of ``scheme`` in a ranking's index, or :class:`.InvalidInputError`."""
    if scheme not in index:
        raise InvalidInputError(f"scheme {scheme} is not a candidate")
    return index[scheme]
