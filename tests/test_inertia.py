"""The mass model of a mechanism: link inertials, read from URDF or stated by the built-ins."""

from __future__ import annotations

import pickle
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dualarm_opt.cli import main
from dualarm_opt.exceptions import InvalidParameterError, MechanismFileError
from dualarm_opt.home import with_home
from dualarm_opt.mechanism import Joint, Limb, LinkInertia, get_mechanism, load_mechanism
from dualarm_opt.mechanism.urdf import limb_chain
from dualarm_opt.paper.robot import RobotParameters, paper_mechanism

DATA = Path(__file__).parents[1] / "dualarm_opt" / "data"
TEST_DATA = Path(__file__).parent / "data"
PANDA_URDF = (DATA / "panda_arm.urdf").read_text()
PANDA_TOML = (DATA / "dual_panda.toml").read_text()
#: The Panda's link masses as franka_ros publishes them
#: (franka_description/robots/common/inertial.yaml) [kg].
PANDA_MASSES_KG = {"panda_link1": 4.970684, "panda_link2": 0.646926, "panda_link3": 3.228604,
                   "panda_link4": 3.587895, "panda_link5": 1.225946, "panda_link6": 1.666555,
                   "panda_link7": 0.735522}
Z = np.array([0.0, 0.0, 1.0])


# ---------------------------------------------------------------- LinkInertia
BAD_INERTIAS = [
    ("negative-mass", {"mass_kg": -1.0}, "mass_kg is negative (-1.0 kg)"),
    ("nan-mass", {"mass_kg": float("nan")}, "mass_kg must be a finite number [kg], got nan"),
    ("infinite-mass", {"mass_kg": float("inf")}, "mass_kg must be a finite number"),
    ("bool-mass", {"mass_kg": True}, "mass_kg must be a finite number"),
    ("text-mass", {"mass_kg": "1"}, "mass_kg must be a finite number"),
    ("com-short", {"com_mm": (0.0, 1.0)}, "com_mm must have shape (3)"),
    ("com-nan", {"com_mm": (0.0, float("nan"), 0.0)}, "com_mm contains NaN"),
    ("inertia-shape", {"inertia_kg_m2": ((1.0, 0.0), (0.0, 1.0))},
     "inertia_kg_m2 must have shape (3x3)"),
    ("inertia-inf", {"inertia_kg_m2": ((float("inf"), 0, 0), (0, 1, 0), (0, 0, 1))},
     "inertia_kg_m2 contains NaN or infinite values"),
    ("not-symmetric", {"inertia_kg_m2": ((1.0, 0.1, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))},
     "inertia_kg_m2 is not symmetric: ixy = 0.1 but iyx = 0 kg m^2"),
    ("not-psd", {"inertia_kg_m2": ((-0.1, 0, 0), (0, 1, 0), (0, 0, 1))},
     "inertia_kg_m2 is not positive semi-definite: its principal moments are -0.1, 1, 1"),
    ("not-psd-off-diagonal", {"inertia_kg_m2": ((1, 2, 0), (2, 1, 0), (0, 0, 1))},
     "inertia_kg_m2 is not positive semi-definite"),
    ("triangle", {"inertia_kg_m2": ((1, 0, 0), (0, 1, 0), (0, 0, 2.001))},
     "break the triangle inequality"),
]


@pytest.mark.parametrize(("changes", "words"), [c[1:] for c in BAD_INERTIAS],
                         ids=[c[0] for c in BAD_INERTIAS])
def test_a_bad_link_inertia_is_refused_naming_the_problem(changes, words) -> None:
    values = {"mass_kg": 1.0, "com_mm": (0.0, 0.0, 0.0),
              "inertia_kg_m2": ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)), **changes}
    with pytest.raises(InvalidParameterError) as info:
        LinkInertia(**values)
    assert words in str(info.value) and "\n" not in str(info.value)


def test_limit_cases_of_a_link_inertia_are_accepted() -> None:
    rod = LinkInertia(2.0, (1.0, 2.0, 3.0), ((0.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)))
    assert rod.inertia_kg_m2[0] == (0.0, 0.0, 0.0)  # a thin rod: I_a + I_b = I_c exactly
    # Rounded as URDF files print them: within INERTIA_TOLERANCE of the trace.
    LinkInertia(1.0, inertia_kg_m2=((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 2.0 + 1e-7)))
    LinkInertia(1.0, inertia_kg_m2=((1.0, 1e-9, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)))
    massless = LinkInertia(0.0)
    assert massless.is_zero and massless.com_mm == (0.0, 0.0, 0.0)
    point = LinkInertia.point(5, (10, 0, 0))
    assert point == LinkInertia(5.0, (10.0, 0.0, 0.0)) and not point.is_zero
    assert isinstance(point.mass_kg, float) and isinstance(point.com_mm[0], float)
    assert hash(point) == hash(LinkInertia(5.0, (10.0, 0.0, 0.0)))
    assert point != LinkInertia.point(5.0, (10.0, 0.0, 1e-9))


def test_transformed_rotates_the_tensor_and_moves_the_centre() -> None:
    body = LinkInertia(2.0, (10.0, 0.0, 0.0),
                       ((1.0, 0.0, 0.0), (0.0, 2.0, 0.0), (0.0, 0.0, 3.0)))
    quarter = np.array([[0.0, -1.0, 0.0, 5.0], [1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0],
                        [0.0, 0.0, 0.0, 1.0]])  # 90 deg about Z, then 5 mm along X
    moved = body.transformed(quarter)
    np.testing.assert_allclose(moved.com, [5.0, 10.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(moved.inertia, np.diag([2.0, 1.0, 3.0]), atol=1e-12)
    assert moved.mass_kg == 2.0
    with pytest.raises(InvalidParameterError, match="transform must be rigid"):
        body.transformed(np.diag([2.0, 1.0, 1.0, 1.0]))
    with pytest.raises(InvalidParameterError, match="transform must be rigid"):
        body.transformed(np.diag([-1.0, 1.0, 1.0, 1.0]))  # a reflection


def test_a_joint_carries_its_child_links_inertia() -> None:
    body = LinkInertia.point(1.0)
    joint = Joint("j", "revolute", np.eye(4), Z, -1.0, 1.0, inertia=body)
    assert joint.inertia is body
    assert Joint("j", "revolute", np.eye(4), Z, -1.0, 1.0).inertia is None
    # Equality and hashing as before: by identity (the joint holds arrays).
    twin = Joint("j", "revolute", np.eye(4), Z, -1.0, 1.0, inertia=body)
    assert joint != twin and len({joint, twin}) == 2
    copy = pickle.loads(pickle.dumps(joint))
    assert copy.inertia == body
    with pytest.raises(InvalidParameterError, match="joint 'j': inertia must be a LinkInertia "
                                                    "or None, got float"):
        Joint("j", "revolute", np.eye(4), Z, -1.0, 1.0, inertia=1.5)  # type: ignore[arg-type]


def _chain_limb(masses: tuple[float | None, ...]) -> Limb:
    joints = tuple(Joint(f"j{k}", "revolute", np.eye(4), Z, -1.0, 1.0,
                         inertia=None if m is None else LinkInertia.point(m))
                   for k, m in enumerate(masses))
    return Limb("limb", joints, np.eye(4), np.eye(4))


def test_limb_mass_and_which_comparison_sees_it() -> None:
    limb = _chain_limb((1.0, None, 2.5, None, 0.5, None))
    assert limb.has_inertia and limb.total_mass_kg == pytest.approx(4.0)
    massless = _chain_limb((None,) * 6)
    assert not massless.has_inertia and massless.total_mass_kg == 0.0
    assert not _chain_limb((0.0,) * 6).has_inertia
    heavier = _chain_limb((1.0, None, 3.5, None, 0.5, None))
    # Kinematics only: the IK solvers (SolverCache) share a solver between these limbs ...
    assert limb.same_chain(heavier) and limb.same_chain(massless)
    # ... a cache of dynamics must not.
    assert not limb.same_dynamics(heavier) and not limb.same_dynamics(massless)
    assert limb.same_dynamics(_chain_limb((1.0, None, 2.5, None, 0.5, None)))
    # A zero inertial is massless, as no inertial is.
    assert massless.same_dynamics(_chain_limb((0.0, None, 0.0, None, 0.0, 0.0)))


# ----------------------------------------------------------------------- URDF
def _rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """URDF's roll-pitch-yaw by hand: Rz(yaw) Ry(pitch) Rx(roll)."""
    c, s = np.cos, np.sin
    rx = np.array([[1, 0, 0], [0, c(roll), -s(roll)], [0, s(roll), c(roll)]])
    ry = np.array([[c(pitch), 0, s(pitch)], [0, 1, 0], [-s(pitch), 0, c(pitch)]])
    rz = np.array([[c(yaw), -s(yaw), 0], [s(yaw), c(yaw), 0], [0, 0, 1]])
    return rz @ ry @ rx


def _inertial(mass: str, inertia: str, origin: str = "") -> str:
    return f"<inertial>{origin}<mass value='{mass}'/><inertia {inertia}/></inertial>"


TENSOR = "ixx='0.04' ixy='0.001' ixz='-0.002' iyy='0.05' iyz='0.003' izz='0.03'"
TINY_LINKS = {
    "l0": _inertial("9.0", TENSOR),  # the base link: not moved, not read
    "l2": _inertial("2.5", TENSOR, "<origin xyz='0.01 -0.02 0.03' rpy='0.3 -0.5 1.1'/>"),
    "l4": _inertial("0.75", "ixx='0.001' ixy='0' ixz='0' iyy='0.002' iyz='0' izz='0.002'"),
    "hand": _inertial("0.5", TENSOR),  # beyond the tip: payload, not read
}


def _tiny_urdf(links: dict[str, str] = TINY_LINKS) -> str:
    """Six revolutes l0 -> l6 and a hand fixed beyond l6."""
    names = [f"l{k}" for k in range(7)] + ["hand"]
    body = "".join(f"<link name='{n}'>{links.get(n, '')}</link>" for n in names)
    axes = ("0 0 1", "0 1 0", "1 0 0")
    body += "".join(f"<joint name='j{k + 1}' type='revolute'><parent link='l{k}'/>"
                    f"<child link='l{k + 1}'/><origin xyz='0 0 0.1'/><axis xyz='{axes[k % 3]}'/>"
                    "<limit lower='-1' upper='1'/></joint>" for k in range(6))
    body += "<joint name='hand_joint' type='fixed'><parent link='l6'/><child link='hand'/></joint>"
    return f"<?xml version='1.0'?><robot name='tiny'>{body}</robot>"


def test_urdf_inertials_in_the_link_frame(tmp_path) -> None:
    path = tmp_path / "tiny.urdf"
    path.write_text(_tiny_urdf())
    joints = {j.name: j for j in limb_chain(path, "l0", "l6").joints}
    tensor = np.array([[0.04, 0.001, -0.002], [0.001, 0.05, 0.003], [-0.002, 0.003, 0.03]])
    rotation = _rpy(0.3, -0.5, 1.1)
    body = joints["j2"].inertia  # j2's child is l2
    assert body is not None and body.mass_kg == 2.5
    np.testing.assert_allclose(body.com, [10.0, -20.0, 30.0], atol=1e-12)  # m -> mm
    np.testing.assert_allclose(body.inertia, rotation @ tensor @ rotation.T, atol=1e-15)
    assert not np.allclose(body.inertia, tensor, atol=1e-3)  # the rotation did something
    l4 = joints["j4"].inertia  # no <origin>: the link frame, com at its origin
    assert l4 == LinkInertia(0.75, (0.0, 0.0, 0.0),
                             ((0.001, 0.0, 0.0), (0.0, 0.002, 0.0), (0.0, 0.0, 0.002)))
    assert [name for name, j in joints.items() if j.inertia is None] == ["j1", "j3", "j5", "j6"]
    limb = Limb("tiny", tuple(joints.values()), np.eye(4), np.eye(4))
    assert limb.total_mass_kg == pytest.approx(3.25)  # neither the base l0 nor the hand
    # With the hand as the tip, it is part of the limb.
    to_hand = limb_chain(path, "l0", "hand").joints
    assert to_hand[-1].inertia is not None and to_hand[-1].inertia.mass_kg == 0.5


def test_the_shipped_panda_has_its_published_masses() -> None:
    joints = limb_chain(DATA / "panda_arm.urdf", "panda_link0", "panda_link8").joints
    got = {f"panda_link{k + 1}": j.inertia.mass_kg for k, j in enumerate(joints)
           if j.inertia is not None}
    assert got == PANDA_MASSES_KG  # panda_link8 (the flange) is massless, link0 the base
    limb = get_mechanism("dual-panda").limbs[0]
    assert limb.total_mass_kg == pytest.approx(sum(PANDA_MASSES_KG.values()), rel=1e-15)
    assert limb.total_mass_kg == pytest.approx(16.062132, rel=1e-15)
    link1 = joints[0].inertia
    assert link1 is not None and link1.com_mm == pytest.approx((3.875, 2.081, -47.62))
    assert link1.inertia_kg_m2[0] == pytest.approx((0.70337, -0.000139, 0.006772))


def test_the_published_panda_urdf_agrees_and_its_hand_is_not_part_of_the_arm() -> None:
    """example-robot-data's Panda (arm, hand, fingers): the same arm, the hand excluded."""
    published = TEST_DATA / "panda_example_robot_data.urdf"
    assert (TEST_DATA / "LICENSE-example-robot-data").read_text().lstrip().startswith(
        "Apache License")
    arm = Limb("a", limb_chain(published, "panda_link0", "panda_link8").joints, np.eye(4),
               np.eye(4))
    ours = get_mechanism("dual-panda").limbs[0]
    assert arm.same_chain(ours) and arm.same_dynamics(ours)  # its link8: mass 0, no inertia
    assert arm.total_mass_kg == pytest.approx(16.062132, rel=1e-15)
    with_hand = limb_chain(published, "panda_link0", "panda_hand").joints
    assert sum(j.inertia.mass_kg for j in with_hand if j.inertia) == pytest.approx(16.792132)


def _write_panda(tmp_path: Path, urdf: str) -> Path:
    (tmp_path / "panda_arm.urdf").write_text(urdf)
    path = tmp_path / "dual_panda.toml"
    path.write_text(PANDA_TOML)
    return path


LINK3_MASS = '<mass value="3.228604"/>'
BAD_URDF_INERTIALS = [
    ("negative-mass", (LINK3_MASS, '<mass value="-3.228604"/>'),
     "<inertial>: mass_kg is negative (-3.228604 kg); a mass is >= 0"),
    ("nan-mass", (LINK3_MASS, '<mass value="nan"/>'), "<mass value='nan'> must be a finite"),
    ("no-mass", (LINK3_MASS, ""), "<inertial> needs <mass value=...> [kg]"),
    ("no-iyz", (' iyz="-1.2805e-02"', ""),
     "<inertial> needs <inertia ixx=... ixy=... ixz=... iyy=... iyz=... izz=...>"),
    ("not-psd", ('ixx="3.7242e-02"', 'ixx="-3.7242e-02"'), "is not positive semi-definite"),
    ("triangle", ('izz="1.0830e-02"', 'izz="1.0830e+00"'), "break the triangle inequality"),
    ("origin-nan", ('xyz="2.7518e-02', 'xyz="nan'), "<origin xyz='nan 3.9252e-02 -6.6502e-02'> "
                                                    "must be 3 finite numbers"),
]


@pytest.mark.parametrize(("change", "words"), [c[1:] for c in BAD_URDF_INERTIALS],
                         ids=[c[0] for c in BAD_URDF_INERTIALS])
def test_a_bad_urdf_inertial_is_one_line_naming_file_and_link(capsys, tmp_path, change,
                                                              words) -> None:
    assert PANDA_URDF.count(change[0]) == 1
    path = _write_panda(tmp_path, PANDA_URDF.replace(*change))
    with pytest.raises(MechanismFileError) as info:
        load_mechanism(path)
    message = str(info.value)
    assert "\n" not in message and words in message
    assert message.startswith(f"{tmp_path / 'panda_arm.urdf'}: link 'panda_link3': ")
    assert main(["schemes", "--mechanism", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_inertials_of_the_base_link_and_beyond_the_tip_are_not_read(tmp_path) -> None:
    urdf = PANDA_URDF.replace('<mass value="0.629769"/>', '<mass value="-1"/>')  # panda_link0
    hand = ('  <link name="hand"><inertial><mass value="nan"/><inertia ixx="1" ixy="0" ixz="0" '
            'iyy="1" iyz="0" izz="9"/></inertial></link>\n  <joint name="hand_joint" '
            'type="fixed"><parent link="panda_link8"/><child link="hand"/></joint>\n')
    mechanism = load_mechanism(_write_panda(tmp_path, urdf.replace("</robot>", hand + "</robot>")))
    assert mechanism.limbs[0].total_mass_kg == pytest.approx(16.062132, rel=1e-15)


# ------------------------------------------------------------------ built-ins
def test_the_paper_robot_has_its_stated_mass_model(paper) -> None:
    arm = paper.limbs[0]
    masses = {j.name: j.inertia.mass_kg for j in arm.joints if j.inertia is not None}
    tube = 2700.0 * (0.08**2 - 0.072**2)  # kg per metre of 80 x 80 x 4 mm aluminium tube
    assert tube == pytest.approx(3.2832)
    assert masses == pytest.approx({"t2": 2 * 1.2 * tube, "t3": 2 * 1.2 * tube,
                                    "t4": 2 * 1.2 * tube, "t4_parallel": 0.2 * tube,
                                    "t5": 5.0, "t6": 3.0, "t7": 2.0}, rel=1e-12)
    assert arm.total_mass_kg == pytest.approx(34.29568, rel=1e-12)
    assert sum(limb.total_mass_kg for limb in paper.limbs) == pytest.approx(68.59136, rel=1e-12)
    bars = {j.name: j.inertia for j in arm.joints}["t2"]
    assert bars is not None and bars.com_mm == pytest.approx((600.0, 0.0, 0.0))
    mass, b2, a2 = 2 * 1.2 * tube, 0.08**2, 0.072**2
    np.testing.assert_allclose(bars.inertia, np.diag([mass * (b2 + a2) / 6,
                                                      mass * (1.2**2 + b2 + a2) / 12,
                                                      mass * (1.2**2 + b2 + a2) / 12]), rtol=1e-12)
    assert arm.same_dynamics(paper.limbs[1])
    # The tubes follow the lengths, the wrist does not.
    shorter = paper_mechanism(RobotParameters(l1_mm=1000.0)).limbs[0]
    assert shorter.total_mass_kg == pytest.approx(3 * 2 * 1.0 * tube + 0.2 * tube + 10.0)


def test_the_paper_urdf_carries_the_same_masses(paper) -> None:
    from_file = load_mechanism(DATA / "paper.toml").limbs[0]
    for ours, theirs in zip(paper.limbs[0].joints, from_file.joints, strict=True):
        assert (ours.inertia is None) == (theirs.inertia is None), ours.name
        if ours.inertia is not None and theirs.inertia is not None:
            assert theirs.inertia.mass_kg == pytest.approx(ours.inertia.mass_kg, rel=1e-11)
            np.testing.assert_allclose(theirs.inertia.com, ours.inertia.com, rtol=1e-11)
            np.testing.assert_allclose(theirs.inertia.inertia, ours.inertia.inertia, rtol=1e-11)


def test_the_stewart_platform_has_its_stated_leg_masses() -> None:
    stewart = get_mechanism("stewart")
    assert sum(limb.total_mass_kg for limb in stewart.limbs) == pytest.approx(27.0)
    for limb in stewart.limbs:
        k = limb.name.removeprefix("leg")
        cylinder = next(j.inertia for j in limb.joints if j.name == f"u{k}_y")
        rod = next(j.inertia for j in limb.joints if j.name == f"leg{k}")
        assert cylinder == LinkInertia(3.0, (0.0, 0.0, 200.0), (
            (3.0 * (3 * 0.04**2 + 0.4**2) / 12, 0.0, 0.0),
            (0.0, 3.0 * (3 * 0.04**2 + 0.4**2) / 12, 0.0), (0.0, 0.0, 3.0 * 0.04**2 / 2)))
        assert rod is not None and rod.mass_kg == 1.5 and rod.com_mm == (0.0, 0.0, -200.0)
        assert rod.inertia_kg_m2[2][2] == pytest.approx(1.5 * 0.015**2 / 2)
        assert limb.total_mass_kg == pytest.approx(4.5)


def test_pickling_and_moving_a_mechanism_keep_its_masses(paper) -> None:
    copy = pickle.loads(pickle.dumps(paper))
    assert all(a.same_dynamics(b) for a, b in zip(paper.limbs, copy.limbs, strict=True))
    assert copy.limbs[0].total_mass_kg == pytest.approx(34.29568, rel=1e-12)
    shift = np.eye(4)
    shift[:3, 3] = (100.0, -50.0, 20.0)  # both bases moved alike: the chain still closes
    moved = paper.with_limbs([replace(limb, base=shift @ limb.base) for limb in paper.limbs])
    assert all(a.same_dynamics(b) for a, b in zip(paper.limbs, moved.limbs, strict=True))
    homed = with_home(paper, paper.home_configuration)
    assert all(a.same_dynamics(b) for a, b in zip(paper.limbs, homed.limbs, strict=True))
    panda = get_mechanism("dual-panda")
    copy = pickle.loads(pickle.dumps(panda))
    assert copy.limbs[1].same_dynamics(panda.limbs[1]) and copy.limbs[1].has_inertia
