"""IK solvers: one contract for every registered solver, and per-solver properties."""

from __future__ import annotations

import numpy as np
import pytest
from reference_model import DualArmRobot

from dualarm_opt.compiled import c_compiler
from dualarm_opt.exceptions import (
    IKFailedError,
    InvalidInputError,
    InvalidParameterError,
    UnknownNameError,
)
from dualarm_opt.mechanism import get_mechanism
from dualarm_opt.paper.trajectories import paper_trajectory
from dualarm_opt.solvers import SOLVERS, IKResult, make_limb_solvers, make_solver, solve_trajectory
from dualarm_opt.solvers.trajectory_ik import closure_errors
from dualarm_opt.trajectory import line

#: Reduced settings that keep the PSO tests short.
FAST_OPTIONS = {"pso": {"n_particles": 100, "iterations": 60}}


@pytest.fixture(scope="module")
def limb_solvers(paper):
    """Per solver, the paper mechanism's limb solvers (both arms share one)."""
    return {name: make_limb_solvers(name, paper, **FAST_OPTIONS.get(name, {}))
            for name in SOLVERS}


@pytest.fixture(scope="module")
def solvers(limb_solvers):
    """Per solver, the single-arm solver (arm 1 = arm 2 in its base frame)."""
    return {name: built.solvers[0] for name, built in limb_solvers.items()}


@pytest.fixture(scope="module")
def exact_paper_results(limb_solvers):
    return {
        (name, traj): solve_trajectory(limb_solvers[name], paper_trajectory(traj))
        for name in ("ipopt", "qp")
        for traj in ("z0", "z1000")
    }


def first_target(robot: DualArmRobot):
    t = paper_trajectory("z0")
    p, r = robot.tool_targets(t.centres_mm[:1], t.rotations[:1])
    return p[0, 0], r[0, 0]


@pytest.mark.parametrize("name", sorted(SOLVERS))
def test_contract_reachable_target(reference, arm, solvers, name) -> None:
    p, r = first_target(reference)
    exact = solvers["ipopt"].solve(p, r, arm.home_configuration)
    q_ref = exact.q + 0.002  # a nearby reference, so even a short PSO run converges
    result = solvers[name].solve(p, r, q_ref, seed=1)
    assert isinstance(result, IKResult)
    assert result.success, result.status
    assert result.q.shape == (7,)
    assert np.all(result.q >= arm.lower_limits)
    assert np.all(result.q <= arm.upper_limits)
    fk_p, _ = reference.arm_fk(result.q)
    assert result.position_error_mm == pytest.approx(np.linalg.norm(fk_p - p), abs=1e-12)
    assert result.position_error_mm <= solvers[name].position_tol_mm
    assert result.solve_time_s > 0
    assert result.iterations >= 0


@pytest.mark.parametrize("name", sorted(SOLVERS))
@pytest.mark.parametrize(
    ("target", "least_error_mm"),
    [
        ([9000.0, 0.0, 0.0], 1000.0),  # beyond the reach 3 l1 + m = 3800 mm
        ([-3000.0, 0.0, 0.0], 100.0),  # within reach, but behind: t1 = pi is outside the limits
    ],
)
def test_contract_unreachable_target(reference, arm, solvers, name, target, least_error_mm) -> None:
    _, r = first_target(reference)
    result = solvers[name].solve(np.array(target), r, arm.home_configuration)
    assert not result.success
    assert result.position_error_mm > least_error_mm
    assert np.all(result.q >= arm.lower_limits)
    assert np.all(result.q <= arm.upper_limits)


@pytest.mark.parametrize("name", sorted(SOLVERS))
def test_contract_bad_input(reference, arm, solvers, name) -> None:
    p, r = first_target(reference)
    with pytest.raises(InvalidInputError):
        solvers[name].solve(p, 2 * r, arm.home_configuration)
    with pytest.raises(InvalidInputError):
        solvers[name].solve([np.nan, 0, 0], r, arm.home_configuration)
    with pytest.raises(InvalidInputError):
        solvers[name].solve(p, r, np.zeros(6))


def test_unknown_solver_lists_available(arm) -> None:
    with pytest.raises(UnknownNameError, match="available: analytic, exact, ipopt, pso, qp"):
        make_solver("newton", arm)


@pytest.mark.parametrize("name", ["ipopt", "qp"])
@pytest.mark.parametrize("traj", ["z0", "z1000"])
def test_exact_solvers_reach_the_pose(reference, paper, exact_paper_results, name, traj) -> None:
    result = exact_paper_results[(name, traj)]
    assert result.all_success
    t = result.trajectory
    target_p, target_r = reference.tool_targets(t.centres_mm, t.rotations)
    for arm in range(2):
        p, r = reference.arm_fk_many(result.q[:, 7 * arm : 7 * arm + 7])
        assert np.abs(p - target_p[:, arm]).max() <= 1e-9  # mm
        # Independent orientation check: the angle from the trace of R_t^T R.
        cos = (np.einsum("nij,nij->n", target_r[:, arm], r) - 1) / 2
        assert np.sqrt(2 * (1 - np.clip(cos, -1, 1))).max() <= 1e-10  # rad (chord ~ angle)
        assert result.orientation_error_rad.max() <= 1e-10
        lower, upper = paper.limbs[arm].lower_limits, paper.limbs[arm].upper_limits
        assert np.all((result.q[:, 7 * arm : 7 * arm + 7] >= lower) &
                      (result.q[:, 7 * arm : 7 * arm + 7] <= upper))


def family_member(robot: DualArmRobot, t2: np.ndarray, p: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Exact IK solutions of one arm parametrised by t2 (the redundant DoF), by hand."""
    l1, m = robot.parameters.l1_mm, robot.parameters.m_mm
    t1 = np.arctan2(p[1], p[0])
    x = np.hypot(p[0], p[1]) - m - l1 * np.cos(t2)
    y = p[2] - l1 * np.sin(t2)
    d = np.hypot(x, y) / l1
    phi = np.arctan2(y, x)
    half = np.arccos(np.clip(d / 2, -1, 1))
    t6 = np.arctan2(np.hypot(r[2, 0], r[2, 1]), r[2, 2])
    t7 = np.arctan2(-r[2, 1], r[2, 0])
    t5 = np.arctan2(-r[1, 2], -r[0, 2]) - t1
    n = t2.size
    return np.column_stack([np.full(n, t1), t2, phi - half, phi + half,
                            np.full(n, t5), np.full(n, t6), np.full(n, t7)])


def test_ipopt_is_nearest_on_the_redundancy_family(reference, arm, solvers) -> None:
    traj = paper_trajectory("z1000")
    p_all, r_all = reference.tool_targets(traj.centres_mm, traj.rotations)
    rng = np.random.default_rng(7)
    for k in (0, 45, 90):
        p, r = p_all[k, 0], r_all[k, 0]
        exact = solvers["ipopt"].solve(p, r, arm.home_configuration)
        q_ref = np.clip(exact.q + rng.normal(0, 0.05, 7),
                        arm.lower_limits, arm.upper_limits)
        result = solvers["ipopt"].solve(p, r, q_ref)
        grid = np.linspace(1e-6, 2 * np.pi / 3 - 1e-6, 400001)
        family = family_member(reference, grid, p, r)
        inside = np.all((family >= arm.lower_limits) & (family <= arm.upper_limits), 1)
        family = family[inside]
        fk_p, _ = reference.arm_fk_many(family[::5000])
        assert np.abs(fk_p - p).max() < 1e-6  # the scan really is on the solution family
        cost = np.sum((family - q_ref) ** 2, axis=1)
        best = family[np.argmin(cost)]
        assert np.sum((result.q - q_ref) ** 2) <= cost.min() + 1e-9
        np.testing.assert_allclose(result.q, best, atol=1e-4)


def test_pso_is_reproducible_and_leaves_global_state(reference, arm, solvers) -> None:
    p, r = first_target(reference)
    np.random.seed(1234)
    expected_next = np.random.random_sample(3)
    np.random.seed(1234)
    a = solvers["pso"].solve(p, r, arm.home_configuration, seed=5)
    after = np.random.random_sample(3)
    np.testing.assert_array_equal(after, expected_next)
    b = solvers["pso"].solve(p, r, arm.home_configuration, seed=5)
    c = solvers["pso"].solve(p, r, arm.home_configuration, seed=6)
    np.testing.assert_array_equal(a.q, b.q)
    assert not np.array_equal(a.q, c.q)


def test_pso_swarm_objective_is_eq_12(reference, arm, solvers) -> None:
    """The vectorised CasADi objective equals eq. (12) computed by hand for a swarm."""
    pso = solvers["pso"]
    p, r = first_target(reference)
    rng = np.random.default_rng(0)
    swarm = rng.uniform(arm.lower_limits, arm.upper_limits, (pso.n_particles, 7))
    q_ref = arm.home_configuration
    entries = [4, 7, 8]
    got = pso._cost(swarm, np.concatenate([p, r.ravel()]), q_ref)
    fk_p, fk_r = reference.arm_fk_many(swarm)
    want = (np.linalg.norm(fk_p - p, axis=1)
            + 1e3 * np.linalg.norm(fk_r.reshape(-1, 9)[:, entries] - r.ravel()[entries], axis=1)
            + 1e3 * np.linalg.norm(swarm - q_ref, axis=1))
    np.testing.assert_allclose(got, want, rtol=1e-12)


def reach_exceeded(robot: DualArmRobot, points: np.ndarray) -> np.ndarray:
    """Per point and arm: the grasp point lies beyond the arm's reach 3 l1 (+ offset m)."""
    tool_p, _ = robot.tool_targets(points, np.broadcast_to(np.eye(3), (len(points), 3, 3)))
    radial = np.hypot(tool_p[..., 0], tool_p[..., 1]) - robot.parameters.m_mm
    return np.hypot(radial, tool_p[..., 2]) > 3 * robot.parameters.l1_mm


def test_unreachable_point_is_named(reference, arm, limb_solvers) -> None:
    path = line([3000.0, 400.0, 0.0], [3800.0, 400.0, 0.0], n_points=41)
    beyond = reach_exceeded(reference, path.centres_mm)
    index, limb = (int(v) for v in np.argwhere(beyond)[0])
    assert 0 < index < 40
    message = f"point {index} \\(limb {limb + 1} 'arm{limb + 1}'\\)"
    with pytest.raises(IKFailedError, match=message) as info:
        solve_trajectory(limb_solvers["ipopt"], path)
    assert (info.value.point_index, info.value.limb) == (index, limb + 1)
    assert info.value.position_error_mm > 1.0
    result = solve_trajectory(limb_solvers["ipopt"], path, raise_on_failure=False)
    assert result.first_failure == (index, limb + 1)
    # Per point and arm, success is exactly "within reach".
    np.testing.assert_array_equal(result.success, ~beyond)


def test_pso_leaves_logging_alone(reference, arm, tmp_path, monkeypatch) -> None:
    import logging

    monkeypatch.chdir(tmp_path)
    root = logging.getLogger()
    handlers, level = list(root.handlers), root.level
    pso = make_solver("pso", arm, n_particles=10, iterations=3)
    p, r = first_target(reference)
    pso.solve(p, r, arm.home_configuration)
    assert list(root.handlers) == handlers and root.level == level
    assert not (tmp_path / "report.log").exists()


def test_rotating_platform(reference, limb_solvers) -> None:
    """A platform that turns about Z and tilts: both exact solvers still reach every pose."""
    from dualarm_opt.trajectory import from_poses

    n = 15
    points = np.column_stack([np.linspace(3000, 2900, n), np.linspace(400, 700, n),
                              np.linspace(0, 300, n)])
    rotvecs = np.column_stack([np.linspace(0, 0.1, n), np.zeros(n), np.linspace(0, 0.3, n)])
    path = from_poses(points, rotvecs)
    target_p, target_r = reference.tool_targets(path.centres_mm, path.rotations)
    for name in ("ipopt", "qp"):
        result = solve_trajectory(limb_solvers[name], path)
        for arm in range(2):
            p, r = reference.arm_fk_many(result.q[:, 7 * arm : 7 * arm + 7])
            assert np.abs(p - target_p[:, arm]).max() <= 1e-9
            assert np.abs(r - target_r[:, arm]).max() <= 1e-10


def test_closure_errors_match_a_closed_form(reference, paper) -> None:
    """Turning arm 2's base joint by d moves its platform centre on a circle about its base axis."""
    traj = paper_trajectory("z0")
    exact = solve_trajectory(make_limb_solvers("ipopt", paper), traj)
    assert exact.closure_gap_mm.max() < 1e-9 and exact.closure_angle_rad.max() < 1e-12
    assert exact.platform_error_mm.max() < 1e-9 and exact.platform_angle_rad.max() < 1e-12
    d = 0.01
    turned = exact.q.copy()
    turned[:, 7] += d
    platform_error, platform_angle, gap, angle = closure_errors(*paper.platform_poses(turned),
                                                                traj)
    radius = np.hypot(*(traj.centres_mm[:, :2] - reference.base_positions_mm[1, :2]).T)
    np.testing.assert_allclose(gap, 2 * radius * np.sin(d / 2), rtol=1e-9)
    np.testing.assert_allclose(angle, d, rtol=1e-9)
    np.testing.assert_allclose(platform_error[:, 1], gap, rtol=1e-9)
    assert platform_error[:, 0].max() < 1e-9 and platform_angle[:, 0].max() < 1e-12


def test_success_means_the_pose_is_reached(reference, arm, paper) -> None:
    """The paper objective does not pin the orientation: such points are not called reached."""
    p, r = first_target(reference)
    exact = make_solver("ipopt", arm).solve(p, r, arm.home_configuration)
    built = make_limb_solvers("pso", paper, n_particles=100, iterations=60, position_tol_mm=5.0)
    pso = built.solvers[0]
    assert not pso.pins_orientation and make_solver("pso", arm, objective="full-pose",
                                                    n_particles=2).pins_orientation
    q_ref = exact.q.copy()
    q_ref[4:] += 0.3  # a wrist far from the exact one: the continuity term keeps it there
    result = pso.solve(p, r, q_ref, seed=0)
    assert result.position_error_mm <= pso.position_tol_mm
    assert result.orientation_error_rad > pso.orientation_tol_rad
    assert not result.success
    assert "orientation not enforced by the pso objective" in result.status
    path = line([3000.0, 400.0, 0.0], [2999.0, 402.0, 0.0], n_points=4)
    traj_result = solve_trajectory(built, path, q_start=np.tile(q_ref, 2))  # no raise
    assert not traj_result.all_success and traj_result.position_reached.all()
    assert traj_result.closure_gap_mm.max() > 1.0  # the object is not held rigidly


def test_solver_cache_shares_solvers_across_designs_of_one_chain() -> None:
    from dualarm_opt.mechanism import build_mechanism
    from dualarm_opt.paper.trajectories import paper_trajectory
    from dualarm_opt.solvers import SolverCache, make_limb_solvers, solve_trajectory
    from dualarm_opt.trajectory import from_poses

    cache = SolverCache()
    narrow = build_mechanism("paper", {"l3_mm": 200.0, "l2_mm": 150.0})
    wide = build_mechanism("paper", {"l3_mm": 300.0, "l2_mm": 200.0})
    longer = build_mechanism("paper", {"l1_mm": 1250.0})
    a, b, c = (cache.limb_solvers("ipopt", m) for m in (narrow, wide, longer))
    assert a.solvers[0] is a.solvers[1] is b.solvers[0]  # bases and grasps moved: one chain
    assert c.solvers[0] is not a.solvers[0]  # a longer link is another chain
    assert cache.limb_solvers("ipopt", wide, budget_ms=20.0).solvers[0] is not b.solvers[0]
    path = from_poses(paper_trajectory("z0").centres_mm[:12])
    shared = solve_trajectory(b, path)
    fresh = solve_trajectory(make_limb_solvers("ipopt", wide), path)
    np.testing.assert_array_equal(shared.q, fresh.q)  # a shared solver keeps no state


def test_analytic_solver_equals_ipopt_on_the_paper_trajectories(paper) -> None:
    from dualarm_opt.paper.trajectories import paper_trajectory
    from dualarm_opt.solvers import make_limb_solvers, solve_trajectory

    closed, exact = make_limb_solvers("analytic", paper), make_limb_solvers("ipopt", paper)
    for name in ("z0", "z1000"):
        path = paper_trajectory(name)
        a, b = solve_trajectory(closed, path), solve_trajectory(exact, path)
        assert a.success.all()
        np.testing.assert_allclose(a.q, b.q, rtol=0, atol=1e-8)


def test_analytic_solver_on_random_warm_started_targets_is_never_farther_than_ipopt(
        arm) -> None:
    from dualarm_opt.solvers import make_solver

    closed, exact = make_solver("analytic", arm), make_solver("ipopt", arm)
    rng = np.random.default_rng(1)
    lower, upper = arm.lower_limits, arm.upper_limits
    agree = 0
    for _ in range(100):
        q = rng.uniform(lower, upper)
        p, r = arm.arm_fk(q)
        ref = np.clip(q + rng.normal(0.0, 0.05, 7), lower, upper)
        a = closed.solve_many(p[None], r[None], ref[None], cold=False)[0]
        b = exact.solve_many(p[None], r[None], ref[None], cold=False)[0]
        assert a.success and a.position_error_mm < 1e-9 and a.orientation_error_rad < 1e-12
        agree += bool(np.abs(a.q - b.q).max() <= 1e-8)
        # Where IPOPT stops at another local solution, the closed form is the nearer one.
        assert np.sum((a.q - ref) ** 2) <= np.sum((b.q - ref) ** 2) + 1e-12
    assert agree >= 98


def test_analytic_solver_is_for_the_paper_arm_only() -> None:
    from dualarm_opt.mechanism.limb_model import LimbModel
    from dualarm_opt.solvers import make_solver

    panda = LimbModel(get_mechanism("dual-panda"), 0)
    with pytest.raises(InvalidParameterError, match="paper robot's arm"):
        make_solver("analytic", panda)
    paper_arm = LimbModel(get_mechanism("paper"), 0)
    assert make_solver("analytic", paper_arm).options()["compiled"] == (c_compiler() is not None)


def test_a_reset_pyswarms_optimiser_follows_a_new_ones_path() -> None:
    """What the PSO solver relies on: two resets under a seed replay a construction under it."""
    from dualarm_opt.solvers.pso import (
        _global_best_pso,
        _pyswarms_logging_untouched,
        isolated_global_seed,
    )

    def sphere(x: np.ndarray) -> np.ndarray:
        return np.sum((x - 0.3) ** 2, axis=1)

    rng = np.random.default_rng(0)
    first, second = rng.uniform(-1.0, 1.0, (2, 40, 3))
    settings = {"n_particles": 40, "dimensions": 3, "options": {"w": 0.7, "c1": 1.5, "c2": 1.5},
                "bounds": (-np.ones(3), np.ones(3)), "bh_strategy": "nearest",
                "velocity_clamp": (-0.5, 0.5)}
    with isolated_global_seed(11), _pyswarms_logging_untouched():
        new = _global_best_pso()(**settings, init_pos=second)
        want = new.optimize(sphere, iters=25, verbose=False)
    with _pyswarms_logging_untouched():
        reused = _global_best_pso()(**settings, init_pos=first)
    reused.optimize(sphere, iters=25, verbose=False)
    reused.init_pos = second
    with isolated_global_seed(11):
        reused.reset()
        reused.reset()
        got = reused.optimize(sphere, iters=25, verbose=False)
    assert got[0] == want[0]
    np.testing.assert_array_equal(got[1], want[1])
    np.testing.assert_array_equal(reused.cost_history, new.cost_history)


def test_pso_results_do_not_depend_on_earlier_solves(reference, arm) -> None:
    p, r = first_target(reference)
    used = make_solver("pso", arm, n_particles=40, iterations=15)
    used.solve(p + 30.0, r, arm.home_configuration, seed=9)
    fresh = make_solver("pso", arm, n_particles=40, iterations=15, compile=False)
    a = used.solve(p, r, arm.home_configuration, seed=2)
    b = fresh.solve(p, r, arm.home_configuration, seed=2)
    np.testing.assert_array_equal(a.q, b.q)
    assert used.options()["compiled"] == (c_compiler() is not None)
    assert fresh.options()["compiled"] is False


def test_a_back_end_following_the_points_alone_equals_the_point_by_point_driver(
        paper, monkeypatch) -> None:
    """The analytic solver tracks each limb itself; going point by point gives the same path."""
    from dualarm_opt.paper.analytic import AnalyticSolver

    paths = [paper_trajectory("z1000"),  # and one that leaves the reach half way
             line([3000.0, 400.0, 0.0], [3800.0, 400.0, 0.0], n_points=41)]
    alone = [solve_trajectory(make_limb_solvers("analytic", paper), path,
                              raise_on_failure=False) for path in paths]
    points: list[int] = []
    monkeypatch.setattr(AnalyticSolver, "_solve_sequence", lambda self, *args: None)
    pointwise = [solve_trajectory(make_limb_solvers("analytic", paper), path,
                                  raise_on_failure=False, progress=points.append)
                 for path in paths]
    for a, b in zip(alone, pointwise, strict=True):
        np.testing.assert_array_equal(a.q, b.q)
        np.testing.assert_array_equal(a.position_error_mm, b.position_error_mm)
        np.testing.assert_array_equal(a.success, b.success)
        assert a.status == b.status
    assert alone[0].success.all() and not alone[1].success.all()
    assert points == [*range(paths[0].n_points), *range(paths[1].n_points)]


def test_analytic_solver_restarts_newton_where_it_diverges_from_the_reference(arm) -> None:
    """From a reference far from the solutions Newton's method diverges; the restart solves it."""
    from dualarm_opt.paper.closed_form import _converged, _newton, _newton_step

    solver = make_solver("analytic", arm)
    q = np.array([0.077, 0.674, -1.988, 0.255, 0.53, -0.639, 0.126])
    ref = np.array([1.497, 2.094, -2.094, 2.094, -1.047, -1.093, 1.047])  # corners of the limits
    p, r = arm.arm_fk(q)
    radius = np.hypot(p[0], p[1])
    ab = np.array([(radius - solver.m_mm) / solver.l1_mm, p[2] / solver.l1_mm])
    state = _newton(_newton_step())(np.clip(ref[1:4], arm.lower_limits[1:4],
                                            arm.upper_limits[1:4]), ab, ref[1:4])
    assert not bool(_converged(state, ab))  # the first Newton run fails here
    result = solver.solve_many(p[None], r[None], ref[None], cold=False)[0]
    assert result.success and result.position_error_mm < 1e-9
    assert np.all(result.q >= arm.lower_limits)
    assert np.all(result.q <= arm.upper_limits)


def test_analytic_solver_takes_the_turn_of_t6_within_its_limits(arm) -> None:
    """t6 spans a full turn: its turn nearest the reference can leave the limits, another not."""
    solver = make_solver("analytic", arm)
    q = np.array([0.2, 0.9, -0.8, 0.7, 0.3, 3.0, -0.4])
    ref = q.copy()
    ref[5] = -3.0  # nearest turn of 3.0 to -3.0 is 3.0 - 2 pi, outside [-pi, pi]
    p, r = arm.arm_fk(q)
    result = solver.solve_many(p[None], r[None], ref[None], cold=False)[0]
    assert result.success
    np.testing.assert_allclose(result.q, q, atol=1e-9)


def test_whether_a_solver_is_stochastic_is_a_property_of_its_class() -> None:
    from dualarm_opt.solvers import SOLVERS, is_stochastic, reference_solver

    assert {n for n in SOLVERS if is_stochastic(n)} == {"pso"}
    assert all(SOLVERS[n].stochastic == is_stochastic(n) for n in SOLVERS)
    assert reference_solver(["pso", "qp", "ipopt"]) == "qp"
    assert reference_solver(["pso"]) == "pso"


def test_a_mechanism_offers_its_own_solvers_and_no_other_mechanism_does() -> None:
    from dualarm_opt.mechanism import get_mechanism, get_study_defaults
    from dualarm_opt.selection import select_scheme
    from dualarm_opt.solvers import check_solver_for, make_limb_solvers, solvers_for

    assert "analytic" in solvers_for(get_study_defaults("paper"))
    check_solver_for("analytic", get_mechanism("paper"), get_study_defaults("paper"))
    assert make_limb_solvers("analytic", get_mechanism("paper")).name == "analytic"
    for name in ("dual-panda", "stewart"):
        mechanism, defaults = get_mechanism(name), get_study_defaults(name)
        assert "analytic" not in solvers_for(defaults)
        with pytest.raises(InvalidParameterError, match="not offered for mechanism"):
            check_solver_for("analytic", mechanism, defaults)
        with pytest.raises(InvalidParameterError, match="not offered for mechanism"):
            select_scheme(mechanism, paper_trajectory("z0"), solvers=("analytic",),
                          study_defaults=defaults)
    with pytest.raises(InvalidParameterError, match="needs the paper robot's 7-joint arm"):
        make_limb_solvers("analytic", get_mechanism("stewart"))  # the solver refuses the limb



@pytest.mark.parametrize("mechanism", ["paper", "dual-panda", "stewart"])
def test_pose_errors_are_the_distance_and_geodesic_angle_on_the_fk(mechanism) -> None:
    """One mapped CasADi call equals numpy's distance and rotation_angles on the limb's FK."""
    from dualarm_opt.mechanism.limb_model import LimbModel
    from dualarm_opt.rotations import rotation_angles
    from dualarm_opt.solvers.restarts import sampling_bounds

    model = LimbModel(get_mechanism(mechanism), 0)
    solver = make_solver("ipopt", model)
    rng = np.random.default_rng(5)
    bounds = sampling_bounds(model.lower_limits, model.upper_limits)
    q = rng.uniform(*bounds, (40, model.n_joints))
    targets = [model.arm_fk(x) for x in rng.uniform(*bounds, (40, model.n_joints))]
    positions = np.array([t[0] for t in targets])
    rotations = np.array([t[1] for t in targets])
    rotations[:5] = [model.arm_fk(x)[1] for x in q[:5]]  # angles near 0
    rotations[5] = model.arm_fk(q[5])[1] @ np.diag([1.0, -1.0, -1.0])  # a half turn
    tips = [model.arm_fk(x) for x in q]
    distances = np.linalg.norm(np.array([t[0] for t in tips]) - positions, axis=1)
    angles = rotation_angles(np.array([t[1] for t in tips]), rotations)
    errors = np.array(solver.pose_errors(q, positions, rotations))
    np.testing.assert_allclose(errors[:, 0], distances, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(errors[:, 1], angles, rtol=0, atol=1e-12)
    assert errors[5, 1] == pytest.approx(np.pi, abs=1e-9)
    single = [solver.pose_errors(x[None], p[None], r[None])[0]
              for x, p, r in zip(q, positions, rotations, strict=True)]
    assert np.array_equal(np.array(single), errors)  # no dependence on how many are checked
