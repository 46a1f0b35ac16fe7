"""The pose problem: one residual, Jacobian, log-map error and true error for every IK method."""

from __future__ import annotations

import re
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dualarm_opt.kinematics import PoseProblem, pack_targets, twist_scaling
from dualarm_opt.mechanism import get_mechanism
from dualarm_opt.mechanism.limb_model import LimbModel
from dualarm_opt.rotations import rotation_angles

PACKAGE = Path(__file__).parent.parent / "dualarm_opt"


def _problem(name: str) -> PoseProblem:
    return PoseProblem(LimbModel(get_mechanism(name), 0))


def _random_q(problem: PoseProblem, rng: np.random.Generator) -> np.ndarray:
    lower, upper = problem.limb.lower_limits, problem.limb.upper_limits
    return rng.uniform(np.where(np.isfinite(lower), lower, -np.pi),
                       np.where(np.isfinite(upper), upper, np.pi))


def _functions(problem: PoseProblem) -> tuple[ca.Function, ca.Function]:
    q, target = ca.SX.sym("q", problem.n_joints), ca.SX.sym("target", 12)
    c = problem.residual(q, target)
    return (ca.Function("c", [q, target], [c]),
            ca.Function("dc", [q, target], [ca.jacobian(c, q)]))


@pytest.mark.parametrize("name", ["paper", "dual-panda", "stewart"])
def test_the_residual_vanishes_at_the_pose_and_at_a_half_turn_only(name) -> None:
    problem = _problem(name)
    rng = np.random.default_rng(1)
    residual, _ = _functions(problem)
    q = _random_q(problem, rng)
    p, r = problem.limb.arm_fk(q)
    assert np.abs(np.asarray(residual(q, pack_targets(p[None], r[None])[0]))).max() < 1e-12
    flipped = r @ Rotation.from_rotvec([np.pi, 0, 0]).as_matrix()
    assert np.abs(np.asarray(residual(q, pack_targets(p[None], flipped[None])[0]))).max() < 1e-12
    tilted = r @ Rotation.from_rotvec([0.1, 0, 0]).as_matrix()
    assert np.abs(np.asarray(residual(q, pack_targets(p[None], tilted[None])[0]))).max() > 1e-2
    moved = np.asarray(residual(q, pack_targets(p[None] + [problem.length_mm, 0, 0],
                                                r[None])[0])).ravel()
    np.testing.assert_allclose(moved[:3], [-1.0, 0.0, 0.0], atol=1e-12)  # scaled by L


@pytest.mark.parametrize("name", ["paper", "stewart"])
def test_the_jacobians_equal_finite_differences(name) -> None:
    problem = _problem(name)
    rng = np.random.default_rng(2)
    residual, jacobian = _functions(problem)
    log_error = problem.log_error_function
    q = _random_q(problem, rng)
    target = pack_targets(*(a[None] for a in problem.limb.arm_fk(_random_q(problem, rng))))[0]
    h = 1e-6
    steps = np.eye(problem.n_joints) * h
    fd = np.column_stack([np.asarray(residual(q + d, target) - residual(q - d, target)).ravel()
                          / (2 * h) for d in steps])
    np.testing.assert_allclose(np.asarray(jacobian(q, target)), fd, atol=1e-7)
    # the log-map error falls along -J D: e(q + D dx) = e(q) - J dx to first order
    error, scaled, _, _ = log_error(q, pack_targets(*(a[None] for a in
                                                      problem.limb.arm_fk(q + 1e-3)))[0])
    near = pack_targets(*(a[None] for a in problem.limb.arm_fk(q)))[0]
    e0 = np.asarray(log_error(q, near)[0]).ravel()
    units = problem.joint_scales
    fd_log = np.column_stack([(np.asarray(log_error(q + units * h * d, near)[0]).ravel() - e0)
                              / h for d in np.eye(problem.n_joints)])
    np.testing.assert_allclose(-np.asarray(log_error(q, near)[1]), fd_log, atol=1e-5)
    assert np.asarray(error).shape == (6, 1) and np.asarray(scaled).shape == (6, problem.n_joints)


def test_the_true_error_is_the_distance_and_the_geodesic_angle() -> None:
    problem = _problem("dual-panda")
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = _random_q(problem, rng)
        p, r = problem.limb.arm_fk(q)
        p_t = p + rng.normal(size=3)
        r_t = Rotation.random(random_state=rng).as_matrix()
        got = np.asarray(problem.error_function(np.concatenate(
            [q, pack_targets(p_t[None], r_t[None])[0]]))).ravel()
        assert got[0] == pytest.approx(np.linalg.norm(p - p_t), rel=1e-12)
        assert got[1] == pytest.approx(rotation_angles(r[None], r_t[None])[0], abs=1e-12)
        log = problem.log_error_function(q, pack_targets(p_t[None], r_t[None])[0])
        assert float(log[2]) == pytest.approx(got[0], rel=1e-12)
        assert float(log[3]) == pytest.approx(got[1], abs=1e-12)


def test_the_twist_scaling_does_not_depend_on_the_unit_of_length() -> None:
    rng = np.random.default_rng(4)
    twists = rng.normal(size=(2, 12, 5))  # two loop-closure matrices of two blocks each
    prismatic = np.array([False, True, False, True, False])
    in_m = twists.copy()
    in_m[:, [3, 4, 5, 9, 10, 11]] /= 1000.0  # linear parts: mm -> m per unit
    in_m[..., prismatic] *= 1000.0  # a prismatic variable per m, not per mm
    np.testing.assert_allclose(twist_scaling(0.5, prismatic).scale(in_m),
                               twist_scaling(500.0, prismatic).scale(twists), rtol=1e-12)
    symbolic = twist_scaling(ca.SX(500.0), prismatic).scale(ca.DM(twists[0]))
    np.testing.assert_allclose(np.asarray(ca.evalf(symbolic)),
                               twist_scaling(500.0, prismatic).scale(twists[0]), rtol=1e-15)


def test_the_pose_residual_is_written_once() -> None:
    """No module but the pose problem takes the skew part of a rotation, or unpacks a target."""
    skew = re.compile(r"\[2, 1\] - \w+\[1, 2\]")
    unpack = re.compile(r"reshape\([^)]*\[\w* ?\+? ?3:\w* ?\+? ?12\]")
    found = [str(path.relative_to(PACKAGE)) for path in sorted(PACKAGE.rglob("*.py"))
             if skew.search(path.read_text()) or unpack.search(path.read_text())]
    assert found == ["kinematics/pose_problem.py"]
