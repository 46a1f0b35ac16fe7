"""IK from a cold start: solve rates on random reachable targets, hard cases, the command."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dualarm_opt.cli import main
from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.kinematics import PoseProblem
from dualarm_opt.mechanism import get_mechanism
from dualarm_opt.mechanism.limb_model import LimbModel
from dualarm_opt.paper.trajectories import paper_trajectory
from dualarm_opt.solvers import make_limb_solvers, make_solver, solve_trajectory
from dualarm_opt.solvers.exact import NEAR_RAD
from dualarm_opt.solvers.solve_rate import measure_solve_rate


def numpy_fk(limb, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The limb's tip pose in its base frame from the joints' origins and axes, in numpy only.

    Independent of the library's CasADi chain: scipy's rotation vectors for the joint
    motions, mimic joints resolved by hand.
    """
    values = dict(zip([j.name for j in limb.independent_joints], q, strict=True))
    transform = np.eye(4)
    for joint in limb.joints:
        if joint.mimic is not None:
            value = joint.mimic.multiplier * values[joint.mimic.master] + joint.mimic.offset
        else:
            value = values.get(joint.name, 0.0)
        motion = np.eye(4)
        if joint.kind == "prismatic":
            motion[:3, 3] = joint.axis * value
        elif joint.kind in ("revolute", "continuous"):
            motion[:3, :3] = Rotation.from_rotvec(joint.axis * value).as_matrix()
        transform = transform @ joint.origin @ motion
    return transform[:3, 3], transform[:3, :3]


@pytest.mark.parametrize(("mechanism", "limb"), [("paper", "arm1"), ("dual-panda", "left"),
                                                 ("stewart", "leg1")])
def test_solve_rate_on_random_reachable_targets(mechanism, limb) -> None:
    built = get_mechanism(mechanism)
    result = measure_solve_rate(built, lambda m: make_solver("ipopt", m), limb=limb, n=150,
                                seed=11)
    assert result.solved / result.n >= 0.99
    chain = next(x for x in built.limbs if x.name == limb)
    for k in np.flatnonzero(result.success):  # every reported success is a true pose
        p, r = numpy_fk(chain, result.q[k])
        assert np.linalg.norm(p - result.targets_mm[k]) <= 1e-9
        target = Rotation.from_rotvec(result.target_rotvecs[k])
        assert (Rotation.from_matrix(r) * target.inv()).magnitude() <= 1e-9
    lower, upper = chain.lower_limits, chain.upper_limits
    assert np.all((result.q >= lower) & (result.q <= upper))


@pytest.fixture(scope="module")
def arm():
    return LimbModel(get_mechanism("paper"), 0)


@pytest.fixture(scope="module")
def ipopt(arm):
    return make_solver("ipopt", arm, budget_ms=30.0)


def test_the_half_turn_that_the_warm_start_returns_is_found_from_cold(arm, ipopt) -> None:
    """A target where IPOPT from home ends a half turn away (its skew constraint is met there)."""
    rng = np.random.default_rng(4)
    for _ in range(300):
        p, r = arm.arm_fk(rng.uniform(arm.lower_limits, arm.upper_limits))
        warm = ipopt.solve_many(p[None], r[None], arm.home_configuration[None], cold=False)[0]
        if warm.position_error_mm < 1e-6 and warm.orientation_error_rad > 3.0:
            break
    else:
        pytest.fail("no half-turn case among 300 targets")
    assert not warm.success
    cold = ipopt.solve(p, r, arm.home_configuration)
    assert cold.success and cold.orientation_error_rad <= 1e-10
    assert "restart search" in cold.status


@pytest.mark.parametrize(("joint", "value"), [(2, 0.0), (0, np.pi / 2), (5, 1e-4), (5, np.pi)])
def test_targets_on_a_limit_and_at_the_wrist_singularity(arm, ipopt, joint, value) -> None:
    """t3 and t1 on a limit; t6 = 1e-4 and pi: the wrist's gimbal singularity (|sin t6| < 1e-3)."""
    q = np.clip(np.array([0.3, 0.9, -0.6, 1.0, 0.2, 1.2, -0.4]), arm.lower_limits,
                arm.upper_limits)
    q[joint] = value
    p, r = arm.arm_fk(q)
    result = ipopt.solve(p, r, arm.home_configuration)
    assert result.success, result.status
    fk_p, fk_r = numpy_fk(get_mechanism("paper").limbs[0], result.q)
    assert np.linalg.norm(fk_p - p) <= 1e-9
    assert Rotation.from_matrix(fk_r.T @ r).magnitude() <= 1e-9
    assert np.all(result.q >= arm.lower_limits) and np.all(
        result.q <= arm.upper_limits)


def test_unreachable_within_reach_but_outside_the_limits_fails_saying_so(arm, ipopt) -> None:
    _, r = arm.arm_fk(arm.home_configuration)
    behind = np.array([-2500.0, 100.0, 500.0])  # 2.7 m away (reach 3.8 m), but t1 = pi
    result = ipopt.solve(behind, r, arm.home_configuration)
    assert not result.success
    assert "no solution within the joint limits found in 30 ms" in result.status


def test_a_trajectory_may_start_far_from_its_reference() -> None:
    paper = get_mechanism("paper")
    far = paper.lower_limits + 0.05  # nowhere near the first point's solution
    solvers = make_limb_solvers("ipopt", paper)
    warm = solvers.solvers[0].solve_many(*(a[0] for a in paper.limb_targets(
        paper_trajectory("z0").centres_mm[:1], paper_trajectory("z0").rotations[:1])),
        far.reshape(2, 7), cold=False)
    assert not all(r.success for r in warm)  # the warm start alone misses
    result = solve_trajectory(solvers, paper_trajectory("z0"), q_start=far)
    assert result.all_success and result.closure_gap_mm.max() < 1e-9


def test_solve_rate_command(capsys, tmp_path) -> None:
    out = tmp_path / "rate.csv"
    code = main(["solve-rate", "--mechanism", "stewart", "--limb", "leg2", "--n", "20",
                 "--json", "--out", str(out)])
    summary = json.loads(capsys.readouterr().out)
    assert code == 0 and summary["n"] == 20 and summary["solved"] == 20
    assert summary["solve_rate"] == 1.0
    assert set(summary["time_ms"]) == {"p50", "p99", "max"}
    assert summary["position_error_mm"]["max"] <= 1e-9
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 20
    assert list(rows[0])[:6] == ["x_mm", "y_mm", "z_mm", "rx", "ry", "rz"]
    assert [c for c in rows[0] if c.startswith("q")] == [f"q{j}" for j in range(1, 7)]
    assert {"success", "position_error_mm", "orientation_error_rad", "time_ms"} <= set(rows[0])
    code = main(["solve-rate", "--limb", "nope"])
    assert code == 2 and "unknown limb 'nope'" in capsys.readouterr().err


def test_a_continuous_joint_is_searched_over_one_turn() -> None:
    from dataclasses import replace

    from dualarm_opt.mechanism import Joint, Mechanism
    from dualarm_opt.paper import RobotParameters
    from dualarm_opt.paper.robot import paper_arm_joints

    joints = list(paper_arm_joints(RobotParameters()))
    first = joints[0]
    joints[0] = Joint(first.name, "continuous", first.origin, first.axis)  # no limits
    limbs = [replace(limb, joints=tuple(joints), home=None)
             for limb in get_mechanism("paper").limbs]
    mechanism = Mechanism("turning", limbs)
    result = measure_solve_rate(mechanism, lambda m: make_solver("ipopt", m), n=40, seed=2)
    assert np.all(np.isfinite(result.targets_mm)) and np.all(np.isfinite(result.q))
    assert result.solved >= 39
    assert np.ptp(result.q[:, 0]) > np.pi  # targets all around the base


def _step_by_step(model, q, position, rotation, tolerances, max_steps):
    """The batch search as a Python loop over interpreted steps: the reference of one batch."""
    from dualarm_opt.kinematics import BatchEvaluator
    from dualarm_opt.solvers.restarts import EXTRA_STEPS, step_function

    size, n = q.shape
    q, step = q.copy(), BatchEvaluator(step_function(PoseProblem(model)), size)
    state = np.concatenate([q, np.zeros_like(q)], axis=1)
    reached, extra, taken = np.zeros(size, dtype=bool), -1, 0
    for taken in range(max_steps + 1):  # noqa: B007 - the count is compared
        out = step(state, np.concatenate([position, rotation.ravel()])).reshape(size, 2 * n + 2)
        now = (out[:, 2 * n] <= tolerances[0]) & (out[:, 2 * n + 1] <= tolerances[1]) & ~reached
        q[now], reached = state[now, :n], reached | now
        extra = EXTRA_STEPS if reached.any() and extra < 0 else extra
        if reached.all() or extra == 0:
            break
        extra -= 1 if extra > 0 else 0
        state = out[:, : 2 * n]
    return q[reached], reached, taken


@pytest.mark.parametrize("mechanism", ["paper", "dual-panda", "stewart"])
def test_one_batch_function_equals_the_step_by_step_search(mechanism) -> None:
    from dualarm_opt.kinematics import BatchEvaluator
    from dualarm_opt.solvers.restarts import RestartSearch, batch_function, sampling_bounds

    model = LimbModel(get_mechanism(mechanism), 0)
    search = RestartSearch(PoseProblem(model), batch_size=4, max_steps=12)
    interpreted = BatchEvaluator(batch_function(PoseProblem(model), 4, 12), 1)
    rng = np.random.default_rng(3)
    bounds = sampling_bounds(model.lower_limits, model.upper_limits)
    tolerances = np.array([1e-10, 1e-11])
    found = 0
    for k in range(40):
        position, rotation = model.arm_fk(rng.uniform(*bounds))
        position = position * (10.0 if k % 5 == 0 else 1.0)  # out of reach: to the step cap
        starts = rng.uniform(*bounds, (4, model.n_joints))
        expected = _step_by_step(model, starts, position, rotation, tolerances, 12)
        for evaluate in (search._batch, interpreted):  # compiled (with a compiler) and not
            out = evaluate(starts, np.concatenate([position, rotation.ravel()]), tolerances)
            reached = out[4 * model.n_joints: 4 * model.n_joints + 4] > 0
            finds = out[: 4 * model.n_joints].reshape(4, model.n_joints)[reached]
            assert np.array_equal(reached, expected[1]) and int(out[-1]) == expected[2]
            assert np.array_equal(finds, expected[0])  # bit for bit
        found += expected[1].any()
    assert 5 <= found <= 32  # batches that end early and batches that run to the cap


def test_the_reference_is_tried_alone_before_any_random_start() -> None:
    """A target near q_ref: one start; a far one: q_ref, then batches of random starts."""
    from dualarm_opt.rotations import rotation_angles
    from dualarm_opt.solvers.restarts import RestartSearch, sampling_bounds

    mechanism = get_mechanism("dual-panda")
    model = LimbModel(mechanism, 0)
    home = mechanism.home_configuration[mechanism.limb_slices[0]]
    search = RestartSearch(PoseProblem(model))
    near = model.arm_fk(home + 0.05)
    found = search.search(*near, home, 0, np.inf, 1e-10, 1e-11)
    assert (found.starts, found.batches) == (1, 1) and len(found.solutions) == 1
    rng = np.random.default_rng(7)
    bounds = sampling_bounds(model.lower_limits, model.upper_limits)
    kinds = set()
    for k in range(30):
        position, rotation = model.arm_fk(rng.uniform(*bounds))
        found = search.search(position, rotation, home, k, np.inf, 1e-10, 1e-11)
        assert found.starts == 1 + (found.batches - 1) * search.batch_size
        kinds.add(found.batches > 1)
        for q in found.solutions:  # every find reaches the pose, on an independent FK
            p, r = numpy_fk(mechanism.limbs[0], q)
            assert np.linalg.norm(p - position) <= 1e-9
            assert rotation_angles(r[None], rotation[None])[0] <= 1e-10
        again = search.search(position, rotation, home, k, np.inf, 1e-10, 1e-11)
        assert all(np.array_equal(a, b) for a, b in zip(found.solutions, again.solutions,
                                                        strict=True))  # seeded
    assert kinds == {False, True}  # both paths taken


@pytest.mark.parametrize("mechanism", ["dual-panda", "paper"])
def test_the_one_call_first_try_is_the_general_paths_result(mechanism) -> None:
    """``solve`` answers from one compiled call where q_ref's own try settles the target.

    Its result is the general path's (``solve_many``, the search, the common checks): the
    same joints, status and success, the errors to round-off, and true poses on numpy's FK.
    """
    built = get_mechanism(mechanism)
    model = LimbModel(built, 0)
    solver = make_solver("ipopt", model)
    home = built.home_configuration[built.limb_slices[0]]
    rng = np.random.default_rng(8)
    quick = 0
    for k in range(60):
        position, rotation = model.arm_fk(rng.uniform(model.lower_limits,
                                                      model.upper_limits))
        first = solver._search.first_try(position, rotation, solver.clip(home),
                                         solver.position_tol_mm, solver.orientation_tol_rad)
        quick += first.reached and np.linalg.norm(first.find - solver.clip(home)) > NEAR_RAD
        one = solver.solve(position, rotation, home, seed=k)
        general = solver.solve_many(position[None], rotation[None], home[None], seeds=[k])[0]
        np.testing.assert_array_equal(one.q, general.q)
        assert (one.status, one.success, one.iterations) == (
            general.status, general.success, general.iterations)
        assert one.position_error_mm == pytest.approx(general.position_error_mm, abs=1e-12)
        assert one.orientation_error_rad == pytest.approx(general.orientation_error_rad,
                                                          abs=1e-14)
        tip, turned = numpy_fk(built.limbs[0], one.q)
        assert one.success and np.linalg.norm(tip - position) < 1e-9
        assert np.allclose(turned, rotation, atol=1e-9)
    assert 10 < quick < 60  # both paths were taken


def test_the_first_try_refuses_what_checked_rotations_refuses() -> None:
    built = get_mechanism("dual-panda")
    solver = make_solver("ipopt", LimbModel(built, 0))
    home = built.home_configuration[built.limb_slices[0]]
    position, rotation = LimbModel(built, 0).arm_fk(home)
    for bad in (rotation * (1 + 2e-9), -rotation, rotation[[1, 0, 2]]):
        with pytest.raises(InvalidInputError, match="target rotation 0 is not a rotation matrix"):
            solver.solve(position, bad, home)
    near = rotation * (1 + 2e-10)  # within the tolerance: accepted, as before
    assert solver.solve(position, near, home).success
