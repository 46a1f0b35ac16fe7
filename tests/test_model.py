"""The symbolic model: validation, FK, closure and derived twists."""

from __future__ import annotations

import numpy as np
import pytest

from dualarm_opt.exceptions import InputFileError, InvalidInputError, InvalidParameterError
from dualarm_opt.model import DualArmRobot, RobotParameters, load_configuration, rot_y, rot_z


def skew_to_vector(w: np.ndarray) -> np.ndarray:
    return np.array([w[2, 1], w[0, 2], w[1, 0]])


def finite_difference_twists(robot: DualArmRobot, q: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """Twists from central differences of the numeric FK, independent of CasADi's AD."""
    out = np.zeros((6, 14))
    for j in range(14):
        arm, local = divmod(j, 7)
        qa = q[7 * arm : 7 * arm + 7]
        step = np.zeros(7)
        step[local] = h
        p_plus, r_plus = robot.arm_fk(qa + step)
        p_minus, r_minus = robot.arm_fk(qa - step)
        p, r = robot.arm_fk(qa)
        omega = skew_to_vector((r_plus - r_minus) / (2 * h) @ r.T)
        world_p = p + robot.base_positions_mm[arm]
        out[:3, j] = omega
        out[3:, j] = (p_plus - p_minus) / (2 * h) - np.cross(omega, world_p)
    return out


def test_fk_matches_model_equations(robot: DualArmRobot) -> None:
    q = np.array([0.3, 0.9, -0.4, 1.1, 0.2, 1.3, -0.5])
    l1, m = 1200.0, 200.0
    r = l1 * (np.cos(q[1]) + np.cos(q[2]) + np.cos(q[3])) + m
    h = l1 * (np.sin(q[1]) + np.sin(q[2]) + np.sin(q[3]))
    p, rot = robot.arm_fk(q)
    np.testing.assert_allclose(p, [r * np.cos(q[0]), r * np.sin(q[0]), h], atol=1e-9)
    np.testing.assert_allclose(rot, rot_z(q[0] + q[4]) @ rot_y(-q[5]) @ rot_z(q[6]), atol=1e-12)


def test_vectorised_fk_and_twists_match_single(robot, random_configurations) -> None:
    qs = random_configurations
    positions, rotations = robot.arm_fk_many(qs[:, 7:])
    twists = robot.twists_many(qs)
    for k, q in enumerate(qs):
        p, r = robot.arm_fk(q[7:])
        np.testing.assert_allclose(positions[k], p, atol=1e-9)
        np.testing.assert_allclose(rotations[k], r, atol=1e-12)
        np.testing.assert_allclose(twists[k], robot.twists(q), atol=1e-9)


def test_tool_poses_are_fk_plus_base(robot, random_configurations) -> None:
    many_p, many_r = robot.tool_poses_many(random_configurations)
    for k, q in enumerate(random_configurations):
        positions, rotations = robot.tool_poses(q)
        np.testing.assert_allclose(many_p[k], positions, atol=1e-9)
        np.testing.assert_allclose(many_r[k], rotations, atol=1e-12)
        for arm in range(2):
            p, r = robot.arm_fk(q[7 * arm : 7 * arm + 7])
            np.testing.assert_allclose(positions[arm], p + robot.base_positions_mm[arm], atol=1e-9)
            np.testing.assert_allclose(rotations[arm], r, atol=1e-12)


def test_platform_poses_invert_the_closure(robot, random_configurations) -> None:
    """From solved joints back to the platform: consistent with tool_targets."""
    centres, rotations = robot.platform_poses(random_configurations)
    for arm in range(2):
        tool_p, tool_r = robot.tool_targets(centres[:, arm], rotations[:, arm])
        positions, tool_rotations = robot.tool_poses_many(random_configurations)
        np.testing.assert_allclose(tool_p[:, arm] + robot.base_positions_mm[arm],
                                   positions[:, arm], atol=1e-9)
        np.testing.assert_allclose(tool_r[:, arm], tool_rotations[:, arm], atol=1e-12)


def test_twists_match_finite_differences(robot, random_configurations) -> None:
    for q in random_configurations:
        derived = robot.twists(q)
        numeric = finite_difference_twists(robot, q)
        np.testing.assert_allclose(derived[:3], numeric[:3], atol=1e-7)
        np.testing.assert_allclose(derived[3:], numeric[3:], atol=1e-4)  # mm


def test_twists_have_the_structure_of_eq_1_2(robot: DualArmRobot) -> None:
    q = robot.initial_configuration()
    s = robot.twists(q)
    positions, _ = robot.tool_poses(q)
    z, x, y = np.eye(3)[2], np.eye(3)[0], np.eye(3)[1]
    for arm in range(2):
        c = 7 * arm
        base = robot.base_positions_mm[arm]
        # S_i1: vertical axis through the base point A_i, v = A_i x z.
        np.testing.assert_allclose(s[:, c], np.r_[z, np.cross(base, z)], atol=1e-9)
        # Parallelogram joints: pure translations, all three parallel at this configuration,
        # in the vertical plane X-Z as [0 0 0 d 0 f].
        for j in (1, 2, 3):
            np.testing.assert_allclose(s[:3, c + j], 0.0, atol=1e-12)
            assert abs(s[4, c + j]) < 1e-9
            np.testing.assert_allclose(s[3:, c + j], s[3:, c + 1], atol=1e-9)
        # Wrist axes along Z, X, Y through the grasp point B_i.
        for j, axis in zip((4, 5, 6), (z, x, y), strict=True):
            omega = s[:3, c + j]
            np.testing.assert_allclose(np.abs(omega), np.abs(axis), atol=1e-12)
            np.testing.assert_allclose(s[3:, c + j], np.cross(positions[arm], omega), atol=1e-9)


def test_platform_closure_round_trip(robot: DualArmRobot) -> None:
    centres = np.array([[3000.0, 400.0, 0.0], [2800.0, 900.0, 1000.0]])
    rotations = np.stack([np.eye(3), rot_z(0.3)])
    tool_p, tool_r = robot.tool_targets(centres, rotations)
    # The grasp points are 2 l2 apart and the tool rotations are R_C R_G.
    grasp = tool_p + robot.base_positions_mm[None]
    np.testing.assert_allclose(np.linalg.norm(grasp[:, 0] - grasp[:, 1], axis=1), 400.0)
    np.testing.assert_allclose(tool_r[1, 0], rot_z(0.3) @ robot.grasp_rotation)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"l1_mm": -1.0}, "l1_mm"),
        ({"m_mm": float("nan")}, "m_mm"),
        ({"l2_mm": 0.0}, "l2_mm"),
        ({"lower_limits_rad": (0.0,) * 7, "upper_limits_rad": (1.0,) * 6 + (0.0,)}, "joint 7"),
        ({"lower_limits_rad": (0.0,) * 6}, "7 values"),
        ({"grasp_rotation": ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 2.0))}, "rotation"),
    ],
)
def test_invalid_parameters_are_rejected(kwargs, match) -> None:
    with pytest.raises(InvalidParameterError, match=match):
        RobotParameters(**kwargs)


@pytest.mark.parametrize(
    "q", [np.zeros(13), np.full(14, np.nan), np.zeros((2, 7)), ["a"] * 14]
)
def test_bad_configurations_raise(robot, q) -> None:
    with pytest.raises(InvalidInputError):
        robot.twists(q)


def test_load_configuration(tmp_path) -> None:
    good = tmp_path / "q.json"
    good.write_text('{"q": [0, 1, 2, 3, 4, 5, 6, 0, 1, 2, 3, 4, 5, 6]}')
    assert load_configuration(good)[8] == 1.0
    for text, error in [
        ("{", InputFileError),
        ('{"x": []}', InputFileError),
        ('{"q": [1, 2]}', InvalidInputError),
        ('{"q": [NaN, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}', InvalidInputError),
    ]:
        bad = tmp_path / "bad.json"
        bad.write_text(text)
        with pytest.raises(error):
            load_configuration(bad)
    with pytest.raises(InputFileError, match="not found"):
        load_configuration(tmp_path / "missing.json")
