"""Per-limb counts: the best common basis of the linear matroid and a partition matroid.

A scheme with at most ``caps[i]`` actuators on limb i (exactly, when the
caps sum to the rank, as the paper's 4 + 4) is a common basis of the linear
matroid of the actuated sets (:class:`~dualarm_opt.schemes.matroid.LinearMatroid`)
and the partition matroid of the limbs. :func:`max_weight_common_basis`
finds the one of largest total key by weighted matroid intersection: grow a
common independent set one element at a time along a shortest augmenting
path of the exchange graph (Bellman-Ford on the node lengths, fewest arcs
among the shortest), each set the heaviest of its size (Schrijver,
Combinatorial Optimization, ch. 41). Polynomial: rank augmentations, each
an exchange graph of n nodes built with one QR factorisation and searched
in at most n rounds of an n x n relaxation.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.schemes.matroid import Decisions, LinearMatroid

#: An integer array of the path search: int64 where the keys allow, else Python integers.
IntArray = np.ndarray[Any, Any]


def max_weight_common_basis(
    matroid: LinearMatroid, limbs: Sequence[int], caps: Sequence[int], keys: Sequence[int], *,
    forced_in: Sequence[int] = (), forced_out: Iterable[int] = (),
    decisions: Decisions | None = None,
) -> tuple[int, ...] | None:
    """The basis of largest total key with at most ``caps[limbs[e]]`` elements per limb.

    Parameters
    ----------
    matroid
        The linear matroid (its bases: the valid actuated sets).
    limbs
        The limb (0-based) of every element.
    caps
        Most elements of a basis on each limb.
    keys
        Exact integer weights (:func:`~dualarm_opt.schemes.matroid.tie_keys`).
    forced_in, forced_out
        Elements every basis returned must hold, and must not.
    decisions
        Where the independence decisions are noted, if anywhere.

    Returns
    -------
    The elements ascending, or None when no such basis exists.
    """
    if len(limbs) != matroid.n_elements or not all(0 <= b < len(caps) for b in limbs):
        raise InvalidInputError(f"limbs needs one limb index in 0-{len(caps) - 1} per element "
                                f"({matroid.n_elements})")
    left = list(caps)
    for e in forced_in:
        left[limbs[e]] -= 1
    if min(left, default=0) < 0 or not matroid.is_independent(forced_in):
        return None
    contracted = matroid.contract(forced_in)
    excluded = set(forced_in) | set(forced_out)
    free = [e for e in range(matroid.n_elements) if e not in excluded]
    current: list[int] = []
    while len(current) < contracted.rank:
        path = _augmenting_path(contracted, free, current, limbs, left, keys, decisions)
        if path is None:
            return None
        current = sorted(set(current).symmetric_difference(path))
    return tuple(sorted([*current, *forced_in]))


def _augmenting_path(
    matroid: LinearMatroid, free: Sequence[int], current: Sequence[int], limbs: Sequence[int],
    caps: Sequence[int], keys: Sequence[int], decisions: Decisions | None,
) -> list[int] | None:
    """The elements of a shortest augmenting path of ``current``'s exchange graph, or None.

    Nodes: the chosen elements, then the others of ``free``; arcs (chosen x
    -> other y) where swapping them keeps the rows independent, (y -> x)
    where it keeps the limb counts; sources the others that the rows
    accept, sinks those their limb accepts. Node lengths: a chosen element's
    key, minus an other's, so a path's length is the key the swap loses.
    """
    chosen = set(current)
    outside = [e for e in free if e not in chosen]
    sources, row_arcs = _row_exchanges(matroid, current, outside, decisions)
    limb_in = np.asarray([limbs[e] for e in current], dtype=np.intp)
    count = np.bincount(limb_in, minlength=len(caps))
    limb_out = np.asarray([limbs[e] for e in outside], dtype=np.intp)
    sinks = count[limb_out] < np.asarray(caps)[limb_out]
    limb_arcs = sinks[:, None] | (limb_out[:, None] == limb_in[None, :])  # (u, t): y -> x
    t, u = len(current), len(outside)
    arcs = np.zeros((t + u, t + u), dtype=bool)
    arcs[:t, t:] = row_arcs
    arcs[t:, :t] = limb_arcs
    lengths = [keys[e] for e in current] + [-keys[e] for e in outside]
    start = np.concatenate([np.zeros(t, dtype=bool), sources])
    end = np.concatenate([np.zeros(t, dtype=bool), sinks])
    nodes = _shortest_path(arcs, lengths, start, end)
    if nodes is None:
        return None
    order = [*current, *outside]
    return [order[v] for v in nodes]


def _row_exchanges(
    matroid: LinearMatroid, current: Sequence[int], outside: Sequence[int],
    decisions: Decisions | None,
) -> tuple[np.ndarray[Any, np.dtype[np.bool_]], np.ndarray[Any, np.dtype[np.bool_]]]:
    """Which others extend ``current`` (u,), and which swaps x out, y in stay independent (t, u).

    With the chosen rows ``R = T^T Q^T`` (QR of their transpose), an other
    row y is ``c R + r_y`` with ``r_y`` orthogonal to them; its distance from
    the span of the chosen rows but x is ``sqrt(|r_y|^2 + c_x^2 d_x^2)``,
    ``d_x = 1 / |row x of T^-1|`` the distance of row x from the other
    chosen ones. Each distance is compared with ``rtol``.
    """
    y = matroid.rows[list(outside)]
    if not current:
        residual = np.linalg.norm(y, axis=1)
        exchange = np.zeros((0, len(outside)))
    else:
        q, t = np.linalg.qr(matroid.rows[list(current)].T)
        z = y @ q
        rest = y - z @ q.T
        rest -= (rest @ q) @ q.T
        residual = np.linalg.norm(rest, axis=1)
        t_inv = np.linalg.inv(t)
        spread = 1.0 / np.linalg.norm(t_inv, axis=1)
        coefficients = z @ t_inv.T
        exchange = np.sqrt(residual[None, :] ** 2 + (coefficients.T * spread[:, None]) ** 2)
    if decisions is not None:
        decisions.note(residual)
        decisions.note(exchange)
    return residual > matroid.rtol, exchange > matroid.rtol


def _shortest_path(
    arcs: np.ndarray[Any, np.dtype[np.bool_]], lengths: Sequence[int],
    start: np.ndarray[Any, np.dtype[np.bool_]], end: np.ndarray[Any, np.dtype[np.bool_]],
) -> list[int] | None:
    """The nodes of a shortest start-to-end path by node lengths, fewest arcs among those.

    Bellman-Ford in rounds: round k holds the shortest length over paths of
    at most k arcs, each improvement keeping the node it came from; the
    first round whose best end node reaches the final best length gives a
    path of fewest arcs. Exact integer arithmetic (int64 where it cannot
    overflow). Ties go to the lowest node index, so the path is determined.
    """
    n = len(lengths)
    big = 2 * (n + 2) * (max((abs(v) for v in lengths), default=0) + 1)
    dtype: Any = np.int64 if 2 * big < 2**62 else object
    length = np.array(lengths, dtype=dtype)
    dist = np.where(start, length, big).astype(dtype)
    rounds, came_from = [dist], []
    for _ in range(n):
        reached = dist < big
        through = np.where(arcs & reached[:, None], dist[:, None] + length[None, :], big)
        best_from = np.argmin(through, axis=0)
        best = through[best_from, np.arange(n)]
        improved = best < dist
        if not improved.any():
            break
        dist = np.where(improved, best, dist).astype(dtype)
        rounds.append(dist)
        came_from.append(np.where(improved, best_from, -1))
    return _trace(rounds, came_from, end, big)


def _trace(rounds: list[IntArray], came_from: list[IntArray],
           end: np.ndarray[Any, np.dtype[np.bool_]], big: int) -> list[int] | None:
    """The path to the best end node in the first round that reaches its length, end last."""
    final = rounds[-1]
    if not (end & (final < big)).any():
        return None
    target = min(final[end])
    k = next(i for i, d in enumerate(rounds) if min(d[end]) == target)
    node = int(np.flatnonzero(end & (rounds[k] == target))[0])
    path = [node]
    while k > 0:
        if came_from[k - 1][node] < 0:
            k -= 1
            continue
        node = int(came_from[k - 1][node])
        path.append(node)
        k -= 1
    return path[::-1]
