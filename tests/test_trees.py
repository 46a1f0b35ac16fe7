"""Trees with loop closures: robot folders, assembly, mobility, validity, schemes, the CLI.

The robots are four of Gepetto's example-parallel-robots (``tests/data/gepetto``,
BSD-3-Clause, see its NOTICE). Ranks and closure are checked against an
independent Pinocchio model of the same files (``tests/reference_closed_loop.py``),
the schemes of limbs-and-platform mechanisms against their exhaustive enumeration.
"""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from dualarm_opt.cli import main
from dualarm_opt.exceptions import DualArmOptError, MechanismFileError
from dualarm_opt.home import at_found_home
from dualarm_opt.home.assembly import AssemblyError, assemble, loop_gaps
from dualarm_opt.mechanism import get_mechanism, get_study_defaults, load_mechanism
from dualarm_opt.mechanism.tree import TreeMechanism, limbs_tree, load_robot_folder, load_tree
from dualarm_opt.physics.statics import Payload, scheme_statics
from dualarm_opt.report.schemes import best_schemes
from dualarm_opt.schemes import enumerate_schemes
from dualarm_opt.schemes.best import best_by_score
from dualarm_opt.schemes.screws import mechanism_chain
from dualarm_opt.schemes.tree_schemes import rank_tree_schemes
from dualarm_opt.schemes.validity import analyse_mobility

reference = pytest.importorskip("reference_closed_loop")

DATA = Path(__file__).parent / "data" / "gepetto"
ROBOTS = ("5bar_linkage", "5bar_linkage_iso3d", "robot_delta", "cassie_like")


@pytest.fixture(scope="module")
def assembled() -> dict[str, tuple[TreeMechanism, np.ndarray]]:
    out = {}
    for name in ROBOTS:
        tree = load_robot_folder(DATA / name)
        out[name] = (tree, assemble(tree).configuration)
    return out


def _pinocchio_q(robot: reference.PinocchioRobot, tree: TreeMechanism,
                 q: np.ndarray) -> np.ndarray:
    """Our configuration as Pinocchio's (every joint of these files has one coordinate)."""
    model = robot.model
    out = np.zeros(model.nq)
    for name, value in zip(tree.joint_names, q, strict=True):
        joint = model.getJointId(name)
        assert model.nqs[joint] == 1
        out[model.idx_qs[joint]] = value
    return out


@pytest.mark.parametrize("name", ROBOTS)
def test_assembly_closes_the_loops_by_pinocchio(name: str, assembled: dict) -> None:
    tree, q = assembled[name]
    robot = reference.load_pinocchio(DATA / name)
    assert np.abs(reference.closure_residual(robot, _pinocchio_q(robot, tree, q))).max() < 1e-12
    assert max(loop_gaps(tree, q).gap_mm) < 1e-9
    assert loop_gaps(tree, tree.home_configuration).worst_mm > 1.0  # the file's pose is open


@pytest.mark.parametrize("name", ROBOTS)
def test_ranks_equal_pinocchio(name: str, assembled: dict) -> None:
    tree, q = assembled[name]
    robot = reference.load_pinocchio(DATA / name)
    expected = reference.ranks(robot, _pinocchio_q(robot, tree, q))
    analysis = analyse_mobility(tree, q)
    assert (analysis.closure_rows, analysis.closure_rank, analysis.mobility) == (
        expected.closure_rows, expected.closure_rank, expected.mobility)
    assert (analysis.output_frame, analysis.output_mobility, analysis.idle) == (
        expected.output_frame, expected.output_mobility, expected.idle)
    assert {tree.joint_names[j] for j in tree.motors} == set(expected.motors)
    assert analysis.matroid("all").is_basis(tree.motors) == expected.valid_all
    assert analysis.matroid("output").is_basis(tree.motors) == expected.valid_output is True


def test_the_planar_five_bar_has_an_idle_spin(assembled: dict) -> None:
    """Its 6d loop closes two coaxial revolute joints: they can spin together, the rest still."""
    tree, q = assembled["5bar_linkage"]
    analysis = analyse_mobility(tree, q)
    assert (analysis.closure_rank, analysis.mobility, analysis.idle) == (3, 3, 1)
    spinning = [tree.joint_names.index(n) for n in ("closedloop1_A", "closedloop1_B")]
    assert sorted(analysis.idle_moved) == sorted(spinning)
    out = tree.scaled_output_jacobian(q)
    assert out is not None
    _, _, vt = np.linalg.svd(out @ analysis.null_space)
    idle = analysis.null_space @ vt[-1]  # the motion that leaves the output still
    assert np.linalg.norm(tree.scaled_closure_matrix(q) @ idle) < 1e-12
    still = np.delete(idle, spinning)
    assert np.abs(still).max() < 1e-12 < np.abs(idle[spinning]).min()


@pytest.mark.parametrize("name", ROBOTS)
def test_the_output_cannot_move_with_valid_motors_locked(name: str, assembled: dict) -> None:
    """A property: every ranked output-mode scheme, locked, leaves only idle motions."""
    tree, q = assembled[name]
    result = rank_tree_schemes(tree, q, mode="output", k=5)
    analysis = result.analysis
    out = tree.scaled_output_jacobian(q)
    assert out is not None
    for scheme in result.schemes:
        n_a = analysis.null_space[list(scheme)]
        _, s, vt = np.linalg.svd(n_a)
        locked = vt[int(np.sum(s > 1e-9)):].T  # the motions with the motors still
        assert np.linalg.norm(out @ analysis.null_space @ locked) < 1e-9
        assert len(scheme) == analysis.output_mobility


@pytest.mark.parametrize("builtin", ["paper", "dual-panda"])
def test_limbs_tree_ranks_as_the_enumeration(builtin: str) -> None:
    """A limbs-and-platform mechanism as a tree: the same best schemes, by greedy and 4 + 4."""
    mechanism = get_mechanism(builtin)
    q = mechanism.configuration(get_study_defaults(builtin).reference_configuration)
    tree = limbs_tree(mechanism)
    chain = mechanism_chain(mechanism, q).scaled_loop_closure_matrix
    assert np.abs(tree.scaled_closure_matrix(q) - chain).max() < 1e-12
    split = rank_tree_schemes(tree, q, mode="all", k=10, per_group=4)
    exhaustive = enumerate_schemes(mechanism, q, per_limb=4, min_score=0)
    order = best_schemes(exhaustive.balanced, 10)  # as ``schemes --top`` lists them
    assert [tuple(j + 1 for j in b) for b in split.schemes] == [s.joints for s in order]
    free = rank_tree_schemes(tree, q, mode="all", k=10)
    best = best_by_score(mechanism, q, k=10)
    assert [tuple(j + 1 for j in b) for b in free.schemes] == [s.joints for s in best.schemes]
    assert free.count.exact == exhaustive.valid_count


def test_results_do_not_depend_on_the_unit_of_length(tmp_path: Path, assembled: dict) -> None:
    """Every length of the URDF times 10: the same assembly, ranks and best schemes."""
    tree, q = assembled["robot_delta"]
    folder = tmp_path / "robot_delta"
    shutil.copytree(DATA / "robot_delta", folder)
    urdf = folder / "robot.urdf"
    urdf.write_text(re.sub(r'xyz="([^"]*)"', lambda m: 'xyz="' + " ".join(
        repr(10 * float(v)) for v in m[1].split()) + '"', urdf.read_text()))
    big = load_robot_folder(folder)
    q_big = assemble(big).configuration
    assert np.allclose(q_big, q, atol=1e-9)
    a, b = rank_tree_schemes(tree, q), rank_tree_schemes(big, q_big)
    assert (a.analysis.mobility, a.analysis.output_mobility, a.schemes, a.count.exact) == (
        b.analysis.mobility, b.analysis.output_mobility, b.schemes, b.count.exact)


def test_a_spherical_retype_equals_pinocchio(tmp_path: Path) -> None:
    """``joint_type: SPHERICAL`` on the 3D five-bar: three revolute joints, Pinocchio's ball."""
    folder = tmp_path / "five_bar_ball"
    shutil.copytree(DATA / "5bar_linkage_iso3d", folder)
    with (folder / "robot.yaml").open("a") as f:
        f.write("joint_name: ['free1']\njoint_type: ['SPHERICAL']\n")
    tree = load_robot_folder(folder)
    assert [n for n in tree.joint_names if n.startswith("free1")] == ["free1_X", "free1_Y",
                                                                       "free1_Z"]
    q = assemble(tree).configuration
    robot = reference.load_pinocchio(folder)
    model = robot.model
    q_pin = np.zeros(model.nq)
    angles = {}
    for name, value in zip(tree.joint_names, q, strict=True):
        if name.startswith("free1_"):
            angles[name[-1]] = value
        else:
            q_pin[model.idx_qs[model.getJointId(name)]] = value
    from scipy.spatial.transform import Rotation

    ball = Rotation.from_euler("XYZ", [angles["X"], angles["Y"], angles["Z"]])
    q_pin[model.idx_qs[model.getJointId("free1")]:][:4] = ball.as_quat()  # x, y, z, w
    assert np.abs(reference.closure_residual(robot, q_pin)).max() < 1e-12
    expected = reference.ranks(robot, q_pin)
    analysis = analyse_mobility(tree, q)
    assert (analysis.mobility, analysis.output_mobility) == (expected.mobility,
                                                             expected.output_mobility)


def _folder_with(tmp_path: Path, yaml_text: str, robot: str = "5bar_linkage_iso3d") -> Path:
    folder = tmp_path / robot
    shutil.copytree(DATA / robot, folder)
    (folder / "robot.yaml").write_text(yaml_text)
    return folder


@pytest.mark.parametrize(("yaml_text", "message"), [
    ("closed_loop: [['closedloop3D_1B', 'closedloop3D_1A']]\ntype: ['3d']\nname_mot: ['m']\n"
     "colour: red\n", "unknown key 'colour'"),
    ("closed_loop: [['closedloop3D_1B', 'closedloop3D_1A']]\ntype: ['4d']\nname_mot: ['mot']\n",
     "type '4d'"),
    ("closed_loop: [['closedloop3D_1B', 'closedloop3D_1A']]\ntype: ['3d']\n"
     "name_mot: ['rotor']\n", "motor pattern 'rotor' matches no"),
    ("closed_loop: [['closedloop3D_1B', 'nowhere']]\ntype: ['3d']\nname_mot: ['mot']\n",
     "'nowhere'"),
    ("closed_loop: [['closedloop3D_1B', 'closedloop3D_1A']]\ntype: ['3d']\nname_mot: ['mot']\n"
     "joint_name: ['free1']\njoint_type: ['HINGE']\n", "joint_type 'HINGE'"),
    ("closed_loop: [['closedloop3D_1B']]\nname_mot: ['mot']\n", "pairs of frame names"),
    ("[1, 2", "not a readable YAML file"),
])
def test_bad_robot_files_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                      yaml_text: str, message: str) -> None:
    folder = _folder_with(tmp_path, yaml_text)
    with pytest.raises(MechanismFileError, match=re.escape(message)):
        load_robot_folder(folder)
    assert main(["schemes", "--mechanism", str(folder)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


def test_a_loop_that_cannot_close_names_its_gap(tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    """The 3D five-bar's loop frame held on the base link, out of the links' reach."""
    folder = _folder_with(tmp_path, "closed_loop: [['closedloop3D_1B', 'part_1']]\n"
                          "type: ['6d']\nname_mot: ['mot']\n")
    tree = load_robot_folder(folder)
    with pytest.raises(AssemblyError, match=r"stays [0-9.e+-]+ mm") as caught:
        assemble(tree, restarts=2)
    assert caught.value.gaps.worst_mm > 1e-3 or caught.value.gaps.worst_rad > 1e-6
    assert main(["home", "--mechanism", str(folder)]) == 2
    assert "do not close" in capsys.readouterr().err


def test_an_unknown_output_frame_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(DualArmOptError, match="'nope'"):
        load_robot_folder(DATA / "robot_delta", output_frame="nope")
    assert main(["schemes", "--mechanism", str(DATA / "robot_delta"), "--output-frame",
                 "nope"]) == 2
    assert "'nope'" in capsys.readouterr().err


def test_schemes_json_names_the_frame_and_judges_the_designers(
        capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["schemes", "--mechanism", str(DATA / "cassie_like"), "--json", "--top",
                 "3"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert (data["output_frame"], data["mobility"], data["output_mobility"], data["idle"]) == (
        "foot_frame", 7, 5, 2)
    assert data["designers"]["valid"] and data["designers"]["motors"] == [
        "motor_hip1", "motor_hip2", "motor_tigh", "motor_knee", "motor_ankle"]
    best = data["best"]
    assert len(best) == 3 and best[0]["weight"] >= best[1]["weight"] >= best[2]["weight"]
    assert data["count"]["exact"] >= data["designers"]["rank"] >= 1
    assert "Infinity" not in json.dumps(data) and "NaN" not in json.dumps(data)


def test_actuatable_restricts_the_motors(capsys: pytest.CaptureFixture[str]) -> None:
    """Motors only on the rods' first joints: every scheme listed uses only those."""
    assert main(["schemes", "--mechanism", str(DATA / "robot_delta"), "--json",
                 "--actuatable", "^mot,^free1_"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert all(re.match("^(mot|free1_)", j) for s in data["best"] for j in s["joints"])
    assert data["count"]["exact"] < 25  # of every joint: 25


def test_home_writes_a_closing_configuration(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "q.json"
    assert main(["home", "--mechanism", str(DATA / "robot_delta"), "--out", str(out)]) == 0
    tree = load_robot_folder(DATA / "robot_delta")
    q = np.array(json.loads(out.read_text())["q"])
    assert loop_gaps(tree, q).closed
    assert "closedloop1_A-closedloop1_B" in capsys.readouterr().out
    assert main(["schemes", "--mechanism", str(DATA / "robot_delta"), "--configuration",
                 str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["assembly"]["iterations"] == 0


def test_assembly_is_deterministic_and_leaves_the_global_random_state(assembled: dict) -> None:
    tree, q = assembled["cassie_like"]
    state = np.random.get_state()[1].copy()
    again = assemble(tree).configuration
    assert np.array_equal(again, q)
    assert np.array_equal(np.random.get_state()[1], state)


def test_a_tree_file_reads_as_its_robot_folder(tmp_path: Path) -> None:
    """Our TOML format with [[loops]]: the same model as the folder's robot.yaml."""
    shutil.copy(DATA / "robot_delta" / "robot.urdf", tmp_path / "delta.urdf")
    (tmp_path / "delta.toml").write_text(
        'urdf = "delta.urdf"\nmotors = ["mot1_rod1", "mot1_rod2"]\n'
        + "".join(f'[[loops]]\nframes = ["{a}", "{b}"]\ntype = "6d"\n'
                  for a, b in (("closedloop1_A", "closedloop1_B"),
                               ("closedloop2_B", "closedloop2_A"),
                               ("closedloop3_A", "closedloop3_B")))
        + '[selection]\nactuatable = ["^mot", "^free"]\n')
    file_tree = load_tree(tmp_path / "delta.toml")
    folder_tree = load_robot_folder(DATA / "robot_delta")
    assert file_tree.output_frame == folder_tree.output_frame == "eff_frame"
    assert file_tree.joint_names == folder_tree.joint_names
    q = assemble(folder_tree).configuration
    assert np.array_equal(assemble(file_tree).configuration, q)
    assert np.allclose(file_tree.scaled_closure_matrix(q), folder_tree.scaled_closure_matrix(q),
                       atol=1e-14)
    allowed = {file_tree.joint_names[j] for j in file_tree.actuatable}
    assert allowed == {n for n in file_tree.joint_names if re.match("^(mot|free)", n)}
    (tmp_path / "bad.toml").write_text('urdf = "delta.urdf"\n[[loops]]\nframe = ["a", "b"]\n')
    with pytest.raises(MechanismFileError, match="unknown key 'frame'"):
        load_tree(tmp_path / "bad.toml")


@pytest.mark.parametrize("command", [["dynamics"], ["solve-rate"],
                                     ["statics", "--payload-kg", "5"]])
def test_other_commands_say_they_take_no_tree(command: list[str],
                                              capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*command, "--mechanism", str(DATA / "robot_delta")]) == 2
    err = capsys.readouterr().err
    assert "tree with loop closures" in err and err.count("\n") == 1


@pytest.mark.parametrize("name", ["cassie_like", "robot_delta"])
def test_results_do_not_depend_on_where_the_robot_stands(name: str, tmp_path: Path,
                                                         assembled: dict) -> None:
    """The whole robot moved and turned in the world (a fixed world link above its root):
    the same mobility, output mobility, count, best schemes and designers' verdict."""
    tree, q = assembled[name]
    folder = tmp_path / name
    shutil.copytree(DATA / name, folder)
    urdf = folder / "robot.urdf"
    root = tree.root
    text = urdf.read_text()
    head, body = text.split(">", 1)
    urdf.write_text(head + '>\n  <link name="world"/>\n  <joint name="world_to_base" '
                    'type="fixed">\n    <origin xyz="1.2 -0.7 2.5" rpy="0.3 -0.4 1.1"/>\n'
                    f'    <parent link="world"/>\n    <child link="{root}"/>\n  </joint>'
                    + body)
    moved = load_robot_folder(folder)
    assert moved.root == "world" and moved.group_sizes == tree.group_sizes
    assert moved.characteristic_length_mm == pytest.approx(tree.characteristic_length_mm,
                                                           rel=1e-12)
    q_moved = assemble(moved).configuration
    assert np.allclose(q_moved, q, atol=1e-9)
    a, b = rank_tree_schemes(tree, q, k=5), rank_tree_schemes(moved, q_moved, k=5)
    assert (a.analysis.mobility, a.analysis.output_mobility, a.analysis.idle) == (
        b.analysis.mobility, b.analysis.output_mobility, b.analysis.idle)
    assert a.schemes == b.schemes and a.count.exact == b.count.exact
    assert (a.designers.valid, a.designers.rank) == (b.designers.valid, b.designers.rank)
    sets = [list(c) for c in a.schemes]
    mode = a.mode
    assert np.allclose(analyse_mobility(tree, q).transmissions(mode, sets),
                       analyse_mobility(moved, q_moved).transmissions(mode, sets), rtol=1e-8)


@pytest.mark.parametrize("name", ["paper", "dual-panda", "stewart"])
def test_a_limbs_trees_transmission_is_the_limbs_statics(name: str) -> None:
    """The tree's G_A = M R_A^-1 against the limbs' statics' platform map, another derivation."""
    mechanism = get_mechanism(name)
    q = mechanism.home_configuration
    schemes = enumerate_schemes(mechanism, q, per_limb=get_study_defaults(name).per_limb)
    chosen = schemes.candidates[:12]
    tree = limbs_tree(mechanism, platform_output=True)
    centres, rotations = mechanism.platform_poses(q[None])
    expected = [s.transmission[0] for s in scheme_statics(
        mechanism, chosen, q[None], centres[:, 0], rotations[:, 0], Payload())]
    got = analyse_mobility(tree, q).transmissions("all", [[j - 1 for j in s.joints]
                                                          for s in chosen])
    assert np.allclose(got, expected, rtol=1e-9, atol=1e-12)
    assert min(expected) > 0


def test_the_panda_ur5_example_closes_and_its_tree_counts_the_enumerations_schemes(
        tmp_path: Path) -> None:
    """Two different arms (7 + 6 joints) from the examples: a found home, mobility 7, and
    the tree's 4 + 3 schemes are the enumeration's."""
    assert main(["examples", str(tmp_path)]) == 0
    mechanism = at_found_home(load_mechanism(tmp_path / "panda_ur5.toml"))
    q = mechanism.home_configuration
    tree = limbs_tree(mechanism, platform_output=True)
    gaps = loop_gaps(tree, q)
    assert gaps.worst_mm < 1e-6 and gaps.worst_rad < 1e-9
    ranked = rank_tree_schemes(tree, q, mode="all", k=10, per_group=(4, 3))
    assert ranked.analysis.mobility == 7 and ranked.analysis.output_mobility == 6
    exhaustive = enumerate_schemes(mechanism, q, per_limb=(4, 3))
    assert rank_tree_schemes(tree, q, mode="all", k=1).count.exact == exhaustive.valid_count
    order = best_schemes(exhaustive.balanced, 10)  # as ``schemes --top`` lists them
    assert [tuple(j + 1 for j in b) for b in ranked.schemes] == [s.joints for s in order]


def test_the_trees_crossings_are_the_limbs_oriented_bases_ones() -> None:
    """Along the dual Panda's arc, 398 of its 993 schemes cross an actuation singularity between
    two points (the limbs' dynamics: a sign change of det B_A on the oriented null basis). The
    tree finds the same steps for every scheme, by Procrustes-aligned matroid rows."""
    from dualarm_opt.app.study import open_study
    from dualarm_opt.physics.dynamics import ChainDynamics, Motors
    from dualarm_opt.physics.statics import Payload
    from dualarm_opt.selection.tree_selection import path_actuation
    from dualarm_opt.solvers import make_limb_solvers
    from dualarm_opt.solvers.trajectory_ik import solve_trajectory

    study = open_study("dual-panda")
    mechanism = study.mechanism
    trajectory = study.trajectory("panda-arc")
    q = solve_trajectory(make_limb_solvers("exact", mechanism), trajectory).q
    schemes = list(enumerate_schemes(
        mechanism, mechanism.configuration(study.defaults.reference_configuration),
        per_limb=study.defaults.per_limb).balanced)
    limbs = ChainDynamics(mechanism).scheme_dynamics(schemes, q, trajectory.times_s, Payload(),
                                                     Motors())
    tree = limbs_tree(mechanism, platform_output=True)
    found = path_actuation(tree, q, [tuple(j - 1 for j in s.joints) for s in schemes], "all")
    expected = [tuple(d.singularity.crossings) for d in limbs]
    assert sum(bool(c) for c in expected) > 100  # the test has crossings to find
    assert list(found.crossings) == expected
