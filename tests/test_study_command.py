"""``dualarm-opt study``: a user's whole study from one spec, equal to the separate commands."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import numpy as np
import pytest

from dualarm_opt.cli import main
from dualarm_opt.mechanism.tree import load_tree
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
    ('mechanism = "paper"\ntrajectory = "z0"\nper_limb = [4, true]\n', "per_limb must be"),
    ('mechanism = "paper"\ntrajectory = "z0"\ndesigners = []\n', "designers must be"),
    ('mechanism = "paper"\ntrajectory = "z0"\nmotor_mass_kg = -1.0\n', "motor mass_kg"),
    ('mechanism = "paper"\ntrajectory = "z0"\nconfiguration = "nowhere"\n',
     "configuration 'nowhere' is not one of paper's: home, paper-initial"),
    ('mechanism = "paper"\ntrajectory = "z0"\ndesigners = [1, 99]\n', "joint number 1-14"),
    ('mechanism = "paper"\ntrajectory = "z0"\n[design]\nobjective = "q_paper"\n'
     '[design.parameters.l9_mm]\nlower = 1.0\nupper = 2.0\n', "no parameter 'l9_mm'"),
    ('mechanism = "paper"\ntrajectory = "z0"\n[design]\nobjective = "q_paper"\nstart = 2\n'
     '[design.parameters.l2_mm]\nlower = 100.0\nupper = 400.0\n', "[design] unknown key"),
    ('mechanism = "paper"\ntrajectory = "z0"\nsolvers = ["exact", "exact"]\n',
     "solvers must be distinct names of exact, ipopt"),
    ('mechanism = "paper"\ntrajectory = "z0"\nsolvers = [["exact"]]\n', "solvers must be"),
    ('mechanism = "paper"\ntrajectory = "z0"\ndesigners = [1, 1]\n',
     "designers: distinct joints are needed"),
    ('mechanism = "dual-panda"\ntrajectory = "z0"\noutput_frame = "nosuch"\n',
     "output_frame applies to a robot folder"),
    (f'mechanism = "{DATA / "robot_delta"}"\ntrajectory = "line:0,-5,0"\n'
     'configuration = "home"\n', "no valid scheme in mode output at `home`"),
    (f'mechanism = "{DATA / "robot_delta"}"\ntrajectory = "line:0,-5,0"\n[design]\n'
     'objective = "q_paper"\n', "[design] takes a limbs mechanism"),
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
                    'candidates = 4\nanimation = false\nsolvers = ["ipopt"]\n'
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


def test_the_studys_design_optimises_the_recommended_schemes_geometry(tmp_path: Path) -> None:
    """A ``[design]`` table: the recommended scheme's l2 within its bounds, an objective no
    worse than the paper's own design's, the optimum in the report and design.json."""
    spec = tmp_path / "d.toml"
    spec.write_text('mechanism = "paper"\ntrajectory = "z0"\nper_limb = 4\ncandidates = 2\n'
                    'configuration = "paper-initial"\nanimation = false\nframes = 2\n'
                    '[design]\nobjective = "q_paper"\nstarts = 1\n'
                    "[design.parameters.l2_mm]\nlower = 150.0\nupper = 300.0\n")
    assert main(["study", str(spec), "--out", str(tmp_path / "out")]) == 0
    design = json.loads((tmp_path / "out" / "design.json").read_text())
    study = json.loads((tmp_path / "out" / "study.json").read_text())
    assert study["design"] == design["parameters"]
    assert 150.0 <= design["parameters"]["l2_mm"] <= 300.0
    assert design["objective"] <= design["objective_default"] * (1 + 1e-9)
    assert design["closure_mm"] < 1e-6
    report = (tmp_path / "out" / "report.md").read_text()
    assert "## Optimised geometry" in report and "| l2_mm | 150 | 300 | 200 |" in report


def test_a_second_solver_ranks_by_q_along_its_own_path(tmp_path: Path) -> None:
    """``solvers = ["exact", "ipopt"]``: IPOPT's Q per candidate is the paper's forward
    differences on the path ``ik --solver ipopt`` writes, and its gap is the two paths'."""
    spec = tmp_path / "two.toml"
    spec.write_text(f'mechanism = "{DATA / "cassie_like"}"\ntrajectory = "line:20,0,30,9"\n'
                    'candidates = 3\nanimation = false\nframes = 2\nsolvers = ["exact", "ipopt"]\n')
    assert main(["study", str(spec), "--out", str(tmp_path / "out")]) == 0
    rows = list(csv.DictReader(io.StringIO((tmp_path / "out" / "selection.csv").read_text())))
    out = tmp_path / "q.csv"
    assert main(["ik", "--mechanism", str(DATA / "cassie_like"), "--trajectory",
                 "line:20,0,30,9", "--solver", "ipopt", "--out", str(out)]) == 0
    table = np.genfromtxt(out, delimiter=",", names=True)
    names = json.loads((tmp_path / "out" / "schemes.json").read_text())["joints"]
    q = np.column_stack([table[n] for n in names])
    dt = np.diff(table["t_s"])[:, None]
    variances = np.var(np.diff(np.diff(q, axis=0) / dt, axis=0) / dt[:-1], axis=0, ddof=1)
    for row in rows:
        joints = [names.index(n.strip()) for n in row["joints"].split(",")]
        assert float(row["q_index_ipopt"]) == pytest.approx(variances[joints].sum(), rel=1e-9)
    ours = np.genfromtxt(tmp_path / "out" / "path.csv", delimiter=",", names=True)
    gap = max(np.abs(ours[n] - table[n]).max() for n in names)
    check = json.loads((tmp_path / "out" / "study.json").read_text())["checks"][0]
    assert check["solver"] == "ipopt" and check["largest_gap"] == pytest.approx(gap, abs=1e-12)


def test_the_designers_motors_compete_only_with_the_actuators_per_group(tmp_path: Path) -> None:
    """The 5-bar's designers put one motor on each leg; with ``per_limb = [2, 0]`` they are
    judged (valid, with a note) but not a candidate, and every candidate keeps 2 + 0."""
    spec = tmp_path / "split.toml"
    spec.write_text(f'mechanism = "{DATA / "5bar_linkage_iso3d"}"\n'
                    'trajectory = "line:10,0,-5,7"\nper_limb = [2, 0]\nanimation = false\n'
                    "frames = 2\n")
    assert main(["study", str(spec), "--out", str(tmp_path / "out")]) == 0
    schemes = json.loads((tmp_path / "out" / "schemes.json").read_text())
    candidates = json.loads((tmp_path / "out" / "selection.json").read_text())["candidates"]
    assert schemes["designers"]["valid"] and not any(c["designers"] for c in candidates)
    tree = load_tree(DATA / "5bar_linkage_iso3d")
    legs = list(dict.fromkeys(tree.groups))
    assert candidates and all(
        [sum(tree.groups[j - 1] == leg for j in c["numbers"]) for leg in legs] == [2, 0]
        for c in candidates)
