"""The actuated sets as the bases of a linear matroid: validity, greedy, intersection, ranking.

Every result is checked against the exhaustive enumeration (the paper's robot
and the dual Panda at their reference configurations, every one of the 3003
sets), against brute force over the valid sets where the weights are not
the scores, and on six Panda arms holding one platform by a one-swap
certificate.
"""

from __future__ import annotations

import json
from fractions import Fraction
from functools import cache
from itertools import combinations
from pathlib import Path

import numpy as np
import pytest

from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError
from dualarm_opt.mechanism import Mechanism, get_mechanism, get_study_defaults, load_mechanism
from dualarm_opt.paper.published import paper_table2
from dualarm_opt.report.schemes import best_schemes
from dualarm_opt.schemes import (
    Decisions,
    InputScheme,
    LinearMatroid,
    RowSpan,
    SchemeEnumeration,
    best_by_score,
    enumerate_schemes,
    estimate_basis_count,
    estimate_scheme_count,
    greedy_basis,
    lawler_murty,
    max_weight_common_basis,
    mechanism_chain,
    null_space_matroid,
    rank_bases,
    row_matroid,
    scheme_matroid,
    tie_keys,
    wilson_interval,
)

SIX_PANDA = Path(__file__).parent / "data" / "six_panda.toml"
#: The joints of each limb of the two-arm mechanisms, 0-based.
LIMBS = [0] * 7 + [1] * 7


@cache
def mechanism(name: str) -> Mechanism:
    return get_mechanism(name)


@cache
def reference(name: str) -> tuple[np.ndarray, SchemeEnumeration]:
    """The reference configuration of a built-in and its exhaustive enumeration."""
    m = mechanism(name)
    q = m.configuration(get_study_defaults(name).reference_configuration)
    return q, enumerate_schemes(m, q)


def exhaustive(name: str, split: tuple[int, int] | None) -> list[InputScheme]:
    """Every valid scheme (with ``split``: of that count per arm), ranked as ``--top`` ranks."""
    result = reference(name)[1]
    pool = [s for s in result.valid
            if split is None or sum(j <= 7 for j in s.joints) == split[0]]
    return best_schemes(pool, len(pool))


@pytest.mark.parametrize("name", ["paper", "dual-panda"])
def test_matroid_validity_is_the_enumerations_for_every_set(name) -> None:
    q, result = reference(name)
    matroid = scheme_matroid(mechanism(name), q)
    assert (matroid.n_elements, matroid.rank) == (14, 8)
    assert not matroid.gap.sensitive and matroid.gap.largest_singular == 0.0
    valid = {tuple(j - 1 for j in s.joints) for s in result.valid}
    sets = list(combinations(range(14), 8))
    batched = matroid.smallest_singular_values(sets) > matroid.rtol
    decisions = Decisions(matroid.rtol)
    for actuated, by_svd in zip(sets, batched, strict=True):
        span = RowSpan(matroid, decisions)
        grown = all(span.add(e) for e in actuated)
        assert by_svd == grown == matroid.is_basis(actuated) == (actuated in valid)
    assert not decisions.gap.sensitive


@pytest.mark.parametrize("name", ["paper", "dual-panda"])
def test_greedy_best_equals_the_exhaustive_best(name) -> None:
    q, _ = reference(name)
    best = best_by_score(mechanism(name), q)
    assert best.method == "greedy" and best.parts_solved == 1
    assert best.schemes == (exhaustive(name, None)[0],)
    assert best.weights == (float(best.schemes[0].score),)
    matroid = scheme_matroid(mechanism(name), q)
    keys = tie_keys(mechanism(name).joint_scores)
    assert greedy_basis(matroid, keys) == best.schemes[0].positions


def test_the_paper_robots_best_four_plus_four_by_intersection_is_table_2s_best() -> None:
    q, result = reference("paper")
    table = list(paper_table2())
    first = max(table, key=lambda s: s.score)  # the first row of the highest score
    best = best_by_score(mechanism("paper"), q, per_limb=4)
    assert best.method == "intersection" and best.per_limb == (4, 4)
    assert best.schemes == (first,) and str(first) == "2 3 4 7 8 9 10 11 (48)"
    assert best.conditioning == (result.conditioning[first],)


@pytest.mark.parametrize("name", ["paper", "dual-panda"])
@pytest.mark.parametrize("split", [None, (4, 4), (5, 3), (3, 5), (2, 6)])
def test_the_whole_ranking_equals_the_exhaustive_one(name, split) -> None:
    """Every valid scheme, best first, ties in Table 2 order; k beyond the count stops there."""
    q, result = reference(name)
    ranked = exhaustive(name, split)
    found = best_by_score(mechanism(name), q, k=len(ranked) + 3, per_limb=split)
    assert list(found.schemes) == ranked
    assert found.conditioning == tuple(result.conditioning[s] for s in ranked)
    assert found.weights == tuple(float(s.score) for s in ranked)
    top = best_by_score(mechanism(name), q, k=10, per_limb=split)
    assert list(top.schemes) == ranked[:10] and top.parts_solved <= 1 + 9 * 8


def test_the_paper_robots_balanced_ranking_is_table_2_ranked() -> None:
    table = list(paper_table2())
    ranked = best_by_score(mechanism("paper"), reference("paper")[0], k=58, per_limb=4)
    assert list(ranked.schemes) == sorted(table, key=lambda s: -s.score)  # stable: Table 2's


def exact_ranking(valid: list[InputScheme], weights: list[Fraction]) -> list[tuple[int, ...]]:
    """Brute force: by exact weight sum, highest first, ties in Table 2 order."""
    ordered = sorted(valid, key=lambda s: s.table_key()[1])  # joints descending
    return [s.joints for s in sorted(ordered, key=lambda s: -sum(weights[j - 1]
                                                                  for j in s.joints))]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_any_weights_rank_as_brute_force_does(seed) -> None:
    """Real weights, and weights with many ties and negative values."""
    rng = np.random.default_rng(seed)
    real = rng.normal(size=14).tolist()
    tied = rng.integers(-2, 3, size=14).tolist()
    q, result = reference("dual-panda")
    for weights in (real, tied):
        exact = [Fraction(w) for w in weights]
        for split, pool in ((None, list(result.valid)), (4, list(result.balanced))):
            found = best_by_score(mechanism("dual-panda"), q, k=25, per_limb=split,
                                 weights=weights)
            assert [s.joints for s in found.schemes] == exact_ranking(pool, exact)[:25]
            assert found.joint_weights == tuple(float(w) for w in weights)


def test_tie_keys_order_sets_by_weight_then_table_2() -> None:
    weights = [3, 1, 1, 3, 2, 1]
    keys = tie_keys(weights)
    sets = list(combinations(range(1, 7), 3))
    schemes = [InputScheme(s, sum(weights[j - 1] for j in s), (3, 3)) for s in sets]
    by_keys = sorted(schemes, key=lambda s: -sum(keys[j - 1] for j in s.joints))
    assert by_keys == best_schemes(sorted(schemes, key=InputScheme.table_key), len(schemes))
    assert len({sum(keys[j - 1] for j in s) for s in sets}) == len(sets)  # all distinct
    assert tie_keys([0.5, 0.25]) == (2 * 4 - 2, 1 * 4 - 1)
    with pytest.raises(InvalidInputError):
        tie_keys([1.0, float("nan")])


def test_intersection_with_caps_that_only_bound_equals_brute_force() -> None:
    """Caps above the rank: at most so many per limb, the best over every such valid set."""
    q, result = reference("dual-panda")
    matroid = scheme_matroid(mechanism("dual-panda"), q)
    keys = tie_keys(mechanism("dual-panda").joint_scores)
    for caps in ([6, 6], [5, 7], [7, 2], [8, 8], [1, 7]):
        pool = [s for s in result.valid if sum(j <= 7 for j in s.joints) <= caps[0]
                and sum(j > 7 for j in s.joints) <= caps[1]]
        found = max_weight_common_basis(matroid, LIMBS, caps, keys)
        assert found == (best_schemes(pool, 1)[0].positions if pool else None)
        ranked, _ = rank_bases(matroid, keys, 12, limbs=LIMBS, caps=caps)
        assert [tuple(e + 1 for e in b) for b in ranked] == [s.joints
                                                             for s in best_schemes(pool, 12)]
    with pytest.raises(InvalidInputError, match="one limb index"):
        max_weight_common_basis(matroid, LIMBS[:13], [4, 4], keys)
    with pytest.raises(InvalidInputError, match="together"):
        rank_bases(matroid, keys, 3, limbs=LIMBS)


def test_forced_joints_restrict_the_greedy_and_the_intersection() -> None:
    q, result = reference("paper")
    matroid = scheme_matroid(mechanism("paper"), q)
    keys = tie_keys(mechanism("paper").joint_scores)
    for forced_in, forced_out in (((3, 10), {0, 9}), ((4,), {0, 1}), ((6, 13), {1, 8})):
        for caps in (None, [4, 4]):
            pool = [s for s in result.valid
                    if all(e in s.positions for e in forced_in)
                    and not forced_out & set(s.positions)
                    and (caps is None or sum(j <= 7 for j in s.joints) == 4)]
            found = (greedy_basis(matroid, keys, forced_in=forced_in, forced_out=forced_out)
                     if caps is None else
                     max_weight_common_basis(matroid, LIMBS, caps, keys, forced_in=forced_in,
                                             forced_out=forced_out))
            assert found == (best_schemes(pool, 1)[0].positions if pool else None)
    assert greedy_basis(matroid, keys, forced_in=(0, 7)) is None  # both vertical base axes
    assert greedy_basis(matroid, keys, forced_out=range(7)) is None  # 7 joints left of 8
    assert max_weight_common_basis(matroid, LIMBS, [4, 4], keys, forced_in=(0, 1, 2, 3, 4))\
        is None


def test_a_row_matrix_of_another_model_gives_the_same_matroid() -> None:
    """Rows times an invertible matrix, or the null space itself: same bases, same ranking."""
    q, _ = reference("dual-panda")
    chain = mechanism_chain(mechanism("dual-panda"), q)
    null = null_space_matroid(chain.scaled_loop_closure_matrix)
    mixed = null.rows @ np.random.default_rng(3).normal(size=(8, 8)) * 1e3
    other = row_matroid(np.column_stack([mixed, mixed[:, :2] + mixed[:, 2:4]]))
    assert other.rank == 8 and other.gap.largest_singular < 1e-12
    sets = list(combinations(range(14), 8))
    assert np.array_equal(other.smallest_singular_values(sets) > other.rtol,
                          null.smallest_singular_values(sets) > null.rtol)
    keys = tie_keys(mechanism("dual-panda").joint_scores)
    ranked, solved = rank_bases(other, keys, 10)
    assert [tuple(e + 1 for e in b) for b in ranked] == [
        s.joints for s in exhaustive("dual-panda", None)[:10]]
    assert solved > 10


def test_contraction_is_independence_together_with_the_contracted_set() -> None:
    q, _ = reference("dual-panda")
    matroid = scheme_matroid(mechanism("dual-panda"), q)
    rng = np.random.default_rng(5)
    for _ in range(20):
        chosen = [int(e) for e in rng.choice(14, size=3, replace=False)]
        if not matroid.is_independent(chosen):
            continue
        contracted = matroid.contract(chosen)
        assert contracted.rank == 5
        rest = [e for e in range(14) if e not in chosen]
        for extra in combinations(rest, 5):
            assert contracted.is_independent(extra) == matroid.is_basis([*chosen, *extra])
    with pytest.raises(InvalidInputError, match="not independent"):
        scheme_matroid(mechanism("paper"), reference("paper")[0]).contract([0, 7])


def test_a_rank_deficient_matrix_has_a_larger_matroid_and_no_scheme() -> None:
    k = np.zeros((6, 8))
    k[:, :5] = np.random.default_rng(0).normal(size=(6, 5))  # rank 5 of 6 rows
    matroid = null_space_matroid(k)
    assert matroid.rank == 3 and matroid.gap.smallest_regular is not None
    assert matroid.gap.largest_singular < 1e-14
    assert np.allclose(k @ matroid.rows, 0.0)


def test_lawler_murty_ranks_a_toy_problem_and_stops_when_the_parts_run_out() -> None:
    """Two of three elements, weights 3, 2, 1: the three sets in order, then none."""
    keys = tie_keys([3, 2, 1])

    def solve(forced_in: tuple[int, ...], forced_out: frozenset[int]) -> tuple[int, ...] | None:
        free = [e for e in (0, 1, 2) if e not in forced_in and e not in forced_out]
        chosen = [*forced_in, *free[: 2 - len(forced_in)]]
        return tuple(sorted(chosen)) if len(chosen) == 2 else None

    ranked, solved = lawler_murty(solve, keys, 5)
    assert ranked == [(0, 1), (0, 2), (1, 2)] and solved >= 3


@pytest.mark.parametrize("name, counts", [("paper", (152, 58)), ("dual-panda", (2495, 993))])
def test_sampled_counts_hold_the_exhaustive_count_within_the_stated_error(name, counts) -> None:
    q, result = reference(name)
    assert (result.valid_count, len(result.balanced)) == counts
    np.random.seed(7)
    state = np.random.get_state()[1].copy()
    for per_limb, exact in zip((None, 4), counts, strict=True):
        estimate = estimate_scheme_count(mechanism(name), q, per_limb=per_limb, seed=11,
                                         samples=20_000, confidence=0.999)
        assert estimate.population == (3003 if per_limb is None else 1225)
        assert estimate.low <= exact <= estimate.high
        assert abs(estimate.estimate - exact) <= 4 * estimate.standard_error
        again = estimate_scheme_count(mechanism(name), q, per_limb=per_limb, seed=11,
                                      samples=20_000, confidence=0.999)
        assert again == estimate and estimate.seed == 11
    assert np.array_equal(np.random.get_state()[1], state)  # the global state is untouched


def test_sampling_takes_a_generator_and_checks_its_arguments() -> None:
    q, _ = reference("paper")
    matroid = scheme_matroid(mechanism("paper"), q)
    estimate = estimate_basis_count(matroid, samples=500, seed=np.random.default_rng(0))
    assert estimate.seed is None and estimate.samples == 500
    assert estimate.low <= estimate.estimate <= estimate.high
    low, high = wilson_interval(0, 100, 0.95)
    assert low == 0.0 and 0.0 < high < 0.05  # none valid still bounds the count
    with pytest.raises(InvalidParameterError):
        estimate_basis_count(matroid, samples=0)
    with pytest.raises(InvalidParameterError):
        estimate_basis_count(matroid, confidence=1.0)
    with pytest.raises(InvalidParameterError):
        estimate_basis_count(matroid, sizes=[7, 7], counts=[5, 4])


def test_rank_schemes_checks_its_arguments() -> None:
    paper = mechanism("paper")
    q = reference("paper")[0]
    with pytest.raises(InvalidParameterError):
        best_by_score(paper, q, k=0)
    with pytest.raises(InvalidInputError, match="14 values"):
        best_by_score(paper, q, weights=[1.0] * 13)
    with pytest.raises(InvalidParameterError):
        best_by_score(paper, q, per_limb=(5, 4))
    with pytest.raises(InvalidParameterError):
        best_by_score(paper, q, rtol=2.0)
    with pytest.raises(InvalidInputError):
        LinearMatroid(np.eye(3), 1e-8, scheme_matroid(paper, q).gap).is_basis([0, 0, 1])


def one_swap_certificate(matroid: LinearMatroid, keys: tuple[int, ...],
                         ranked: list[tuple[int, ...]], same_limb: list[int] | None) -> bool:
    """Whether no basis one swap from a listed one outranks the last listed yet is missing.

    For the best alone (no per-limb counts) this proves it optimal: a basis
    no single exchange improves is a maximum-weight basis of a matroid.
    """
    last = sum(keys[e] for e in ranked[-1])
    listed = set(ranked)
    for basis in ranked:
        for out in basis:
            for into in set(range(matroid.n_elements)) - set(basis):
                if same_limb is not None and same_limb[out] != same_limb[into]:
                    continue
                swapped = tuple(sorted({*basis, into} - {out}))
                if (sum(keys[e] for e in swapped) > last and swapped not in listed
                        and matroid.is_basis(swapped)):
                    return False
    return True


def test_six_pandas_rank_their_best_and_top_ten_with_a_one_swap_certificate() -> None:
    six = load_mechanism(SIX_PANDA)
    q = six.home_configuration
    assert (six.n_joints, mechanism_chain(six, q).mobility) == (42, 12)
    matroid = scheme_matroid(six, q)
    keys = tie_keys(six.joint_scores)
    limbs = np.repeat(np.arange(6), 7).tolist()
    for per_limb in (None, 2):
        top = best_by_score(six, q, k=10, per_limb=per_limb)
        assert len(top.schemes) == 10 and not top.decision_gap.sensitive
        ranked = [s.positions for s in top.schemes]
        assert all(matroid.is_basis(b) for b in ranked)
        assert [sum(keys[e] for e in b) for b in ranked] == sorted(
            (sum(keys[e] for e in b) for b in ranked), reverse=True)
        assert one_swap_certificate(matroid, keys, ranked,
                                    None if per_limb is None else limbs)
        assert best_by_score(six, q, per_limb=per_limb).schemes == top.schemes[:1]


def test_schemes_of_six_pandas_by_intersection_on_the_command_line(
        capsys: pytest.CaptureFixture[str]) -> None:
    """Too many sets to enumerate: the best balanced schemes, each valid, best first."""
    from dualarm_opt.cli import main

    assert main(["schemes", "--mechanism", str(SIX_PANDA), "--json", "--top", "3"]) == 0
    data = json.loads(capsys.readouterr().out)
    six = load_mechanism(SIX_PANDA)
    k = mechanism_chain(six, six.home_configuration).scaled_loop_closure_matrix
    scores = [s["score"] for s in data["best"]]
    assert data["method"] == "intersection" and scores == sorted(scores, reverse=True)
    for scheme in data["best"]:
        passive = np.setdiff1d(np.arange(six.n_joints), np.array(scheme["joints"]) - 1)
        sigma = np.linalg.svd(k[:, passive], compute_uv=False)
        assert sigma[-1] / sigma[0] > 1e-8  # valid by the enumeration's own test
        assert all(len(joints) == 2 for joints in scheme["by_limb"].values())
    assert data["count"]["low"] <= data["count"]["estimate"] <= data["count"]["high"]
