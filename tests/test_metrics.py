"""Motion metrics of eq. (14)-(15)."""

from __future__ import annotations

import numpy as np
import pytest

from dualarm_opt.exceptions import InvalidInputError, UnknownNameError
from dualarm_opt.physics.motion import acceleration_variance, joint_motion, scheme_index
from dualarm_opt.schemes import InputScheme
from dualarm_opt.trajectory import from_poses, line

#: Joints per limb of the paper robot, for the schemes' labels.
PAPER = (7, 7)


def test_forward_differences_of_eq_14() -> None:
    # Uneven spacing: segments of 10, 20 and 40 mm at 10 mm/s take 1, 2 and 4 s.
    t = from_poses([[0, 0, 0], [10, 0, 0], [30, 0, 0], [70, 0, 0]], speed_mm_s=10.0)
    q = np.array([[0.0], [1.0], [5.0], [6.0]])
    motion = joint_motion(q, t)
    np.testing.assert_allclose(motion.velocity[:, 0], [1.0, 2.0, 0.25])
    # a_i = (omega_{i+1} - omega_i) / t_i with the same t_i.
    np.testing.assert_allclose(motion.acceleration[:, 0], [1.0, -0.875])
    np.testing.assert_allclose(motion.velocity_times_s, [0.0, 1.0, 3.0])


def test_central_differences_are_exact_on_a_parabola() -> None:
    t = line([0, 0, 0], [90, 0, 0], n_points=10, speed_mm_s=10.0)  # 1 s per segment
    times = t.times_s
    q = (0.5 * 3.0 * times**2)[:, None]
    motion = joint_motion(q, t, method="central")
    np.testing.assert_allclose(motion.acceleration[2:-2, 0], 3.0, rtol=1e-12)
    with pytest.raises(UnknownNameError, match="central, forward"):
        joint_motion(q, t, method="spline")


def test_q_is_a_variance_sum_on_a_hand_made_curve() -> None:
    rng = np.random.default_rng(1)
    acc = rng.normal(size=(30, 14)) * np.arange(1, 15)
    variances = acceleration_variance(acc)
    scheme = InputScheme((2, 3, 4, 7, 8, 9, 10, 13), 46, PAPER)
    direct = 0.0
    for j in scheme.joints:
        x = acc[:, j - 1]
        direct += np.sum((x - x.mean()) ** 2) / (len(x) - 1)
    assert scheme_index(variances, scheme) == pytest.approx(direct, rel=1e-12)


def test_metric_input_errors() -> None:
    with pytest.raises(InvalidInputError):
        acceleration_variance(np.ones((1, 14)))
    with pytest.raises(InvalidInputError):
        scheme_index(np.ones(7), InputScheme((1, 2, 3, 4, 8, 9, 10, 11), 0, PAPER))
    t = line([0, 0, 0], [1, 0, 0], n_points=5)
    with pytest.raises(InvalidInputError, match="shape"):
        joint_motion(np.ones((4, 14)), t)


def test_vectorised_q_equals_q_per_scheme_bit_for_bit() -> None:
    from dualarm_opt.physics.motion import scheme_indices
    from dualarm_opt.schemes import InputScheme

    rng = np.random.default_rng(3)
    variances = rng.random(14) * 10.0 ** rng.uniform(-6, 6, 14)
    schemes = [InputScheme(tuple(sorted(rng.choice(14, 8, replace=False) + 1)), 0, PAPER)
               for _ in range(300)]
    assert scheme_indices(variances, schemes) == [scheme_index(variances, s) for s in schemes]
    mixed = [*schemes[:3], InputScheme((1, 2), 0, PAPER)]  # unequal sizes: one by one
    assert scheme_indices(variances, mixed) == [scheme_index(variances, s) for s in mixed]
    with pytest.raises(InvalidInputError, match="beyond the 7 variances"):
        scheme_indices(variances[:7], schemes)
