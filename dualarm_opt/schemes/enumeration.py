"""Enumeration of the valid input schemes of a closed chain at one configuration.

Locking the actuated joints must leave the platform no motion: the
loop-closure matrix restricted to the passive joints must be square and
invertible. For two limbs that is the paper's test, rank 6 of the six passive
twists (section 2.1.3); for k limbs the rank is 6 (k - 1). Every passive set
is tried (:func:`enumerate_chain_schemes`, :func:`enumerate_schemes`), or
only the balanced ones when there are too many (:data:`MAX_ALL_SUBSETS`),
with the screened rank test of :mod:`dualarm_opt.schemes.screening`. The
result (:class:`.SchemeEnumeration`) holds the valid schemes, the balanced
ones (``per_limb`` actuators on each limb, :func:`per_limb_counts`) and the
candidates, and how clearly the test decided (:class:`.DecisionGap`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from itertools import combinations, pairwise
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualarm_opt.arrays import FloatArray
from dualarm_opt.checks import is_integer
from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError
from dualarm_opt.mechanism import Mechanism, check_mechanism
from dualarm_opt.schemes.scheme import InputScheme, split_text, table_order
from dualarm_opt.schemes.screening import chunked_conditioning
from dualarm_opt.schemes.screws import DEFAULT_RTOL, ClosedChain, mechanism_chain

#: A decision gap narrower than this factor makes the counts sensitive to the tolerance.
SENSITIVE_GAP = 100.0


@dataclass(frozen=True)
class DecisionGap:
    """How clearly the rank test separated the singular passive sets from the regular ones.

    Attributes
    ----------
    largest_singular
        The largest relative smallest singular value among the sets judged
        singular, 0 when there are none: exact where it lies within
        :data:`SENSITIVE_GAP` of ``smallest_regular``, else possibly the
        screen's upper bound on it (still that far below).
    smallest_regular
        The smallest among the sets judged regular (valid), None when none is.
    rtol
        The tolerance between them.
    """

    largest_singular: float
    smallest_regular: float | None
    rtol: float

    @property
    def ratio(self) -> float:
        """``smallest_regular / largest_singular`` (infinite when either side is empty or 0)."""
        if self.smallest_regular is None or self.largest_singular == 0.0:
            return math.inf
        return self.smallest_regular / self.largest_singular

    @property
    def sensitive(self) -> bool:
        """Whether the two sides lie within :data:`SENSITIVE_GAP` of each other.

        Then the count depends on the tolerance at this configuration (a pose
        near a singular one): a slightly different tolerance, or another
        library's, counts differently.
        """
        return self.ratio < SENSITIVE_GAP


def _decision_gap(scaled_k: FloatArray, passive: NDArray[np.intp], cond: FloatArray,
                  rtol: float) -> DecisionGap:
    """The :class:`.DecisionGap` of screened values ``cond`` (upper bounds where singular).

    A singular set whose bound could lie within :data:`SENSITIVE_GAP` of the
    smallest regular value gets its exact value by SVD; the others keep
    their bounds, which are far enough below not to matter.
    """
    singular = cond <= rtol
    regular = cond[~singular]
    smallest = float(regular.min()) if regular.size else None
    values = cond[singular].copy()
    near = np.flatnonzero(values > (smallest or rtol) / SENSITIVE_GAP)
    norm = float(np.linalg.norm(scaled_k, ord=2))
    if near.size and norm > 0.0:
        blocks = np.moveaxis(scaled_k[:, passive[singular][near]], 1, 0)
        values[near] = np.linalg.svd(blocks, compute_uv=False)[:, -1] / norm
    return DecisionGap(float(values.max()) if values.size else 0.0, smallest, rtol)


@dataclass(frozen=True)
class SchemeEnumeration:
    """Every valid input scheme of a closed chain at one configuration.

    Attributes
    ----------
    n_subsets
        Number of passive sets tried (3003 for the paper's robot).
    valid_count
        Number of passive sets of full rank (6 (k - 1) for k limbs: 6 for
        two, 30 for a Stewart platform): the number of valid schemes.
    valid
        Every valid scheme, in Table 2 order.
    balanced
        The valid schemes with ``per_limb[i]`` actuators on limb ``i``.
    candidates
        The balanced schemes with score >= ``min_score``.
    conditioning
        Relative smallest scaled singular value of each valid scheme.
    min_score, per_limb
        The thresholds used: the score, and the actuators of each limb.
    configuration
        The configuration analysed, when there is one: every independent joint
        [rad, or mm for a prismatic joint].
    balanced_only
        Whether only the balanced passive sets were tried (``n_subsets`` and
        ``valid`` then count balanced sets only).
    gap
        How clearly the singular and the regular sets were apart
        (:class:`.DecisionGap`; ``gap.sensitive`` warns of a near-singular pose).
    """

    n_subsets: int
    valid_count: int
    valid: tuple[InputScheme, ...]
    balanced: tuple[InputScheme, ...]
    candidates: tuple[InputScheme, ...]
    conditioning: dict[InputScheme, float]
    min_score: int
    per_limb: tuple[int, ...]
    configuration: FloatArray | None = None
    balanced_only: bool = False
    gap: DecisionGap | None = None


#: Up to this many passive sets, every subset is tried; beyond it only the balanced ones.
MAX_ALL_SUBSETS = 200_000
#: Most passive sets one enumeration examines (:func:`passive_set_count`); more raise
#: :class:`~dualarm_opt.exceptions.InvalidParameterError` before any set is built (they are
#: counted, not listed, so the refusal is immediate). Each set examined costs an SVD and each
#: valid one a scheme of about 1.7 KB: two limbs of 21 joints, 1,768,900 balanced sets, all
#: valid at a generic configuration, take 23 s and 2.9 GiB on this project's 2-core machine,
#: and every subset of the Stewart platform, C(36, 6) = 1,947,792 sets of 30 x 30 blocks
#: (its default tries the 46,656 balanced ones), 67 s and 1.6 GiB: inside a 24 GiB machine
#: with room to spare. Two limbs of 22 joints (2,371,600 balanced sets) are refused, and so
#: are two of 30 (16,483,600 sets, which once took 12 GiB and gave no result in 90 s).
MAX_PASSIVE_SETS = 2_000_000


def _balanced_passive_sets(limb_sizes: Sequence[int], per_limb: Sequence[int]) -> FloatArray:
    """The passive sets of the balanced schemes: the product of per-limb choices, 0-based.

    Built without a Python loop over sets: one index grid over the per-limb
    combinations (for example 6^6 = 46,656 sets for a Stewart platform).
    """
    starts = np.cumsum((0, *limb_sizes))
    sets = [list(combinations(range(a, b), b - a - c))
            for (a, b), c in zip(pairwise(starts), per_limb, strict=True)]
    choices = [np.array(c, dtype=int).reshape(len(c), -1 if c[0] else 0) for c in sets]
    grid = np.indices([len(c) for c in choices]).reshape(len(choices), -1).T
    return np.concatenate([c[grid[:, i]] for i, c in enumerate(choices)], axis=1)


def passive_set_count(
    limb_sizes: Sequence[int], n_passive: int, per_limb: int | Sequence[int],
    balanced_only: bool
) -> int:
    """How many passive sets an enumeration examines (counted, never built).

    The balanced sets (``balanced_only``) are the product over the limbs of
    ``C(n_i, n_i - per_limb[i])``; every subset is ``C(sum n_i, n_passive)``.
    """
    if balanced_only:
        counts = (list(per_limb) if isinstance(per_limb, Sequence)
                  else [int(per_limb)] * len(limb_sizes))
        return math.prod(math.comb(n, n - c) for n, c in zip(limb_sizes, counts, strict=True))
    return math.comb(sum(limb_sizes), n_passive)


def enumeration_size(chain: ClosedChain, per_limb: Sequence[int]) -> int:
    """How many passive sets :func:`enumerate_schemes` examines on ``chain`` (never built)."""
    return passive_set_count(chain.limb_sizes, chain.n_passive, per_limb,
                             _default_balanced_only(chain))


def _default_balanced_only(chain: ClosedChain) -> bool:
    """Whether an enumeration tries only the balanced sets by default (:data:`MAX_ALL_SUBSETS`)."""
    return math.comb(chain.n_joints, chain.n_passive) > MAX_ALL_SUBSETS


def _check_size(chain: ClosedChain, per_limb: Sequence[int], balanced_only: bool,
                what: str) -> None:
    """Refuse an enumeration of more than :data:`MAX_PASSIVE_SETS` passive sets, naming why."""
    count = passive_set_count(chain.limb_sizes, chain.n_passive, per_limb, balanced_only)
    if count <= MAX_PASSIVE_SETS:
        return
    sizes = ", ".join(map(str, chain.limb_sizes))
    if balanced_only:
        product = " x ".join(f"C({n}, {n - c})" for n, c in zip(chain.limb_sizes, per_limb,
                                                                 strict=True))
        how = (f"the balanced ones, {product}, for limbs of {sizes} independent joints and "
               + (f"{per_limb[0]} actuators each" if len(set(per_limb)) == 1 else
                  f"{split_text(per_limb)} actuators"))
    else:
        how = f"every subset, C({chain.n_joints}, {chain.n_passive}), for limbs of {sizes} joints"
    raise InvalidParameterError(
        f"{what}: its schemes need {count:,} passive sets to be examined ({how}); an "
        f"enumeration examines at most {MAX_PASSIVE_SETS:,} (MAX_PASSIVE_SETS): use limbs "
        "with fewer independent joints"
    )


@lru_cache(maxsize=8)
def _passive_sets(n_joints: int, n_passive: int) -> FloatArray:
    """All passive sets as 0-based indices, shape (C(n, k), k); read-only."""
    sets = np.array(list(combinations(range(n_joints), n_passive)), dtype=int)
    sets.setflags(write=False)
    return sets


def _example_splits(n_actuated: int, limb_sizes: Sequence[int]) -> list[tuple[int, ...]]:
    """Up to two per-limb splits of ``n_actuated`` that fit the limbs, as even as possible."""
    k = len(limb_sizes)
    base, extra = divmod(n_actuated, k)
    first = tuple(base + (i < extra) for i in range(k))
    splits = [first, tuple(reversed(first))] if extra else [first]
    return [c for c in dict.fromkeys(splits) if all(0 <= a <= n for a, n in
                                                    zip(c, limb_sizes, strict=True))]


def per_limb_counts(per_limb: int | Sequence[int], chain: ClosedChain) -> tuple[int, ...]:
    """The actuators of each limb: one count for every limb, or one count per limb.

    The counts must be integers, one per limb, each at most its limb's
    independent joints, summing to the mobility; otherwise
    :class:`.InvalidParameterError` says which rule fails and what would be valid.
    """
    n_actuated = chain.n_joints - chain.n_passive
    sizes = chain.limb_sizes
    if isinstance(per_limb, np.ndarray) and per_limb.ndim == 1:
        per_limb = per_limb.tolist()
    if is_integer(per_limb):
        counts: tuple[Any, ...] = (per_limb,) * len(sizes)
    elif isinstance(per_limb, Sequence) and not isinstance(per_limb, str):
        counts = tuple(per_limb)
    else:
        counts = ()
    problem = _split_problem(counts, sizes, n_actuated)
    if problem is None:
        return tuple(int(c) for c in counts)
    examples = " or ".join(",".join(map(str, c)) for c in _example_splits(n_actuated, sizes))
    raise InvalidParameterError(
        f"per-limb count {per_limb!r} allows no balanced scheme: {problem}; the counts "
        f"must sum to the mobility {n_actuated}" + (f", e.g. {examples}" if examples else ""))


def _split_problem(counts: tuple[Any, ...], sizes: Sequence[int], n_actuated: int) -> str | None:
    """Why ``counts`` is not a split of ``n_actuated`` actuators over limbs of ``sizes``."""
    if not counts or not all(is_integer(c) for c in counts):
        return "give one integer for every limb, or one integer per limb"
    if len(counts) != len(sizes):
        return f"{len(counts)} counts for {len(sizes)} limbs"
    for k, (c, n) in enumerate(zip(counts, sizes, strict=True)):
        if not 0 <= c <= n:
            return f"limb {k + 1} has {n} independent joints, so its count must lie in [0, {n}]"
    if sum(counts) != n_actuated:
        return f"they sum to {sum(counts)}"
    return None


def _check_min_score(
    chain: ClosedChain, joint_scores: Sequence[int], per_limb: Sequence[int], min_score: int
) -> None:
    """Reject a ``min_score`` that no balanced scheme can meet."""
    starts = np.cumsum((0, *chain.limb_sizes))
    best = sum(sum(sorted(joint_scores[a:b], reverse=True)[:c])
               for (a, b), c in zip(pairwise(starts), per_limb, strict=True))
    if not is_integer(min_score) or min_score > best:
        raise InvalidParameterError(
            f"min_score {min_score!r} is above the largest score a balanced scheme can have "
            f"({best})"
        )


def enumerate_chain_schemes(
    chain: ClosedChain,
    joint_scores: Sequence[int],
    *,
    per_limb: int | Sequence[int],
    min_score: int,
    rtol: float = DEFAULT_RTOL,
    configuration: FloatArray | None = None,
    balanced_only: bool | None = None,
) -> SchemeEnumeration:
    """Enumerate the valid schemes of any closed chain, batched over the subsets.

    Parameters
    ----------
    chain
        The closed chain.
    joint_scores
        Base-proximity score of every joint.
    per_limb
        Actuators per limb of a balanced scheme.
    min_score
        Candidate threshold on the score.
    rtol
        Validity threshold on the relative smallest scaled singular value.
    configuration
        The configuration the chain's twists belong to [rad, or mm for a prismatic
        joint], kept in the result.
    balanced_only
        Try only the balanced passive sets (then ``valid`` holds only
        balanced schemes). Default: every subset when there are at most
        :data:`MAX_ALL_SUBSETS`, else only the balanced ones.

    Raises
    ------
    ~dualarm_opt.exceptions.InvalidParameterError
        When more than :data:`MAX_PASSIVE_SETS` passive sets would be
        examined (checked before any is built).
    """
    _check_scores_and_rtol(chain, joint_scores, rtol)
    per_limb = per_limb_counts(per_limb, chain)
    _check_min_score(chain, joint_scores, per_limb, min_score)
    passive, balanced_only = _sets_to_try(chain, per_limb, balanced_only)
    cond = chunked_conditioning(chain.scaled_loop_closure_matrix, passive, rtol)
    gap = _decision_gap(chain.scaled_loop_closure_matrix, passive, cond, rtol)
    keep = np.flatnonzero(cond > rtol)
    rows = _valid_rows(chain, joint_scores, per_limb, passive[keep], cond[keep])
    balanced = tuple(scheme for scheme, _, b in rows if b)
    return SchemeEnumeration(
        n_subsets=passive.shape[0],
        valid_count=len(rows),
        valid=tuple(scheme for scheme, _, _ in rows),
        balanced=balanced,
        candidates=tuple(scheme for scheme in balanced if scheme.score >= min_score),
        conditioning={scheme: c for scheme, c, _ in rows},
        min_score=min_score,
        per_limb=per_limb,
        configuration=configuration,
        balanced_only=balanced_only,
        gap=gap,
    )


def _check_scores_and_rtol(chain: ClosedChain, joint_scores: Sequence[int], rtol: float) -> None:
    """Refuse a score list of the wrong length and a tolerance outside (0, 1)."""
    if len(joint_scores) != chain.n_joints:
        raise InvalidInputError(
            f"joint_scores needs {chain.n_joints} values, got {len(joint_scores)}"
        )
    if not 0 < rtol < 1:
        raise InvalidParameterError(f"rtol must lie in (0, 1), got {rtol}")


def _sets_to_try(
    chain: ClosedChain, per_limb: Sequence[int], balanced_only: bool | None
) -> tuple[np.ndarray[Any, Any], bool]:
    """The passive sets an enumeration tries, and whether they are only the balanced ones.

    ``balanced_only`` None takes :func:`_default_balanced_only`; more than
    :data:`MAX_PASSIVE_SETS` sets are refused before any is built.
    """
    if balanced_only is None:
        balanced_only = _default_balanced_only(chain)
    _check_size(chain, per_limb, balanced_only, "closed chain")
    passive = (_balanced_passive_sets(chain.limb_sizes, per_limb) if balanced_only
               else _passive_sets(chain.n_joints, chain.n_passive))
    return passive, balanced_only


def _valid_rows(
    chain: ClosedChain, joint_scores: Sequence[int], per_limb: Sequence[int],
    passive: np.ndarray[Any, Any], cond: FloatArray
) -> list[tuple[InputScheme, float, bool]]:
    """The schemes of the valid passive sets ``passive`` in Table 2 order.

    Each comes with its conditioning (from ``cond``, one value per set) and
    whether it is balanced (``per_limb[i]`` actuators on limb ``i``).
    """
    m = passive.shape[0]
    actuated = np.ones((m, chain.n_joints), dtype=bool)
    actuated[np.arange(m)[:, None], passive] = False
    scores = actuated.astype(int) @ np.asarray(joint_scores, dtype=int)
    starts = np.cumsum((0, *chain.limb_sizes))[:-1]
    is_balanced = np.all(np.add.reduceat(actuated, starts, axis=1) == np.array(per_limb), axis=1)
    joints = np.nonzero(actuated)[1].reshape(m, chain.n_joints - chain.n_passive) + 1
    order = table_order(joints, scores)
    sizes = chain.limb_sizes
    return [
        (InputScheme(tuple(j), int(score), sizes), float(c), bool(b))
        for j, score, c, b in zip(joints[order].tolist(), scores[order].tolist(),
                                  cond[order].tolist(), is_balanced[order].tolist(),
                                  strict=True)
    ]


def enumerate_schemes(
    mechanism: Mechanism,
    configuration: ArrayLike,
    *,
    per_limb: int | Sequence[int] | None = None,
    min_score: int = 0,
    rtol: float = DEFAULT_RTOL,
) -> SchemeEnumeration:
    """Every valid input scheme of ``mechanism`` at ``configuration``.

    ``per_limb`` defaults to the mobility split equally over the limbs;
    ``min_score`` is the candidates' threshold (a study's are its
    :class:`~dualarm_opt.mechanism.study_defaults.StudyDefaults`). ``rtol`` is
    the validity threshold on the relative smallest scaled singular value.
    More than :data:`MAX_PASSIVE_SETS` passive sets raise
    :class:`~dualarm_opt.exceptions.InvalidParameterError` naming the
    mechanism, before any set is built.

    Examples
    --------
    >>> from dualarm_opt.mechanism import get_mechanism
    >>> paper = get_mechanism("paper")
    >>> result = enumerate_schemes(paper, paper.configuration("paper-initial"), min_score=44)
    >>> result.valid_count, len(result.balanced), len(result.candidates)
    (152, 58, 26)
    """
    q = check_mechanism(mechanism).check_configuration(configuration, "configuration")
    chain = mechanism_chain(mechanism, q)
    if per_limb is None:
        k = len(mechanism.limbs)
        if chain.mobility % k:
            examples = " or ".join(str(list(c)) for c in _example_splits(chain.mobility,
                                                                         chain.limb_sizes))
            raise InvalidParameterError(
                f"mechanism {mechanism.name!r}: its mobility {chain.mobility} does not split "
                f"equally over {k} limbs; give per_limb, one count per limb"
                + (f", e.g. {examples}" if examples else ""))
        per_limb = chain.mobility // k
    counts = per_limb_counts(per_limb, chain)
    _check_size(chain, counts, _default_balanced_only(chain), f"mechanism {mechanism.name!r}")
    return enumerate_chain_schemes(
        chain, mechanism.joint_scores, per_limb=counts, min_score=min_score,
        rtol=rtol, configuration=q,
    )
