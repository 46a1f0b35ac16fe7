"""Screw tools and the enumeration of input schemes."""

from __future__ import annotations

from itertools import combinations

import numpy as np
import pytest

from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.paper.published import paper_table2 as PAPER_TABLE2
from dualarm_opt.paper.robot import paper_initial_configuration
from dualarm_opt.schemes import (
    ClosedChain,
    InputScheme,
    check_schemes_along,
    enumerate_chain_schemes,
    enumerate_schemes,
    reciprocal_product,
    reciprocal_screws,
    scale_twists,
)

#: Joints per limb of the paper robot, for the schemes' labels.
PAPER = (7, 7)


def paper_table2() -> list[tuple[tuple[int, ...], int]]:
    """Table 2 of the paper, copied row by row (order as printed)."""
    return [(s.joints, s.score) for s in PAPER_TABLE2()]


def brute_force_valid_sets(twists: np.ndarray, length: float, rtol: float) -> set[tuple[int, ...]]:
    """Independent check: one matrix_rank call per passive set, in a plain loop."""
    scaled = twists.copy()
    scaled[3:] /= length
    k = np.concatenate([scaled[:, :7], -scaled[:, 7:]], axis=1)
    tol = rtol * np.linalg.norm(k, 2)
    valid = set()
    for passive in combinations(range(14), 6):
        if np.linalg.matrix_rank(k[:, passive], tol=tol) == 6:
            valid.add(tuple(sorted(set(range(1, 15)) - {p + 1 for p in passive})))
    return valid


def test_balanced_schemes_are_table_2(paper) -> None:
    result = enumerate_schemes(paper, paper.configuration("paper-initial"), min_score=44)
    table = paper_table2()
    assert len(table) == 58
    assert [(s.joints, s.score) for s in result.balanced] == table
    assert [(s.joints, s.score) for s in result.candidates] == [r for r in table if r[1] >= 44]
    assert len(result.candidates) == 26
    assert result.n_subsets == 3003
    assert result.valid_count == len(result.valid) >= len(result.balanced)


def test_rank_count_does_not_depend_on_parallelogram_angle(paper) -> None:
    counts = {
        enumerate_schemes(paper, paper_initial_configuration(a)).valid_count
        for a in (np.pi / 6, np.pi / 4, 1.0)
    }
    assert len(counts) == 1


def test_batched_enumeration_matches_plain_rank(paper, reference, random_configurations) -> None:
    """The package's batched enumeration against a plain loop on the closed-form twists."""
    for q in random_configurations[:3]:
        result = enumerate_schemes(paper, q)
        expected = brute_force_valid_sets(reference.twists(q), reference.characteristic_length_mm,
                                          1e-8)
        assert {s.joints for s in result.valid} == expected
        for s in result.balanced:
            assert sum(j <= 7 for j in s.joints) == 4


def test_candidates_respect_thresholds(paper, random_configurations) -> None:
    result = enumerate_schemes(paper, random_configurations[0], min_score=40, per_limb=4)
    assert all(s.score >= 40 for s in result.candidates)
    assert set(result.candidates) <= set(result.balanced)
    scores = [s.table_key() for s in result.balanced]
    assert scores == sorted(scores)


def test_generic_chain_with_three_limbs() -> None:
    rng = np.random.default_rng(3)
    limbs = tuple(rng.normal(size=(6, 5)) for _ in range(3))
    chain = ClosedChain(limbs, length_mm=1.0)
    assert chain.loop_closure_matrix.shape == (12, 15)
    assert chain.mobility == 3
    result = enumerate_chain_schemes(chain, list(range(15)), per_limb=1, min_score=20)
    assert result.n_subsets == 455
    k = chain.loop_closure_matrix
    expected = {
        tuple(sorted(set(range(1, 16)) - {p + 1 for p in passive}))
        for passive in combinations(range(15), 12)
        if np.linalg.matrix_rank(k[:, passive]) == 12
    }
    assert {s.joints for s in result.valid} == expected
    balanced = {s for s in result.valid
                if all(sum(lo < j <= lo + 5 for j in s.joints) == 1 for lo in (0, 5, 10))}
    assert set(result.balanced) == balanced
    assert all(s.score == sum(j - 1 for j in s.joints) for s in result.valid)
    assert set(result.candidates) == {s for s in balanced if s.score >= 20}


def test_reciprocal_product_and_screws(paper, random_configurations) -> None:
    s = paper.twists(paper.configuration("paper-initial"))
    # A revolute twist is reciprocal to itself (zero pitch).
    assert reciprocal_product(s[:, 0], s[:, 0]) == pytest.approx(0.0)
    # At a general configuration a limb spans 6 dimensions: no constraint screw (eq. 4).
    general = paper.twists(random_configurations[0])
    assert reciprocal_screws(scale_twists(general[:, :7], 3800.0)).shape == (6, 0)
    # At the initial configuration the three parallel parallelogram twists coincide, so one
    # limb alone spans 5 dimensions and has one constraint screw (a deviation from eq. 4).
    limb = s[:, :7]
    basis = reciprocal_screws(limb)
    assert basis.shape == (6, 1)
    np.testing.assert_allclose(reciprocal_product(limb.T, basis[:, 0]), 0, atol=1e-9)
    # Four parallel vertical axes leave reciprocal screws, and they are reciprocal indeed.
    axes = np.array([[0, 0, 1, y, -x, 0] for x, y in [(0, 0), (1, 0), (0, 1), (2, 3)]]).T
    basis = reciprocal_screws(axes)
    assert basis.shape[1] == 3
    np.testing.assert_allclose(reciprocal_product(axes.T[:, None, :], basis.T[None]), 0, atol=1e-12)


def test_scheme_labels_and_validation(paper) -> None:
    scheme = InputScheme((2, 3, 4, 7, 8, 9, 10, 13), 46, PAPER)
    assert scheme.label == "S12 S13 S14 S17 S21 S22 S23 S26"
    assert {scheme: 1}[InputScheme((2, 3, 4, 7, 8, 9, 10, 13), 46, PAPER)] == 1
    with pytest.raises(InvalidInputError, match="8 of the 14"):
        check_schemes_along(paper, [InputScheme((1, 2), 18, PAPER)],
                            paper.configuration("paper-initial")[None])


def test_check_along_path(paper, random_configurations) -> None:
    initial = paper.configuration("paper-initial")
    path = np.vstack([random_configurations[:2], initial[None]])
    candidates = enumerate_schemes(paper, initial, min_score=44).candidates
    # Both wrists passive: two spherical wrists share the rotation about the line B1 B2,
    # so their six twists span only five dimensions at every configuration.
    both_wrists_passive = InputScheme((1, 2, 3, 4, 8, 9, 10, 11), 56, PAPER)
    checks = check_schemes_along(paper, [*candidates, both_wrists_passive], path)
    for check in checks[:-1]:
        per_point = [enumerate_schemes(paper, q).conditioning.get(check.scheme, 0.0) for q in path]
        assert check.worst_conditioning == pytest.approx(min(per_point), rel=1e-9, abs=1e-15)
        assert check.worst_index == int(np.argmin(per_point))
    last = checks[-1]
    assert not last.valid_everywhere
    assert last.worst_conditioning < 1e-12
    for q in path:
        assert both_wrists_passive not in enumerate_schemes(paper, q).conditioning


def test_qr_screen_matches_lapack_and_skipping_it_changes_nothing(paper) -> None:
    from dualarm_opt.schemes import mechanism_chain
    from dualarm_opt.schemes.enumeration import _passive_sets
    from dualarm_opt.schemes.screening import _r_diagonal, _screened_conditioning

    rng = np.random.default_rng(5)
    blocks = rng.normal(size=(50, 6, 6))
    blocks[:10, :, 5] = blocks[:10, :, :5] @ rng.normal(size=5)  # rank 5: last column dependent
    lapack = np.abs(np.diagonal(np.linalg.qr(blocks, mode="r"), axis1=1, axis2=2))
    np.testing.assert_allclose(_r_diagonal(blocks), lapack, rtol=1e-10, atol=1e-12)
    assert _r_diagonal(blocks)[:10].min(axis=1).max() < 1e-12
    chain = mechanism_chain(paper, paper.configuration("paper-initial"))
    scaled = scale_twists(chain.loop_closure_matrix, chain.length_mm)
    passive = _passive_sets(14, 6)
    screened = _screened_conditioning(scaled, passive, 1e-8)
    exact = _screened_conditioning(scaled, passive, 1e-8, screen=False)
    np.testing.assert_array_equal(screened > 1e-8, exact > 1e-8)
    np.testing.assert_array_equal(screened[screened > 1e-8], exact[exact > 1e-8])
    assert (exact > 1e-8).sum() == 152


def test_the_enumeration_bound_admits_every_stewart_subset_and_refuses_beyond() -> None:
    import math

    from dualarm_opt.exceptions import InvalidParameterError
    from dualarm_opt.schemes.enumeration import (
        MAX_PASSIVE_SETS,
        _check_size,
        passive_set_count,
    )

    # Counted without building: the Stewart platform's balanced sets and all of its subsets.
    assert passive_set_count((6,) * 6, 30, 1, True) == 6**6 == 46_656
    assert passive_set_count((6,) * 6, 30, 1, False) == math.comb(36, 6) == 1_947_792
    assert passive_set_count((21, 21), 6, 18, True) == math.comb(21, 3) ** 2 <= MAX_PASSIVE_SETS
    assert passive_set_count((22, 22), 6, 19, True) > MAX_PASSIVE_SETS
    rng = np.random.default_rng(4)
    stewart_like = ClosedChain(tuple(rng.normal(size=(6, 6)) for _ in range(6)), 1.0)
    _check_size(stewart_like, 1, False, "stewart")  # every subset stays allowed
    chain = ClosedChain(tuple(rng.normal(size=(6, 22)) for _ in range(2)), 1.0)
    assert chain.mobility == 38
    with pytest.raises(InvalidParameterError, match=r"^closed chain: its schemes need 2,371,600 "
                                                    r"passive sets .* C\(22, 3\) x C\(22, 3\)"):
        enumerate_chain_schemes(chain, [1] * 44, per_limb=19, min_score=0)
    with pytest.raises(InvalidParameterError, match=r"every subset, C\(44, 6\), for limbs of "
                                                    "22, 22 joints"):
        enumerate_chain_schemes(chain, [1] * 44, per_limb=19, min_score=0, balanced_only=False)


def test_scaling_makes_every_block_and_prismatic_column_dimensionless() -> None:
    """Revolute columns (w; v / L), prismatic ones (L w; v), in every 6-row block of K."""
    rng = np.random.default_rng(6)
    length = 800.0
    revolute = np.concatenate([rng.normal(size=3), 500.0 * rng.normal(size=3)])  # v in mm/rad
    translation = np.concatenate([np.zeros(3), [0.6, 0.0, 0.8]])  # (0; d), d a unit direction
    rack = np.array([0.0, 0.0, 0.01, 0.0, 0.0, 1.0])  # turns 0.01 rad per mm (a mimic revolute)
    limb = np.column_stack([revolute, translation, rack, revolute])
    chain = ClosedChain((limb, limb, limb), length, np.tile([False, True, True, False], 3))
    scaled = chain.scaled_loop_closure_matrix  # 12 x 12: [J1, -J2, 0; J1, 0, -J3]
    by_hand = np.column_stack([np.concatenate([revolute[:3], revolute[3:] / length]),
                               translation,  # dimensionless already: unchanged
                               np.concatenate([length * rack[:3], rack[3:]]),
                               np.concatenate([revolute[:3], revolute[3:] / length])])
    for rows, own in ((slice(0, 6), slice(4, 8)), (slice(6, 12), slice(8, 12))):
        np.testing.assert_allclose(scaled[rows, :4], by_hand, rtol=1e-15)
        np.testing.assert_allclose(scaled[rows, own], -by_hand, rtol=1e-15)
    # Without flags every column is taken as revolute (the paper robot has no prismatic
    # joint): bit for bit the linear rows of every block divided by L.
    plain = chain.loop_closure_matrix.copy()
    plain[3:6] /= length
    plain[9:12] /= length
    np.testing.assert_array_equal(scale_twists(chain.loop_closure_matrix, length), plain)
    with pytest.raises(InvalidInputError, match="one flag per joint"):
        ClosedChain((limb, limb, limb), length, [True, False])


def test_the_decision_gap_is_exact_near_the_threshold_and_flags_a_near_singular_pose(
        paper) -> None:
    from dualarm_opt.schemes import mechanism_chain

    q0 = paper.configuration("paper-initial")
    clear = enumerate_schemes(paper, q0).gap
    assert not clear.sensitive and clear.ratio > 1e6 and clear.smallest_regular > 0.01
    near = q0 + 1e-6 * np.random.default_rng(0).standard_normal(q0.size)
    result = enumerate_schemes(paper, near)
    gap = result.gap
    assert gap.sensitive and gap.largest_singular <= gap.rtol < gap.smallest_regular
    # every passive set by plain SVD, no screen: the same two sides, exactly
    k = mechanism_chain(paper, near).scaled_loop_closure_matrix
    sets = np.array(list(combinations(range(14), 6)))
    ratios = (np.linalg.svd(np.moveaxis(k[:, sets], 1, 0), compute_uv=False)[:, -1]
              / np.linalg.norm(k, ord=2))
    assert np.sum(ratios > gap.rtol) == result.valid_count
    np.testing.assert_allclose(gap.largest_singular, ratios[ratios <= gap.rtol].max(), rtol=1e-6)
    np.testing.assert_allclose(gap.smallest_regular, ratios[ratios > gap.rtol].min(), rtol=1e-6)


def test_passive_count_is_six_per_limb_beyond_the_first(paper) -> None:
    from dualarm_opt.schemes import mechanism_chain, passive_count

    chain = mechanism_chain(paper, paper.configuration("paper-initial"))
    assert passive_count(paper) == passive_count(chain) == chain.n_passive == 6
    rng = np.random.default_rng(6)
    stewart_like = ClosedChain(tuple(rng.normal(size=(6, 6)) for _ in range(6)), 1.0)
    assert passive_count(stewart_like) == stewart_like.n_passive == 30


def test_joints_text_is_the_joints_separated_by_spaces(paper) -> None:
    from dualarm_opt.schemes import scheme_for

    scheme = scheme_for(paper, [13, 2, 3, 4, 7, 8, 9, 10])
    assert scheme.joints_text == "2 3 4 7 8 9 10 13"
    assert str(scheme) == f"2 3 4 7 8 9 10 13 ({scheme.score})"


def test_schemes_of_the_wrong_size_are_refused_along_a_path_and_in_statics(paper) -> None:
    from dualarm_opt.physics.statics import Payload, scheme_statics
    from dualarm_opt.schemes import scheme_for

    q0 = paper.configuration("paper-initial")
    centres, rotations = paper.platform_poses(q0[None])[0][:, 0], np.eye(3)[None]
    message = "every scheme must actuate exactly 8 of the 14 joints"
    for scheme in (scheme_for(paper, range(1, 8)), InputScheme((1,) * 8, 0, (7, 7)),
                   InputScheme(tuple(range(8, 16)), 0, (7, 7))):
        with pytest.raises(InvalidInputError, match=message):
            check_schemes_along(paper, [scheme], q0[None])
        with pytest.raises(InvalidInputError, match=message):
            scheme_statics(paper, [scheme], q0[None], centres, rotations, Payload())


def test_positions_are_the_0_based_actuated_joints() -> None:
    scheme = InputScheme((1, 2, 3, 4, 8, 9, 10, 12), 0, (7, 7))
    assert scheme.positions == (0, 1, 2, 3, 7, 8, 9, 11)
