"""Several criteria: the Pareto set (properties) and the recommendation rules."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from dualarm_opt.criteria import CRITERIA, pareto_set, recommend
from dualarm_opt.exceptions import InvalidInputError, UnknownNameError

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
