"""The compiled Newton tracker: IPOPT's solution of the same problem, and IPOPT where it fails."""

from __future__ import annotations

import numpy as np
import pytest

from dualarm_opt.kinematics import PoseProblem
from dualarm_opt.mechanism import get_mechanism
from dualarm_opt.mechanism.limb_model import LimbModel
from dualarm_opt.solvers import make_limb_solvers, make_solver, solve_trajectory
from dualarm_opt.solvers.newton import NewtonTracker
from dualarm_opt.trajectory import get_trajectory


@pytest.mark.parametrize(("mechanism", "trajectory"), [
    ("paper", "z0"), ("paper", "z1000"), ("dual-panda", "panda-arc"),
    ("stewart", "stewart-lift")])
def test_the_tracker_follows_ipopts_paths(mechanism, trajectory) -> None:
    built = get_mechanism(mechanism)
    path = get_trajectory(trajectory)
    newton = solve_trajectory(make_limb_solvers("ipopt", built), path)
    ipopt = solve_trajectory(make_limb_solvers("ipopt", built, newton=False), path)
    assert newton.success.all()
    np.testing.assert_allclose(newton.q, ipopt.q, rtol=0, atol=1e-9)
    assert all(s.startswith("Newton: converged") for row in newton.status[1:] for s in row)
    assert all("Newton" not in s for row in ipopt.status for s in row)


def test_held_joints_match_ipopts_bound_solutions() -> None:
    """Targets whose nearest solution from q_ref keeps a joint at its limit (the active set)."""
    model = LimbModel(get_mechanism("dual-panda"), 0)
    tracker = NewtonTracker(PoseProblem(model), 1e-10, 1e-11)
    ipopt = make_solver("ipopt", model, newton=False)
    lower, upper = model.lower_limits, model.upper_limits
    rng = np.random.default_rng(5)
    held = agree = converged = 0
    for k in range(60):
        q = rng.uniform(lower + 0.2, upper - 0.2)
        q[k % 7] = lower[k % 7]  # the solution sits on a limit ...
        p, r = model.arm_fk(q)
        q_ref = np.clip(q + rng.normal(0.0, 0.03, 7), lower, upper)
        q_ref[k % 7] = lower[k % 7]  # ... and the reference presses against it
        q_newton, ok, _ = tracker.solve(p, r, q_ref)
        if not ok:
            continue
        converged += 1
        expected = ipopt.solve_many(p[None], r[None], q_ref[None], cold=False)[0].q
        agree += bool(np.abs(q_newton - expected).max() <= 1e-9)
        held += bool(np.isclose(q_newton, lower, rtol=0, atol=1e-12).any())
        assert np.all(q_newton >= lower) and np.all(q_newton <= upper)
    assert converged >= 50 and agree >= converged - 1 and held >= 20


def test_a_point_the_tracker_cannot_reach_goes_to_ipopt() -> None:
    model = LimbModel(get_mechanism("dual-panda"), 0)
    solver = make_solver("ipopt", model)
    home = get_mechanism("dual-panda").home_configuration[:7]
    p, r = model.arm_fk(home)
    result = solver.solve_many((p * 3)[None], r[None], home[None], cold=False)[0]  # out of reach
    assert "Newton did not converge; IPOPT:" in result.status and not result.success
    near = solver.solve_many((p + 1.0)[None], r[None], home[None], cold=False)[0]
    assert near.success and near.status.startswith("Newton: converged")
