"""The best input schemes without enumeration: greedy, intersection, Lawler-Murty ranking.

:func:`best_by_score` finds the k best valid schemes of a mechanism by a
per-joint weight (default the paper's base-proximity score), ties in Table 2
order as ``--top`` lists them, without trying every actuated set: the best
is a maximum-weight basis of the linear matroid of the actuated sets
(:func:`~dualarm_opt.schemes.matroid.greedy_basis`), or with per-limb
counts a maximum-weight common basis with the limbs' partition matroid
(:func:`~dualarm_opt.schemes.intersection.max_weight_common_basis`); the
k best come from :func:`lawler_murty`, which splits the remaining sets by
joints forced in and out and solves each part the same way.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import positive_int
from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.mechanism import Mechanism, check_mechanism
from dualarm_opt.schemes.enumeration import DecisionGap, per_limb_counts
from dualarm_opt.schemes.intersection import max_weight_common_basis
from dualarm_opt.schemes.matroid import (
    Decisions,
    LinearMatroid,
    greedy_basis,
    null_space_matroid,
    tie_keys,
)
from dualarm_opt.schemes.scheme import InputScheme, scheme_for
from dualarm_opt.schemes.screening import conditioning
from dualarm_opt.schemes.screws import DEFAULT_RTOL, mechanism_chain
from dualarm_opt.schemes.secular import complement_sets

#: Solves one part of the ranking: the best basis holding the first joints, none of the second.
PartSolver = Callable[[tuple[int, ...], frozenset[int]], tuple[int, ...] | None]


def lawler_murty(solve: PartSolver, keys: Sequence[int], k: int) -> tuple[list[tuple[int, ...]],
                                                                           int]:
    """The ``k`` bases of largest total key, best first, and the number of parts solved.

    Lawler-Murty ranking: the best basis of a part (joints forced in, joints
    forced out) is taken from a heap of parts; the rest of its part is split
    into disjoint parts, the i-th forcing in its first i - 1 free joints and
    forcing out its i-th, and each is solved by ``solve`` and pushed. Every
    basis lies in exactly one part, so the bases come out in order of their
    keys (distinct sums: :func:`~dualarm_opt.schemes.matroid.tie_keys`);
    about ``k`` times the rank parts are solved.
    """
    heap: list[tuple[int, int, tuple[int, ...], tuple[int, ...], frozenset[int]]] = []
    solved = 0

    def push(forced_in: tuple[int, ...], forced_out: frozenset[int]) -> None:
        nonlocal solved
        solved += 1
        basis = solve(forced_in, forced_out)
        if basis is not None:
            total = sum(keys[e] for e in basis)
            heapq.heappush(heap, (-total, solved, basis, forced_in, forced_out))

    push((), frozenset())
    ranked: list[tuple[int, ...]] = []
    while heap and len(ranked) < k:
        _, _, basis, forced_in, forced_out = heapq.heappop(heap)
        ranked.append(basis)
        if len(ranked) == k:
            break
        free = [e for e in basis if e not in forced_in]
        for i, e in enumerate(free):
            push((*forced_in, *free[:i]), forced_out | {e})
    return ranked, solved


def rank_bases(
    matroid: LinearMatroid, keys: Sequence[int], k: int, *,
    limbs: Sequence[int] | None = None, caps: Sequence[int] | None = None,
    decisions: Decisions | None = None,
) -> tuple[list[tuple[int, ...]], int]:
    """The ``k`` best bases of ``matroid`` by ``keys`` (0-based, ascending), and the parts solved.

    With ``limbs`` and ``caps`` only the bases with at most ``caps[i]``
    elements on limb i count, each part solved by weighted matroid
    intersection; without them, each by the greedy algorithm.
    """
    if (limbs is None) != (caps is None):
        raise InvalidInputError("give limbs and caps together, or neither")

    def solve(forced_in: tuple[int, ...], forced_out: frozenset[int]) -> tuple[int, ...] | None:
        if limbs is None or caps is None:
            return greedy_basis(matroid, keys, forced_in=forced_in, forced_out=forced_out,
                                decisions=decisions)
        return max_weight_common_basis(matroid, limbs, caps, keys, forced_in=forced_in,
                                       forced_out=forced_out, decisions=decisions)

    return lawler_murty(solve, keys, k)


@dataclass(frozen=True)
class RankedSchemes:
    """The k best valid schemes of a mechanism at one configuration, best first.

    Attributes
    ----------
    schemes
        The schemes, best first: by total weight, the highest first, ties in
        Table 2 order (the ranking ``--top`` prints). Fewer than asked when
        there are fewer valid schemes, none where K is rank deficient at the
        configuration (``rank_gap`` shows it: no scheme is valid there).
    weights
        Each scheme's total weight: the sum of its joints' weights, correctly
        rounded (``math.fsum``); the paper's score by default.
    conditioning
        Each scheme's conditioning as the enumeration gives it: the
        smallest singular value of the scaled K on its passive joints over
        the largest of K (dimensionless).
    method
        ``"greedy"`` (every valid scheme) or ``"intersection"`` (per-limb counts).
    parts_solved
        Greedy or intersection runs: 1 for the best alone, more for the
        Lawler-Murty ranking of k > 1.
    per_limb
        The actuators of each limb, or None (every valid scheme).
    joint_weights
        The weight of every joint used, joint after joint.
    rank_gap
        How clearly the rank of K was decided (its singular values over the
        largest): the null space the matroid is built on.
    decision_gap
        How clearly the independence tests decided: the largest Gram-Schmidt
        residual judged dependent and the smallest judged independent, both
        dimensionless (an upper bound on the smallest singular value of the
        rows of N tested); ``decision_gap.sensitive`` warns that the
        tolerance is near a decision.
    configuration
        The configuration [rad, or mm for a prismatic joint].
    """

    schemes: tuple[InputScheme, ...]
    weights: tuple[float, ...]
    conditioning: tuple[float, ...]
    method: Literal["greedy", "intersection"]
    parts_solved: int
    per_limb: tuple[int, ...] | None
    joint_weights: tuple[float, ...]
    rank_gap: DecisionGap
    decision_gap: DecisionGap
    configuration: FloatArray


def best_by_score(
    mechanism: Mechanism, configuration: ArrayLike, *, k: int = 1,
    per_limb: int | Sequence[int] | None = None, weights: Sequence[float] | None = None,
    rtol: float = DEFAULT_RTOL,
) -> RankedSchemes:
    """The ``k`` best valid schemes of ``mechanism`` at ``configuration``, without enumeration.

    Parameters
    ----------
    mechanism
        The mechanism.
    configuration
        Its joint values [rad, or mm for a prismatic joint].
    k
        How many schemes (at least 1).
    per_limb
        None: every valid scheme competes (``all``). Otherwise the actuators
        of each limb, one count for every limb or one per limb summing to
        the mobility, as :func:`~dualarm_opt.schemes.enumeration.enumerate_schemes` takes them.
    weights
        A weight per joint, joint after joint (any finite reals); default
        the mechanism's base-proximity scores.
    rtol
        The rank tolerance, the enumeration's (relative, dimensionless).

    Examples
    --------
    >>> from dualarm_opt.mechanism import get_mechanism, get_study_defaults
    >>> paper = get_mechanism("paper")
    >>> q = paper.configuration(get_study_defaults("paper").reference_configuration)
    >>> print(best_by_score(paper, q, per_limb=4).schemes[0])
    2 3 4 7 8 9 10 11 (48)
    """
    q = check_mechanism(mechanism).check_configuration(configuration, "configuration")
    k = positive_int("k", k)
    chain = mechanism_chain(mechanism, q)
    chosen = tuple(mechanism.joint_scores) if weights is None else tuple(weights)
    if len(chosen) != mechanism.n_joints:
        raise InvalidInputError(f"weights needs {mechanism.n_joints} values, one per joint, got "
                                f"{len(chosen)}")
    keys = tie_keys(chosen)
    counts = None if per_limb is None else per_limb_counts(per_limb, chain)
    matroid = null_space_matroid(chain.scaled_loop_closure_matrix, rtol)
    decisions = Decisions(matroid.rtol)
    bases: list[tuple[int, ...]] = []
    solved = 0
    if matroid.rank == chain.n_joints - chain.n_passive:  # else K is rank deficient: none valid
        limbs = np.repeat(np.arange(len(chain.limb_sizes)), chain.limb_sizes).tolist()
        bases, solved = rank_bases(matroid, keys, k,
                                   limbs=None if counts is None else limbs, caps=counts,
                                   decisions=decisions)
    schemes = tuple(scheme_for(mechanism, [e + 1 for e in b]) for b in bases)
    return RankedSchemes(
        schemes=schemes,
        weights=tuple(math.fsum(chosen[e] for e in b) for b in bases),
        conditioning=_conditioning(chain.scaled_loop_closure_matrix, bases),
        method="greedy" if counts is None else "intersection",
        parts_solved=solved, per_limb=counts, joint_weights=tuple(float(w) for w in chosen),
        rank_gap=matroid.gap, decision_gap=decisions.gap, configuration=q,
    )


def _conditioning(scaled_k: FloatArray, bases: Sequence[tuple[int, ...]]) -> tuple[float, ...]:
    """The enumeration's conditioning of each basis's passive joints (the other joints)."""
    if not bases:
        return ()
    passive = complement_sets(np.asarray(bases, dtype=np.intp), scaled_k.shape[1])
    return tuple(float(c) for c in conditioning(scaled_k[None], passive)[0])
