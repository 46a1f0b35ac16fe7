"""Checks of the Pinocchio-only closed-loop reference against things independent of it.

The Jacobians are compared with central finite differences of forward kinematics
(``pin.framesForwardKinematics`` and ``pin.integrate`` only, no Jacobian routine),
the assembly with its residual, and the null space with closure to second order.
"""

from __future__ import annotations

import hashlib
import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")
pytest.importorskip("yaml")

import reference_closed_loop as ref  # noqa: E402

DATA = Path(__file__).parent / "data" / "gepetto"
ROBOTS = ("5bar_linkage", "5bar_linkage_iso3d", "robot_delta", "cassie_like")


@pytest.fixture(scope="module")
def robots() -> dict[str, tuple[ref.PinocchioRobot, np.ndarray]]:
    """Each test robot with its closed configuration (assembled from the URDF pose)."""
    out = {}
    for name in ROBOTS:
        robot = ref.load_pinocchio(DATA / name)
        q, residual = ref.closing_configuration(robot)
        assert residual <= 1e-9, (name, residual)
        out[name] = (robot, q)
    return out


def _random_q(robot: ref.PinocchioRobot, seed: int, scale: float = 1.0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    model = robot.model
    return pin.integrate(model, pin.neutral(model), scale * rng.uniform(-1, 1, model.nv))


def _placement(robot: ref.PinocchioRobot, q: np.ndarray, frame: str) -> pin.SE3:
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    return data.oMf[robot.model.getFrameId(frame)].copy()


def _fd(f: Callable[[np.ndarray], np.ndarray], model: pin.Model, q: np.ndarray) -> np.ndarray:
    """Central differences of ``f`` along each velocity coordinate (via pin.integrate)."""
    h = 1e-6
    cols = []
    for k in range(model.nv):
        e = np.zeros(model.nv)
        e[k] = h
        cols.append((f(pin.integrate(model, q, e)) - f(pin.integrate(model, q, -e))) / (2 * h))
    return np.array(cols).T


def _world_twist_fd(robot: ref.PinocchioRobot, q: np.ndarray, frame: str) -> np.ndarray:
    """The frame origin's velocity and the frame's angular velocity, world axes, by FD."""
    here = _placement(robot, q, frame)

    def pose(qq: np.ndarray) -> np.ndarray:
        there = _placement(robot, qq, frame)
        rot = pin.log3(there.rotation @ here.rotation.T)
        return np.concatenate([there.translation, rot])

    return _fd(pose, robot.model, q)


# ------------------------------------------------------------------------------ data


def _git_blob(path: Path) -> str:
    content = path.read_bytes()
    return hashlib.sha1(b"blob %d\0" % len(content) + content).hexdigest()


def test_data_files_match_the_notice() -> None:
    notice = (DATA / "NOTICE").read_text()
    listed = dict(re.findall(r"^\s+(\S+/robot\.(?:urdf|yaml))\s+([0-9a-f]{40})$", notice, re.M))
    assert sorted(listed) == sorted(f"{r}/robot.{e}" for r in ROBOTS for e in ("urdf", "yaml"))
    for rel, blob in listed.items():
        assert _git_blob(DATA / rel) == blob, rel
    assert (DATA / "LICENSE").read_text().startswith("BSD 3-Clause License")


@pytest.mark.parametrize(
    ("name", "loops", "motors", "output"),
    [
        ("5bar_linkage", ["6d"], ("mot1", "mot2"), "effector_frame"),
        ("5bar_linkage_iso3d", ["3d"], ("mot2", "mot1"), "effector_frame"),
        ("robot_delta", ["6d"] * 3, ("mot1_rod1", "mot1_rod2"), "eff_frame"),
        (
            "cassie_like",
            ["6d"] * 2,
            ("motor_hip1", "motor_hip2", "motor_tigh", "motor_knee", "motor_ankle"),
            "foot_frame",
        ),
    ],
)
def test_load(name: str, loops: list[str], motors: tuple[str, ...], output: str) -> None:
    robot = ref.load_pinocchio(DATA / name)
    assert [kind for *_, kind in robot.loops] == loops
    assert set(robot.motors) == set(motors)
    assert robot.output_frame == output


def test_retyping_builds_spherical_and_ujoints(tmp_path: Path) -> None:
    # Re-type two revolute joints of the 5-bar (upstream's SPHERICAL and UJOINT rules).
    (tmp_path / "robot.urdf").write_bytes((DATA / "5bar_linkage" / "robot.urdf").read_bytes())
    (tmp_path / "robot.yaml").write_text(
        "closed_loop: [['closedloop1_A', 'closedloop1_B']]\ntype: ['6d']\n"
        "name_mot: ['mot1', 'mot2']\njoint_name: ['free1', 'free2']\n"
        "joint_type: ['SPHERICAL', 'UJOINT_ZX']\n"
    )
    plain = ref.load_pinocchio(DATA / "5bar_linkage")
    robot = ref.load_pinocchio(tmp_path)
    model = robot.model
    assert model.nv == plain.model.nv + 2 + 1
    assert model.joints[model.getJointId("free1")].shortname() == "JointModelSpherical"
    assert model.existJointName("free2_Z") and model.existJointName("free2_X")
    # At the neutral pose every frame sits where it sat before the re-typing.
    for frame in ("closedloop1_A", "closedloop1_B", "effector_frame"):
        before = _placement(plain, pin.neutral(plain.model), frame)
        after = _placement(robot, pin.neutral(model), frame)
        assert np.allclose(before.homogeneous, after.homogeneous, atol=1e-12)


# ------------------------------------------------------------------------- Jacobians


@pytest.mark.parametrize("name", ROBOTS)
def test_closure_jacobian_matches_finite_differences(name: str) -> None:
    robot = ref.load_pinocchio(DATA / name)
    q = _random_q(robot, seed=1)
    blocks = []
    for frame_a, frame_b, kind in robot.loops:
        diff = _world_twist_fd(robot, q, frame_a) - _world_twist_fd(robot, q, frame_b)
        blocks.append(diff if kind == "6d" else diff[:3])
    expected = np.vstack(blocks)
    jac = ref.closure_jacobian(robot, q)
    assert jac.shape == (sum(6 if k == "6d" else 3 for *_, k in robot.loops), robot.model.nv)
    assert np.allclose(jac, expected, atol=1e-7)


@pytest.mark.parametrize("name", ROBOTS)
def test_output_jacobian_matches_finite_differences(name: str) -> None:
    robot = ref.load_pinocchio(DATA / name)
    q = _random_q(robot, seed=2)
    assert robot.output_frame is not None
    expected = _world_twist_fd(robot, q, robot.output_frame)
    assert np.allclose(ref.output_jacobian(robot, q), expected, atol=1e-7)


@pytest.mark.parametrize("name", ROBOTS)
def test_residual_jacobian_matches_finite_differences(name: str) -> None:
    robot = ref.load_pinocchio(DATA / name)
    q = _random_q(robot, seed=3, scale=0.5)
    expected = _fd(lambda qq: ref.closure_residual(robot, qq), robot.model, q)
    assert np.allclose(ref.residual_jacobian(robot, q), expected, atol=1e-6)


def test_residual_jacobian_is_the_closure_jacobian_when_closed(robots: dict) -> None:
    # Closed, d log6(aMb) = -R_a^T (J_a - J_b) (both blocks), d(p_a - p_b) = J_a - J_b.
    for robot, q in robots.values():
        blocks = []
        row = 0
        closure = ref.closure_jacobian(robot, q)
        for frame_a, _, kind in robot.loops:
            rot = _placement(robot, q, frame_a).rotation
            if kind == "6d":
                block = closure[row : row + 6]
                blocks.append(-np.vstack([rot.T @ block[:3], rot.T @ block[3:]]))
                row += 6
            else:
                blocks.append(closure[row : row + 3])
                row += 3
        assert np.allclose(ref.residual_jacobian(robot, q), np.vstack(blocks), atol=1e-8)


# -------------------------------------------------------------------------- assembly


@pytest.mark.parametrize("name", ROBOTS)
def test_assembly_closes_within_limits(name: str, robots: dict) -> None:
    robot, q = robots[name]
    assert np.linalg.norm(ref.closure_residual(robot, q)) <= 1e-9
    assert ref.within_limits(robot, q)
    # From a perturbed closed pose too, and deterministically.
    start = _random_q(robot, seed=4, scale=0.05)
    start = pin.integrate(
        robot.model, q, pin.difference(robot.model, pin.neutral(robot.model), start)
    )
    q1, res1 = ref.closing_configuration(robot, start)
    q2, res2 = ref.closing_configuration(robot, start)
    assert res1 <= 1e-9 and ref.within_limits(robot, q1)
    assert np.array_equal(q1, q2) and res1 == res2
    assert np.linalg.norm(ref.closure_residual(robot, q1)) == pytest.approx(res1, abs=1e-15)


def test_assembly_respects_a_limit() -> None:
    robot = ref.load_pinocchio(DATA / "robot_delta")
    j = robot.model.getJointId("free2_rod1")  # the only joint with lower < upper
    k = robot.model.idx_qs[j]
    start = pin.neutral(robot.model)
    start[k] = 3.0  # beyond its bound pi/2: clamped first
    q, _ = ref.closing_configuration(robot, start)
    assert robot.model.lowerPositionLimit[k] <= q[k] <= robot.model.upperPositionLimit[k]


@pytest.mark.parametrize("name", ROBOTS)
def test_null_space_motion_keeps_closure_to_second_order(name: str, robots: dict) -> None:
    robot, q = robots[name]
    model = robot.model
    jac = ref.closure_jacobian(robot, q)
    _, sv, vt = np.linalg.svd(jac)
    rank = int(np.sum(sv > 1e-9 * sv[0]))
    basis = vt[rank:].T
    rng = np.random.default_rng(5)
    inside = basis @ rng.standard_normal(basis.shape[1])
    inside /= np.linalg.norm(inside)
    outside = vt[0]  # the closure Jacobian's strongest direction

    def residual(direction: np.ndarray, t: float) -> float:
        return float(
            np.linalg.norm(ref.closure_residual(robot, pin.integrate(model, q, t * direction)))
        )

    big, small = residual(inside, 1e-2), residual(inside, 1e-3)
    assert small <= 0.02 * big + 1e-13  # O(t^2): a tenth of t, a hundredth of the residual
    out_big, out_small = residual(outside, 1e-2), residual(outside, 1e-3)
    assert 0.05 < out_small / out_big < 0.2  # O(t) off the null space: the test can tell


# ----------------------------------------------------------------------------- ranks


@pytest.mark.parametrize(
    ("name", "mobility", "output_mobility", "valid_all"),
    [
        # Planar 5-bar closed by a 6d loop between two coaxial revolute joints: the
        # pair spins freely (an idle motion), so the two motors fix the effector only.
        ("5bar_linkage", 3, 2, False),
        ("5bar_linkage_iso3d", 2, 2, True),
        # Planar delta, three such coaxial pairs: three idle spins.
        ("robot_delta", 5, 2, False),
        # Two rods with a ball joint (three revolute joints) at each end: each spins
        # about its own axis.
        ("cassie_like", 7, 5, False),
    ],
)
def test_ranks(
    name: str, mobility: int, output_mobility: int, valid_all: bool, robots: dict
) -> None:
    robot, q = robots[name]
    report = ref.ranks(robot, q)
    assert report.closure_rank == np.linalg.matrix_rank(ref.closure_jacobian(robot, q), tol=1e-8)
    assert report.mobility == mobility
    assert report.output_mobility == output_mobility
    assert report.idle == mobility - output_mobility
    assert report.valid_all is valid_all
    assert report.valid_output is True
    assert report.closure_gap > 1e6 and report.output_gap is not None and report.output_gap > 1e6
    # A rank does not depend on the unit of length.
    other = ref.ranks(robot, q, length_m=10 * report.length_m)
    assert (other.closure_rank, other.output_mobility) == (report.closure_rank, output_mobility)
