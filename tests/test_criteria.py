"""Several criteria: the Pareto set (properties) and the recommendation rules."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from dualarm_opt.exceptions import InvalidInputError, UnknownNameError
from dualarm_opt.selection import CRITERIA, pareto_set, recommend

NAMES = ("q_paper", "peak_torque", "singularity_margin")
VALUES = arrays(np.float64, st.tuples(st.integers(1, 25), st.just(3)),
                elements=st.sampled_from([0.0, 0.5, 1.0, 2.0, 3.0, np.inf]))


def dominates(a: np.ndarray, b: np.ndarray) -> bool:
    """a dominates b (both as costs): no worse anywhere, better somewhere."""
    return bool(np.all(a <= b) and np.any(a < b))


@settings(max_examples=200)
@given(VALUES)
def test_pareto_members_are_undominated_and_the_rest_dominated(values) -> None:
    cost = values * np.array([1.0, 1.0, -1.0])  # the margin is maximised
    front = set(pareto_set(values, NAMES).tolist())
    for i in range(len(values)):
        beaten = any(dominates(cost[j], cost[i]) for j in range(len(values)) if j != i)
        assert (i in front) == (not beaten)
        if i not in front:
            assert any(dominates(cost[j], cost[i]) for j in front)


@settings(max_examples=150)
@given(VALUES, st.integers(1, 3), st.integers(1, 40), st.floats(0.0, 1e-6))
def test_pareto_blocks_and_one_criterion_agree_with_all_pairs(values, k, pairs, jitter) -> None:
    """The blocked and the one-criterion forms decide as the all-pairs definition, ties too."""
    from dualarm_opt.selection import pareto
    from dualarm_opt.selection.ranking import strictly_less

    values = values[:, :k] * (1 + jitter * np.arange(len(values)))[:, None]
    c = pareto.costs(values, NAMES[:k])
    better = strictly_less(c[:, None, :], c[None, :, :], pareto.DEFAULT_TIE_RTOL)
    dominated = (better.any(axis=2) & ~better.transpose(1, 0, 2).any(axis=2)).any(axis=0)
    saved = pareto.PARETO_PAIRS
    try:
        pareto.PARETO_PAIRS = pairs  # blocks of a few schemes
        np.testing.assert_array_equal(pareto_set(values, NAMES[:k]), np.flatnonzero(~dominated))
    finally:
        pareto.PARETO_PAIRS = saved


def test_pareto_of_the_stewart_candidate_count_is_linear_in_memory() -> None:
    """44,868 schemes on one criterion: all pairs would take 15 GiB."""
    values = np.random.default_rng(0).permutation(44_868)[:, None] + 1.0
    np.testing.assert_array_equal(pareto_set(values, ("q_paper",)), [np.argmin(values)])


def test_directions_and_a_small_case() -> None:
    assert CRITERIA["singularity_margin"] and not CRITERIA["q_paper"]
    values = np.array([[1.0, 10.0, 0.5],    # best Q
                       [2.0, 5.0, 0.5],     # best torque
                       [2.0, 5.0, 0.1],     # dominated by 1 (worse margin)
                       [3.0, 6.0, 0.9]])    # best margin
    np.testing.assert_array_equal(pareto_set(values, NAMES), [0, 1, 3])
    assert recommend(values, NAMES).index == 0
    assert recommend(values[:, [1, 0, 2]], ("peak_torque", "q_paper",
                                            "singularity_margin")).index == 1
    weighted = recommend(values, NAMES, weights={"singularity_margin": 1.0})
    assert weighted.index == 3 and weighted.rule == "weighted"
    np.testing.assert_allclose(weighted.scores, [0.5, 0.5, 1.0, 0.0])


def test_lexicographic_ties_go_to_the_next_criterion() -> None:
    values = np.array([[1.0, 9.0, 0.0], [1.0 + 1e-9, 3.0, 0.0], [1.1, 1.0, 0.0]])
    assert recommend(values, NAMES).index == 1  # a tie on Q; the torque decides


def test_bad_criteria_and_weights() -> None:
    values = np.ones((2, 3))
    with pytest.raises(UnknownNameError, match="criterion"):
        pareto_set(values, ("q_paper", "cost", "peak_torque"))
    with pytest.raises(InvalidInputError, match="twice"):
        pareto_set(values, ("q_paper", "q_paper", "peak_torque"))
    with pytest.raises(InvalidInputError, match="shape"):
        pareto_set(np.ones((2, 2)), NAMES)
    with pytest.raises(InvalidInputError, match="NaN"):
        pareto_set(np.full((2, 3), np.nan), NAMES)
    with pytest.raises(InvalidInputError, match="not one of the criteria"):
        recommend(values, NAMES, weights={"peak_power": 1.0})
    with pytest.raises(InvalidInputError, match="positive"):
        recommend(values, NAMES, weights={"q_paper": 0.0})


PHYSICS = ("q_paper", "peak_torque", "singularity_margin", "transmission", "peak_speed",
           "peak_power", "rms_torque")


@pytest.fixture(scope="module")
def physics(paper):
    from dualarm_opt.paper.robot import PAPER_DEFAULTS
    from dualarm_opt.paper.trajectories import paper_trajectory
    from dualarm_opt.physics.statics import Payload
    from dualarm_opt.selection import select_scheme

    return select_scheme(paper, paper_trajectory("z0"), solvers=("ipopt",), criteria=PHYSICS,
                         payload=Payload(mass_kg=50.0), study_defaults=PAPER_DEFAULTS)


def test_selection_on_physics_matches_the_statics_point_by_point(paper, physics) -> None:
    from dualarm_opt.physics.statics import Payload, scheme_statics

    selection = physics.selections["ipopt"]
    result = selection.criteria
    assert result.criteria == PHYSICS and result.candidates == physics.candidates
    assert ([(s.scheme, s.rank) for s in result.rankings["q_paper"]]
            == [(s.scheme, s.rank) for s in selection.scores])  # the paper's ranking, unchanged
    q = selection.ik.q
    times = physics.trajectory.times_s
    rates = np.gradient(q, times, axis=0)  # central differences, one-sided at the ends
    centres, rotations = paper.platform_poses(q)
    peak = np.zeros(len(result.candidates))
    margin = np.full(len(result.candidates), np.inf)
    power = np.zeros(len(result.candidates))
    for i in range(len(q)):  # one point at a time, against the batched path
        at = scheme_statics(paper, result.candidates, q[i:i + 1], centres[i:i + 1, 0],
                            rotations[i:i + 1, 0], Payload(mass_kg=50.0))
        for k, (scheme, s) in enumerate(zip(result.candidates, at, strict=True)):
            peak[k] = max(peak[k], np.abs(s.torques).max())
            margin[k] = min(margin[k], s.singularity_margin[0])
            power[k] = max(power[k], np.abs(s.torques[0] * rates[i, list(scheme.positions)]).sum())
    np.testing.assert_allclose(result.values[:, 1], peak, rtol=1e-12)
    np.testing.assert_allclose(result.values[:, 2], margin, rtol=1e-12)
    np.testing.assert_allclose(result.values[:, 5], power, rtol=1e-9)
    speeds = [np.abs(rates[:, list(s.positions)]).max() for s in result.candidates]
    np.testing.assert_allclose(result.values[:, 4], speeds, rtol=1e-12)
    assert np.all(result.values[:, 1] >= result.values[:, 6])  # peak >= rms


def test_selection_on_physics_pareto_set_and_recommendation(physics) -> None:
    from dualarm_opt.selection import evaluate_criteria

    result = physics.selections["ipopt"].criteria
    assert result.pareto == tuple(result.candidates[i] for i in pareto_set(result.values, PHYSICS))
    assert result.recommendation.rule == "lexicographic"
    assert result.recommended in result.best("q_paper") and result.recommended in result.pareto
    for name in PHYSICS:
        best = result.best(name)
        column = result.values[:, PHYSICS.index(name)]
        target = column.max() if CRITERIA[name] else column.min()
        assert all(result.value(s, name) == pytest.approx(target, rel=1e-6) for s in best)
    q = result.values[:, 0].tolist()
    by_margin = evaluate_criteria(result.candidates, PHYSICS, q, result.statics,
                                  weights={"singularity_margin": 1.0})
    assert by_margin.recommendation.rule == "weighted"
    assert by_margin.recommended in result.best("singularity_margin")


def test_selection_criteria_need_what_they_use(paper) -> None:
    from dualarm_opt.exceptions import InvalidParameterError
    from dualarm_opt.paper.trajectories import paper_trajectory
    from dualarm_opt.physics.statics import Payload
    from dualarm_opt.selection import select_scheme

    traj = paper_trajectory("z0")
    with pytest.raises(InvalidParameterError, match="'peak_torque' needs a payload"):
        select_scheme(paper, traj, solvers=("ipopt",), criteria=("q_paper", "peak_torque"))
    with pytest.raises(InvalidInputError, match="'rms_torque' is not one of the criteria"):
        select_scheme(paper, traj, solvers=("ipopt",), criteria=("q_paper",),
                      weights={"rms_torque": 1.0})
    with pytest.raises(UnknownNameError, match="criterion"):
        select_scheme(paper, traj, solvers=("ipopt",), criteria=("torque",), payload=Payload(1.0))
    with pytest.raises(InvalidParameterError, match="Payload"):
        select_scheme(paper, traj, solvers=("ipopt",), payload=50.0)  # type: ignore[arg-type]


def test_a_round_off_difference_never_decides_dominance() -> None:
    base = np.array([1.0, 500.0, 0.02])
    noise = base * np.array([1 + 1e-13, 1 - 1e-13, 1 + 1e-13])
    # two schemes equal up to round-off: neither dominates, both stay
    np.testing.assert_array_equal(pareto_set(np.stack([base, noise]), NAMES), [0, 1])
    # tied on two criteria and clearly better on the third: that one dominates
    better = noise * np.array([1.0, 0.9, 1.0])
    np.testing.assert_array_equal(pareto_set(np.stack([base, better]), NAMES), [1])
    # a larger tolerance turns a real 1 % difference into a tie
    np.testing.assert_array_equal(pareto_set(np.stack([base, base * [1, 0.99, 1]]), NAMES,
                                             tie_rtol=0.02), [0, 1])


def test_criteria_are_one_registry() -> None:
    from dualarm_opt.exceptions import InvalidParameterError
    from dualarm_opt.selection import (
        CRITERION_REGISTRY,
        CRITERION_UNITS,
        register_criterion,
    )

    assert list(CRITERIA) == list(CRITERION_REGISTRY) == list(CRITERION_UNITS)
    assert all(CRITERIA[n] == c.maximised and CRITERION_UNITS[n] == c.unit
               for n, c in CRITERION_REGISTRY.items())
    assert {n for n, c in CRITERION_REGISTRY.items() if c.needs_payload} == {
        "peak_torque", "peak_force", "rms_torque", "rms_force", "peak_power"}
    dynamic = ["dyn_peak_torque", "dyn_peak_force", "dyn_rms_torque", "dyn_rms_force",
               "dyn_peak_power", "energy_J"]
    assert [n for n, c in CRITERION_REGISTRY.items() if not c.needs_statics] == [
        "q_paper", *dynamic]
    assert [n for n, c in CRITERION_REGISTRY.items() if c.needs_dynamics] == dynamic
    # A load or a rate is one kind's: N m or rad/s for a revolute actuator, N or m/s for
    # a prismatic one, each criterion with its counterpart of the other kind.
    kinds = {n: (c.kind, c.unit, c.counterpart) for n, c in CRITERION_REGISTRY.items()
             if c.kind is not None}
    assert kinds == {
        "peak_torque": ("revolute", "N m", "peak_force"),
        "peak_force": ("prismatic", "N", "peak_torque"),
        "rms_torque": ("revolute", "N m", "rms_force"),
        "rms_force": ("prismatic", "N", "rms_torque"),
        "peak_speed": ("revolute", "rad/s", "peak_linear_speed"),
        "peak_linear_speed": ("prismatic", "m/s", "peak_speed"),
        "dyn_peak_torque": ("revolute", "N m", "dyn_peak_force"),
        "dyn_peak_force": ("prismatic", "N", "dyn_peak_torque"),
        "dyn_rms_torque": ("revolute", "N m", "dyn_rms_force"),
        "dyn_rms_force": ("prismatic", "N", "dyn_rms_torque")}
    assert CRITERION_REGISTRY["q_paper"].unit_for(True) == "rad^2/s^4 + mm^2/s^4"
    assert CRITERION_REGISTRY["q_paper"].unit_for(False) == "rad^2/s^4"
    assert CRITERION_REGISTRY["peak_power"].unit_for(True) == "W"
    with pytest.raises(TypeError):
        CRITERIA["q_paper"] = True  # type: ignore[index]
    with pytest.raises(InvalidParameterError, match="already registered"):
        register_criterion(CRITERION_REGISTRY["q_paper"])


def test_rank_of_reads_the_rankings(physics) -> None:
    result = physics.selections["ipopt"].criteria
    for name in PHYSICS:
        for score in result.rankings[name]:
            assert result.rank_of(score.scheme, name) == score.rank
    with pytest.raises(InvalidInputError, match="not evaluated"):
        result.rank_of(result.candidates[0], "cost")
