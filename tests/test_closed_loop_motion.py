"""Trees with loops in motion: closed-loop IK along output paths, and FK from the motors.

The output frames' poses are checked against an independent Pinocchio model of the
same files (``tests/reference_closed_loop.py``); the least displacement of IPOPT
against Newton's steps; FK against the IK it inverts.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from dualarm_opt.cli import main
from dualarm_opt.exceptions import InvalidInputError
from dualarm_opt.home.assembly import assemble
from dualarm_opt.mechanism.tree import TreeMechanism, load_tree
from dualarm_opt.physics.closed_loop_fk import forward_kinematics
from dualarm_opt.schemes import analyse_mobility
from dualarm_opt.solvers.closed_loop import (
    ClosedLoopProblem,
    solve_output_path_ipopt,
    track_output_path,
)
from dualarm_opt.trajectory.output_paths import output_path

reference = pytest.importorskip("reference_closed_loop")
pin = pytest.importorskip("pinocchio")

DATA = Path(__file__).parent / "data" / "gepetto"
#: A path each robot can follow from its assembly (the Delta's assembly is near a
#: singularity of its closure in most directions, see docs/closed-loops.md).
PATHS = {"cassie_like": "line:20,0,30", "5bar_linkage_iso3d": "line:10,0,-5",
         "robot_delta": "line:0,-5,0"}


@pytest.fixture(scope="module")
def solved() -> dict[str, tuple[TreeMechanism, np.ndarray, object, object]]:
    out = {}
    for name, spec in PATHS.items():
        tree = load_tree(DATA / name)
        q0 = assemble(tree).configuration
        path = output_path(tree, q0, spec)
        problem = ClosedLoopProblem(tree, q0, "position")
        out[name] = (tree, q0, path, track_output_path(problem, q0, path.targets))
    return out


def _pinocchio_output_mm(robot: object, tree: TreeMechanism, q: np.ndarray) -> np.ndarray:
    model = robot.model
    q_pin = np.zeros(model.nq)
    for name, value in zip(tree.joint_names, q, strict=True):
        q_pin[model.idx_qs[model.getJointId(name)]] = value
    data = model.createData()
    pin.framesForwardKinematics(model, data, q_pin)
    return np.array(data.oMf[model.getFrameId(tree.output_frames[0])].translation) * 1000.0


@pytest.mark.parametrize("name", list(PATHS))
def test_the_path_closes_the_loops_and_reaches_its_targets_by_pinocchio(name: str,
                                                                        solved: dict) -> None:
    tree, _, path, solution = solved[name]
    robot = reference.load_pinocchio(DATA / name)
    for i in (0, len(solution.q) // 2, len(solution.q) - 1):
        q_pin = np.zeros(robot.model.nq)
        for joint, value in zip(tree.joint_names, solution.q[i], strict=True):
            q_pin[robot.model.idx_qs[robot.model.getJointId(joint)]] = value
        assert np.abs(reference.closure_residual(robot, q_pin)).max() < 1e-12  # m, rad
        reached = _pinocchio_output_mm(robot, tree, solution.q[i])
        assert np.linalg.norm(reached - path.targets[i, 0, :3, 3]) < 1e-6  # mm
    assert solution.loop_gap_mm.max() < 1e-9
    moved = path.targets[-1, 0, :3, 3] - path.targets[0, 0, :3, 3]
    assert np.linalg.norm(moved) > 4.9  # the path really moves the output


@pytest.mark.parametrize("name", list(PATHS))
def test_ipopt_moves_the_joints_least(name: str, solved: dict) -> None:
    """From the same point, IPOPT's least displacement is never longer than Newton's steps."""
    tree, q0, path, newton = solved[name]
    problem = ClosedLoopProblem(tree, q0, "position")
    units = np.where(tree.prismatic, tree.characteristic_length_mm, 1.0)
    for i in (1, len(newton.q) // 2):
        start, target = newton.q[i - 1], path.targets[i:i + 1]
        by_ipopt = solve_output_path_ipopt(problem, start, target).q[0]
        by_newton = track_output_path(problem, start, target).q[0]
        assert np.linalg.norm((by_ipopt - start) / units) <= np.linalg.norm(
            (by_newton - start) / units) * (1 + 1e-6) + 1e-12


@pytest.mark.parametrize("name", list(PATHS))
def test_fk_of_the_motors_returns_the_path(name: str, solved: dict) -> None:
    """The designers' motors at the IK's values set the same output and determined joints."""
    tree, q0, path, solution = solved[name]
    motors = list(tree.motors)
    fk = forward_kinematics(tree, motors, solution.q[:, motors], q0, "output")
    assert np.abs(fk.output_poses[:, 0, :3, 3] - path.targets[:, 0, :3, 3]).max() < 1e-9
    idle = set(analyse_mobility(tree, q0).idle_moved)
    determined = [j for j in range(tree.n_joints) if j not in idle]
    assert np.abs(fk.q[:, determined] - solution.q[:, determined]).max() < 1e-9
    assert fk.margins.min() > 1e-3


def test_a_path_off_the_plane_is_refused(solved: dict,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    tree, q0, _, _ = solved["5bar_linkage_iso3d"]  # moves in its x-z plane
    problem = ClosedLoopProblem(tree, q0, "position")
    with pytest.raises(InvalidInputError, match="leaves the motions the output can make"):
        track_output_path(problem, q0, output_path(tree, q0, "line:0,10,0").targets)
    assert main(["ik", "--mechanism", str(DATA / "5bar_linkage_iso3d"), "--trajectory",
                 "line:0,10,0"]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_an_arc_turns_the_output_about_its_axis(solved: dict) -> None:
    tree, q0, _, _ = solved["5bar_linkage_iso3d"]
    path = output_path(tree, q0, "arc:0,0,-10,30,0,1,0,7")
    centre = path.targets[0, 0, :3, 3] + np.array([0.0, 0.0, -10.0])
    radii = np.linalg.norm(path.targets[:, 0, :3, 3] - centre, axis=1)
    assert np.allclose(radii, 10.0) and path.targets.shape[0] == 7
    a, b = (path.targets[k, 0, :3, 3] - centre for k in (0, -1))
    assert np.degrees(np.arccos(a @ b / 100.0)) == pytest.approx(30.0)
    solution = track_output_path(ClosedLoopProblem(tree, q0, "position"), q0, path.targets)
    assert solution.loop_gap_mm.max() < 1e-9


def test_ik_then_fk_on_the_command_line(tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    folder = str(DATA / "cassie_like")
    out = tmp_path / "q.csv"
    assert main(["ik", "--mechanism", folder, "--trajectory", "line:20,0,30", "--out",
                 str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["loop_gap_mm"] < 1e-9 and summary["points"] == 21
    motors = "motor_hip1,motor_hip2,motor_tigh,motor_knee,motor_ankle"
    assert main(["fk", "--mechanism", folder, "--scheme", motors, "--actuated-csv", str(out),
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    tree = load_tree(folder)
    q0 = assemble(tree).configuration
    targets = output_path(tree, q0, "line:20,0,30").targets[:, 0, :3, 3]
    assert np.abs(np.array(data["outputs"]["foot_frame"]["position_mm"]) - targets).max() < 1e-8
    assert main(["fk", "--mechanism", folder, "--scheme", "motor_hip1", "--actuated",
                 "0.1"]) == 2
    assert "has 5 motors, got 1" in capsys.readouterr().err
    assert main(["fk", "--mechanism", folder, "--scheme", motors]) == 2
    assert "--actuated" in capsys.readouterr().err
    assert main(["fk", "--mechanism", "paper", "--scheme", "1", "--actuated", "0"]) == 2


def test_select_ranks_the_candidates_along_the_path(tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    """Q is the actuated joints' acceleration variances of the path ``ik`` writes, by the
    paper's forward differences (eq. 14), as the limbs' selection takes them."""
    folder = str(DATA / "cassie_like")
    assert main(["select", "--mechanism", folder, "--trajectory", "line:20,0,30", "--top", "4",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    candidates = data["candidates"]
    keys = [(not c["bounded"], c["q_index"]) for c in candidates]
    assert keys == sorted(keys) and sum(c["designers"] for c in candidates) == 1
    out = tmp_path / "q.csv"
    assert main(["ik", "--mechanism", folder, "--trajectory", "line:20,0,30", "--out",
                 str(out)]) == 0
    table = np.genfromtxt(out, delimiter=",", names=True)
    tree = load_tree(folder)
    q = np.column_stack([table[name] for name in tree.joint_names])
    dt = np.diff(table["t_s"])[:, None]
    qdd = np.diff(np.diff(q, axis=0) / dt, axis=0) / dt[:-1]
    variances = np.var(qdd, axis=0, ddof=1)
    for c in candidates:
        assert c["q_index"] == pytest.approx(sum(variances[j - 1] for j in c["numbers"]),
                                             rel=1e-9)
        assert c["idle_imbalance"] < 1e-3 and c["peak_torque_nm"] > 0


@pytest.mark.parametrize(("builtin", "trajectory"), [("paper", "z0"),
                                                     ("dual-panda", "panda-arc")])
def test_the_general_solver_gives_the_limbs_paths(builtin: str, trajectory: str) -> None:
    """A limbs-and-platform mechanism as a tree: IPOPT on the whole tree (least displacement
    over every joint, loops held closed, the platform on its path) follows the per-limb
    ``ipopt`` solver's path to 1e-9 rad."""
    from dualarm_opt.app.ik_run import IkOptions, run_ik
    from dualarm_opt.app.study import open_study
    from dualarm_opt.mechanism.tree import limbs_tree

    study = open_study(builtin)
    limbs = run_ik(study, IkOptions(trajectory=trajectory, solver="ipopt"))
    tree = limbs_tree(study.mechanism, platform_output=True)
    poses = limbs.trajectory
    targets = np.tile(np.eye(4), (poses.n_points, 1, 1, 1))
    targets[:, 0, :3, :3], targets[:, 0, :3, 3] = poses.rotations, poses.centres_mm
    problem = ClosedLoopProblem(tree, limbs.q[0], "pose")
    general = solve_output_path_ipopt(problem, limbs.q[0], targets)
    assert np.abs(general.q - limbs.q).max() < 1e-9
    assert general.loop_gap_mm.max() < 1e-9
