"""How many schemes are valid, estimated by sampling where they are too many to count.

Uniform random actuated sets of the right size (or of the right count on
each limb) are tested for independence in the linear matroid
(:meth:`~dualarm_opt.schemes.matroid.LinearMatroid.smallest_singular_values`,
the test of :meth:`~dualarm_opt.schemes.matroid.LinearMatroid.is_basis`):
the fraction found valid, times the number of such sets, estimates the
count, with its binomial standard error and Wilson's score interval
(:class:`SchemeCountEstimate`). Seeded with a numpy Generator of its own:
the caller's global random state is untouched.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from statistics import NormalDist

import numpy as np
from numpy.typing import ArrayLike

from dualarm_opt.checks import is_integer, is_real, positive_int
from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.mechanism import Mechanism, check_mechanism
from dualarm_opt.schemes.enumeration import per_limb_counts
from dualarm_opt.schemes.matroid import LinearMatroid, null_space_matroid
from dualarm_opt.schemes.screws import DEFAULT_RTOL, mechanism_chain

#: Random sets tested by default: a standard error of at most 0.5 % of the sets (p = 1/2).
DEFAULT_SAMPLES = 10_000


@dataclass(frozen=True)
class SchemeCountEstimate:
    """An estimate of the number of valid schemes from random sets.

    Attributes
    ----------
    population
        How many sets were drawn from: ``C(n, mobility)``, or with per-limb
        counts the product of ``C(n_i, c_i)``.
    samples, valid
        Sets drawn (uniformly, with replacement) and those found valid.
    estimate
        ``population * valid / samples``.
    standard_error
        Its binomial standard error, ``population * sqrt(p (1 - p) / samples)``
        with ``p = valid / samples`` (0 when every set or none is valid: the
        interval still bounds it).
    confidence, low, high
        Wilson's score interval at that confidence for the count.
    seed
        The seed of the draws, if an integer was given.
    """

    population: int
    samples: int
    valid: int
    estimate: float
    standard_error: float
    confidence: float
    low: float
    high: float
    seed: int | None


def wilson_interval(valid: int, samples: int, confidence: float) -> tuple[float, float]:
    """Wilson's score interval for a proportion: ``valid`` of ``samples`` at ``confidence``."""
    z = NormalDist().inv_cdf(0.5 + confidence / 2)
    p = valid / samples
    denominator = 1 + z * z / samples
    centre = (p + z * z / (2 * samples)) / denominator
    half = z * math.sqrt(p * (1 - p) / samples + z * z / (4 * samples**2)) / denominator
    return max(0.0, centre - half), min(1.0, centre + half)


def _draw(rng: np.random.Generator, sizes: Sequence[int], counts: Sequence[int],
          samples: int) -> np.ndarray:
    """Uniform random sets, ``counts[i]`` of the ``sizes[i]`` elements of each part, (m, sum c)."""
    starts = np.cumsum((0, *sizes))[:-1]
    parts = [np.argsort(rng.random((samples, n)), axis=1)[:, :c] + a
             for a, n, c in zip(starts, sizes, counts, strict=True)]
    return np.sort(np.concatenate(parts, axis=1), axis=1)


def estimate_basis_count(
    matroid: LinearMatroid, *, samples: int = DEFAULT_SAMPLES,
    seed: int | np.random.Generator = 0, sizes: Sequence[int] | None = None,
    counts: Sequence[int] | None = None, confidence: float = 0.95,
) -> SchemeCountEstimate:
    """Estimate the number of bases of ``matroid`` from ``samples`` random sets of its rank.

    With ``sizes`` (consecutive parts of the elements, the limbs) and
    ``counts``, only the sets of ``counts[i]`` elements in part i are drawn
    and counted (the balanced schemes).
    """
    samples = positive_int("samples", samples)
    if not (is_real(confidence) and 0 < confidence < 1):
        raise InvalidParameterError(f"confidence must lie in (0, 1), got {confidence!r}")
    sizes = [matroid.n_elements] if sizes is None else list(sizes)
    counts = [matroid.rank] if counts is None else list(counts)
    if sum(sizes) != matroid.n_elements or sum(counts) != matroid.rank or len(counts) != len(
            sizes) or not all(0 <= c <= n for c, n in zip(counts, sizes, strict=True)):
        raise InvalidParameterError(f"counts {counts} of parts {sizes}: one count per part, at "
                                    f"most its size, summing to the rank {matroid.rank}")
    rng = np.random.default_rng(seed)
    sets = _draw(rng, sizes, counts, samples)
    valid = int(np.sum(matroid.smallest_singular_values(sets) > matroid.rtol))
    population = math.prod(math.comb(n, c) for n, c in zip(sizes, counts, strict=True))
    p = valid / samples
    low, high = wilson_interval(valid, samples, confidence)
    return SchemeCountEstimate(
        population=population, samples=samples, valid=valid, estimate=population * p,
        standard_error=population * math.sqrt(p * (1 - p) / samples), confidence=confidence,
        low=population * low, high=population * high,
        seed=int(seed) if is_integer(seed) else None,
    )


def estimate_scheme_count(
    mechanism: Mechanism, configuration: ArrayLike, *, samples: int = DEFAULT_SAMPLES,
    per_limb: int | Sequence[int] | None = None, seed: int | np.random.Generator = 0,
    confidence: float = 0.95, rtol: float = DEFAULT_RTOL,
) -> SchemeCountEstimate:
    """Estimate how many schemes of ``mechanism`` are valid at ``configuration`` [rad, or mm].

    Every actuated set of the mobility's size competes, or with ``per_limb``
    (as :func:`~dualarm_opt.schemes.enumeration.enumerate_schemes` takes it)
    the balanced ones. The same tolerance ``rtol`` as the enumeration's.

    Examples
    --------
    >>> from dualarm_opt.mechanism import get_mechanism, get_study_defaults
    >>> paper = get_mechanism("paper")
    >>> q = paper.configuration(get_study_defaults("paper").reference_configuration)
    >>> count = estimate_scheme_count(paper, q, per_limb=4, seed=1)
    >>> count.low <= 58 <= count.high  # 58 balanced schemes are valid (Table 2)
    True
    """
    q = check_mechanism(mechanism).check_configuration(configuration, "configuration")
    chain = mechanism_chain(mechanism, q)
    matroid = null_space_matroid(chain.scaled_loop_closure_matrix, rtol)
    if matroid.rank != chain.n_joints - chain.n_passive:  # K rank deficient: none is valid
        matroid = LinearMatroid(np.zeros((chain.n_joints, chain.n_joints - chain.n_passive)),
                                matroid.rtol, matroid.gap)
    if per_limb is None:
        return estimate_basis_count(matroid, samples=samples, seed=seed, confidence=confidence)
    return estimate_basis_count(matroid, samples=samples, seed=seed, sizes=chain.limb_sizes,
                                counts=per_limb_counts(per_limb, chain), confidence=confidence)
