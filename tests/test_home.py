"""A home found (issue 20, item 3): the [platform] table, find_home and ``dualarm-opt home``.

The closure check is independent of the search and of the library's CasADi
kinematics: the forward kinematics is written here with numpy from the
URDF's joint elements (read with ElementTree), and the bases and grasps from
the TOML values.
"""

from __future__ import annotations

import json
import math
import pickle
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import dualarm_opt
from dualarm_opt import DualArmOptError
from dualarm_opt.cli import main
from dualarm_opt.exceptions import MechanismFileError
from dualarm_opt.home import HomeNotFoundError, find_home, limit_margins, with_home
from dualarm_opt.mechanism import get_mechanism, load_mechanism

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

DATA = Path(dualarm_opt.__file__).parent / "data"
PLATFORM = "[platform]\nhome_xyz = [0.5, 0.0, 0.4]\nhome_rpy = [0.05, -0.1, 0.2]\n"


def panda_file(folder: Path, platform: str = PLATFORM, homes: bool = False) -> Path:
    """The dual Panda's mechanism file, its homes removed, with ``platform`` appended."""
    text = (DATA / "dual_panda.toml").read_text()
    if not homes:
        text = re.sub(r"^home = .*\n", "", text, flags=re.M)
    text = text.replace('urdf = "panda_arm.urdf"', f'urdf = "{DATA / "panda_arm.urdf"}"')
    path = folder / "panda_no_home.toml"
    path.write_text(text + "\n" + platform)
    return path


@pytest.fixture(scope="module")
def no_home_file(tmp_path_factory) -> Path:
    return panda_file(tmp_path_factory.mktemp("home"))


@pytest.fixture(scope="module")
def found(no_home_file):
    return find_home(load_mechanism(no_home_file))


# --------------------------------------------------- an independent forward kinematics
def _rpy(rpy) -> np.ndarray:
    """URDF fixed-axis roll, pitch, yaw: Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    return rz @ ry @ rx


def _transform(xyz_m, rpy) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = _rpy(rpy)
    t[:3, 3] = np.asarray(xyz_m, dtype=float) * 1000.0
    return t


def _axis_angle(axis, angle) -> np.ndarray:
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    t = np.eye(4)
    t[:3, :3] = np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k
    return t


def urdf_chain(urdf: Path, base: str, tip: str) -> list[dict]:
    """The joints from ``base`` to ``tip``: origin (4, 4) [mm], kind, axis, limits [rad]."""
    joints = {j.find("child").get("link"): j for j in ET.parse(urdf).getroot().iter("joint")}
    chain, link = [], tip
    while link != base:
        j = joints[link]
        origin = j.find("origin")
        attributes = origin.attrib if origin is not None else {}
        xyz = [float(v) for v in attributes.get("xyz", "0 0 0").split()]
        rpy = [float(v) for v in attributes.get("rpy", "0 0 0").split()]
        axis = j.find("axis")
        limit = j.find("limit")
        chain.append({"origin": _transform(xyz, rpy), "kind": j.get("type"),
                      "axis": [float(v) for v in axis.get("xyz").split()] if axis is not None
                      else [1.0, 0.0, 0.0],
                      "lower": float(limit.get("lower")) if limit is not None else -np.inf,
                      "upper": float(limit.get("upper")) if limit is not None else np.inf})
        link = j.find("parent").get("link")
    return chain[::-1]


def numpy_platform_poses(path: Path, q: np.ndarray) -> list[np.ndarray]:
    """Per limb, the platform pose (4, 4) [mm] its joints ``q`` imply: base FK grasp^-1."""
    data = tomllib.loads(path.read_text())
    poses, start = [], 0
    for limb in data["limbs"]:
        chain = urdf_chain(Path(limb["urdf"]), limb["base_link"], limb["tip_link"])
        t = _transform(limb.get("base_xyz", [0, 0, 0]), limb.get("base_rpy", [0, 0, 0]))
        for joint in chain:
            t = t @ joint["origin"]
            if joint["kind"] in ("revolute", "continuous"):
                t = t @ _axis_angle(joint["axis"], q[start])
                start += 1
            assert joint["kind"] in ("revolute", "continuous", "fixed")  # the Panda's kinds
        grasp = _transform(limb.get("grasp_xyz", [0, 0, 0]), limb.get("grasp_rpy", [0, 0, 0]))
        poses.append(t @ np.linalg.inv(grasp))
    assert start == len(q)
    return poses


def urdf_limits(path: Path) -> tuple[np.ndarray, np.ndarray]:
    data = tomllib.loads(path.read_text())
    chains = [urdf_chain(Path(limb["urdf"]), limb["base_link"], limb["tip_link"])
              for limb in data["limbs"]]
    movable = [j for chain in chains for j in chain if j["kind"] != "fixed"]
    return np.array([j["lower"] for j in movable]), np.array([j["upper"] for j in movable])


# ----------------------------------------------------------------------------- tests
def test_found_home_closes_by_an_independent_fk_within_the_limits(no_home_file, found) -> None:
    data = tomllib.loads(no_home_file.read_text())["platform"]
    target = _transform(data["home_xyz"], data["home_rpy"])
    for pose in numpy_platform_poses(no_home_file, found.q):
        assert np.linalg.norm(pose[:3, 3] - target[:3, 3]) < 1e-9  # mm
        cos = (np.trace(target[:3, :3].T @ pose[:3, :3]) - 1) / 2
        assert math.acos(min(1.0, cos)) < 1e-7  # acos near 1 resolves ~1e-8 rad only
        assert np.abs(target[:3, :3].T @ pose[:3, :3] - np.eye(3)).max() < 1e-12
    lower, upper = urdf_limits(no_home_file)
    assert np.all(found.q >= lower) and np.all(found.q <= upper)
    assert found.closure_error_mm < 1e-9 and found.closure_error_rad < 1e-9
    assert found.min_limit_margin == pytest.approx(
        limit_margins(found.q, lower, upper).min(), abs=1e-12)


def test_found_home_is_far_from_the_limits_and_from_singularity(no_home_file, found) -> None:
    mechanism = load_mechanism(no_home_file)
    assert not mechanism.limb_homes_given and mechanism.platform_home is not None
    assert found.min_limit_margin > 0.15  # of each joint's range; 0.5 is mid-range
    assert found.conditioning > 0.05  # the dual Panda's shipped home: 0.050 (level box)
    # The middle of the limits (the default home) does not even close the chain.
    mid = np.concatenate([(limb.lower_limits + limb.upper_limits) / 2
                          for limb in mechanism.limbs])
    assert np.array_equal(mechanism.home_configuration, mid)
    assert len(found.limbs) == 2 and [limb.name for limb in found.limbs] == ["left", "right"]


def test_search_is_deterministic_and_leaves_the_global_rng_alone(no_home_file, found) -> None:
    mechanism = load_mechanism(no_home_file)
    np.random.seed(123)
    state = np.random.get_state()
    again = find_home(mechanism)
    after = np.random.get_state()
    assert state[0] == after[0] and np.array_equal(state[1], after[1]) and state[2:] == after[2:]
    assert np.array_equal(again.q, found.q)
    assert again.conditioning == found.conditioning
    other = find_home(mechanism, seed=7)  # another seed: another search, a home all the same
    assert other.closure_error_mm < 1e-9 and other.seed == 7


def test_home_on_the_dual_panda_at_its_own_platform_pose() -> None:
    panda = get_mechanism("dual-panda")
    result = find_home(panda)  # no [platform]: the pose its shipped homes hold the box at
    np.testing.assert_allclose(result.platform_centre_mm, [500.0, 0.0, 400.0], atol=1e-6)
    assert result.closure_error_mm < 1e-9 and result.min_limit_margin > 0.15
    assert result.conditioning > 0.06  # at the shipped home the worse limb's is 0.050


def test_with_home_and_pickling_keep_the_platform(no_home_file, found) -> None:
    mechanism = load_mechanism(no_home_file)
    homed = with_home(mechanism, found.q)
    assert homed.limb_homes_given
    np.testing.assert_array_equal(homed.configuration("home"), found.q)
    np.testing.assert_array_equal(homed.platform_home, mechanism.platform_home)
    copy = pickle.loads(pickle.dumps(mechanism))
    assert not copy.limb_homes_given
    np.testing.assert_array_equal(copy.platform_home, mechanism.platform_home)


@pytest.mark.parametrize(("platform", "words"), [
    ("[platform]\nhome_xyz = [0.5, 0.0, 0.4]\nhome_xyzw = [0.0]\n", "unknown key 'home_xyzw'"),
    ("[platform]\nhome_xyz = [0.5, nan, 0.4]\n", "platform.home_xyz must be a list of 3 finite"),
    ("[platform]\nhome_xyz = [0.5, 0.0, 0.4]\nhome_rpy = [0.0, inf, 0.0]\n",
     "platform.home_rpy must be a list of 3 finite"),
    ("[platform]\nhome_xyz = [0.5, 0.0]\n", "platform.home_xyz must be a list of 3 finite"),
    ("[platform]\nhome_rpy = [0.0, 0.0, 0.0]\n", "platform.home_xyz is missing"),
    ("[platform]\nhome_xyz = [0.5, \"0\", 0.4]\n", "platform.home_xyz must be a list of 3"),
])
def test_bad_platform_table_names_the_key(tmp_path, platform, words) -> None:
    with pytest.raises(MechanismFileError, match=re.escape(words)):
        load_mechanism(panda_file(tmp_path, platform))


def test_platform_with_some_homes_is_refused(tmp_path) -> None:
    path = panda_file(tmp_path, homes=True)
    text = path.read_text()
    path.write_text(text.replace("home = [0.87", "# home = [0.87", 1))
    with pytest.raises(MechanismFileError, match="every limb a home or none"):
        load_mechanism(path)
    path.write_text(text)  # every limb a home and a platform pose: both kept
    mechanism = load_mechanism(path)
    assert mechanism.limb_homes_given and mechanism.platform_home is not None


def test_unreachable_pose_and_no_pose_raise_a_library_error(tmp_path) -> None:
    far = load_mechanism(panda_file(tmp_path, "[platform]\nhome_xyz = [3.0, 0.0, 0.4]\n"))
    with pytest.raises(HomeNotFoundError, match=r"limb 'left' .* cannot reach its grasp"):
        find_home(far)
    nothing = load_mechanism(panda_file(tmp_path, ""))
    with pytest.raises(HomeNotFoundError, match=r"add home = .* or a \[platform\] table"):
        find_home(nothing)
    assert issubclass(HomeNotFoundError, DualArmOptError)


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_home_json_out_and_the_other_commands(capsys, tmp_path, no_home_file, found) -> None:
    out = tmp_path / "home.json"
    code, text, err = run(capsys, "home", "--mechanism", str(no_home_file), "--json",
                          "--out", str(out))
    assert code == 0, err
    data = json.loads(text)
    assert {"q", "closure_error_mm", "closure_error_rad", "min_limit_margin",
            "conditioning"} <= set(data)
    assert data["q"] == found.q.tolist()
    assert data["closure_error_mm"] < 1e-9 and data["min_limit_margin"] > 0.15
    assert json.loads(out.read_text()) == {"q": found.q.tolist()}
    # The configuration file is one the other commands read ...
    code, text, err = run(capsys, "schemes", "--mechanism", str(no_home_file),
                          "--configuration", str(out), "--json")
    assert code == 0, err
    assert json.loads(text)["q"] == found.q.tolist()
    # ... and without it they use the found home too.
    code, text, err = run(capsys, "schemes", "--mechanism", str(no_home_file), "--json")
    assert code == 0, err
    assert json.loads(text)["q"] == found.q.tolist()
    code, text, err = run(capsys, "statics", "--mechanism", str(no_home_file), "--payload-kg", "5",
                          "--json")
    assert code == 0, err
    statics = json.loads(text)
    assert statics["configuration"] == "home"
    np.testing.assert_allclose(statics["platform_centre_mm"], [500.0, 0.0, 400.0], atol=1e-9)


def test_cli_home_text(capsys, no_home_file) -> None:
    code, text, err = run(capsys, "home", "--mechanism", str(no_home_file))
    assert code == 0, err
    assert "home at platform centre (500.0, 0.0, 400.0) mm" in text
    for words in ("left ", "right ", "min margin", "conditioning", "closure error",
                  "margins (fraction of each range)"):
        assert words in text
    code, text, err = run(capsys, "home", "--mechanism", "paper")
    assert code == 2 and text == "" and err.count("\n") == 1
    assert "does not close the loop" in err


def test_a_sweep_task_runs_at_the_found_home(no_home_file, found) -> None:
    from dualarm_opt import enumerate_schemes
    from dualarm_opt.home import at_found_home
    from dualarm_opt.sweep import load_sweep_spec
    from dualarm_opt.sweep.task import run_task

    centre = found.platform_centre_mm
    end = centre + np.array([0.0, 0.0, 10.0])
    spec = no_home_file.parent / "sweep.toml"
    spec.write_text(f'mechanism = "{no_home_file.name}"\nsolvers = ["ipopt"]\nseeds = [0]\n'
                    'criteria = ["q_paper"]\ntrajectories = [{ builder = "line", n_points = 5, '
                    f'start_mm = {centre.tolist()}, end_mm = {end.tolist()}, '
                    f'rotation = {found.platform_rotation.tolist()} }}]\n')
    result = run_task(load_sweep_spec(spec).tasks()[0])
    assert result.status == "ok", result.error
    homed = at_found_home(load_mechanism(no_home_file))
    np.testing.assert_array_equal(homed.home_configuration, found.q)
    expected = enumerate_schemes(homed, homed.home_configuration).candidates
    assert sorted(row["joints"] for row in result.rows) == sorted(
        " ".join(map(str, s.joints)) for s in expected)


@pytest.mark.parametrize(("kwargs", "words"), [
    ({"seed": -1}, "seed must be an integer >= 0"), ({"seed": 1.5}, "seed"),
    ({"seed": None}, "seed"), ({"starts": 10**12}, "starts must be at most"),
    ({"progress": 5}, "progress must be callable")])
def test_find_home_names_a_bad_argument(no_home_file, kwargs, words) -> None:
    from dualarm_opt.exceptions import DualArmOptError

    with pytest.raises(DualArmOptError, match=words):
        find_home(load_mechanism(no_home_file), **kwargs)


def test_limb_homes_that_disagree_with_the_platform_table_are_refused(tmp_path) -> None:
    from dualarm_opt.cli import main

    path = panda_file(tmp_path, platform="[platform]\nhome_xyz = [0.5, 0.1, 0.4]\n", homes=True)
    assert main(["schemes", "--mechanism", str(path)]) == 2  # the homes hold y = 0
    (tmp_path / "ok").mkdir()
    agree = panda_file(tmp_path / "ok", platform="[platform]\nhome_xyz = [0.5, 0.0, 0.4]\n",
                       homes=True)
    assert main(["schemes", "--mechanism", str(agree)]) == 0
