"""A mechanism whose mobility does not split evenly: a Panda (7 joints) and a 6-joint arm.

``data/panda_and_six.toml`` holds one box with a Panda and an arm with the
UR5's kinematics (``data/six_joint_arm.urdf``): mobility 7, split 4 + 3 by
its ``[selection] per_limb = [4, 3]``. The valid balanced schemes are
counted again here from the URDF files alone (ElementTree and numpy: the
joint origins, a forward kinematics of their own, twists, column-normalised
passive blocks), and the commands run on the file.
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from itertools import combinations, product
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dualarm_opt import enumerate_schemes, mobility, select_scheme
from dualarm_opt.cli import main
from dualarm_opt.mechanism import load_mechanism, load_study_defaults
from dualarm_opt.trajectory import line

FILE = Path(__file__).parent / "data" / "panda_and_six.toml"


def _transform(xyz: list[float], rpy: list[float]) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = Rotation.from_euler("xyz", rpy).as_matrix()  # URDF: fixed-axis roll, pitch, yaw
    t[:3, 3] = xyz
    return t


def _twists(urdf: Path, base: str, tip: str, base_pose: np.ndarray,
            q: np.ndarray) -> np.ndarray:
    """Unit twists (omega; v) [mm] about the world origin, from the URDF's joint origins alone."""
    joints = {j.find("child").get("link"): j for j in ET.parse(urdf).getroot().iter("joint")}
    chain, link = [], tip
    while link != base:
        chain.append(joints[link])
        link = chain[-1].find("parent").get("link")
    pose, columns, k = base_pose.copy(), [], 0
    for joint in reversed(chain):
        origin = joint.find("origin")
        xyz = [float(v) for v in origin.get("xyz", "0 0 0").split()]
        rpy = [float(v) for v in origin.get("rpy", "0 0 0").split()]
        pose = pose @ _transform([1000 * v for v in xyz], rpy)
        if joint.get("type") == "fixed":
            continue
        axis = np.array([float(v) for v in joint.find("axis").get("xyz").split()])
        omega = pose[:3, :3] @ axis
        columns.append(np.concatenate([omega, np.cross(pose[:3, 3], omega)]))
        turn = np.eye(4)
        turn[:3, :3] = Rotation.from_rotvec(axis * q[k]).as_matrix()
        pose, k = pose @ turn, k + 1
    return np.array(columns).T


def _independent_valid_sets(mechanism) -> set[tuple[int, ...]]:
    """Passive sets (0-based) of the 4 + 3 schemes whose six twists are independent."""
    import tomllib

    spec = tomllib.loads(FILE.read_text())
    q = mechanism.home_configuration
    blocks = []
    for limb, cols in zip(spec["limbs"], mechanism.limb_slices, strict=True):
        base = _transform([1000 * v for v in limb["base_xyz"]], limb["base_rpy"])
        blocks.append(_twists(FILE.parent / limb["urdf"], limb["base_link"], limb["tip_link"],
                              base, q[cols]))
    k = np.concatenate([blocks[0], -blocks[1]], axis=1)
    k = k / np.linalg.norm(k, axis=0)  # unit columns: no length scale at all
    sets = set()
    for a, b in product(combinations(range(7), 3), combinations(range(7, 13), 3)):
        passive = a + b
        values = np.linalg.svd(k[:, passive], compute_uv=False)
        if values[-1] > 1e-8 * np.linalg.norm(k, ord=2):
            sets.add(passive)
    return sets


@pytest.fixture(scope="module")
def mechanism():
    return load_mechanism(FILE)


def test_the_4_plus_3_schemes_equal_an_independent_count(mechanism) -> None:
    split = load_study_defaults(FILE).per_limb
    assert mobility(mechanism) == 7 and split == (4, 3)
    result = enumerate_schemes(mechanism, mechanism.home_configuration, per_limb=split)
    assert result.per_limb == (4, 3) and result.gap.ratio > 1e6
    found = {tuple(j for j in range(13) if j not in s.positions) for s in result.balanced}
    assert found == _independent_valid_sets(mechanism)
    assert len(found) > 600
    for scheme in result.balanced:
        assert sum(j <= 7 for j in scheme.joints) == 4  # 1-based: the Panda is joints 1-7
    other = enumerate_schemes(mechanism, mechanism.home_configuration, per_limb=(3, 4))
    assert other.per_limb == (3, 4) and set(other.balanced).isdisjoint(result.balanced)


@pytest.mark.parametrize("bad", [4, (4, 4), (4, 3, 0), (0, 7), "4,3"])
def test_a_split_that_does_not_fit_says_what_would(mechanism, bad) -> None:
    from dualarm_opt.exceptions import InvalidParameterError

    message = r"must sum to the mobility 7, e\.g\. 4,3 or 3,4"
    with pytest.raises(InvalidParameterError, match=message):
        enumerate_schemes(mechanism, mechanism.home_configuration, per_limb=bad)


def test_schemes_select_and_statics_work_on_the_file(capsys, mechanism, tmp_path) -> None:
    assert main(["schemes", "--mechanism", str(FILE)]) == 0
    out = capsys.readouterr().out
    assert "balanced (4+3 per limb):" in out
    assert main(["schemes", "--mechanism", str(FILE), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["per_limb"] == [4, 3]
    code = main(["schemes", "--mechanism", str(FILE), "--per-limb", "4,4"])
    err = capsys.readouterr().err
    assert code == 2 and "e.g. 4,3 or 3,4" in err and len(err.splitlines()) == 1
    centre = mechanism.platform_poses(mechanism.home_configuration[None])[0][0, 0]
    path = tmp_path / "lift.csv"
    points = centre + np.linspace(0, 1, 6)[:, None] * np.array([0.0, 0.0, 20.0])
    path.write_text("x,y,z\n" + "".join(f"{x},{y},{z}\n" for x, y, z in points))
    assert main(["select", "--mechanism", str(FILE), "--trajectory", str(path),
                 "--solvers", "ipopt", "--json"]) == 0
    best = json.loads(capsys.readouterr().out)["best"]["ipopt"]
    assert best and all(len(s["by_limb"]["panda"]) == 4 for s in best)
    assert main(["statics", "--mechanism", str(FILE), "--payload-kg", "10", "--json"]) == 0
    schemes = json.loads(capsys.readouterr().out)["schemes"]
    defaults = load_study_defaults(FILE)
    assert len(schemes) == len(enumerate_schemes(mechanism, mechanism.home_configuration,
                                                 per_limb=defaults.per_limb).candidates)
    assert all(len(s["by_limb"]["panda"]) == 4 and len(s["by_limb"]["six"]) == 3
               for s in schemes)
    result = select_scheme(mechanism, line(points[0], points[-1], n_points=6), solvers=("ipopt",),
                           study_defaults=defaults)
    assert result.selections["ipopt"].ik.all_success


def test_a_limb_may_carry_every_actuator() -> None:
    from dualarm_opt import get_mechanism

    stewart = get_mechanism("stewart")
    result = enumerate_schemes(stewart, stewart.configuration("home"),
                               per_limb=np.array([6, 0, 0, 0, 0, 0]))
    assert result.per_limb == (6, 0, 0, 0, 0, 0)
    assert [s.joints for s in result.balanced] == [(1, 2, 3, 4, 5, 6)]
