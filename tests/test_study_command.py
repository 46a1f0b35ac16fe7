"""``dualarm-opt study``: a user's whole study from one spec, equal to the separate commands."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from dualarm_opt.cli import main
from dualarm_opt.outputs import MARKER

pytest.importorskip("pinocchio")  # the data of the robot folder come with the test extras

DATA = Path(__file__).parent / "data" / "gepetto"
FILES = {"report.md", "robot.png", "motion_strip.png", "motion.gif", "margins.png",
         "schemes.json", "path.csv", "path.json", "selection.json", "selection.csv",
         "study.json"}


@pytest.fixture(scope="module")
def leg_study(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("study")
    spec = folder / "leg.toml"
    spec.write_text(f'mechanism = "{DATA / "cassie_like"}"\ntrajectory = "line:20,0,30,9"\n'
                    "payload_kg = 2.0\ncandidates = 4\nframes = 3\n")
    assert main(["study", str(spec), "--out", str(folder / "out")]) == 0
    return folder / "out"


def test_the_study_writes_every_promised_file(leg_study: Path) -> None:
    assert {p.name for p in leg_study.iterdir()} - {MARKER} == FILES
    report = (leg_study / "report.md").read_text()
    for picture in ("robot.png", "motion_strip.png", "margins.png", "motion.gif"):
        assert picture in report
    recommendation = json.loads((leg_study / "study.json").read_text())
    selection = json.loads((leg_study / "selection.json").read_text())
    assert recommendation["recommended"]["joints"] == selection["candidates"][0]["joints"]


def test_the_studys_numbers_are_the_commands(leg_study: Path, tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    folder = str(DATA / "cassie_like")
    assert main(["schemes", "--mechanism", folder, "--top", "4", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == json.loads(
        (leg_study / "schemes.json").read_text())
    assert main(["select", "--mechanism", folder, "--trajectory", "line:20,0,30,9",
                 "--payload-kg", "2", "--top", "4", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == json.loads(
        (leg_study / "selection.json").read_text())
    out = tmp_path / "q.csv"
    assert main(["ik", "--mechanism", folder, "--trajectory", "line:20,0,30,9", "--out",
                 str(out)]) == 0
    ours = np.genfromtxt(leg_study / "path.csv", delimiter=",", names=True)
    theirs = np.genfromtxt(out, delimiter=",", names=True)
    assert all(np.array_equal(ours[name], theirs[name]) for name in ours.dtype.names)


@pytest.mark.parametrize(("spec", "message"), [
    ('mechanism = "paper"\n', "trajectory is missing"),
    ('mechanism = "paper"\ntrajectory = "line:0,0,10"\nshade = 1\n', "unknown key 'shade'"),
    ('mechanism = "paper"\ntrajectory = "line:0,0,10"\ncandidates = 0\n', "candidates"),
    ('mechanism = "paper"\ntrajectory = "line:0,0,10"\npayload_kg = "2"\n', "payload_kg"),
])
def test_a_bad_spec_is_one_line_and_writes_nothing(spec: str, message: str, tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(spec)
    assert main(["study", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not (tmp_path / "out").exists()


def test_a_limbs_mechanism_studied_as_a_tree(tmp_path: Path) -> None:
    """The dual Panda, 4 actuators per arm, along its built-in arc: the recommended scheme is
    valid by the enumeration."""
    from dualarm_opt.mechanism import get_mechanism
    from dualarm_opt.schemes import enumerate_schemes

    spec = tmp_path / "dp.toml"
    spec.write_text('mechanism = "dual-panda"\ntrajectory = "panda-arc"\nper_limb = 4\n'
                    "candidates = 3\nanimation = false\nframes = 2\n")
    assert main(["study", str(spec), "--out", str(tmp_path / "out")]) == 0
    chosen = json.loads((tmp_path / "out" / "selection.json").read_text())["candidates"][0]
    assert json.loads((tmp_path / "out" / "path.json").read_text())["points"] == 61
    panda = get_mechanism("dual-panda")
    valid = {s.joints for s in enumerate_schemes(panda, panda.home_configuration,
                                                 per_limb=4).balanced}
    assert tuple(chosen["numbers"]) in valid


def test_weights_recommend_by_the_weighted_rule(tmp_path: Path) -> None:
    """All the weight on the margin: the recommended scheme is the candidate of the largest."""
    spec = tmp_path / "w.toml"
    spec.write_text(f'mechanism = "{DATA / "cassie_like"}"\ntrajectory = "line:20,0,30,7"\n'
                    'candidates = 4\nanimation = false\nsolver = "ipopt"\n'
                    "[weights]\nsingularity_margin = 1.0\n")
    assert main(["study", str(spec), "--out", str(tmp_path / "out")]) == 0
    chosen = json.loads((tmp_path / "out" / "study.json").read_text())["recommended"]
    candidates = json.loads((tmp_path / "out" / "selection.json").read_text())["candidates"]
    assert chosen["min_margin"] == max(c["min_margin"] for c in candidates)
    assert chosen["joints"] != candidates[0]["joints"]  # not the smallest Q here
    spec.write_text('mechanism = "paper"\ntrajectory = "z0"\n[weights]\nbogus = 1.0\n')
    assert main(["study", str(spec), "--out", str(tmp_path / "bad")]) == 2
    assert not (tmp_path / "bad").exists()


def test_an_unwritable_folder_is_refused_before_any_work(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = tmp_path / "leg.toml"
    spec.write_text(f'mechanism = "{DATA / "cassie_like"}"\ntrajectory = "line:20,0,30"\n')
    taken = tmp_path / "taken"
    taken.write_text("a file where the folder would go")
    assert main(["study", str(spec), "--out", str(taken)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "taken" in err and taken.read_text().startswith("a file")
