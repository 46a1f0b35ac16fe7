"""Mechanisms described by data: the paper robot three ways, URDF limbs, mechanism files."""

from __future__ import annotations

import json
from itertools import combinations
from pathlib import Path

import numpy as np
import pytest
import yourdfpy
from reference_model import stewart_closed_configuration

from dualarm_opt.cli import main
from dualarm_opt.exceptions import (
    InputFileError,
    InvalidParameterError,
    MechanismFileError,
    UnknownNameError,
)
from dualarm_opt.mechanism import (
    Limb,
    Mechanism,
    StudyDefaults,
    get_mechanism,
    get_study_defaults,
    load_mechanism,
    load_study_defaults,
)
from dualarm_opt.paper.published import paper_table2
from dualarm_opt.schemes import enumerate_schemes, mobility

DATA = Path(__file__).parents[1] / "dualarm_opt" / "data"


@pytest.fixture(scope="module")
def paper_file():
    return load_mechanism(DATA / "paper.toml")


def test_paper_mechanism_defaults(paper, reference) -> None:
    from dualarm_opt.paper.robot import paper_home_configuration

    home = paper_home_configuration(reference.parameters)
    np.testing.assert_allclose(paper.home_configuration, np.tile(home, 2))
    assert np.all(home > paper.limbs[0].lower_limits) and np.all(home < paper.limbs[0].upper_limits)
    assert paper.characteristic_length_mm == pytest.approx(reference.characteristic_length_mm)
    assert paper.limbs[0].same_chain(paper.limbs[1])


def test_twists_are_derivatives_of_the_tip_poses(paper, random_configurations) -> None:
    q, h = random_configurations[0], 1e-6
    twists = paper.twists(q)
    for j in range(paper.n_joints):
        limb = 0 if j < 7 else 1
        step = np.zeros(paper.n_joints)
        step[j] = h
        (p_plus, r_plus), (p_minus, r_minus) = paper.tip_poses(q + step), paper.tip_poses(q - step)
        d_r = (r_plus[limb] - r_minus[limb]) / (2 * h)
        omega_x = d_r @ paper.tip_poses(q)[1][limb].T
        omega = np.array([omega_x[2, 1], omega_x[0, 2], omega_x[1, 0]])
        p = paper.tip_poses(q)[0][limb]
        v = (p_plus[limb] - p_minus[limb]) / (2 * h) - np.cross(omega, p)
        np.testing.assert_allclose(twists[:3, j], omega, atol=1e-7)
        np.testing.assert_allclose(twists[3:, j], v, rtol=1e-6, atol=1e-4)
    # Mimic joints through the chain rule: the parallelograms are pure translations.
    assert np.abs(twists[:3, [1, 2, 3, 8, 9, 10]]).max() < 1e-12


def test_table_2_from_the_mechanism_and_from_its_file(paper, paper_file) -> None:
    q = paper.configuration("paper-initial")
    for mechanism, defaults in ((paper, get_study_defaults("paper")),
                                (paper_file, load_study_defaults(DATA / "paper.toml"))):
        result = enumerate_schemes(mechanism, q, per_limb=defaults.per_limb,
                                   min_score=defaults.min_score)
        assert result.valid_count == 152
        assert result.balanced == paper_table2()
        assert len(result.candidates) == 26
        assert mobility(mechanism) == 8


def test_file_paper_agrees_with_the_python_one(paper, paper_file, random_configurations) -> None:
    for q in random_configurations:
        np.testing.assert_allclose(paper_file.twists(q), paper.twists(q), atol=1e-9)
    centres = np.array([[3000.0, 400.0, 0.0], [2500.0, 900.0, 1000.0]])
    rotations = np.stack([np.eye(3), np.eye(3)])
    for a, b in zip(paper_file.tool_targets(centres, rotations),
                    paper.tool_targets(centres, rotations), strict=True):
        np.testing.assert_allclose(a, b, atol=1e-9)
    np.testing.assert_allclose(paper_file.home_configuration, paper.home_configuration)
    np.testing.assert_allclose(paper_file.lower_limits, paper.lower_limits)
    assert paper_file.joint_scores == paper.joint_scores
    file_defaults = load_study_defaults(DATA / "paper.toml")
    assert (file_defaults.per_limb, file_defaults.min_score) == (4, 44)
    assert (file_defaults.trajectory, file_defaults.reference_configuration) == (None, "home")


def test_urdf_limb_against_yourdfpy_forward_kinematics(paper_file, random_configurations) -> None:
    """Independent reference: yourdfpy's own scene graph (mimic joints included) in metres."""
    urdf = yourdfpy.URDF.load(str(DATA / "paper_arm.urdf"), load_meshes=False)
    limb = paper_file.limbs[0]
    for q in random_configurations:
        urdf.update_cfg({j.name: v for j, v in zip(limb.independent_joints, q[:7], strict=True)})
        reference = urdf.get_transform("grasp_link", "base_link")
        positions, rotations = paper_file.tip_poses(q)
        np.testing.assert_allclose(positions[0] - limb.base[:3, 3], reference[:3, 3] * 1000,
                                   atol=1e-9)
        np.testing.assert_allclose(rotations[0], reference[:3, :3], atol=1e-12)


def test_configuration_file_by_limb(tmp_path, paper) -> None:
    q = paper.configuration("paper-initial")
    path = tmp_path / "q.json"
    path.write_text(json.dumps({"limbs": {"arm2": q[7:].tolist(), "arm1": q[:7].tolist()}}))
    np.testing.assert_array_equal(paper.load_configuration(path), q)
    path.write_text(json.dumps({"limbs": {"arm1": q[:7].tolist()}}))
    with pytest.raises(InputFileError, match="exactly the limbs arm1, arm2"):
        paper.load_configuration(path)


def test_schemes_cli_on_a_mechanism_file(capsys, tmp_path, paper_file) -> None:
    from dualarm_opt.paper.trajectories import paper_trajectory
    from dualarm_opt.solvers import make_limb_solvers, solve_trajectory

    code = main(["schemes", "--mechanism", str(DATA / "paper.toml"), "--configuration", "home"])
    err = capsys.readouterr().err  # the file's home is the paper's initial pose: open
    assert code == 2 and "does not close the loop" in err
    start = solve_trajectory(make_limb_solvers("ipopt", paper_file), paper_trajectory("z0"))
    path = tmp_path / "start.json"
    path.write_text(json.dumps({"q": start.q[0].tolist()}))  # a pose that closes
    code = main(["schemes", "--mechanism", str(DATA / "paper.toml"), "--configuration",
                 str(path), "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["mechanism"] == "paper"
    first = data["balanced"][0]
    assert sum(len(v) for v in first["by_limb"].values()) == 8
    assert set(first["by_limb"]) == {"arm1", "arm2"}


ARM_URDF = (DATA / "paper_arm.urdf").read_text()
LIMB = """
[[limbs]]
name = "{name}"
urdf = "{urdf}"
base_link = "base_link"
tip_link = "{tip}"
base_xyz = [0.0, {y}, 0.0]
"""


def write_mechanism(tmp_path: Path, *, urdf: str = ARM_URDF, tip: str = "grasp_link",
                    extra: str = "", head: str = 'name = "m"\n') -> Path:
    (tmp_path / "arm.urdf").write_text(urdf)
    limbs = "".join(LIMB.format(name=n, urdf="arm.urdf", tip=tip, y=y)
                    for n, y in (("a", 0.25), ("b", -0.25)))
    path = tmp_path / "m.toml"
    path.write_text(head + limbs + extra)
    return path


BAD_FILES = [
    ("toml", {"head": 'name = "m\n'}, "not valid TOML"),
    ("missing-name", {"head": ""}, "name is missing"),
    ("unknown-key", {"extra": "colour = 1\n"}, "unknown key 'colour'"),
    ("unknown-link", {"tip": "hand"}, "tip_link 'hand' is not a link"),
    ("no-path", {"urdf": ARM_URDF.replace('<link name="base_link"/>',
                                          '<link name="base_link"/><link name="island"/>'),
                 "tip": "island"}, "no chain of joints"),
    ("not-urdf", {"urdf": "<robot"}, "not a well-formed XML file"),
    ("floating", {"urdf": ARM_URDF.replace('name="t7" type="revolute"',
                                           'name="t7" type="floating"')}, "type 'floating'"),
    ("mimic-unknown", {"urdf": ARM_URDF.replace('<mimic joint="t3"', '<mimic joint="t9"')},
     "mimics 't9'"),
    ("too-few-joints", {"tip": "link_t5"}, "at least 6"),
    ("selection", {"extra": '[selection]\nper_limb = "4"\n'}, "selection.per_limb"),
]


@pytest.mark.parametrize(("kwargs", "words"), [c[1:] for c in BAD_FILES],
                         ids=[c[0] for c in BAD_FILES])
def test_bad_mechanism_files_are_one_clear_line(capsys, tmp_path, kwargs, words) -> None:
    path = write_mechanism(tmp_path, **kwargs)
    with pytest.raises(MechanismFileError, match=words.replace("(", r"\(")) as info:
        load_mechanism(path)
    assert "\n" not in str(info.value) and str(path.parent) in str(info.value)
    code = main(["schemes", "--mechanism", str(path)])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and words in err


def test_bad_numbers_in_a_mechanism_file(tmp_path) -> None:
    path = write_mechanism(tmp_path)
    path.write_text(path.read_text().replace("base_xyz = [0.0, 0.25, 0.0]",
                                             'base_xyz = [0.0, "x", 0.0]'))
    with pytest.raises(MechanismFileError, match=r"limbs\[0\].base_xyz must be a list of 3"):
        load_mechanism(path)


def test_scores_in_a_mechanism_file_must_be_integers(tmp_path) -> None:
    path = write_mechanism(tmp_path)
    text = path.read_text()
    for scores in ("[10, 8, 6, 4, 2, 2, 2.5]", "[10, 8, 6, 4, 2, 2, nan]", '"high"'):
        path.write_text(text.replace("base_xyz = [0.0, 0.25, 0.0]",
                                     f"base_xyz = [0.0, 0.25, 0.0]\nscores = {scores}"))
        with pytest.raises(MechanismFileError, match=r"limbs\[0\]\.scores must be a list of "
                                                     "integers, one per independent joint"):
            load_mechanism(path)
    path.write_text(text.replace("base_xyz = [0.0, 0.25, 0.0]",
                                 "base_xyz = [0.0, 0.25, 0.0]\nscores = [1, 2, 3, 4, 5, 6, 7]"))
    assert load_mechanism(path).joint_scores[:7] == (1, 2, 3, 4, 5, 6, 7)


def test_unknown_mechanism_and_too_few_limbs(paper) -> None:
    with pytest.raises(UnknownNameError, match=r"unknown mechanism 'nope'; available: FILE\.toml"):
        get_mechanism("nope")
    with pytest.raises(InvalidParameterError, match="at least two limbs"):
        Mechanism("one", paper.limbs[:1])


def test_every_joint_says_its_unit() -> None:
    """rad for a revolute joint, mm for a prismatic one: per limb, per mechanism, per model."""
    from dualarm_opt.mechanism.limb_model import LimbModel

    stewart = get_mechanism("stewart")
    leg = ("rad", "rad", "mm", "rad", "rad", "rad")
    assert stewart.limbs[0].joint_units == leg == LimbModel(stewart, 0).joint_units
    assert stewart.joint_units == leg * 6
    assert [u == "mm" for u in stewart.joint_units] == stewart.prismatic.tolist()
    assert get_mechanism("paper").joint_units == ("rad",) * 14


def test_stewart_platform_mobility_and_its_known_scheme() -> None:
    from scipy.spatial.transform import Rotation

    stewart = get_mechanism("stewart")
    assert (stewart.n_joints, len(stewart.limbs), mobility(stewart)) == (36, 6, 6)
    legs = tuple(range(3, 37, 6))  # the six prismatic joints, 1-based
    rotation = Rotation.from_rotvec([0.1, -0.15, 0.2]).as_matrix()
    centre = np.array([40.0, -30.0, 620.0])
    q = stewart_closed_configuration(stewart, centre, rotation)
    targets_p, targets_r = stewart.tool_targets(centre[None], rotation[None])
    positions, rotations = stewart.tip_poses(q)
    np.testing.assert_allclose(positions, targets_p[0], atol=1e-9)  # the chain is closed
    np.testing.assert_allclose(rotations, targets_r[0], atol=1e-12)
    assert mobility(stewart, q) == 6
    for configuration in (stewart.home_configuration, q):
        result = enumerate_schemes(stewart, configuration)
        assert result.balanced_only and result.n_subsets == 6**6
        scheme = next(s for s in result.balanced if s.joints == legs)
        assert result.conditioning[scheme] > 1e-6


def test_dual_panda_home_holds_the_box_and_has_mobility_8() -> None:
    from dualarm_opt.mechanism.builtins.dual_panda import HOME_PLATFORM_MM

    panda = get_mechanism("dual-panda")
    assert (panda.n_joints, mobility(panda)) == (14, 8)
    targets_p, targets_r = panda.tool_targets(HOME_PLATFORM_MM[None], np.eye(3)[None])
    positions, rotations = panda.tip_poses(panda.home_configuration)
    np.testing.assert_allclose(positions, targets_p[0], atol=1e-6)  # mm
    np.testing.assert_allclose(rotations, targets_r[0], atol=1e-9)
    assert np.linalg.norm(positions[0] - positions[1]) == pytest.approx(400.0, abs=1e-6)
    result = enumerate_schemes(panda, panda.home_configuration)
    assert not result.balanced_only and result.n_subsets == 3003
    assert all(sum(1 for j in s.joints if j <= 7) == 4 for s in result.balanced)
    assert 0 < len(result.balanced) <= result.valid_count <= 3003


def test_panda_urdf_against_yourdfpy() -> None:
    panda = get_mechanism("dual-panda")
    urdf = yourdfpy.URDF.load(str(DATA / "panda_arm.urdf"), load_meshes=False)
    limb = panda.limbs[0]
    rng = np.random.default_rng(3)
    for q in rng.uniform(panda.lower_limits, panda.upper_limits, (5, 14)):
        urdf.update_cfg({j.name: v for j, v in zip(limb.independent_joints, q[:7], strict=True)})
        reference = limb.base @ np.diag([1000.0, 1000.0, 1000.0, 1.0]) @ urdf.get_transform(
            "panda_link8", "panda_link0") @ np.diag([1e-3, 1e-3, 1e-3, 1.0])
        positions, rotations = panda.tip_poses(q)
        np.testing.assert_allclose(positions[0], reference[:3, 3], atol=1e-9)
        np.testing.assert_allclose(rotations[0], reference[:3, :3], atol=1e-12)


def test_ipopt_on_the_paper_mechanism_follows_the_closed_form_paths(reference, paper,
                                                                    paper_file) -> None:
    """The chain-of-transforms arms (Python and URDF) against IPOPT on the closed-form arm."""
    from dualarm_opt import make_solver, paper_trajectory, solve_trajectory
    from dualarm_opt.solvers import LimbSolvers, make_limb_solvers

    closed_form = make_solver("ipopt", reference)
    for mechanism in (paper, paper_file):
        solvers = make_limb_solvers("ipopt", mechanism)
        for traj in ("z0", "z1000"):
            trajectory = paper_trajectory(traj)
            closed = solve_trajectory(LimbSolvers(paper, (closed_form, closed_form)),
                                      trajectory)
            limbs = solve_trajectory(solvers, trajectory)
            np.testing.assert_allclose(limbs.q, closed.q, atol=1e-10)
            assert limbs.all_success and limbs.closure_gap_mm.max() < 1e-9


def test_ik_along_the_built_in_trajectories(capsys) -> None:
    from scipy.spatial.transform import Rotation

    from dualarm_opt.solvers import make_limb_solvers, solve_trajectory
    from dualarm_opt.trajectory import get_trajectory

    panda = get_mechanism("dual-panda")
    result = solve_trajectory(make_limb_solvers("ipopt", panda),
                              get_trajectory(get_study_defaults("dual-panda").trajectory))
    assert result.all_success and result.closure_gap_mm.max() < 1e-9
    assert np.all(result.q >= panda.lower_limits)
    assert np.all(result.q <= panda.upper_limits)
    stewart = get_mechanism("stewart")
    lift = get_trajectory(get_study_defaults("stewart").trajectory)
    result = solve_trajectory(make_limb_solvers("ipopt", stewart), lift)
    # The QP tracker caps prismatic steps in mm (max_step_mm), not in rad.
    tracked = solve_trajectory(make_limb_solvers("qp", stewart), lift)
    assert result.all_success and tracked.all_success
    for i in (0, 10, 20):  # each 6-joint limb has one solution near home: the closed form's
        rotation = Rotation.from_matrix(lift.rotations[i]).as_matrix()
        expected = stewart_closed_configuration(stewart, lift.centres_mm[i], rotation)
        np.testing.assert_allclose(result.q[i], expected, atol=1e-8)
        np.testing.assert_allclose(tracked.q[i], expected, atol=1e-8)
    code = main(["ik", "--mechanism", "dual-panda", "--json"])
    summary = json.loads(capsys.readouterr().out)
    assert code == 0 and summary["all_success"] and summary["trajectory"] == "panda-arc"


def test_limb_solvers_must_match_the_mechanism(paper) -> None:
    from dualarm_opt import make_solver, paper_trajectory, solve_trajectory
    from dualarm_opt.solvers import LimbSolvers, make_limb_solvers

    panda_solvers = make_limb_solvers("ipopt", get_mechanism("dual-panda"))
    with pytest.raises(InvalidParameterError, match="one per limb"):
        LimbSolvers(paper, panda_solvers.solvers[:1])
    with pytest.raises(InvalidParameterError, match="make_limb_solvers"):
        solve_trajectory(panda_solvers.solvers[0], paper_trajectory("z0"))  # type: ignore[arg-type]
    built = make_limb_solvers("ipopt", paper)
    assert built.solvers[0] is built.solvers[1]  # the two arms share one chain and one solver
    assert [limbs for _, limbs in built.groups()] == [[0, 1]]
    assert len({id(s) for s in panda_solvers.solvers}) == 1  # the Pandas share one too
    stewart = make_limb_solvers("qp", get_mechanism("stewart"))
    assert len({id(s) for s in stewart.solvers}) == 6  # six leg geometries
    pso = make_solver("pso", built.solvers[0].limb, n_particles=20, iterations=5)
    p, r = paper.limb_targets(np.array([[3000.0, 400.0, 0.0]]), np.eye(3)[None])
    assert pso.solve(p[0, 0], r[0, 0], paper.limbs[0].home).q.shape == (7,)


def test_selection_on_a_mechanism_does_not_depend_on_the_workers() -> None:
    from dualarm_opt import check_schemes_along, from_poses, select_scheme
    from dualarm_opt.trajectory import get_trajectory

    panda = get_mechanism("dual-panda")
    short = from_poses(get_trajectory("panda-arc").centres_mm[:8], name="short")
    serial = select_scheme(panda, short, solvers=("ipopt", "qp"), workers=1)
    pooled = select_scheme(panda, short, solvers=("ipopt", "qp"), workers=2)
    assert len(serial.candidates) == len(enumerate_schemes(
        panda, panda.home_configuration).candidates)
    for name in ("ipopt", "qp"):
        np.testing.assert_array_equal(serial.selections[name].ik.q,
                                      pooled.selections[name].ik.q)
        assert serial.selections[name].best == pooled.selections[name].best
    checks = check_schemes_along(panda, serial.candidates[:5], serial.selections["ipopt"].ik.q)
    for check in checks:
        per_point = [enumerate_schemes(panda, q).conditioning[check.scheme]
                     for q in serial.selections["ipopt"].ik.q]
        assert check.worst_conditioning == pytest.approx(min(per_point), rel=1e-9)


def test_joint_origins_snap_rounding_noise_to_exact_zeros_and_ones() -> None:
    from scipy.spatial.transform import Rotation

    from dualarm_opt.mechanism import Joint
    from dualarm_opt.mechanism.joint import transform_from

    noisy = Rotation.from_euler("xyz", [np.pi / 2, 0.0, np.pi]).as_matrix()
    assert 0 < np.abs(noisy[np.abs(noisy) < 0.5]).max() < 1e-15  # URDF rpy gives 6e-17, not 0
    joint = Joint("j", "revolute", transform_from(np.array([1.0, 2.0, 3.0]), noisy),
                  np.array([0.0, 0.0, 1.0]), -1.0, 1.0)
    rotation = joint.origin[:3, :3]
    assert set(np.unique(rotation).tolist()) <= {-1.0, 0.0, 1.0}
    np.testing.assert_allclose(rotation, noisy, atol=1e-15)
    np.testing.assert_array_equal(joint.origin[:3, 3], [1.0, 2.0, 3.0])


@pytest.mark.parametrize("name", ["paper", "dual-panda", "stewart"])
def test_frame_jacobian_equals_the_derivative_of_the_tip_pose(name) -> None:
    import casadi as ca

    from dualarm_opt.kinematics import angular_jacobian
    from dualarm_opt.mechanism.limb_model import LimbModel

    mechanism = get_mechanism(name)
    rng = np.random.default_rng(8)
    for index, limb in enumerate(mechanism.limbs[:2]):
        model = LimbModel(mechanism, index)
        q = ca.SX.sym("q", model.n_joints)
        p, r = limb.tip_pose(q, in_world=False)
        derived = ca.Function("derived", [q], [ca.jacobian(p, q), angular_jacobian(r, q)])
        for x in rng.uniform(model.lower_limits, model.upper_limits, (10, q.numel())):
            for ours, reference in zip(model.jacobian_function(x), derived(x), strict=True):
                np.testing.assert_allclose(np.asarray(ours), np.asarray(reference), atol=1e-9)


PANDA_URDF = (DATA / "panda_arm.urdf").read_text()
PANDA_TOML = (DATA / "dual_panda.toml").read_text()


def write_panda(tmp_path: Path, urdf: str = PANDA_URDF, toml: str = PANDA_TOML) -> Path:
    """The dual Panda's mechanism file and a (modified) copy of its URDF in ``tmp_path``."""
    (tmp_path / "panda_arm.urdf").write_text(urdf)
    path = tmp_path / "dual_panda.toml"
    path.write_text(toml)
    return path


def extra_joint(name: str, parent: str, child: str) -> str:
    """A Panda URDF with one more fixed joint from ``parent`` to ``child``."""
    joint = (f'  <joint name="{name}" type="fixed"><parent link="{parent}"/>'
             f'<child link="{child}"/></joint>\n')
    return PANDA_URDF.replace("</robot>", joint + "</robot>")


def assert_one_line_file_error(capsys, path: Path, *words: str) -> str:
    """Loading ``path`` raises one line naming the URDF file and ``words``; the CLI exits 2."""
    with pytest.raises(MechanismFileError) as info:
        load_mechanism(path)
    message = str(info.value)
    assert "\n" not in message and str(path.parent / "panda_arm.urdf") in message
    for word in words:
        assert word in message
    assert main(["schemes", "--mechanism", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err
    return message


NOT_A_TREE = [
    # The chain's own tip back to its base: today's report (issue 19), once accepted as valid.
    ("tip-to-base", extra_joint("loop_back", "panda_link8", "panda_link0"),
     ("'loop_back'", "loop of 9 joints", "must form a tree")),
    # A second way into link 3 (from link 5): a loop through links 3, 4, 5.
    ("inner-loop", extra_joint("shortcut", "panda_link5", "panda_link3"),
     ("'shortcut'", "second parent joint", "'panda_joint3'", "must form a tree")),
    ("self-loop", extra_joint("self", "panda_link8", "panda_link8"),
     ("'self'", "second parent joint", "'panda_joint8'")),
    ("unknown-link", extra_joint("dangling", "panda_link8", "hand"),
     ("'dangling'", "child link 'hand' is not a link")),
    ("link-twice", PANDA_URDF.replace('<link name="panda_link3">',
                                      '<link name="panda_link3"/><link name="panda_link3">'),
     ("link 'panda_link3' is defined twice",)),
    ("joint-twice", PANDA_URDF.replace('name="panda_joint3"', 'name="panda_joint2"'),
     ("joint 'panda_joint2' is defined twice",)),
]


@pytest.mark.parametrize(("urdf", "words"), [c[1:] for c in NOT_A_TREE],
                         ids=[c[0] for c in NOT_A_TREE])
def test_a_urdf_whose_links_do_not_form_a_tree_is_refused(capsys, tmp_path, urdf, words) -> None:
    assert_one_line_file_error(capsys, write_panda(tmp_path, urdf), *words)


def test_a_loop_of_joints_without_a_second_parent_is_found() -> None:
    """A loop where no link has two parents: every link of the loop has exactly one parent."""
    import types

    from dualarm_opt.mechanism.urdf import _check_tree

    def joint(name: str, parent: str, child: str) -> types.SimpleNamespace:
        return types.SimpleNamespace(name=name, parent=parent, child=child)

    links = [types.SimpleNamespace(name=n) for n in ("root", "a", "b", "c")]
    robot = types.SimpleNamespace(robot=types.SimpleNamespace(
        links=links, joints=[joint("j1", "root", "a"), joint("j2", "c", "b"),
                             joint("j3", "b", "c")]))
    with pytest.raises(MechanismFileError, match=r"f\.urdf: joint 'j3' \(parent 'b', child 'c'\) "
                                                 r"closes a loop of 2 joints"):
        _check_tree(robot, Path("f.urdf"))
    robot.robot.joints[1:] = [joint("j2", "a", "b"), joint("j3", "b", "c")]
    assert set(_check_tree(robot, Path("f.urdf"))) == {"a", "b", "c"}  # a tree: accepted


JOINT5 = '<joint name="panda_joint5" type="revolute">'


def panda_with(element: str) -> str:
    """A Panda URDF with ``element`` added to panda_joint5."""
    assert PANDA_URDF.count(JOINT5) == 1
    return PANDA_URDF.replace(JOINT5, JOINT5 + element)


ONE_CHAIN = "a mimic joint must follow another, independent (not fixed, not mimic) joint of the "
UNHELPFUL = [
    # Malformed XML: yourdfpy's fallback said "Invalid input object: NoneType", or its recover
    # mode read the joints before the error and the limb lacked its tip.
    ("unclosed-tag", PANDA_URDF.replace('<link name="panda_link8"/>', '<link name="panda_link8">'),
     ("not a well-formed XML file (mismatched tag: line", "<robot name=...> root element")),
    ("not-xml", "hello", ("not a well-formed XML file",)),
    ("cut-short", PANDA_URDF[: len(PANDA_URDF) // 2], ("not a well-formed XML file",)),
    ("root", '<?xml version="1.0"?><arm name="a"/>', ("root element is <arm name=...>",)),
    # Mimics that were reported as a wrong `home` length in the mechanism file.
    ("mimic-self", panda_with('<mimic joint="panda_joint5"/>'),
     ("joint 'panda_joint5' mimics itself", ONE_CHAIN)),
    ("mimic-missing", panda_with('<mimic joint="panda_joint9"/>'),
     ("joint 'panda_joint5' mimics 'panda_joint9', which is not a joint of this URDF", ONE_CHAIN)),
    ("mimic-fixed", panda_with('<mimic joint="panda_joint8"/>'),
     ("mimics 'panda_joint8', which is a fixed joint", ONE_CHAIN)),
    ("mimic-of-mimic", panda_with('<mimic joint="panda_joint4"/>').replace(
        '<joint name="panda_joint4" type="revolute">',
        '<joint name="panda_joint4" type="revolute"><mimic joint="panda_joint3"/>'),
     ("mimics 'panda_joint4', which is itself a mimic joint",)),
    ("mimic-no-master", panda_with("<mimic/>"),
     ("joint 'panda_joint5': <mimic> needs a joint attribute",)),
    # Numbers that are not finite: "limb 1 twists contains NaN", without file or joint.
    ("multiplier-nan", panda_with('<mimic joint="panda_joint4" multiplier="nan"/>'),
     ("joint 'panda_joint5': <mimic multiplier='nan'> must be a finite number",)),
    ("multiplier-inf", panda_with('<mimic joint="panda_joint4" multiplier="-inf"/>'),
     ("joint 'panda_joint5': <mimic multiplier='-inf'> must be a finite number",)),
    ("offset-nan", panda_with('<mimic joint="panda_joint4" offset="NaN"/>'),
     ("joint 'panda_joint5': <mimic offset='NaN'> must be a finite number",)),
    ("multiplier-text", panda_with('<mimic joint="panda_joint4" multiplier="two"/>'),
     ("<mimic multiplier='two'> must be a finite number",)),
    ("origin-inf", PANDA_URDF.replace('xyz="0 0 0.333"', 'xyz="0 inf 0.333"'),
     ("joint 'panda_joint1': <origin xyz='0 inf 0.333'> must be 3 finite numbers",)),
    ("axis-short", PANDA_URDF.replace('<axis xyz="0 0 1"/>', '<axis xyz="0 1"/>', 1),
     ("joint 'panda_joint1': <axis xyz='0 1'> must be 3 finite numbers",)),
]


@pytest.mark.parametrize(("urdf", "words"), [c[1:] for c in UNHELPFUL],
                         ids=[c[0] for c in UNHELPFUL])
def test_bad_urdf_content_names_the_joint_and_what_is_allowed(capsys, tmp_path, urdf,
                                                              words) -> None:
    message = assert_one_line_file_error(capsys, write_panda(tmp_path, urdf), *words)
    assert "home" not in message and "twists" not in message


def test_mimic_multiplier_and_offset_must_be_finite_in_python_too() -> None:
    from dualarm_opt.mechanism import Joint
    from dualarm_opt.mechanism.joint import Mimic

    for mimic, label in ((Mimic("a", np.nan), "multiplier"), (Mimic("a", 1.0, np.inf), "offset"),
                         (Mimic("a", True), "multiplier")):
        with pytest.raises(InvalidParameterError, match=f"joint 'b': mimic {label} must be a "
                                                        "finite number"):
            Joint("b", "revolute", np.eye(4), np.array([0.0, 0.0, 1.0]), mimic=mimic)


def write_chain(tmp_path: Path, n: int, limbs: int = 2) -> Path:
    """A mechanism file of ``limbs`` limbs, each a chain of ``n`` revolute joints (one URDF)."""
    axes = ("0 0 1", "0 1 0", "1 0 0")
    links = "".join(f'<link name="l{i}"/>' for i in range(n + 1))
    joints = "".join(
        f'<joint name="j{i + 1}" type="revolute"><parent link="l{i}"/><child link="l{i + 1}"/>'
        f'<origin xyz="0 0 0.05"/><axis xyz="{axes[i % 3]}"/><limit lower="-1" upper="1"/>'
        "</joint>\n" for i in range(n))
    (tmp_path / "chain.urdf").write_text(f'<robot name="chain">{links}\n{joints}</robot>\n')
    tables = "".join(f'[[limbs]]\nname = "limb{k}"\nurdf = "chain.urdf"\nbase_link = "l0"\n'
                     f'tip_link = "l{n}"\nbase_xyz = [0.0, {0.3 * k}, 0.0]\n'
                     f'grasp_xyz = [0.0, {0.3 * k}, 0.0]\n'  # the homes hold one platform
                     for k in range(limbs))
    path = tmp_path / "chain.toml"
    path.write_text(f'name = "chain{n}"\n{tables}')
    return path


def test_a_runaway_limb_is_refused_before_any_symbolic_work(capsys, tmp_path, monkeypatch,
                                                            paper) -> None:
    """Issue 19: a limb of 9,999 joints used 24 GB and was killed; now one line, at once.

    The bound sits between the limbs there are and the runaway: the paper's
    arms and a chain of ``MAX_LIMB_JOINTS`` load, one joint more is refused.
    """
    from dualarm_opt.mechanism.limb import MAX_LIMB_JOINTS

    assert max(paper.limb_sizes) <= MAX_LIMB_JOINTS < 9999
    big = MAX_LIMB_JOINTS + 1

    def no_symbolic_work(self: Mechanism) -> None:
        raise AssertionError("the CasADi functions were built")

    for n in (9999, big):
        path = write_chain(tmp_path, n)
        with monkeypatch.context() as patch:
            patch.setattr(Mechanism, "_build", no_symbolic_work)
            with pytest.raises(MechanismFileError) as info:
                load_mechanism(path)
        message = str(info.value)
        assert message == (f"{tmp_path / 'chain.urdf'}: the chain from 'l0' to 'l{n}' has {n} "
                           f"joints (joint 'j{big}' is number {big} from the base); a limb may "
                           f"have at most {MAX_LIMB_JOINTS} (MAX_LIMB_JOINTS)")
        assert main(["schemes", "--mechanism", str(path)]) == 2
        assert capsys.readouterr().err.count("\n") == 1
    mechanism = load_mechanism(write_chain(tmp_path, MAX_LIMB_JOINTS))  # the largest accepted
    # Two limbs of n joints holding one platform: 2 n - 6 degrees of freedom.
    assert mechanism.limb_sizes == (MAX_LIMB_JOINTS,) * 2
    assert mobility(mechanism) == 2 * MAX_LIMB_JOINTS - 6
    with pytest.raises(InvalidParameterError, match=f"limb 'long' has {big} joints; a limb may "
                                                    f"have at most {MAX_LIMB_JOINTS} "
                                                    r"\(MAX_LIMB_JOINTS\)"):
        Limb("long", mechanism.limbs[0].joints + mechanism.limbs[0].joints[:1],
             np.eye(4), np.eye(4))


def test_enumerating_too_many_passive_sets_is_refused_at_once(capsys, tmp_path,
                                                              monkeypatch) -> None:
    """Two limbs of 30 joints: 16.5 million balanced sets took 12 GB and no result in 90 s."""
    import dualarm_opt.schemes.enumeration as enumeration

    def no_sets(*args: object) -> None:
        raise AssertionError("the passive sets were built")

    monkeypatch.setattr(enumeration, "_balanced_passive_sets", no_sets)
    monkeypatch.setattr(enumeration, "_passive_sets", no_sets)
    path = write_chain(tmp_path, 30)
    mechanism = load_mechanism(path)  # loading is fine: 0.5 s
    assert mobility(mechanism) == 54
    expected = ("mechanism 'chain30': its schemes need 16,483,600 passive sets to be examined "
                "(the balanced ones, C(30, 3) x C(30, 3), for limbs of 30, 30 independent joints "
                "and 27 actuators each); an enumeration examines at most 2,000,000 "
                "(MAX_PASSIVE_SETS): use limbs with fewer independent joints")
    with pytest.raises(InvalidParameterError) as info:
        enumerate_schemes(mechanism, mechanism.home_configuration)
    assert str(info.value) == expected
    # The command line ranks the best by matroid intersection instead, building no set.
    assert main(["schemes", "--mechanism", str(path), "--top", "2"]) == 0
    out = capsys.readouterr().out
    assert "too many sets to enumerate (16,483,600 balanced sets" in out
    assert "found by matroid intersection" in out


def test_too_many_limbs_are_refused_before_reading_their_urdf(tmp_path, paper) -> None:
    from dualarm_opt.mechanism.mechanism import MAX_LIMBS

    tables = "".join(f'[[limbs]]\nname = "l{k}"\nurdf = "missing.urdf"\nbase_link = "a"\n'
                     'tip_link = "b"\n' for k in range(MAX_LIMBS + 1))
    path = tmp_path / "many.toml"
    path.write_text(f'name = "many"\n{tables}')
    with pytest.raises(MechanismFileError, match=r"many\.toml: \[\[limbs\]\] needs at least two "
                                                 r"limb tables and at most 16 \(MAX_LIMBS\), "
                                                 "got 17"):
        load_mechanism(path)
    with pytest.raises(InvalidParameterError, match=r"at most 16 \(MAX_LIMBS\), got 17"):
        Mechanism("many", paper.limbs[:1] * 17)


@pytest.fixture(scope="module")
def stewart_home():
    stewart = get_mechanism("stewart")
    return stewart, enumerate_schemes(stewart, stewart.home_configuration)


def test_stewart_conditioning_is_on_the_paper_robots_scale(paper, stewart_home) -> None:
    """Issue 19: its prismatic columns were divided by L, its blocks 2-5 not at all.

    Measured at home: balanced values 4.3e-7 to 5.9e-2, median 9.8e-3, the legs 2.8e-2
    (before: 1.0e-8 to 9.6e-5, median 1.4e-7, the legs 9.6e-5); the paper robot's balanced
    schemes at its home configuration lie between 6.1e-3 and 0.118.
    """
    from dualarm_opt.schemes import scheme_for

    stewart, result = stewart_home
    values = np.array([result.conditioning[s] for s in result.balanced])
    home = enumerate_schemes(paper, paper.home_configuration)
    reference = np.array([home.conditioning[s] for s in home.balanced])
    assert reference.min() < np.median(values) < reference.max()
    assert reference.min() < values.max() < reference.max()
    legs = scheme_for(stewart, [6 * k + 3 for k in range(6)])
    assert reference.min() < result.conditioning[legs] < reference.max()


def test_stewart_conditioning_does_not_depend_on_the_unit_of_length(stewart_home) -> None:
    from dualarm_opt.mechanism import stewart_mechanism

    stewart, result = stewart_home
    big = stewart_mechanism(500e3, 300e3, 600e3)  # every length times 1000
    assert big.characteristic_length_mm == pytest.approx(1000 * stewart.characteristic_length_mm)
    scaled = enumerate_schemes(big, big.home_configuration)
    assert scaled.valid == result.valid and scaled.balanced == result.balanced
    np.testing.assert_allclose([scaled.conditioning[s] for s in scaled.valid],
                               [result.conditioning[s] for s in result.valid], rtol=1e-8)


def test_stewart_rank_decisions_agree_with_a_scale_free_test(stewart_home) -> None:
    """Which balanced sets are valid, checked without the characteristic length.

    Scaling a column of a block does not change whether it is singular, so each raw
    passive block (mm and rad mixed) with its columns scaled to unit norm is singular
    exactly when the enumeration says so. At home the platform's symmetry makes 1,788
    sets exactly singular (ratio below 1e-14) and leaves every other one above 1e-10.
    The enumeration finds 44,868 valid sets; before issue 19 it found 43,389: with mixed
    units 1,479 regular sets fell below the threshold.
    """
    from itertools import product

    from dualarm_opt.mechanism.closure import loop_closure

    stewart, result = stewart_home
    twists = stewart.twists(stewart.home_configuration)
    k = loop_closure([twists[:, cols] for cols in stewart.limb_slices])
    per_limb = [list(combinations(range(6 * i, 6 * i + 6), 5)) for i in range(6)]
    passive = np.array([sum(choice, ()) for choice in product(*per_limb)])
    ratios = []
    for start in range(0, len(passive), 4096):
        blocks = np.moveaxis(k[:, passive[start : start + 4096]], 1, 0)
        blocks = blocks / np.linalg.norm(blocks, axis=1, keepdims=True)
        s = np.linalg.svd(blocks, compute_uv=False)
        ratios.append(s[:, -1] / s[:, 0])
    ratio = np.concatenate(ratios)
    assert not np.any((ratio > 1e-14) & (ratio < 1e-10))  # a clear gap
    every = set(range(1, 37))
    regular = {tuple(sorted(every - {p + 1 for p in sets})) for sets in passive[ratio > 1e-12]}
    assert {s.joints for s in result.valid} == regular
    assert result.valid_count == len(regular) == 44_868


def test_a_copy_with_other_limbs_keeps_every_other_datum_and_pickles(paper) -> None:
    import pickle

    copy = paper.with_limbs(paper.limbs)
    np.testing.assert_array_equal(copy.configuration("paper-initial"),
                                  paper.configuration("paper-initial"))
    again = pickle.loads(pickle.dumps(copy))
    assert set(again.configurations) == {"home", "paper-initial"}
    assert (again.platform_home, again.limb_homes_given) == (None, True)


def test_study_defaults_are_stated_beside_the_mechanism_not_in_it(tmp_path) -> None:
    """A built-in's come with its entry, a file's from its [selection]; a bad one is named."""
    from dualarm_opt.paper.robot import PAPER_DEFAULTS

    assert get_study_defaults("paper") == PAPER_DEFAULTS == StudyDefaults(
        per_limb=4, min_score=44, trajectory="z0", reference_configuration="paper-initial",
        solvers=("analytic",))
    assert get_study_defaults("stewart") == StudyDefaults(per_limb=1, trajectory="stewart-lift")
    assert get_study_defaults("dual-panda") == StudyDefaults(trajectory="panda-arc")
    assert get_study_defaults(DATA / "dual_panda.toml") == StudyDefaults()  # the file alone
    assert StudyDefaults(per_limb=[4, 3]).per_limb == (4, 3)
    assert not hasattr(get_mechanism("paper"), "per_limb")
    with pytest.raises(UnknownNameError, match="unknown mechanism 'nowhere'"):
        get_study_defaults("nowhere")
    for bad in ({"per_limb": "4"}, {"min_score": 4.5}, {"solvers": "analytic"},
                {"trajectory": 3}, {"reference_configuration": None}):
        with pytest.raises(InvalidParameterError, match=next(iter(bad))):
            StudyDefaults(**bad)
