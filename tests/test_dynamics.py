"""Inverse dynamics: one limb against closed forms, the closed chain against statics and energy."""

from __future__ import annotations

import warnings
from dataclasses import replace

import casadi as ca
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dualarm_opt import (
    Payload,
    get_mechanism,
    get_study_defaults,
    make_limb_solvers,
    select_scheme,
    solve_trajectory,
)
from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError, MasslessLimbWarning
from dualarm_opt.mechanism.joint import Joint, transform_from
from dualarm_opt.mechanism.limb import Limb
from dualarm_opt.paper.robot import PAPER_DEFAULTS
from dualarm_opt.physics.dynamics import (
    ChainDynamics,
    Motors,
    SchemeDynamics,
    path_rates,
)
from dualarm_opt.physics.limb_dynamics import GRAVITY_M_S2, LimbDynamics
from dualarm_opt.physics.statics import scheme_statics
from dualarm_opt.selection import default_candidates
from dualarm_opt.trajectory import arc, from_poses


def _rz(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])

G = GRAVITY_M_S2


def _pendulum() -> Limb:
    """Joint 1 about +Y at the base, five more about X, the tip 1 m along X."""
    joints = [Joint("a", "revolute", np.eye(4), np.array([0.0, 1.0, 0.0]), -3.0, 3.0)]
    joints += [Joint(f"b{i}", "revolute", np.eye(4), np.array([1.0, 0.0, 0.0]), -3.0, 3.0)
               for i in range(5)]
    joints.append(Joint("tip", "fixed", transform_from(np.array([1000.0, 0.0, 0.0]), np.eye(3)),
                        np.array([1.0, 0.0, 0.0])))
    return Limb("pendulum", tuple(joints), base=np.eye(4), grasp=np.eye(4))


def _first(value: float) -> np.ndarray:
    out = np.zeros((1, 6))
    out[0, 0] = value
    return out


@pytest.mark.parametrize(("theta", "rate", "acceleration"), [(0.0, 0.0, 0.0), (0.3, 0.0, 1.5),
                                                             (-0.7, 2.0, -0.4)])
def test_a_pendulum_needs_its_closed_form_torque(theta, rate, acceleration) -> None:
    """A point mass m on a 1 m arm about Y: tau = m (l^2 qdd - g l cos q), plus I qdd."""
    dynamics = LimbDynamics(_pendulum())
    payload = np.zeros(13)
    payload[0] = 2.0
    tau = dynamics.forces(_first(theta), _first(rate), _first(acceleration), payload=payload)
    expected = 2.0 * acceleration - 2.0 * G * np.cos(theta)
    assert tau[0, 0] == pytest.approx(expected, rel=1e-12, abs=1e-12)
    payload[4:13] = np.diag([0.1, 0.5, 0.2]).ravel()  # its inertia about Y adds 0.5 qdd
    tau = dynamics.forces(_first(theta), _first(rate), _first(acceleration), payload=payload)
    assert tau[0, 0] == pytest.approx(expected + 0.5 * acceleration, rel=1e-12, abs=1e-12)


def test_a_motor_rides_on_its_joints_parent_link() -> None:
    """A motor at joint 1's origin sits on the base; one at joint 2's, 1 m out, rides link 1."""
    joints = [Joint("a", "revolute", np.eye(4), np.array([0.0, 1.0, 0.0]), -3.0, 3.0),
              Joint("b0", "revolute", transform_from(np.array([1000.0, 0.0, 0.0]), np.eye(3)),
                    np.array([1.0, 0.0, 0.0]), -3.0, 3.0)]
    joints += [Joint(f"b{i}", "revolute", np.eye(4), np.array([1.0, 0.0, 0.0]), -3.0, 3.0)
               for i in range(1, 5)]
    dynamics = LimbDynamics(Limb("arm", tuple(joints), base=np.eye(4), grasp=np.eye(4)))
    theta, rate, acceleration = 0.4, 1.0, 0.5
    args = (_first(theta), _first(rate), _first(acceleration))
    bare = dynamics.forces(*args)
    np.testing.assert_allclose(bare, 0.0, atol=1e-12)
    on_base, on_link = np.zeros(6), np.zeros(6)
    on_base[0], on_link[1] = 3.0, 3.0
    np.testing.assert_allclose(dynamics.forces(*args, motors_kg=on_base), 0.0, atol=1e-12)
    loaded = dynamics.forces(*args, motors_kg=on_link)
    assert loaded[0, 0] == pytest.approx(3.0 * (acceleration - G * np.cos(theta)), rel=1e-12)


def _massless(mechanism):
    """The mechanism with every link's mass removed."""
    limbs = [replace(limb, joints=tuple(replace(j, inertia=None) for j in limb.joints))
             for limb in mechanism.limbs]
    return mechanism.with_limbs(limbs)


@pytest.mark.parametrize("name", ["paper", "dual-panda", "stewart"])
def test_at_rest_without_link_masses_the_forces_are_the_static_loads(name) -> None:
    mechanism = _massless(get_mechanism(name))
    assert not any(limb.has_inertia for limb in mechanism.limbs)
    defaults = get_study_defaults(name)
    if defaults.reference_configuration != "home":  # the paper's drawing pose does not close
        trajectory = arc(z_mm=0.0, n_points=5, name="start")
        q0 = solve_trajectory(make_limb_solvers("ipopt", mechanism), trajectory).q[0]
    else:
        q0 = mechanism.home_configuration
    schemes = default_candidates(mechanism, defaults)[:6]
    payload = Payload(mass_kg=50.0, com_mm=(10.0, -20.0, 30.0),
                      wrench=(10.0, -20.0, 30.0, 1.0, -2.0, 3.0),
                      inertia_kg_m2=np.diag([1.0, 2.0, 2.5]))  # no rotation: no effect
    q = np.repeat(q0[None], 5, axis=0)
    with pytest.warns(MasslessLimbWarning, match="no link masses"):
        chain = ChainDynamics(mechanism)
    dynamics = chain.scheme_dynamics(schemes, q, np.arange(5) * 0.1, payload)
    centres, rotations = mechanism.platform_poses(q0[None])
    statics = scheme_statics(mechanism, schemes, q0[None], centres[:, 0], rotations[:, 0],
                             payload)
    for moving, still in zip(dynamics, statics, strict=True):
        scale = np.abs(still.torques[0]).max()
        np.testing.assert_allclose(moving.torques,
                                   np.broadcast_to(still.torques[0], moving.torques.shape),
                                   rtol=0, atol=1e-9 * scale)
        np.testing.assert_allclose(moving.speeds, 0.0, atol=1e-12)


def _angular_velocities(rotations: np.ndarray, times: np.ndarray) -> np.ndarray:
    """World angular velocities (n, 3) [rad/s] of rotations (n, 3, 3), by central differences."""
    from scipy.spatial.transform import Rotation

    ahead = np.concatenate([rotations[1:], rotations[-1:]])
    behind = np.concatenate([rotations[:1], rotations[:-1]])
    span = np.concatenate([times[1:], times[-1:]]) - np.concatenate([times[:1], times[:-1]])
    turn = Rotation.from_matrix(ahead @ np.swapaxes(behind, 1, 2)).as_rotvec()
    return turn / span[:, None]


def _link_energy(limb, q, times):
    """Kinetic plus potential energy [J] of a limb's links along a path, from their frames."""
    qs = ca.SX.sym("q", limb.n_independent)
    frames = limb.frames(qs)
    energy = np.zeros(len(times))
    for joint, frame in zip(limb.joints, frames[1:], strict=True):
        if joint.inertia is None or joint.inertia.is_zero:
            continue
        pose = ca.Function("pose", [qs], [frame])
        poses = np.stack([np.asarray(pose(row)) for row in q])
        rotation = poses[:, :3, :3]
        com = (poses[:, :3, 3] + rotation @ joint.inertia.com) / 1000.0
        velocity = np.gradient(com, times, axis=0, edge_order=2)
        omega = _angular_velocities(rotation, times)
        inertia = rotation @ joint.inertia.inertia @ np.swapaxes(rotation, 1, 2)
        mass = joint.inertia.mass_kg
        energy += (0.5 * mass * np.sum(velocity**2, axis=1) + mass * G * com[:, 2]
                   + 0.5 * np.einsum("ni,nij,nj->n", omega, inertia, omega))
    return energy


def _point_energy(mechanism, q, times, scheme, motor_kg, payload):
    """Kinetic plus potential energy [J] of the links, motors and payload, from their poses."""
    centres, rotations = mechanism.platform_poses(q)
    rotation = rotations[:, 0]
    com = (centres[:, 0] + rotation @ np.asarray(payload.com_mm)) / 1000.0
    velocity = np.gradient(com, times, axis=0, edge_order=2)
    omega = _angular_velocities(rotation, times)
    inertia = rotation @ np.asarray(payload.inertia_kg_m2) @ np.swapaxes(rotation, 1, 2)
    energy = (0.5 * payload.mass_kg * np.sum(velocity**2, axis=1) + payload.mass_kg * G * com[:, 2]
              + 0.5 * np.einsum("ni,nij,nj->n", omega, inertia, omega))
    for limb, cols in zip(mechanism.limbs, mechanism.limb_slices, strict=True):
        energy += _link_energy(limb, q[:, cols], times)
        qs = ca.SX.sym("q", limb.n_independent)
        frames = limb.frames(qs)
        independent = [k for k, joint in enumerate(limb.joints) if joint.independent]
        origins = ca.Function("origins", [qs], [ca.horzcat(
            *[(frames[k] @ ca.DM(limb.joints[k].origin))[:3, 3] for k in independent])])
        points = np.stack([np.asarray(origins(row)).T for row in q[:, cols]]) / 1000.0
        for column, joint in enumerate(range(cols.start, cols.stop)):
            if joint + 1 in scheme.joints:
                rate = np.gradient(points[:, column], times, axis=0, edge_order=2)
                energy += 0.5 * motor_kg * np.sum(rate**2, axis=1)
                energy += motor_kg * G * points[:, column, 2]
    return energy


def test_the_actuators_work_is_the_change_of_the_mechanisms_energy() -> None:
    """Power balance on a fast closed-chain path: work of tau_A equals the energy's change.

    The energy comes from the links', motors' and payload's poses alone
    (finite differences in time), independently of the Newton-Euler
    projection and of the closure map; both sides are second order. The
    platform turns with the arc, so rotational inertia stores energy too.
    """
    paper = get_mechanism("paper")
    rotations = np.stack([_rz(a) for a in np.linspace(0.0, 0.3, 201)])
    base = arc(z_mm=0.0, n_points=201, speed_mm_s=400.0, name="fast")
    trajectory = from_poses(base.centres_mm, Rotation.from_matrix(rotations).as_rotvec(),
                            speed_mm_s=400.0, name="fast")
    q = solve_trajectory(make_limb_solvers("ipopt", paper), trajectory).q
    times = trajectory.times_s
    payload = Payload(mass_kg=20.0, com_mm=(0.0, 0.0, 100.0),
                      inertia_kg_m2=np.diag([4.0, 6.0, 8.0]))
    schemes = default_candidates(paper, PAPER_DEFAULTS)[:3]
    for result in ChainDynamics(paper).scheme_dynamics(schemes, q, times, payload,
                                                       Motors(mass_kg=5.0)):
        energy = _point_energy(paper, q, times, result.scheme, 5.0, payload)
        power = result.power.sum(axis=1)
        work = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(times))])
        change = energy - energy[0]
        assert np.abs(change).max() > 1.0  # the test moves real energy around
        np.testing.assert_allclose(work, change, rtol=0, atol=1e-4 * np.abs(change).max())


def test_path_rates_are_exact_on_quadratics_at_any_spacing() -> None:
    times = np.array([0.0, 0.1, 0.25, 0.3, 0.7, 0.75, 1.2])
    q = np.stack([3.0 - 2.0 * times + 1.5 * times**2, 0.5 * times**2], axis=1)
    rates, accelerations = path_rates(q, times)
    np.testing.assert_allclose(rates, np.stack([-2.0 + 3.0 * times, times], axis=1), atol=1e-12)
    np.testing.assert_allclose(accelerations, np.broadcast_to([3.0, 1.0], q.shape), atol=1e-9)
    with pytest.raises(InvalidInputError, match="increase strictly"):
        path_rates(q, times[::-1])
    with pytest.raises(InvalidInputError, match="at least 4"):
        path_rates(q[:3], times[:3])


def test_the_figures_of_a_schemes_dynamics() -> None:
    times = np.linspace(0.0, 2.0, 5)
    torques = np.array([[1.0, -2.0]] * 5)
    speeds = np.array([[3.0, 1.0]] * 5)
    scheme = default_candidates(get_mechanism("paper"), PAPER_DEFAULTS)[0]
    result = SchemeDynamics(scheme, times, torques, speeds)
    assert result.peak_torque == 2.0
    np.testing.assert_allclose(result.rms_torques, [1.0, 2.0])
    assert result.peak_power == 5.0  # |3| + |-2|
    assert result.energy_j == pytest.approx(3.0 * 2.0)  # only the positive power counts


@pytest.mark.parametrize("motors", [{"mass_kg": -1.0}, {"mass_kg": float("nan")},
                                    {"rotor_inertia_kg_m2": -0.1}])
def test_bad_motors_are_refused(motors) -> None:
    with pytest.raises(InvalidParameterError):
        Motors(**motors)


def test_the_dynamic_criteria_are_those_of_the_schemes_dynamics() -> None:
    paper = get_mechanism("paper")
    trajectory = arc(z_mm=0.0, n_points=31, name="short")
    payload, motors = Payload(mass_kg=30.0), Motors(mass_kg=4.0, rotor_inertia_kg_m2=0.02)
    criteria = ("dyn_rms_torque", "dyn_peak_torque", "dyn_peak_power", "energy_J")
    result = select_scheme(paper, trajectory, solvers=("ipopt",), criteria=criteria,
                           payload=payload, motors=motors, study_defaults=PAPER_DEFAULTS)
    run = result.selections["ipopt"]
    direct = ChainDynamics(paper).scheme_dynamics(result.candidates, run.ik.q,
                                                  trajectory.times_s, payload, motors)
    for scheme, forces in zip(result.candidates, direct, strict=True):
        assert run.criteria.value(scheme, "dyn_rms_torque") == forces.rms_torque
        assert run.criteria.value(scheme, "dyn_peak_torque") == forces.peak_torque
        assert run.criteria.value(scheme, "dyn_peak_power") == forces.peak_power
        assert run.criteria.value(scheme, "energy_J") == forces.energy_j
    heavier = select_scheme(paper, trajectory, solvers=("ipopt",), criteria=criteria,
                            payload=payload, motors=Motors(mass_kg=8.0),
                            study_defaults=PAPER_DEFAULTS)
    assert (heavier.selections["ipopt"].criteria.value(result.candidates[0], "dyn_peak_torque")
            != run.criteria.value(result.candidates[0], "dyn_peak_torque"))


@pytest.mark.parametrize(("inertia", "match"), [
    (np.diag([1.0, 1.0, -1.0]), "positive semi-definite"),
    (np.diag([1.0, 1.0, 3.0]), "triangle"),
    ([[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "symmetric"),
    (np.full((3, 3), np.nan), "finite|NaN|nan"), (np.eye(2), "shape|3")])
def test_a_payload_inertia_that_no_body_has_is_refused(inertia, match) -> None:
    with pytest.raises(InvalidParameterError, match=match):
        Payload(mass_kg=1.0, inertia_kg_m2=inertia)


@pytest.mark.parametrize(("args", "message"), [
    (["--payload-inertia-kg-m2", "1,1,1"], "needs --payload-kg"),
    (["--payload-kg", "5", "--payload-inertia-kg-m2", "1,2"], "IXX,IYY,IZZ"),
    (["--payload-kg", "5", "--payload-inertia-kg-m2", "1,1,5"], "triangle"),
    (["--payload-kg", "5", "--payload-inertia-kg-m2", "1,1,1,nan,0,0"], "finite"),
    (["--motor-mass-kg", "-2"], ">= 0"),
    (["--rotor-inertia-kg-m2", "inf"], ">= 0"),
])
def test_bad_dynamics_options_are_one_line_and_exit_2(capsys, args, message) -> None:
    from dualarm_opt.cli import main

    try:
        code = main(["select", "--solvers", "ipopt", "--criteria", "dyn_rms_torque", *args])
    except SystemExit as exc:  # argparse's own errors exit at once
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1


def test_select_ranks_by_the_dynamic_criteria_with_motors(capsys) -> None:
    import json

    from dualarm_opt.cli import main

    args = ["select", "--solvers", "ipopt", "--criteria", "dyn_rms_torque,q_paper",
            "--payload-kg", "20", "--payload-inertia-kg-m2", "1,2,3", "--json"]
    assert main([*args, "--motor-mass-kg", "4"]) == 0
    heavy = json.loads(capsys.readouterr().out)["criteria"]["ipopt"]
    assert main(args) == 0
    light = json.loads(capsys.readouterr().out)["criteria"]["ipopt"]
    assert heavy["units"]["dyn_rms_torque"] == "N m"
    pairs = zip(heavy["candidates"], light["candidates"], strict=True)
    assert all(h["values"]["dyn_rms_torque"] != w["values"]["dyn_rms_torque"] for h, w in pairs)


def test_one_limb_equals_pinocchios_rnea_on_a_published_panda_urdf() -> None:
    """Joint torques of example-robot-data's Panda (arm and hand) against ``pin.rnea``."""
    pin = pytest.importorskip("pinocchio")
    from pathlib import Path

    from dualarm_opt.mechanism.urdf import limb_chain

    urdf = Path(__file__).parent / "data" / "panda_example_robot_data.urdf"
    limb = Limb("panda", limb_chain(urdf, "panda_link0", "panda_hand").joints, base=np.eye(4),
                grasp=np.eye(4))
    model = pin.buildModelFromUrdf(str(urdf))
    fingers = [model.getJointId(name) for name in ("panda_finger_joint1", "panda_finger_joint2")]
    for joint in fingers:  # beyond the limb's tip: not part of it
        model.inertias[joint] = pin.Inertia.Zero()
    model = pin.buildReducedModel(model, fingers, pin.neutral(model))
    model.gravity.linear = np.array([0.0, 0.0, -G])
    data = model.createData()
    rng = np.random.default_rng(7)
    lower, upper = limb.lower_limits, limb.upper_limits
    q = rng.uniform(lower, upper, size=(1000, 7))
    qd, qdd = rng.uniform(-2.0, 2.0, size=(1000, 7)), rng.uniform(-5.0, 5.0, size=(1000, 7))
    ours = LimbDynamics(limb).forces(q, qd, qdd)
    theirs = np.array([pin.rnea(model, data, *row) for row in zip(q, qd, qdd, strict=True)])
    scale = np.abs(theirs).max(axis=1, keepdims=True)
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-9 * scale.max())
    np.testing.assert_allclose(ours / scale, theirs / scale, rtol=0, atol=1e-9)


def test_the_dynamics_command_writes_the_path_its_forces_come_from(capsys, tmp_path) -> None:
    import csv
    import json

    from dualarm_opt.cli import main

    out, plot = tmp_path / "tau.csv", tmp_path / "tau.png"
    scheme = "1 2 3 4 9 10 11 14"
    assert main(["dynamics", "--scheme", scheme, "--payload-kg", "50", "--motor-mass-kg", "3",
                 "--out", str(out), "--plot", str(plot), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    (only,) = report["schemes"]
    assert only["joints"] == [int(j) for j in scheme.split()]
    assert [a["name"] for a in only["actuators"]][:2] == ["arm1/t1", "arm1/t2"]
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 91 and plot.stat().st_size > 10_000
    times = np.array([float(r["t_s"]) for r in rows])
    q = np.array([[float(r[f"q{j}"]) for j in range(1, 15)] for r in rows])
    qd = np.array([[float(r[f"qd{j}"]) for j in range(1, 15)] for r in rows])
    qdd = np.array([[float(r[f"qdd{j}"]) for j in range(1, 15)] for r in rows])
    rates, accelerations = path_rates(q, times)
    np.testing.assert_allclose(qd, rates, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(qdd, accelerations, rtol=1e-12, atol=1e-15)
    for actuator in only["actuators"]:
        tau = np.array([float(r[f"tau{actuator['joint']}"]) for r in rows])
        assert np.abs(tau).max() == pytest.approx(actuator["peak_torque"], rel=1e-12)


@pytest.mark.parametrize(("args", "message"), [
    (["--out", "{tmp}/x.csv"], "give --scheme"), (["--plot", "{tmp}/x.png"], "give --scheme"),
    (["--scheme", "1 2 x"], "joint numbers"), (["--scheme", "1 2 3"], "8 distinct joints"),
    (["--scheme", "1 2 3 4 9 10 11 99"], "1-14"),
])
def test_bad_dynamics_commands_are_one_line_and_exit_2(capsys, tmp_path, args, message) -> None:
    from dualarm_opt.cli import main

    code = main(["dynamics", *[a.replace("{tmp}", str(tmp_path)) for a in args]])
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not list(tmp_path.iterdir())  # nothing written


def test_with_masses_the_forces_solve_the_constrained_equations_of_motion() -> None:
    """Lagrange multipliers, solved by least squares: tau_tree = E_A^T tau_A + K^T lambda.

    The open tree's forces (checked against Pinocchio) must be balanced by the
    actuators and by constraint forces along the loop closure's rows; solving
    that overdetermined system in numpy is independent of the passive-rate map
    the library uses.
    """
    from dualarm_opt.mechanism.closure import loop_closure

    paper = get_mechanism("paper")  # revolute joints only: native and SI rates agree
    trajectory = arc(z_mm=0.0, n_points=21, speed_mm_s=400.0, name="fast")
    q = solve_trajectory(make_limb_solvers("ipopt", paper), trajectory).q
    payload, motors = Payload(mass_kg=20.0, com_mm=(0.0, 0.0, 100.0)), Motors(mass_kg=5.0)
    chain = ChainDynamics(paper)
    schemes = default_candidates(paper, PAPER_DEFAULTS)[:4]
    results = chain.scheme_dynamics(schemes, q, trajectory.times_s, payload, motors)
    qd, qdd = path_rates(q, trajectory.times_s)
    bare, per_motor = chain.tree_forces(q, qd, qdd, payload)
    twists = paper.twists_many(q)
    for scheme, result in zip(schemes, results, strict=True):
        actuated = list(scheme.positions)
        tree = bare + motors.mass_kg * per_motor[:, :, actuated].sum(axis=2)
        for i in range(0, 21, 5):
            k = loop_closure([twists[i][:, cols] for cols in paper.limb_slices])
            k_si = k * np.array([1.0] * 3 + [1e-3] * 3)[:, None]  # rows: rad/s and m/s
            select = np.eye(paper.n_joints)[:, actuated]
            system = np.hstack([select, k_si.T])
            solution = np.linalg.lstsq(system, tree[i], rcond=None)[0]
            assert np.linalg.norm(system @ solution - tree[i]) < 1e-9 * np.abs(tree[i]).max()
            np.testing.assert_allclose(result.torques[i], solution[:len(actuated)], rtol=0,
                                       atol=1e-8 * np.abs(result.torques[i]).max())


def test_the_forces_do_not_depend_on_where_the_mechanism_stands() -> None:
    """Moving the whole mechanism (a shift and a turn about the vertical) changes no force.

    The joint path is the same (IK works in each limb's base frame); gravity
    stays along -Z, so a turn about Z and any shift leave every force as it was.
    """
    paper = get_mechanism("paper")
    trajectory = arc(z_mm=0.0, n_points=21, speed_mm_s=400.0, name="fast")
    q = solve_trajectory(make_limb_solvers("ipopt", paper), trajectory).q
    move = transform_from(np.array([1234.0, -567.0, 89.0]), _rz(0.7))
    moved = paper.with_limbs([replace(limb, base=move @ limb.base) for limb in paper.limbs])
    payload, motors = Payload(mass_kg=20.0, com_mm=(0.0, 0.0, 100.0)), Motors(mass_kg=5.0)
    schemes = default_candidates(paper, PAPER_DEFAULTS)[:3]
    here = ChainDynamics(paper).scheme_dynamics(schemes, q, trajectory.times_s, payload, motors)
    there = ChainDynamics(moved).scheme_dynamics(schemes, q, trajectory.times_s, payload,
                                                 motors)
    for a, b in zip(here, there, strict=True):
        np.testing.assert_allclose(b.torques, a.torques, rtol=0,
                                   atol=1e-9 * np.abs(a.torques).max())


def test_limbs_without_link_masses_are_named_in_a_warning(capsys, tmp_path) -> None:
    """A mechanism file whose URDF has no inertials: the forces say they are not the robot's."""
    import re
    from importlib import resources

    from dualarm_opt.cli import main

    data = resources.files("dualarm_opt") / "data"
    urdf = re.sub(r"<inertial>.*?</inertial>", "", (data / "paper_arm.urdf").read_text(),
                  flags=re.DOTALL)
    assert "<inertial>" not in urdf
    (tmp_path / "paper_arm.urdf").write_text(urdf)
    spec = tmp_path / "massless.toml"
    spec.write_text((data / "paper.toml").read_text())
    mechanism = get_mechanism(str(spec))
    with pytest.warns(MasslessLimbWarning, match=r"limb\(s\) arm1, arm2 have no link masses"):
        ChainDynamics(mechanism)
    with warnings.catch_warnings():
        warnings.simplefilter("error", MasslessLimbWarning)
        ChainDynamics(get_mechanism("paper"))  # the built-in states its masses: no warning
    assert main(["dynamics", "--mechanism", str(spec), "--trajectory", "z0",
                 "--scheme", "1 2 3 4 9 10 11 14"]) == 0
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if "no link masses" in line]
    assert len(lines) == 1 and lines[0].startswith("dualarm-opt: warning: mechanism ")
