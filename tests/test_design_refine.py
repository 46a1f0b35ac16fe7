"""The design's second-order refinement: it escapes the tracker's saddle and ends at a minimum.

The paper robot at its own lengths on the 11-point arc of ``test_design``,
the lengths held (the inner problem of a grid point), started from the
``ipopt`` tracker's paths. Local optimality is checked independently of the
refinement's code: random joint motions, taken back onto the closure by a
Gauss-Newton projection on the mechanism's own forward kinematics (not the
design NLP's rows), never lower Q to first order.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from dualarm_opt.design import DesignProblem, design_setup
from dualarm_opt.design.tasks import tracked_paths
from dualarm_opt.trajectory import arc

SCHEME = (1, 2, 3, 4, 9, 11, 13, 14)
OWN = np.array([200.0, 250.0])  # l2, l3 [mm]
SHORT = arc(n_points=11, name="short")


@pytest.fixture(scope="module")
def problem() -> DesignProblem:
    bounds = {"l2_mm": (100.0, 400.0), "l3_mm": (150.0, 500.0)}
    return DesignProblem(design_setup("paper", [SHORT], SCHEME, "q_paper", bounds))


@pytest.fixture(scope="module")
def solutions(problem):
    paths = tracked_paths(problem, OWN)
    start = problem.objective_value(OWN, paths)
    alone = problem.solve(OWN, paths, fixed=True, refine=False)
    refined = problem.solve(OWN, paths, fixed=True)
    return start, alone, refined


def _projector(mechanism):
    """Gauss-Newton projection of one point's joint values onto its planned tip poses."""
    q, targets = ca.SX.sym("q", mechanism.n_joints), ca.SX.sym("t", 12 * len(mechanism.limbs))
    out = mechanism.tip_poses_function(q)
    residuals = []
    for k in range(len(mechanism.limbs)):
        block = targets[12 * k: 12 * k + 12]
        rotation = ca.reshape(out[2 * k + 1], 3, 3).T
        relative = ca.reshape(block[3:], 3, 3) @ rotation  # target^T R (rows stored row-major)
        residuals += [out[2 * k] - block[:3],
                      ca.vertcat(relative[2, 1] - relative[1, 2], relative[0, 2] - relative[2, 0],
                                 relative[1, 0] - relative[0, 1]) / 2]
    residual = ca.vertcat(*residuals)
    step = ca.Function("step", [q, targets], [residual, ca.jacobian(residual, q)])

    def project(q0, tips_p, tips_r):
        target = np.concatenate([np.concatenate([p, r.ravel()])
                                 for p, r in zip(tips_p, tips_r, strict=True)])
        x = q0.copy()
        for _ in range(20):
            r, j = (np.asarray(v) for v in step(x, target))
            x = x - np.linalg.lstsq(j, r.ravel(), rcond=None)[0]
        assert np.abs(np.asarray(step(x, target)[0])).max() < 1e-10
        return x

    return project


def test_refinement_leaves_the_saddle_of_the_tracker_paths(solutions) -> None:
    start, alone, refined = solutions
    # IPOPT alone stays at (or near) the tracker's Q, about 2.7e-9 rad^2/s^4, here
    assert refined.objective < 0.5 * min(start, alone.objective)
    assert "refined by" in refined.status and "refined by" not in alone.status


def test_refined_paths_close_the_chain(problem, solutions) -> None:
    _, _, refined = solutions
    check = problem.check(refined)
    assert check.feasible
    assert check.closure_mm <= 1e-8
    np.testing.assert_array_equal(refined.parameters, OWN)  # the lengths were held


def test_refined_paths_are_a_local_minimum_of_q(problem, solutions) -> None:
    _, _, refined = solutions
    mechanism = problem.parametric.build(OWN)
    project = _projector(mechanism)
    tips_p, tips_r = mechanism.tool_targets(SHORT.centres_mm, SHORT.rotations)
    q = refined.paths[0]
    base = problem.objective_value(OWN, [q])
    rng = np.random.default_rng(3)
    for _ in range(4):
        direction = rng.normal(size=q.shape)
        values = []
        for sign in (1.0, -1.0):
            moved = np.array([project(q[i] + sign * 1e-4 * direction[i], tips_p[i], tips_r[i])
                              for i in range(SHORT.n_points)])
            values.append(problem.objective_value(OWN, [moved]))
        # a first-order decrease would make one side lower; at a minimum both rise
        assert min(values) >= base * (1 - 1e-6)
