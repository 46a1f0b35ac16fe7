"""Property-based tests (hypothesis) of the ranking and the motion metrics."""

from __future__ import annotations

from itertools import pairwise

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from dualarm_opt.paper import paper_mechanism
from dualarm_opt.physics.motion import joint_motion
from dualarm_opt.schemes import enumerate_schemes
from dualarm_opt.selection import rank_schemes
from dualarm_opt.trajectory import from_poses

_PAPER = paper_mechanism()
CANDIDATES = enumerate_schemes(_PAPER, _PAPER.configuration("paper-initial"),
                               min_score=44).candidates
variances = arrays(np.float64, 14, elements=st.floats(0.0, 1.0, allow_nan=False))


@given(variances)
def test_ranks_follow_q(values: np.ndarray) -> None:
    scores = rank_schemes(values, CANDIDATES)
    q = [s.q_index for s in scores]
    assert q == sorted(q)
    assert [s.rank for s in scores] == sorted(s.rank for s in scores)
    assert scores[0].rank == 1
    for s in scores:
        for other in s.tied_with:
            partner = next(t for t in scores if t.scheme == other)
            assert partner.rank == s.rank and s.scheme in partner.tied_with
    for a, b in pairwise(scores):
        if a.q_index == b.q_index:
            assert a.rank == b.rank


@settings(max_examples=30, deadline=None)
@given(st.floats(10.0, 500.0), st.floats(0.2, 5.0), st.integers(0, 2**32 - 1))
def test_speed_scales_q_but_not_the_ranking(speed: float, factor: float, seed: int) -> None:
    """Accelerations scale with v^2, so Q scales with v^4 and the ranking does not change."""
    rng = np.random.default_rng(seed)
    points = np.column_stack([np.cumsum(rng.uniform(5.0, 30.0, 12)), np.zeros(12), np.zeros(12)])
    q = np.cumsum(rng.normal(0.0, 0.01, (12, 14)), axis=0)
    slow = joint_motion(q, from_poses(points, speed_mm_s=speed)).acceleration_variance
    fast = joint_motion(q, from_poses(points, speed_mm_s=speed * factor)).acceleration_variance
    np.testing.assert_allclose(fast, slow * factor**4, rtol=1e-9)
    rank_slow = [(s.scheme, s.rank) for s in rank_schemes(slow, CANDIDATES)]
    rank_fast = [(s.scheme, s.rank) for s in rank_schemes(fast, CANDIDATES)]
    assert rank_slow == rank_fast


@given(st.floats(-2.0, 2.0), st.floats(-2.0, 2.0))
def test_constant_velocity_has_no_acceleration(offset: float, rate: float) -> None:
    points = np.column_stack([np.linspace(0, 100, 9), np.zeros(9), np.zeros(9)])
    trajectory = from_poses(points, speed_mm_s=50.0)
    q = offset + rate * trajectory.times_s[:, None] * np.ones((1, 14))
    for method in ("forward", "central"):
        motion = joint_motion(q, trajectory, method)
        np.testing.assert_allclose(motion.velocity, rate, atol=1e-9)
        np.testing.assert_allclose(motion.acceleration, 0.0, atol=1e-8)
