"""Smallest singular values of many square column blocks of one matrix, without their SVDs.

A passive block ``K_P`` of a loop-closure matrix ``K`` (``r x n``, full row
rank) leaves out the ``a = n - r`` actuated columns ``A``. With the SVD
``K = U diag(sigma) V_r^T``, ``D = diag(sigma^2)``, ``W = V_r[A]`` and ``N``
an orthonormal basis of the null space of ``K``, the block has the singular
values of ``V_r[P] diag(sigma)``, and for ``lambda < sigma_r^2``
(Woodbury's identity on ``K_P K_P^T = K K^T - K_A K_A^T``)::

    sigma_min(K_P)^2 > lambda  <=>  T(lambda) = N_A N_A^T - lambda W (D - lambda)^-1 W^T
                                    is positive definite,

the secular equation of the removed columns. ``T`` is ``a x a``: for the
Stewart platform 6 x 6 against the block's 30 x 30, built from one SVD of
``K`` shared by every block. :func:`exceeds` is that test, certified
against rounding; :func:`smallest_singular_values` finds each block's value
by Rayleigh quotient iteration, solving with ``K_P K_P^T - rho`` through
``T(rho)``, and certifies it from both sides (an upper bound by
construction, a lower one by :func:`exceeds`); a block it cannot certify
to :data:`CERTIFIED_RTOL` gets its SVD. The test squares the block's
condition number, so near-singular blocks are the ones that fall back.
:func:`log_volumes` is a cheaper proxy: the log of each block's squared
volume.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from dualarm_opt.arrays import FloatArray

#: A value is certified when its lower and upper bounds agree to this relative width.
CERTIFIED_RTOL = 1e-6
#: Inverse iteration steps on ``N_A N_A^T`` (a x a) that give the first iterate.
INVERSE_STEPS = 4
#: Rayleigh quotient iteration steps (cubically convergent near the value).
RAYLEIGH_STEPS = 3
#: Offset of each Rayleigh shift below its quotient, relative, and absolute in units of
#: ``sigma_1^2``: it keeps ``T(rho)`` regular to working precision once the quotient has
#: converged, and still amplifies the wanted vector about 1e10 times a step.
_SHIFT_OFFSET = 1e-10
_SHIFT_FLOOR = 1e3 * float(np.finfo(float).eps)
#: Rounding bound of ``T``, in units of machine epsilon per row of ``T``.
_ROUNDING = 16.0

IndexArray = np.ndarray[Any, np.dtype[np.intp]]


@dataclass(frozen=True)
class SecularFactors:
    """The SVD of one matrix ``K`` (``r x n``, full row rank) that every block test shares.

    Attributes
    ----------
    sigma
        Singular values of ``K``, descending, shape (r,).
    row_space
        ``V_r``: right singular vectors, shape (n, r).
    null_projector
        ``N N^T``: the orthogonal projector onto the null space of ``K``, shape (n, n).
    """

    sigma: FloatArray
    row_space: FloatArray
    null_projector: FloatArray

    @property
    def largest(self) -> float:
        """The largest singular value of ``K``."""
        return float(self.sigma[0])

    @property
    def full_rank(self) -> bool:
        """Whether ``K`` has full row rank beyond rounding (else every block is singular)."""
        return bool(self.sigma[-1] > self.sigma.size * np.finfo(float).eps * self.sigma[0])


def secular_factors(k: FloatArray) -> SecularFactors:
    """The shared factors of ``k``, shape (r, n) with r < n."""
    _, sigma, vt = np.linalg.svd(k, full_matrices=True)
    rows = k.shape[0]
    null = vt[rows:].T
    return SecularFactors(sigma, np.ascontiguousarray(vt[:rows].T), null @ null.T)


def complement_sets(passive: IndexArray, n: int) -> IndexArray:
    """The other columns of ``range(n)`` for each row of ``passive`` (m, r), sorted: (m, n - r)."""
    mask = np.ones((passive.shape[0], n), dtype=bool)
    mask[np.arange(passive.shape[0])[:, None], passive] = False
    return np.nonzero(mask)[1].reshape(passive.shape[0], n - passive.shape[1])


def _null_gram(factors: SecularFactors, actuated: IndexArray) -> FloatArray:
    """``N_A N_A^T`` for each actuated set (m, a), shape (m, a, a): ``T(0)``."""
    return np.asarray(factors.null_projector[actuated[:, :, None], actuated[:, None, :]])


@dataclass(frozen=True)
class _Blocks:
    """The ``a x a`` pieces of ``T`` for a batch of actuated sets ``A`` (shape (m, a))."""

    factors: SecularFactors
    removed: FloatArray  # W = V_r[A], (m, a, r)
    null_gram: FloatArray  # N_A N_A^T, (m, a, a)

    @classmethod
    def of(cls, factors: SecularFactors, actuated: IndexArray) -> _Blocks:
        """The pieces for the actuated sets ``actuated``."""
        return cls(factors, factors.row_space[actuated], _null_gram(factors, actuated))

    def t_matrix(self, lam: FloatArray) -> tuple[FloatArray, FloatArray]:
        """``T(lambda)`` and ``(D - lambda)^-1`` per block, for ``lambda`` below ``sigma_r^2``."""
        inverse = 1.0 / (self.factors.sigma[None, :] ** 2 - lam[:, None])
        weighted = self.removed * inverse[:, None, :]
        t = self.null_gram - lam[:, None, None] * (weighted @ np.swapaxes(self.removed, 1, 2))
        return t, inverse

    def rounding(self, lam: FloatArray) -> FloatArray:
        """A bound on the rounding error of the computed ``T(lambda)`` in the 2-norm."""
        gap = np.maximum(self.factors.sigma[-1] ** 2 - lam, 0.0)
        ratio = np.divide(np.abs(lam), gap, out=np.full(lam.shape, np.inf), where=gap > 0.0)
        return np.asarray(_ROUNDING * self.removed.shape[1] * np.finfo(float).eps * (1.0 + ratio))


def _entries(t: FloatArray) -> list[list[FloatArray]]:
    """The lower triangle of each matrix (m, a, a) as contiguous batch vectors: [i][j], j <= i.

    Small factorisations run fastest with the batch last: every step is then
    one operation on a contiguous vector of m numbers, where numpy's batched
    LAPACK pays a call per matrix and a batch-first loop strided access.
    """
    return [[np.ascontiguousarray(t[:, i, j]) for j in range(i + 1)] for i in range(t.shape[1])]


def _ldl(t: FloatArray, guard: bool) -> tuple[list[list[FloatArray]], list[FloatArray]]:
    """``t = L diag(d) L^T`` for each symmetric matrix (m, a, a), without pivoting.

    Returns the strictly lower entries of unit-diagonal ``L`` (as
    :func:`_entries`) and the pivots ``d``. With ``guard``, a pivot below
    rounding is replaced by a tiny one of its sign, as inverse iteration does
    (LAPACK's ``dstein``): the huge solution then points along the wanted
    vector. Without it a non-positive pivot is kept (the later ones are then void).
    """
    low = _entries(t)
    a = len(low)
    tiny = np.finfo(float).eps * np.maximum(np.abs(t).max(axis=(1, 2)), 1.0)  # T's scale: 1
    pivots: list[FloatArray] = []
    for k in range(a):
        d = low[k][k]
        if guard:
            d = np.where(np.abs(d) < tiny, np.copysign(tiny, d), d)
        pivots.append(d)
        safe = np.where(d != 0.0, d, 1.0)
        column = [low[i][k] / safe for i in range(k + 1, a)]
        for i in range(k + 1, a):
            for j in range(k + 1, i + 1):
                low[i][j] = low[i][j] - column[i - k - 1] * low[j][k]
        for i in range(k + 1, a):
            low[i][k] = column[i - k - 1]
    return low, pivots


def _cholesky_pivots(t: FloatArray) -> FloatArray:
    """The pivots of the ``L D L^T`` (so Cholesky) factorisation of each matrix, (m, a).

    Vectorised over the batch, so one indefinite matrix does not stop the
    others (numpy's batched ``cholesky`` raises); a non-positive pivot means
    the matrix is not positive definite, and the pivots after it are void.
    """
    return np.stack(_ldl(t, guard=False)[1], axis=1)


def _positive_definite(t: FloatArray, margin: FloatArray) -> np.ndarray[Any, np.dtype[np.bool_]]:
    """Whether ``t - margin I`` (per matrix) has a Cholesky factorisation."""
    shifted = t - margin[:, None, None] * np.eye(t.shape[1])
    return np.asarray(np.all(_cholesky_pivots(shifted) > 0.0, axis=1))


def exceeds(
    factors: SecularFactors, actuated: IndexArray, lam: FloatArray
) -> np.ndarray[Any, np.dtype[np.bool_]]:
    """Whether ``sigma_min(K_P)^2 > lam`` for each actuated set, certified against rounding.

    True only where ``T(lam)`` stays positive definite after removing a bound
    on its rounding error, so a True is certain; a False may be a near tie.
    """
    return _exceeds(_Blocks.of(factors, actuated), lam)


def _exceeds(blocks: _Blocks, lam: FloatArray) -> np.ndarray[Any, np.dtype[np.bool_]]:
    """:func:`exceeds` on prepared blocks."""
    below = lam < blocks.factors.sigma[-1] ** 2
    safe = np.where(below, lam, 0.0)
    t, _ = blocks.t_matrix(safe)
    return np.asarray(below & _positive_definite(t, blocks.rounding(safe)))


def log_volumes(factors: SecularFactors, actuated: IndexArray) -> FloatArray:
    """``log det T(0) = 2 log |det K_P| - log det(K K^T)`` per actuated set, shape (m,).

    The log of each block's squared volume relative to ``K``'s: a cheap
    proxy of its conditioning (``-inf`` for a singular block), from the
    Cholesky pivots of ``N_A N_A^T``.
    """
    pivots = _cholesky_pivots(_null_gram(factors, actuated))
    with np.errstate(divide="ignore"):
        return np.asarray(np.log(np.maximum(pivots, 0.0)).sum(axis=1))


def _solve(t: FloatArray, b: FloatArray) -> FloatArray:
    """``t x = b`` for each symmetric matrix (m, a, a), by a guarded ``L D L^T`` (:func:`_ldl`).

    No pivoting: ``T(rho)`` has at most the one negative eigenvalue of a
    shift above the wanted value, and a solve that loses accuracy only costs
    the block its certificate (and an SVD), never a wrong value.
    """
    low, pivots = _ldl(t, guard=True)
    a = len(low)
    y = [np.array(b[:, i]) for i in range(a)]
    for i in range(a):
        for j in range(i):
            y[i] -= low[i][j] * y[j]
    for i in range(a - 1, -1, -1):
        y[i] = y[i] / pivots[i]
        for j in range(i + 1, a):
            y[i] -= low[j][i] * y[j]
    return np.stack(y, axis=1)


def _shifted_solve(blocks: _Blocks, rho: FloatArray, x: FloatArray) -> FloatArray:
    """``(K_P K_P^T - rho)^-1 x`` in the coordinates of ``U`` (Woodbury through ``T(rho)``).

    With ``E = (D - rho)^-1`` and ``Z = diag(sigma) W^T``, the inverse is
    ``E + E Z T(rho)^-1 Z^T E``.
    """
    t, inverse = blocks.t_matrix(rho)
    ex = inverse * x
    sigma = blocks.factors.sigma
    zt_ex = np.einsum("mar,mr->ma", blocks.removed, sigma * ex)
    y = _solve(t, zt_ex)
    return np.asarray(ex + inverse * sigma * np.einsum("mar,ma->mr", blocks.removed, y))


def _images(factors: SecularFactors, actuated: IndexArray, x: FloatArray) -> FloatArray:
    """``V_r diag(sigma) x`` per block with its actuated entries zeroed, shape (m, n).

    Its passive entries are ``V_r[P] diag(sigma) x``, whose norm is the norm
    the block gives unit ``x``: computed so, with no cancellation.
    """
    image = (x * factors.sigma) @ factors.row_space.T
    np.put_along_axis(image, actuated, 0.0, axis=1)
    return np.asarray(image)


def _unit(x: FloatArray) -> FloatArray:
    """Rows of ``x`` scaled to unit length (zero rows stay zero: their blocks get the SVD)."""
    norm = np.linalg.norm(x, axis=1, keepdims=True)
    return np.asarray(x / np.where(norm > 0.0, norm, 1.0))


def _start(blocks: _Blocks, vectors: FloatArray | None) -> FloatArray:
    """The first iterate: one step of inverse iteration (shift 0) from a guess.

    Without ``vectors`` the guess comes from the small ``T(0) = N_A N_A^T``:
    inverse iteration gives its least eigenvector ``y``, and
    ``(K_P K_P^T)^-1`` maps nearly everything onto ``D^-1 Z y`` (Woodbury at
    shift 0). A unit joint-space vector ``u`` (zero at the actuated joints)
    near the block's smallest right singular vector gives the guess
    ``diag(sigma) V_r^T u`` (``K_P^T u`` in these coordinates).
    """
    if vectors is not None:
        guess = (vectors @ blocks.factors.row_space) * blocks.factors.sigma
    else:
        y = np.ones(blocks.null_gram.shape[:2])
        for _ in range(INVERSE_STEPS):
            y = _unit(_solve(blocks.null_gram, y))
        guess = np.einsum("mar,ma->mr", blocks.removed, y) / blocks.factors.sigma
    return _unit(_shifted_solve(blocks, np.zeros(guess.shape[0]), guess))


def _offset(rho: FloatArray, blocks: _Blocks) -> FloatArray:
    """The shift for quotient ``rho``: slightly below it (:data:`_SHIFT_OFFSET`)."""
    floor = _SHIFT_FLOOR * blocks.factors.largest**2
    return np.asarray(rho - np.maximum(_SHIFT_OFFSET * rho, floor))


def _rayleigh(blocks: _Blocks, actuated: IndexArray, vectors: FloatArray | None) -> FloatArray:
    """Each block's unit vector ``x`` (coordinates of ``U``) after Rayleigh quotient iteration."""
    x = _start(blocks, vectors)
    for _ in range(RAYLEIGH_STEPS):
        image = _images(blocks.factors, actuated, x)
        x = _unit(_shifted_solve(blocks, _offset(np.einsum("mn,mn->m", image, image), blocks), x))
    return x


def _slack(blocks: _Blocks, x: FloatArray, lam: FloatArray) -> FloatArray:
    """The relative step below ``lam`` at which :func:`_exceeds` can certify it, per block.

    Near the value ``lambda*``, the least eigenvalue of ``T(lambda)`` is about
    ``(lambda* - lambda) / (x^T D x - lambda*)`` for the unit eigenvector ``x``
    (its derivative along the null vector ``Z^T x``), so the test clears its
    rounding bound four times over at this step.
    """
    spread = np.einsum("mr,r,mr->m", x, blocks.factors.sigma**2, x) - lam
    floor = np.finfo(float).eps * blocks.factors.largest**2
    step = (4.0 * blocks.rounding(lam) * np.maximum(spread, floor)
            / np.maximum(lam, np.finfo(float).tiny))
    return np.asarray(np.maximum(1e-10, step))


@dataclass(frozen=True)
class BlockMinima:
    """The smallest singular value of each of m passive blocks and its right singular vector.

    Attributes
    ----------
    value
        Smallest singular values, shape (m,).
    vector
        Unit right singular vectors of the blocks in joint space, zero at the
        actuated joints, shape (m, n): the iteration's, also where the value
        came from an SVD, so ``|K_P u|`` is an upper bound of it
        (:func:`rayleigh_bounds`) and a start for a nearby configuration.
    """

    value: FloatArray
    vector: FloatArray


def smallest_singular_values(
    k: FloatArray, factors: SecularFactors, actuated: IndexArray, passive: IndexArray,
    vectors: FloatArray | None = None,
) -> BlockMinima:
    """The smallest singular value of each passive block ``k[:, passive[i]]``.

    ``factors`` are :func:`secular_factors` of ``k`` (full row rank), ``actuated``
    (m, a) and ``passive`` (m, r) the complementary column sets; ``vectors``
    (m, n), optional, joint-space guesses of the singular vectors (from a
    nearby configuration) shorten the iteration. Each value is the SVD's to
    within :data:`CERTIFIED_RTOL` (relative), proved by bounds on both sides
    (the rounding of ``T`` and the backward error of the SVD of ``k`` included),
    and in practice to 1e-10 or better; blocks that cannot be certified
    (near-singular ones, or an iteration that found another singular value)
    get their SVD.
    """
    blocks = _Blocks.of(factors, actuated)
    x = _rayleigh(blocks, actuated, vectors)
    image = _images(factors, actuated, x)
    value = np.linalg.norm(image, axis=1)
    vector = image / np.where(value > 0.0, value, 1.0)[:, None]
    slack = _slack(blocks, x, value**2)
    # The factors are exact for a K within `backward` of it (the SVD's backward error),
    # which moves both bounds by as much.
    backward = _ROUNDING * factors.row_space.shape[0] * np.finfo(float).eps * factors.largest
    with np.errstate(divide="ignore"):
        narrow = slack / 2.0 + 2.0 * backward / value <= CERTIFIED_RTOL
    certified = narrow & _exceeds(blocks, np.where(narrow, value**2 * (1.0 - slack), 0.0))
    doubtful = np.flatnonzero(~certified)
    if doubtful.size:
        exact = np.moveaxis(k[:, passive[doubtful]], 1, 0)
        value[doubtful] = np.linalg.svd(exact, compute_uv=False)[:, -1]
    return BlockMinima(value, vector)


def rayleigh_bounds(factors: SecularFactors, vectors: FloatArray) -> FloatArray:
    """``|K_P u|`` for unit joint-space vectors ``u`` (m, n), zero at the actuated joints.

    An upper bound of ``sigma_min(K_P)`` for any such ``u``, tight when ``u``
    is the block's singular vector: one matrix product for all blocks.
    """
    b = (vectors @ factors.row_space) * factors.sigma
    return np.asarray(np.linalg.norm(b, axis=1))
