"""The schemes of a tree with loops: the k best, how many there are, the designers' verdict.

At a closed configuration, the valid actuated sets of a mode are the bases
of a linear matroid (:mod:`~dualarm_opt.schemes.validity`). :func:`rank_tree_schemes`
finds the ``k`` best by a per-joint weight (default the base-proximity
scores) without trying every set: the greedy algorithm, or with per-group
counts weighted matroid intersection, and the Lawler-Murty ranking over
either (:func:`~dualarm_opt.schemes.best.rank_bases`). It counts the valid
sets exactly where the candidates are few (:data:`EXACT_COUNT_LIMIT`), else
estimates the count from seeded random sets with its interval; and where the
file names the designers' motors it says whether they are valid and where
they rank.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from itertools import combinations
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.checks import positive_int
from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.mechanism.tree import TreeMechanism
from dualarm_opt.schemes.best import rank_bases
from dualarm_opt.schemes.enumeration import DecisionGap
from dualarm_opt.schemes.matroid import Decisions, LinearMatroid, tie_keys
from dualarm_opt.schemes.sampling import SchemeCountEstimate, estimate_basis_count
from dualarm_opt.schemes.screws import DEFAULT_RTOL
from dualarm_opt.schemes.validity import MobilityAnalysis, Mode, analyse_mobility

#: The valid sets are counted one by one up to this many candidate sets, else estimated.
EXACT_COUNT_LIMIT = 200_000
#: The designers' motors are ranked among the best this many valid schemes at most.
RANK_SEARCH_LIMIT = 200


@dataclass(frozen=True)
class SchemeCount:
    """How many actuated sets are valid: exactly, or estimated.

    Attributes
    ----------
    candidates
        The sets of the right size on joints a valid set may use.
    exact
        The count, when every candidate was tested; else None.
    estimate
        The sampled estimate with its interval, when not.
    """

    candidates: int
    exact: int | None
    estimate: SchemeCountEstimate | None


@dataclass(frozen=True)
class DesignersVerdict:
    """The designers' motors judged as a scheme.

    Attributes
    ----------
    joints
        Their joints (0-based).
    valid
        Whether they form a valid scheme in the mode (on every joint, whatever
        ``actuatable`` and the per-group counts allow).
    weight
        Their total weight.
    rank
        Their place among the valid schemes by weight (1: the best), ties in
        Table 2 order; None when not valid, not ranked (``note``) or beyond
        :data:`RANK_SEARCH_LIMIT`.
    better
        How many valid schemes weigh strictly more (None where ``rank`` is):
        the rank without the tie order.
    reason
        Why they are not valid, if they are not.
    note
        Why a valid set is not ranked: a motor where ``actuatable`` allows
        none, or more motors in a group than the per-group count.
    """

    joints: tuple[int, ...]
    valid: bool
    weight: float
    rank: int | None
    better: int | None
    reason: str | None
    note: str | None


@dataclass(frozen=True)
class TreeSchemes:
    """The best schemes of a tree with loops at one configuration, and what else is known.

    Attributes
    ----------
    mode
        ``all`` or ``output``.
    analysis
        Mobility, output mobility and idle motions.
    schemes
        The best valid schemes, best first, each its joints (0-based, ascending).
    weights
        Each scheme's total weight.
    method
        ``greedy`` or ``intersection`` (per-group counts).
    parts_solved
        Greedy or intersection runs of the ranking.
    per_group
        Actuators per group, or None.
    count
        How many schemes are valid, of any split between the groups.
    designers
        The designers' motors judged, or None when the file names none.
    decision_gap
        How clearly the independence tests decided.
    """

    mode: Mode
    analysis: MobilityAnalysis
    schemes: tuple[tuple[int, ...], ...]
    weights: tuple[float, ...]
    method: Literal["greedy", "intersection"]
    parts_solved: int
    per_group: tuple[int, ...] | None
    count: SchemeCount
    designers: DesignersVerdict | None
    decision_gap: DecisionGap


def _group_caps(tree: TreeMechanism, per_group: int | Sequence[int], total: int) -> tuple[int,
                                                                                          ...]:
    sizes = tree.group_sizes
    caps = (per_group,) * len(sizes) if isinstance(per_group, int) else tuple(per_group)
    if len(caps) != len(sizes) or sum(caps) != total or not all(
            0 <= c <= n for c, n in zip(caps, sizes, strict=True)):
        raise InvalidInputError(f"per_group {list(caps)}: one count per group ({len(sizes)} "
                                f"groups of {list(sizes)} joints), summing to {total}",
                                parameter="per_group")
    return caps


def count_bases(matroid: LinearMatroid, seed: int = 0, known: int = 0) -> SchemeCount:
    """The valid sets counted among the sets of nonzero rows, or estimated beyond the limit.

    ``known``: how many valid sets are known (found by the ranking), a lower
    bound of an estimate's interval.
    """
    eligible = np.flatnonzero(np.linalg.norm(matroid.rows, axis=1) > matroid.rtol)
    candidates = math.comb(eligible.size, matroid.rank)
    if candidates <= EXACT_COUNT_LIMIT:
        sets = np.array(list(combinations(eligible.tolist(), matroid.rank)), dtype=np.intp)
        sets = sets.reshape(-1, matroid.rank)
        exact = int(np.sum(matroid.smallest_singular_values(sets) > matroid.rtol))
        return SchemeCount(candidates, exact, None)
    reduced = LinearMatroid(matroid.rows[eligible], matroid.rtol, matroid.gap)
    estimate = estimate_basis_count(reduced, seed=seed)
    if estimate.low < known:  # the ranking found more than the samples suggest
        estimate = replace(estimate, low=float(known), estimate=max(estimate.estimate, known),
                           high=max(estimate.high, float(known)))
    return SchemeCount(candidates, None, estimate)


@dataclass(frozen=True)
class _Ranking:
    """What a ranking needs: the matroid, the keys, the groups and their caps."""

    matroid: LinearMatroid
    keys: tuple[int, ...]
    limbs: list[int] | None
    caps: tuple[int, ...] | None

    def best(self, k: int, decisions: Decisions | None = None) -> tuple[list[tuple[int, ...]],
                                                                          int]:
        """The ``k`` best bases and the parts solved."""
        return rank_bases(self.matroid, self.keys, k, limbs=self.limbs, caps=self.caps,
                          decisions=decisions)

    def outside_caps(self, joints: tuple[int, ...]) -> int | None:
        """The first group holding more of ``joints`` than its cap, or None."""
        if self.limbs is None or self.caps is None:
            return None
        counts = np.bincount([self.limbs[j] for j in joints], minlength=len(self.caps))
        over = np.flatnonzero(counts > np.array(self.caps))
        return int(over[0]) if over.size else None


def _invalid_reason(tree: TreeMechanism, analysis: MobilityAnalysis, mode: Mode) -> str | None:
    """Why the designers' motors are no valid scheme in ``mode``, or None when they are one."""
    motors, matroid = tree.motors, analysis.matroid(mode)
    if len(motors) != matroid.rank:
        return f"{len(motors)} motors, but a valid scheme in mode {mode!r} has {matroid.rank}"
    if mode == "output" and set(motors) & set(analysis.idle_moved):
        moved = sorted(set(motors) & set(analysis.idle_moved))
        return f"an idle motion moves {tree.joint_names[moved[0]]!r}"
    if not matroid.is_basis(motors):
        return ("with them locked the mechanism can still move" if mode == "all" else
                "with them locked the output frame can still move")
    return None


def _verdict(tree: TreeMechanism, analysis: MobilityAnalysis, mode: Mode, ranking: _Ranking,
             weights: Sequence[float], found: list[tuple[int, ...]]) -> DesignersVerdict | None:
    """The designers' motors judged on the mode's whole matroid, then placed in the ranking."""
    motors = tree.motors
    if not motors:
        return None
    weight = math.fsum(weights[j] for j in motors)
    reason = _invalid_reason(tree, analysis, mode)
    if reason is not None:
        return DesignersVerdict(motors, False, weight, None, None, reason, None)
    outside = sorted(set(motors) - set(tree.actuatable))
    group = ranking.outside_caps(motors)
    if outside or group is not None:
        note = (f"{tree.joint_names[outside[0]]!r} is not actuatable" if outside else
                f"group {(group or 0) + 1} holds more motors than its count")
        return DesignersVerdict(motors, True, weight, None, None, None, note)
    listed = found if motors in found else ranking.best(RANK_SEARCH_LIMIT)[0]
    place = next((i + 1 for i, b in enumerate(listed) if b == motors), None)
    better = None if place is None else sum(
        1 for b in listed[:place] if math.fsum(weights[e] for e in b) > weight)
    return DesignersVerdict(motors, True, weight, place, better, None, None)


def rank_tree_schemes(
    tree: TreeMechanism, configuration: ArrayLike, *, mode: Mode | None = None, k: int = 5,
    per_group: int | Sequence[int] | None = None, weights: Sequence[float] | None = None,
    rtol: float = DEFAULT_RTOL, seed: int = 0,
) -> TreeSchemes:
    """The ``k`` best valid schemes of ``tree`` at a closed ``configuration`` (module docstring).

    Parameters
    ----------
    tree
        The mechanism.
    configuration
        A closed configuration [rad, or mm for a prismatic joint].
    mode
        ``all`` or ``output``; default ``output`` with an output frame, else ``all``.
    k
        How many schemes.
    per_group
        Actuators per group (the root's branches), one count for all or one
        per group; None: any split.
    weights
        A weight per independent joint; default the tree's scores.
    rtol
        The rank tolerance (relative).
    seed
        Seeds the count's random sets where it is estimated.
    """
    k = positive_int("k", k)
    analysis = analyse_mobility(tree, configuration, rtol)
    chosen_mode: Mode = analysis.default_mode if mode is None else mode
    matroid = analysis.matroid(chosen_mode, tree.actuatable)
    chosen = tuple(tree.joint_scores) if weights is None else tuple(float(w) for w in weights)
    if len(chosen) != tree.n_joints:
        raise InvalidInputError(f"weights needs {tree.n_joints} values, one per joint, got "
                                f"{len(chosen)}", parameter="weights")
    keys = tie_keys(chosen)
    caps = None if per_group is None else _group_caps(tree, per_group, matroid.rank)
    groups = list(dict.fromkeys(tree.groups))
    limbs = None if caps is None else [groups.index(g) for g in tree.groups]
    ranking = _Ranking(matroid, keys, limbs, caps)
    decisions = Decisions(matroid.rtol)
    found, solved = ranking.best(k, decisions)
    designers = _verdict(tree, analysis, chosen_mode, ranking, chosen, found)
    known = len(found) + int(designers is not None and designers.valid
                             and designers.joints not in found and designers.note is None)
    return TreeSchemes(
        mode=chosen_mode, analysis=analysis, schemes=tuple(found),
        weights=tuple(math.fsum(chosen[e] for e in b) for b in found),
        method="greedy" if caps is None else "intersection", parts_solved=solved,
        per_group=caps, count=count_bases(matroid, seed, known), designers=designers,
        decision_gap=decisions.gap)

