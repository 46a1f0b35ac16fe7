"""The tuned rank test of passive sets: conditioning, screened and batched.

A passive set is valid when its block of the scaled loop-closure matrix is
regular; its conditioning is the block's smallest singular value relative to
the largest of K (:func:`conditioning`). Enumerations test many sets, so
:func:`chunked_conditioning` first bounds each block's smallest singular
value from above, by column pairs and by the diagonal of a QR
factorisation, and gives an exact value only to the blocks the bounds
leave open (exact wherever a set is valid): an SVD, or where the blocks are
larger than the secular test's, the iteration of
:mod:`~dualarm_opt.schemes.secular`. It runs over batches of :data:`CHUNK`
sets (:data:`SECULAR_BATCH` for the iteration) on threads
(:func:`on_threads`), and skips the screen when a pilot batch of
:data:`PILOT` sets shows that it does not pay (:data:`SCREEN_PAYS_BELOW`).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any, TypeVar

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.schemes.secular import (
    SecularFactors,
    complement_sets,
    secular_factors,
    smallest_singular_values,
)

#: What the work of :func:`on_threads` returns for one chunk.
Result = TypeVar("Result")

#: Passive sets tested per batch (bounds the memory of the batched QR and SVD).
CHUNK = 4096
#: Passive sets per batch of the secular iteration: long vectors keep the interpreter's share
#: small (it runs on many small numpy calls), at about 50 MB per (sets, a, r) array and
#: 160 MB at the peak of a Stewart-sized batch; over all cores at most
#: :data:`SECULAR_IN_FLIGHT` sets are worked on at once.
SECULAR_BATCH = 32768
#: Passive sets in the secular iteration at once, over all threads (bounds the memory).
SECULAR_IN_FLIGHT = 65536
#: Passive sets screened first, to decide whether the screen pays.
PILOT = 512
#: The QR screen is kept while at most this fraction of the pilot sets are valid.
SCREEN_PAYS_BELOW = 0.5


def conditioning(scaled_k: FloatArray, passive_sets: np.ndarray[Any, Any]) -> FloatArray:
    """Relative smallest singular value of passive blocks, batched.

    Parameters
    ----------
    scaled_k
        Scaled loop-closure matrices, shape (n, rows, n_joints).
    passive_sets
        0-based passive joint indices, shape (m, rows).

    Returns
    -------
    Array (n, m): smallest singular value of each passive block divided by the
    largest singular value of its configuration's K.
    """
    blocks = scaled_k[:, :, passive_sets]  # (n, rows, m, rows)
    blocks = np.moveaxis(blocks, 2, 1)  # (n, m, rows, rows)
    smallest = np.linalg.svd(blocks, compute_uv=False)[..., -1]
    largest = np.linalg.norm(scaled_k, ord=2, axis=(1, 2))
    return np.asarray(smallest / largest[:, None])


def _r_diagonal(blocks: FloatArray) -> FloatArray:
    """``|R_kk|`` of the QR factorisation of every block (m, n, n), shape (m, n).

    Modified Gram-Schmidt vectorised over the blocks, one column at a time:
    for many small blocks it is several times faster than numpy's batched
    ``qr``, which pays a LAPACK call per block. Its R is the exact R of a
    matrix within a few rounding errors of the block (MGS is backward stable
    for R), which is all the screen needs.
    """
    columns = np.array(np.swapaxes(blocks, 1, 2), dtype=float)  # (m, n, rows): contiguous
    n = columns.shape[1]
    diagonal = np.empty((columns.shape[0], n))
    for k in range(n):
        column = columns[:, k]
        norm = np.sqrt(np.einsum("mi,mi->m", column, column))
        diagonal[:, k] = norm
        if k + 1 < n:
            unit = column / np.where(norm > 0.0, norm, 1.0)[:, None]
            rest = columns[:, k + 1 :]
            rest -= np.einsum("mi,mji->mj", unit, rest)[:, :, None] * unit[:, None, :]
    return diagonal


def _pair_bounds(scaled_k: FloatArray, passive_sets: np.ndarray[Any, Any]) -> FloatArray:
    """An upper bound on the smallest singular value of each passive block, from column pairs.

    For unit ``x``, ``sigma_min(B) <= |B x|``: with ``x = e_i`` that is a
    column's norm, with ``x = (e_i -+ e_j) / sqrt(2)`` the distance between
    two columns (or their sum) over sqrt(2). Coinciding twists (the paper
    robot's parallelograms at its initial configuration) make most blocks
    singular, and this bound proves it for them at the cost of a table
    look-up, before any factorisation.
    """
    columns = scaled_k.T  # (n_joints, rows)
    difference = np.linalg.norm(columns[:, None] - columns[None], axis=2)
    total = np.linalg.norm(columns[:, None] + columns[None], axis=2)
    pair = np.minimum(difference, total) / np.sqrt(2.0)
    np.fill_diagonal(pair, np.linalg.norm(columns, axis=1))
    a, b = np.triu_indices(passive_sets.shape[1])  # every pair, and each column alone
    flat = passive_sets[:, a] * pair.shape[0] + passive_sets[:, b]  # one 1-D gather
    return np.asarray(pair.ravel()[flat].min(axis=1))


def _screened_conditioning(
    scaled_k: FloatArray, passive_sets: np.ndarray[Any, Any], rtol: float, *, screen: bool = True,
    factors: SecularFactors | None = None,
) -> FloatArray:
    """Conditioning of each passive block, exact wherever it exceeds ``rtol``.

    Two bounds screen the blocks first: :func:`_pair_bounds`, then a QR
    factorisation (no pivoting, :func:`_r_diagonal`) of the blocks it leaves:
    the smallest singular value of a square matrix is at most the smallest
    ``|R_kk|``, and a rank-deficient block has a column in the span of the
    ones before it, so ``R_kk`` vanishes there. Blocks whose bound is at most
    ``rtol`` are singular for certain and keep that bound; only the others
    need an exact value (:func:`_exact_conditioning`). With ``screen`` False
    every block gets its exact value: the same decisions and the same values
    above ``rtol``, cheaper when most blocks are regular.
    """
    largest = float(np.linalg.norm(scaled_k, ord=2))
    if largest == 0.0:  # no motion at all: every passive set is singular
        return np.zeros(passive_sets.shape[0])
    if not screen:
        return _exact_conditioning(scaled_k, passive_sets, largest, factors)
    bound = _pair_bounds(scaled_k, passive_sets) / largest
    open_ = np.flatnonzero(bound > rtol)
    if open_.size:
        blocks = np.moveaxis(scaled_k[:, passive_sets[open_]], 1, 0)
        bound[open_] = np.minimum(bound[open_], _r_diagonal(blocks).min(axis=1) / largest)
    maybe = np.flatnonzero(bound > rtol)
    if maybe.size:
        bound[maybe] = _exact_conditioning(scaled_k, passive_sets[maybe], largest, factors)
    return np.asarray(bound)


def _exact_conditioning(scaled_k: FloatArray, passive_sets: np.ndarray[Any, Any],
                        largest: float, factors: SecularFactors | None) -> FloatArray:
    """Each block's smallest singular value over ``largest``: by SVD, or the secular iteration.

    ``factors`` (:func:`secular_factors_if_cheaper`) choose the iteration of
    :func:`~dualarm_opt.schemes.secular.smallest_singular_values`: the SVD's
    value to rounding (certified to
    :data:`~dualarm_opt.schemes.secular.CERTIFIED_RTOL`), several times
    cheaper on the Stewart platform's 30 x 30 blocks.
    """
    if factors is None:
        blocks = np.moveaxis(scaled_k[:, passive_sets], 1, 0)  # (m, rows, rows)
        return np.asarray(np.linalg.svd(blocks, compute_uv=False)[:, -1] / largest)
    actuated = complement_sets(passive_sets, scaled_k.shape[1])
    return np.asarray(smallest_singular_values(scaled_k, factors, actuated,
                                               passive_sets).value / largest)


def secular_factors_if_cheaper(scaled_k: FloatArray, passive_count: int) -> SecularFactors | None:
    """:func:`~dualarm_opt.schemes.secular.secular_factors` where the secular iteration is cheaper.

    It is where the blocks are square and larger than the secular test's
    ``a x a`` (fewer actuated joints than passive ones), and ``K`` has full
    row rank; elsewhere None (the SVD is used).
    """
    rows, joints = scaled_k.shape
    if passive_count != rows or joints - rows >= rows:
        return None
    factors = secular_factors(scaled_k)
    return factors if factors.full_rank else None


def chunked_conditioning(
    scaled_k: FloatArray, passive: np.ndarray[Any, Any], rtol: float
) -> FloatArray:
    """``_screened_conditioning`` over batches of :data:`CHUNK` passive sets.

    Up to one batch is screened at once. Beyond that, the first
    :data:`PILOT` sets are screened; when more than
    :data:`SCREEN_PAYS_BELOW` of them turn out valid (the Stewart platform's
    93 %), the screen costs more than it saves and the other sets go straight
    to their exact values (the results are the same either way). Their
    batches run on threads, one per core: numpy's batched QR and SVD release
    the GIL, and each batch's result does not depend on the others.
    """
    factors = secular_factors_if_cheaper(scaled_k, passive.shape[1])
    if passive.shape[0] <= CHUNK:
        return _screened_conditioning(scaled_k, passive, rtol, factors=factors)
    first = _screened_conditioning(scaled_k, passive[:PILOT], rtol, factors=factors)
    screen = float(np.mean(first > rtol)) <= SCREEN_PAYS_BELOW
    rest = passive[PILOT:]
    size = CHUNK if screen or factors is None else SECULAR_BATCH
    parts = on_threads(lambda c: _screened_conditioning(scaled_k, rest[c], rtol, screen=screen,
                                                        factors=factors),
                       batches(rest.shape[0], size))
    return np.concatenate([first, *parts])


def batches(count: int, largest: int) -> list[np.ndarray[Any, np.dtype[np.intp]]]:
    """Indices ``range(count)`` in consecutive batches, one a core at least.

    Each holds at most ``largest``, and all cores' batches together at most
    :data:`SECULAR_IN_FLIGHT`; equal batches, as few as that allows: every
    batch's numpy calls then work on long vectors, and the threads of
    :func:`on_threads` share the work evenly.
    """
    cores = os.cpu_count() or 1
    largest = max(1, min(largest, SECULAR_IN_FLIGHT // cores))
    pieces = max(cores, -(-count // largest))
    return [part for part in np.array_split(np.arange(count), pieces) if part.size]


def on_threads(
    work: Callable[[np.ndarray[Any, Any]], Result], chunks: Sequence[np.ndarray[Any, Any]]
) -> list[Result]:
    """``work`` on every chunk, on one thread per core when there are several chunks."""
    threads = min(len(chunks), os.cpu_count() or 1)
    if threads <= 1:
        return [work(c) for c in chunks]
    with ThreadPoolExecutor(threads) as pool:
        return list(pool.map(work, chunks))
