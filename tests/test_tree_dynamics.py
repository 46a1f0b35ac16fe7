"""Statics and dynamics of trees with loops, against Pinocchio's constrained equations.

Pinocchio (test-only) computes the tree's inverse dynamics (``rnea``) of the same
URDF and, with the loops' constraint Jacobian of ``tests/reference_closed_loop.py``,
the motors' forces by least squares; a payload's statics and the invariance of the
forces to the order of the motors are properties.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dualarm_opt.home.assembly import assemble
from dualarm_opt.mechanism.tree import load_tree
from dualarm_opt.physics.dynamics import Motors, path_rates
from dualarm_opt.physics.tree_dynamics import TreeDynamics, actuator_forces
from dualarm_opt.solvers.closed_loop import ClosedLoopProblem, track_output_path
from dualarm_opt.trajectory.output_paths import output_path
from dualarm_opt.units import GRAVITY_M_S2

reference = pytest.importorskip("reference_closed_loop")
pin = pytest.importorskip("pinocchio")

DATA = Path(__file__).parent / "data" / "gepetto"
PATHS = {"cassie_like": "line:20,0,30,121", "robot_delta": "line:0,-5,0,121",
         "5bar_linkage_iso3d": "line:10,0,-5,121"}


@pytest.fixture(scope="module", params=list(PATHS))
def moving(request: pytest.FixtureRequest) -> tuple:
    name = request.param
    tree = load_tree(DATA / name)
    q0 = assemble(tree).configuration
    path = output_path(tree, q0, PATHS[name])
    path = type(path)(path.trajectory.with_speed(400.0), path.targets)  # a fast path
    solution = track_output_path(ClosedLoopProblem(tree, q0, "position"), q0, path.targets)
    qd, qdd = path_rates(solution.q, path.trajectory.times_s)
    robot = reference.load_pinocchio(DATA / name)
    robot.model.gravity.linear = np.array([0.0, 0.0, -GRAVITY_M_S2])
    return tree, solution.q, qd, qdd, robot, path.trajectory.times_s


def _pinocchio(robot: object, tree: object, *values: np.ndarray) -> list[np.ndarray]:
    index = [robot.model.idx_vs[robot.model.getJointId(n)] for n in tree.joint_names]
    out = []
    for v in values:
        full = np.zeros(robot.model.nv)
        full[index] = v
        out.append(full)
    return out


def test_the_tree_forces_and_the_motors_equal_pinocchios(moving: tuple) -> None:
    tree, q, qd, qdd, robot, _ = moving
    tau = TreeDynamics(tree).joint_forces(q, qd, qdd)
    motors = list(tree.motors)
    loads = actuator_forces(tree, motors, q, tau)
    model = robot.model
    data = model.createData()
    for i in (1, len(q) // 2, len(q) - 2):
        q_pin, v_pin, a_pin = _pinocchio(robot, tree, q[i], qd[i], qdd[i])
        expected = pin.rnea(model, data, q_pin, v_pin, a_pin)
        assert np.abs(expected - _pinocchio(robot, tree, tau[i])[0]).max() <= (
            1e-9 * np.abs(expected).max())
        constraint = reference.closure_jacobian(robot, q_pin)
        select = np.zeros((model.nv, len(motors)))
        index = [model.idx_vs[model.getJointId(tree.joint_names[m])] for m in motors]
        select[index, np.arange(len(motors))] = 1.0
        solved, *_ = np.linalg.lstsq(np.hstack([select, constraint.T]), expected, rcond=None)
        assert np.abs(solved[:len(motors)] - loads.forces[i]).max() <= (
            1e-8 * np.abs(solved[:len(motors)]).max())
    assert loads.imbalance.max() < 1e-3  # the idle motions carry (almost) no load


def test_the_order_of_the_motors_does_not_change_their_forces(moving: tuple) -> None:
    tree, q, qd, qdd, _, _ = moving
    tau = TreeDynamics(tree).joint_forces(q, qd, qdd)
    motors = list(tree.motors)
    forward = actuator_forces(tree, motors, q, tau).forces
    backward = actuator_forces(tree, motors[::-1], q, tau).forces
    assert np.allclose(forward, backward[:, ::-1], rtol=1e-9, atol=1e-12 * np.abs(forward).max())


def test_a_payload_at_rest_costs_its_weight_times_the_lever(moving: tuple) -> None:
    """Statics, a property: the payload's extra forces do virtual work m g dz of the output."""
    tree, q, _, _, _, _ = moving
    zero = np.zeros_like(q[:1])
    payload = np.zeros(13)
    payload[0] = 2.0  # kg, at the output frame's origin
    dynamics = TreeDynamics(tree)
    extra = dynamics.joint_forces(q[:1], zero, zero, payload) - dynamics.joint_forces(
        q[:1], zero, zero)
    jac = tree.scaled_output_jacobian(q[0])
    assert jac is not None
    dz_dq = jac[5] * tree.characteristic_length_mm / 1000.0  # m per rad (revolute joints)
    assert np.allclose(extra[0], 2.0 * GRAVITY_M_S2 * dz_dq, rtol=1e-9, atol=1e-12)


def test_the_motors_power_is_the_rate_of_the_energy(moving: tuple) -> None:
    """Along a fast path the motors' power equals d/dt of Pinocchio's kinetic and potential
    energy: the loops' constraint forces do no work, and the idle motions carry no load."""
    tree, q, qd, qdd, robot, times = moving
    tau = TreeDynamics(tree).joint_forces(q, qd, qdd)
    motors = list(tree.motors)
    power = np.sum(actuator_forces(tree, motors, q, tau).forces * qd[:, motors], axis=1)  # W
    model, data = robot.model, robot.model.createData()
    energy = []
    for qi, vi in zip(q, qd, strict=True):
        q_pin, v_pin = _pinocchio(robot, tree, qi, vi)
        energy.append(pin.computeKineticEnergy(model, data, q_pin, v_pin)
                      + pin.computePotentialEnergy(model, data, q_pin))  # J
    rate = np.gradient(np.array(energy), times)  # W, second order inside
    inner = slice(3, len(q) - 3)
    assert np.abs(power[inner] - rate[inner]).max() <= 1e-2 * np.abs(power[inner]).max()


def test_the_motors_masses_and_rotors_equal_pinocchios_with_them_added(moving: tuple) -> None:
    """Each motor a point mass at its joint's origin on the parent link, J qdd on its joint."""
    tree, q, qd, qdd, robot, _ = moving
    motors = Motors(mass_kg=1.5, rotor_inertia_kg_m2=0.02)
    actuated = list(tree.motors)
    tau = TreeDynamics(tree).scheme_forces(q, qd, qdd, None, actuated, motors)
    model = robot.model.copy()
    for j in actuated:
        joint = model.getJointId(tree.joint_names[j])
        lever = model.jointPlacements[joint].translation
        model.appendBodyToJoint(model.parents[joint],
                                pin.Inertia(motors.mass_kg, lever, np.zeros((3, 3))),
                                pin.SE3.Identity())
    data = model.createData()
    index = [model.idx_vs[model.getJointId(tree.joint_names[j])] for j in actuated]
    for i in (1, len(q) // 2):
        q_pin, v_pin, a_pin = _pinocchio(robot, tree, q[i], qd[i], qdd[i])
        expected = pin.rnea(model, data, q_pin, v_pin, a_pin)
        expected[index] += motors.rotor_inertia_kg_m2 * a_pin[index]
        assert np.abs(expected - _pinocchio(robot, tree, tau[i])[0]).max() <= (
            1e-9 * np.abs(expected).max())
