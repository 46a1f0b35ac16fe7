"""Actuator loads, transmission and margins: virtual work, finite differences, a hand case."""

from __future__ import annotations

import numpy as np
import pytest

from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.mechanism import get_mechanism
from dualarm_opt.mechanism.closure import loop_closure
from dualarm_opt.physics.statics import (
    GRAVITY_M_S2,
    MM_PER_M,
    Payload,
    actuator_rates,
    scheme_statics,
)
from dualarm_opt.schemes import enumerate_schemes

PAYLOAD = Payload(mass_kg=50.0, com_mm=(30.0, -20.0, 10.0), wrench=(5.0, -3.0, 2.0, 1.0, 0.5, -2.0))


def _setting(name: str):
    mechanism = get_mechanism(name)
    q = mechanism.configuration("home")
    schemes = enumerate_schemes(mechanism, q).balanced[:12]
    centres, rotations = mechanism.platform_poses(q[None])
    return mechanism, q, schemes, centres[:, 0], rotations[:, 0]


def _joint_rates(mechanism, q, scheme, u_native):
    """Every joint's rate for actuated rates ``u_native``, from the loop closure by lstsq."""
    twists = mechanism.twists(q)
    k = loop_closure([twists[:, cols] for cols in mechanism.limb_slices])
    a = list(scheme.positions)
    p = [j for j in range(mechanism.n_joints) if j not in a]
    rates = np.zeros(mechanism.n_joints)
    rates[a] = u_native
    rates[p] = np.linalg.lstsq(k[:, p], -k[:, a] @ u_native, rcond=None)[0]
    np.testing.assert_allclose(k @ rates, 0.0, atol=1e-12 * np.abs(k).max() * np.abs(rates).sum())
    return rates


@pytest.mark.parametrize("name", ["paper", "dual-panda", "stewart"])
def test_virtual_work_of_the_loads_equals_the_payload_power(name) -> None:
    mechanism, q, schemes, centres, rotations = _setting(name)
    statics = scheme_statics(mechanism, schemes, q[None], centres, rotations, PAYLOAD)
    wrench = PAYLOAD.wrenches(centres, rotations)[0]
    rng = np.random.default_rng(3)
    last = mechanism.limb_slices[-1]
    for scheme, result in zip(schemes, statics, strict=True):
        u_native = rng.normal(size=len(scheme.joints))
        rates = _joint_rates(mechanism, q, scheme, u_native)
        twist = mechanism.twists(q)[:, last] @ rates[last]  # through the last limb
        twist_si = np.concatenate([twist[:3], twist[3:] / MM_PER_M])
        u_si = actuator_rates(scheme, mechanism, rates[None])[0]
        power = result.torques[0] @ u_si
        assert power == pytest.approx(-wrench @ twist_si, rel=1e-7, abs=1e-9)


@pytest.mark.parametrize("name", ["paper", "stewart"])
def test_actuation_jacobian_against_finite_differences_of_the_platform(name) -> None:
    """G_A u is the platform's twist along the closure-consistent motion of rates u."""
    from dualarm_opt.physics.statics import Payload as P

    mechanism, q, schemes, centres, rotations = _setting(name)
    rng = np.random.default_rng(5)
    h = 1e-6
    for scheme in schemes[:4]:
        u = rng.normal(size=len(scheme.joints))
        rates = _joint_rates(mechanism, q, scheme, u)
        plus, _ = mechanism.platform_poses((q + h * rates)[None])
        minus, _ = mechanism.platform_poses((q - h * rates)[None])
        v_centre = (plus[0, 0] - minus[0, 0]) / (2 * h)  # [mm per unit rate]
        _, r_plus = mechanism.platform_poses((q + h * rates)[None])
        _, r_minus = mechanism.platform_poses((q - h * rates)[None])
        d_r = (r_plus[0, 0] - r_minus[0, 0]) / (2 * h) @ rotations[0].T
        omega = np.array([d_r[2, 1], d_r[0, 2], d_r[1, 0]])
        # A unit force along each axis at the platform centre: tau = -G^T w reads G row by row.
        rows = []
        for axis in range(6):
            wrench = np.zeros(6)
            wrench[axis] = 1.0
            load = scheme_statics(mechanism, [scheme], q[None], centres, rotations,
                                  P(wrench=tuple(wrench)))[0].torques[0]
            rows.append(-load)
        g_force, g_moment = np.array(rows[:3]), np.array(rows[3:])  # force and moment rows
        u_si = actuator_rates(scheme, mechanism, rates[None])[0]
        # A force at the centre does power f . v_centre [m/s]; a moment does m . omega.
        np.testing.assert_allclose(g_force @ u_si, v_centre / MM_PER_M, rtol=1e-5, atol=1e-9)
        np.testing.assert_allclose(g_moment @ u_si, omega, rtol=1e-5, atol=1e-9)


def test_stewart_legs_share_the_weight_equally_as_by_hand() -> None:
    """Six actuated legs of the symmetric 6-UPS at home, 50 kg at the platform centre."""
    stewart = get_mechanism("stewart")
    q = stewart.configuration("home")
    legs = [scheme for scheme in enumerate_schemes(stewart, q).balanced
            if all((j - 1) % 6 == 2 for j in scheme.joints)]
    assert len(legs) == 1
    centres, rotations = stewart.platform_poses(q[None])
    loads = scheme_statics(stewart, legs, q[None], centres[:, 0], rotations[:, 0],
                           Payload(mass_kg=50.0))[0].torques[0]
    points = stewart.joint_points(q)
    directions = np.array([(p[-1] - p[0]) / np.linalg.norm(p[-1] - p[0]) for p in points])
    by_hand = 50.0 * GRAVITY_M_S2 / (6 * directions[:, 2])  # each leg's share of the weight
    np.testing.assert_allclose(np.abs(loads), np.abs(by_hand), rtol=1e-9)
    np.testing.assert_allclose(loads, loads[0], rtol=1e-9)  # equal, and of one sign


def test_paper_robot_at_a_mirror_symmetric_pose_as_by_hand() -> None:
    """Both arms at one configuration, facing the same way, 50 kg at the platform centre.

    With l2 = l3 and R_G = Ry(-90 deg) the arms (bases at y = +-l3, grasps at
    y = +-l2) are mirror images in the plane y = 0 when each is at t1 = t5 =
    t7 = 0. Moving parallelogram k of *both* arms by the same rate translates
    the platform rigidly by l1 along the link's normal, so virtual work gives
    by hand, for every valid scheme (a passive joint carries 0):
    tau(k, arm 1) + tau(k, arm 2) = m g l1 cos t_k, the weight's moment about
    the shoulder axes through the link. Turning both wrists' t6 turns the
    platform about the line through the two grasps, which holds the weight:
    tau(6) + tau(13) = 0. A scheme and its mirror image (the arms' joint sets
    swapped) load mirrored joints equally, with opposite signs about the
    vertical Z axes of t1, t5 and t7.
    """
    from dualarm_opt.paper import RobotParameters, paper_mechanism

    ry = ((0.0, 0.0, -1.0), (0.0, 1.0, 0.0), (1.0, 0.0, 0.0))  # Ry(-90 deg)
    robot = paper_mechanism(RobotParameters(l2_mm=250.0, l3_mm=250.0, grasp_rotation=ry))
    arm = np.array([0.0, np.pi / 4, -np.pi / 6, np.pi / 4, 0.0, np.pi / 2, 0.0])
    q = np.r_[arm, arm]
    centres, rotations = robot.platform_poses(q[None])
    np.testing.assert_allclose(centres[0, 0], centres[0, 1], atol=1e-9)  # the loop closes
    schemes = enumerate_schemes(robot, q).balanced
    weight = 50.0 * GRAVITY_M_S2
    results = scheme_statics(robot, schemes, q[None], centres[:, 0], rotations[:, 0],
                             Payload(mass_kg=50.0))
    loads = {}
    for scheme, result in zip(schemes, results, strict=True):
        tau = np.zeros(14)
        tau[list(scheme.positions)] = result.torques[0]
        loads[scheme.joints] = tau
        for k in (1, 2, 3):  # t2, t3, t4
            by_hand = weight * RobotParameters().l1_mm / MM_PER_M * np.cos(arm[k])
            assert tau[k] + tau[k + 7] == pytest.approx(by_hand, rel=1e-9)
        assert tau[5] + tau[12] == pytest.approx(0.0, abs=1e-9 * weight)
    signs = np.array([-1.0, 1.0, 1.0, 1.0, -1.0, 1.0, -1.0])
    pairs = 0
    for joints, tau in loads.items():
        mirror = tuple(sorted(j + 7 if j <= 7 else j - 7 for j in joints))
        if mirror in loads:  # the mirror image of the scheme: arm 2 does what arm 1 did
            pairs += 1
            np.testing.assert_allclose(loads[mirror][7:], signs * tau[:7], atol=1e-9 * weight)
    assert len(schemes) == 98 and pairs == 98  # the valid set is mirror symmetric too


def _actuation_singularity(paper, scheme_list, q_a, q_b):
    """A scheme and a point of the segment q_a -> q_b where det(K_P) changes sign, by bisection."""
    def det(scheme, s):
        q = q_a + s * (q_b - q_a)
        twists = paper.twists(q)
        k = loop_closure([twists[:, cols] for cols in paper.limb_slices])
        passive = [j for j in range(paper.n_joints) if j not in scheme.positions]
        return np.linalg.det(k[:, passive])

    grid = np.linspace(0.0, 1.0, 41)
    for scheme in scheme_list:
        values = np.array([det(scheme, s) for s in grid])
        flips = np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)
        if flips.size:
            lo, hi = grid[flips[0]], grid[flips[0] + 1]
            for _ in range(60):
                mid = (lo + hi) / 2
                lo, hi = (mid, hi) if np.sign(det(scheme, mid)) == np.sign(det(scheme, lo)) \
                    else (lo, mid)
            return scheme, lo
    pytest.fail("no actuation singularity on the segment")


def test_approaching_an_actuation_singularity_the_loads_grow_without_bound(
        random_configurations) -> None:
    paper = get_mechanism("paper")
    q_a, q_b = random_configurations[0], random_configurations[1]
    candidates = enumerate_schemes(paper, q_a).balanced
    scheme, s_star = _actuation_singularity(paper, candidates, q_a, q_b)
    offsets = np.array([1e-2, 1e-3, 1e-4, 1e-5, 0.0])
    path = q_a + (s_star - offsets)[:, None] * (q_b - q_a)
    centres, rotations = paper.platform_poses(path)
    result = scheme_statics(paper, [scheme], path, centres[:, 0], rotations[:, 0], PAYLOAD)[0]
    assert not np.any(np.isnan(result.torques))
    margins = result.singularity_margin
    assert np.all(np.diff(margins) < 0) and margins[-1] <= 1e-8  # shrinking to the singularity
    loads = np.abs(result.torques).max(axis=1)
    assert np.all(np.diff(loads[:-1]) > 0)  # growing as the margin shrinks
    assert loads[-2] > 100 * loads[0]
    assert np.all(np.isinf(result.torques[-1])) and result.transmission[-1] == 0.0
    assert np.isinf(result.transmission_condition[-1])
    assert result.min_singularity_margin == margins[-1]


@pytest.mark.parametrize(("kwargs", "word"), [({"mass_kg": -1.0}, "mass_kg"),
                                              ({"mass_kg": float("nan")}, "mass_kg"),
                                              ({"com_mm": (1.0, 2.0)}, "com_mm"),
                                              ({"wrench": (0.0,) * 5}, "wrench")])
def test_bad_payloads_are_rejected(kwargs, word) -> None:
    with pytest.raises(InvalidParameterError, match=word):
        Payload(**kwargs)


def test_speeds_and_power_along_a_solved_path() -> None:
    from dualarm_opt.paper.trajectories import paper_trajectory
    from dualarm_opt.physics.motion import joint_motion
    from dualarm_opt.solvers import make_limb_solvers, solve_trajectory

    paper = get_mechanism("paper")
    path = paper_trajectory("z0")
    ik = solve_trajectory(make_limb_solvers("ipopt", paper), path)
    velocity = joint_motion(ik.q, path).velocity  # forward differences, (n - 1, 14)
    schemes = enumerate_schemes(paper, paper.configuration("paper-initial"),
                                min_score=44).candidates
    centres, rotations = paper.platform_poses(ik.q[:-1])
    results = scheme_statics(paper, schemes, ik.q[:-1], centres[:, 0], rotations[:, 0],
                             Payload(mass_kg=50.0), joint_rates=velocity)
    assert len(results) == 26
    for scheme, result in zip(schemes, results, strict=True):
        speeds = velocity[:, list(scheme.positions)]
        assert result.peak_speed == pytest.approx(np.abs(speeds).max(), rel=1e-12)
        power = np.abs(result.torques * speeds).sum(axis=1).max()
        assert result.peak_power == pytest.approx(power, rel=1e-12)
        assert result.peak_torque >= result.rms_torque > 0
        assert result.min_transmission > 0 and result.min_singularity_margin > 1e-8
    no_rates = scheme_statics(paper, schemes[:1], ik.q[:1], centres[:1, 0],
                              rotations[:1, 0], Payload(mass_kg=50.0))[0]
    assert no_rates.peak_speed is None and no_rates.peak_power is None


@pytest.mark.parametrize("shape", [(6, 8), (6, 6), (6, 4)])
def test_singular_value_extremes_match_the_svd_even_near_rank_loss(shape) -> None:
    from dualarm_opt.physics.statics import singular_value_extremes

    rng = np.random.default_rng(11)
    u, _ = np.linalg.qr(rng.normal(size=(40, shape[0], shape[0])))
    v, _ = np.linalg.qr(rng.normal(size=(40, shape[1], shape[1])))
    k = min(shape)
    sigma = np.sort(rng.uniform(0.1, 3.0, size=(40, k)))[:, ::-1]
    sigma[:10, -1] = 10.0 ** -rng.uniform(2, 14, size=10)  # near rank loss: the exact path
    sigma[10, -1] = 0.0
    middle = np.zeros((40, *shape))
    middle[:, np.arange(k), np.arange(k)] = sigma
    matrices = u @ middle @ v
    smallest, largest = singular_value_extremes(matrices)
    exact = np.linalg.svd(matrices, compute_uv=False)
    np.testing.assert_allclose(largest, exact[:, 0], rtol=1e-12)
    np.testing.assert_allclose(smallest, exact[:, -1], rtol=1e-7, atol=1e-15)


def test_stewart_margin_is_unit_consistent_and_the_enumerations_conditioning() -> None:
    """Issue 19: the margin scales prismatic columns like the transmission does.

    Every length times 1000 leaves the margin, the transmission and their conditioning
    unchanged, and the margin equals the enumeration's conditioning (measured at home:
    the six legs 2.8e-2, before the fix 9.6e-5, which changed with the unit of length).
    """
    from dualarm_opt.mechanism import stewart_mechanism
    from dualarm_opt.schemes import check_schemes_along, scheme_for

    figures = []
    for factor in (1.0, 1000.0):
        stewart = stewart_mechanism(500.0 * factor, 300.0 * factor, 600.0 * factor)
        q = stewart.home_configuration
        # Six schemes: the same joint of every leg actuated (the legs' prismatic joints are 3).
        schemes = [scheme_for(stewart, [6 * k + j for k in range(6)]) for j in range(1, 7)]
        centres, rotations = stewart.platform_poses(q[None])
        statics = scheme_statics(stewart, schemes, q[None], centres[:, 0], rotations[:, 0],
                                 PAYLOAD)
        margins = np.array([r.singularity_margin[0] for r in statics])
        checks = check_schemes_along(stewart, schemes, q[None])
        np.testing.assert_allclose(margins, [c.worst_conditioning for c in checks], rtol=1e-12)
        assert 1e-2 < margins[2] < 1e-1  # the legs
        figures.append(np.array([margins, [r.transmission[0] for r in statics],
                                 [r.transmission_condition[0] for r in statics]]))
    regular = figures[0][0] > 1e-8  # three of the six are singular: margin round-off, 1e-17
    assert regular.sum() == 3
    np.testing.assert_array_equal(figures[1][0] > 1e-8, regular)
    np.testing.assert_allclose(figures[1][:, regular], figures[0][:, regular], rtol=1e-8)
