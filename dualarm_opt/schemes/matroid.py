"""The valid actuated sets of a closed chain as the bases of a linear matroid.

With N an orthonormal basis of the null space of the scaled loop-closure
matrix K (n joints, rank r = 6 (k - 1) for k limbs), a set A of n - r
actuated joints is valid, K restricted to the passive joints P invertible,
exactly when the rows N_A are invertible (docs/screws.md derives it): the
valid sets are the bases of the linear matroid on the rows of N. This module
builds that matroid (:func:`null_space_matroid`, :func:`scheme_matroid`, or
:func:`row_matroid` from any row matrix, for another model's rows), tests
sets (:meth:`LinearMatroid.is_basis`, batched
:meth:`LinearMatroid.smallest_singular_values`), grows an independent set
one row at a time by Gram-Schmidt (:class:`RowSpan`, O(m^2) a test for the
mobility m) and
finds a maximum-weight basis by the greedy algorithm (:func:`greedy_basis`).
Weights become exact integer keys with the Table 2 tie rule built in
(:func:`tie_keys`), so every maximum is unique and equals the exhaustive
ranking's first.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray, as_array
from dualarm_opt.checks import is_real
from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError
from dualarm_opt.mechanism import Mechanism
from dualarm_opt.schemes.enumeration import DecisionGap
from dualarm_opt.schemes.screening import CHUNK
from dualarm_opt.schemes.screws import DEFAULT_RTOL, mechanism_chain


@dataclass(frozen=True)
class LinearMatroid:
    """The linear matroid of the rows of a matrix with orthonormal columns.

    A set of elements (row indices) is independent when its rows are
    linearly independent, judged by their smallest singular value against
    ``rtol`` (the columns are orthonormal, so the largest singular value of
    the whole matrix is 1 and the test is relative); its bases are the sets
    of ``rank`` independent rows.

    Attributes
    ----------
    rows
        The elements' rows, shape (n, rank), dimensionless, orthonormal columns.
    rtol
        The tolerance of every independence decision.
    gap
        How clearly the rank of the matrix the rows came from was decided
        (:class:`~dualarm_opt.schemes.enumeration.DecisionGap` of its
        singular values relative to the largest).
    """

    rows: FloatArray
    rtol: float
    gap: DecisionGap

    @property
    def n_elements(self) -> int:
        """Number of elements (joints)."""
        return int(self.rows.shape[0])

    @property
    def rank(self) -> int:
        """Size of every basis (the mobility, for a closure's null space)."""
        return int(self.rows.shape[1])

    def smallest_singular_values(self, sets: ArrayLike) -> FloatArray:
        """The smallest singular value of the rows of each set, shape (m,), for sets (m, s).

        ``s`` is at most :attr:`rank`; batched over :data:`~.screening.CHUNK` sets.
        """
        index = np.asarray(sets, dtype=np.intp)
        if index.ndim != 2 or index.shape[1] > self.rank:
            raise InvalidInputError(f"sets need shape (m, s) with s <= {self.rank}, got "
                                    f"{index.shape}")
        if index.shape[1] == 0:
            return np.ones(index.shape[0])
        parts = [np.linalg.svd(self.rows[index[a:a + CHUNK]], compute_uv=False)[:, -1]
                 for a in range(0, index.shape[0], CHUNK)]
        return np.concatenate(parts) if parts else np.zeros(0)

    def is_independent(self, elements: Iterable[int]) -> bool:
        """Whether the rows of ``elements`` (distinct, 0-based) are independent."""
        chosen = _distinct(elements, self.n_elements)
        if len(chosen) > self.rank:
            return False
        return bool(self.smallest_singular_values([chosen])[0] > self.rtol)

    def is_basis(self, elements: Iterable[int]) -> bool:
        """Whether ``elements`` is a basis: a valid actuated set, for a closure's null space."""
        chosen = _distinct(elements, self.n_elements)
        return len(chosen) == self.rank and self.is_independent(chosen)

    def contract(self, elements: Sequence[int]) -> LinearMatroid:
        """The contraction by independent ``elements``: their span projected out of every row.

        A set B is independent in it when B together with ``elements`` is
        independent here; its rank is ``rank - len(elements)``.
        """
        chosen = _distinct(elements, self.n_elements)
        if not chosen:
            return self
        if not self.is_independent(chosen):
            raise InvalidInputError(f"elements {chosen} are not independent: no contraction")
        q, _ = np.linalg.qr(self.rows[chosen].T, mode="complete")
        return LinearMatroid(self.rows @ q[:, len(chosen):], self.rtol, self.gap)


def _distinct(elements: Iterable[int], n: int) -> list[int]:
    """``elements`` as a list of distinct 0-based indices below ``n``, or an error."""
    chosen = [int(e) for e in elements]
    if len(set(chosen)) != len(chosen) or not all(0 <= e < n for e in chosen):
        raise InvalidInputError(f"elements {chosen}: distinct indices 0-{n - 1} are needed")
    return chosen


def _checked_rtol(rtol: float) -> float:
    if not (is_real(rtol) and 0 < rtol < 1):
        raise InvalidParameterError(f"rtol must lie in (0, 1), got {rtol!r}")
    return float(rtol)


def rank_gap(singular: FloatArray, rtol: float) -> tuple[int, DecisionGap]:
    """The numerical rank of singular values ``singular`` (descending) and its decision gap."""
    largest = float(singular[0]) if singular.size else 0.0
    relative = singular / largest if largest > 0.0 else np.zeros_like(singular)
    rank = int(np.sum(relative > rtol))
    dropped = relative[rank:]
    return rank, DecisionGap(float(dropped.max()) if dropped.size else 0.0,
                             float(relative[rank - 1]) if rank else None, rtol)


def row_matroid(rows: ArrayLike, rtol: float = DEFAULT_RTOL) -> LinearMatroid:
    """The linear matroid of the rows of any matrix (n, m), its rank decided by SVD.

    The rows are replaced by those of an orthonormal basis of the column
    space (the left singular vectors of the singular values above ``rtol``
    times the largest): an invertible change of coordinates, so every set
    keeps its independence, and the tests become relative. Another model's
    rows (an output frame's, say) give their matroid this way.
    """
    matrix = as_array(rows, (-1, -1), "rows")
    rtol = _checked_rtol(rtol)
    u, s, _ = np.linalg.svd(matrix, full_matrices=False)
    rank, gap = rank_gap(s, rtol)
    return LinearMatroid(np.ascontiguousarray(u[:, :rank]), rtol, gap)


def null_space_matroid(matrix: ArrayLike, rtol: float = DEFAULT_RTOL) -> LinearMatroid:
    """The linear matroid of the rows of an orthonormal null-space basis N of ``matrix`` (p, n).

    ``matrix`` is the scaled loop-closure matrix K, dimensionless
    (:func:`~dualarm_opt.schemes.screws.scale_twists`); its rank is the
    number of singular values above ``rtol`` times the largest (the
    enumeration's tolerance, :data:`~dualarm_opt.schemes.screws.DEFAULT_RTOL`),
    and N the right singular vectors of the others. Its bases are the valid
    actuated sets when K has full row rank.
    """
    k = as_array(matrix, (-1, -1), "matrix")
    rtol = _checked_rtol(rtol)
    _, s, vt = np.linalg.svd(k, full_matrices=True)
    rank, gap = rank_gap(s, rtol)
    return LinearMatroid(np.ascontiguousarray(vt[rank:].T), rtol, gap)


def scheme_matroid(mechanism: Mechanism, configuration: ArrayLike,
                   rtol: float = DEFAULT_RTOL) -> LinearMatroid:
    """The matroid of ``mechanism``'s actuated sets at ``configuration`` [rad, or mm].

    :func:`null_space_matroid` of the scaled loop-closure matrix of
    :func:`~dualarm_opt.schemes.screws.mechanism_chain`, the matrix the
    enumeration tests.
    """
    return null_space_matroid(mechanism_chain(mechanism, configuration)
                              .scaled_loop_closure_matrix, rtol)


class Decisions:
    """How clearly independence tests decided: the largest rejected, smallest accepted residual.

    Each test compares a row's distance from the span of the rows chosen
    before it (its Gram-Schmidt residual, dimensionless) with ``rtol``; a
    rejected residual bounds the smallest singular value of the dependent
    set from above.
    """

    def __init__(self, rtol: float) -> None:
        self.rtol = rtol
        self.largest_rejected = 0.0
        self.smallest_accepted = math.inf

    def note(self, residuals: FloatArray) -> None:
        """Note the residuals of several tests, each decided against ``rtol``."""
        values = np.ravel(residuals)
        accepted = values > self.rtol
        if accepted.any():
            self.smallest_accepted = min(self.smallest_accepted, float(values[accepted].min()))
        if not accepted.all():
            self.largest_rejected = max(self.largest_rejected, float(values[~accepted].max()))

    @property
    def gap(self) -> DecisionGap:
        """The decisions so far as a :class:`~dualarm_opt.schemes.enumeration.DecisionGap`."""
        smallest = None if math.isinf(self.smallest_accepted) else self.smallest_accepted
        return DecisionGap(self.largest_rejected, smallest, self.rtol)


class RowSpan:
    """An independent set of a :class:`LinearMatroid`, grown one element at a time.

    Keeps an orthonormal basis of the chosen rows (classical Gram-Schmidt,
    run twice for orthogonality to rounding): testing and adding an element
    costs O(t m) for t chosen rows of a matroid of rank m, so a greedy pass
    over n elements costs O(n m^2).
    """

    def __init__(self, matroid: LinearMatroid, decisions: Decisions | None = None) -> None:
        self._rows = matroid.rows
        self._rtol = matroid.rtol
        self._basis = np.zeros((matroid.rank, matroid.rank))
        self._decisions = decisions
        self.members: list[int] = []

    @property
    def full(self) -> bool:
        """Whether the chosen rows span the whole row space (a basis)."""
        return len(self.members) == self._basis.shape[0]

    def add(self, element: int) -> bool:
        """Add ``element`` if its row is independent of the chosen ones; say whether it was."""
        if self.full:
            return False
        q = self._basis[: len(self.members)]
        v = self._rows[element]
        for _ in range(2):
            v = v - (q @ v) @ q
        norm = float(np.linalg.norm(v))
        if self._decisions is not None:
            self._decisions.note(np.array([norm]))
        if norm <= self._rtol:
            return False
        self._basis[len(self.members)] = v / norm
        self.members.append(element)
        return True


def greedy_basis(
    matroid: LinearMatroid, keys: Sequence[int], *, forced_in: Sequence[int] = (),
    forced_out: Iterable[int] = (), decisions: Decisions | None = None,
) -> tuple[int, ...] | None:
    """The basis of largest total key holding ``forced_in`` and none of ``forced_out``.

    The greedy algorithm: ``forced_in`` first, then every other element by
    key, largest first, kept when independent of those kept. Exact on a
    matroid for any keys (it is the matroid's defining property); with
    distinct sums (:func:`tie_keys`) its basis is the unique maximum. None
    when no such basis exists. Returns the elements ascending.
    """
    span = RowSpan(matroid, decisions)
    if not all(span.add(e) for e in forced_in):
        return None
    excluded = set(forced_in) | set(forced_out)
    for e in sorted(range(matroid.n_elements), key=lambda e: -keys[e]):
        if span.full:
            break
        if e not in excluded:
            span.add(e)
    return tuple(sorted(span.members)) if span.full else None


def tie_keys(weights: Sequence[float]) -> tuple[int, ...]:
    """Exact integer keys ordering sets by weight, ties in Table 2 order.

    Key ``j`` (0-based, of n) is ``W_j 2^n - 2^(n - 1 - j)`` with ``W_j`` the
    weights scaled to integers by their common denominator (a float is a
    binary fraction, so the keys are exact). For two sets of one size the
    sums of keys compare as their weights, and where those are equal the
    set holding the smallest joint of their symmetric difference has the
    smaller sum: it comes later, as Table 2's order (by score, then joints
    descending: :meth:`~dualarm_opt.schemes.scheme.InputScheme.table_key`)
    puts it, and as ``--top`` lists ties. Every set has its own sum (the
    powers of two are distinct), so every maximum is unique.

    Examples
    --------
    >>> tie_keys([0.5, 0.25])  # 2 and 1 quarters, times 2^2, less 2^1 and 2^0
    (6, 3)
    """
    if not all(is_real(w) and math.isfinite(w) for w in weights):
        raise InvalidInputError("weights must be finite real numbers, one per joint")
    exact = [Fraction(w) for w in weights]
    scale = math.lcm(*(w.denominator for w in exact)) if exact else 1
    n = len(exact)
    return tuple(int(w * scale) * 2**n - 2 ** (n - 1 - j) for j, w in enumerate(exact))
