"""The command-line interface: output and clean errors."""

from __future__ import annotations

import csv
import io
import json
import re
import subprocess
import sys

import numpy as np
import pytest

from dualarm_opt.cli import main
from dualarm_opt.selection import pareto_set


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_schemes_json(capsys) -> None:
    code, out, _ = run(capsys, "schemes", "--json")
    data = json.loads(out)
    assert code == 0
    assert len(data["balanced"]) == 58
    assert len(data["candidates"]) == 26
    assert data["valid_count"] >= 58
    last = data["candidates"][-1]
    assert last["joints"] == [1, 2, 3, 4, 9, 10, 11, 14] and last["score"] == 48
    assert last["labels"] == ["S11", "S12", "S13", "S14", "S22", "S23", "S24", "S27"]
    assert 0 < last["conditioning"] < 1


def test_schemes_table_and_thresholds(capsys) -> None:
    code, out, _ = run(capsys, "schemes", "--min-score", "48")
    assert code == 0
    assert "candidates (>= 48):   2   (paper, >= 44: 26)" in out
    assert "S12 S13 S14 S17 S21 S22 S23 S24" in out


def test_schemes_from_file(capsys, tmp_path) -> None:
    from dualarm_opt import get_mechanism

    home = get_mechanism("dual-panda").configuration("home")
    path = tmp_path / "q.json"
    path.write_text(json.dumps({"q": home.tolist()}))
    code, out, _ = run(capsys, "schemes", "--mechanism", "dual-panda", "--configuration",
                       str(path), "--json")
    assert code == 0
    data = json.loads(out)
    assert data["q"] == home.tolist() and data["joint_units"] == ["rad"] * 14
    assert data["decision_gap"]["sensitive"] is False and data["decision_gap"]["ratio"] > 100
    path.write_text(json.dumps({"q": (home + 0.01).tolist()}))  # the chain opens
    code, out, err = run(capsys, "schemes", "--mechanism", "dual-panda", "--configuration",
                         str(path))
    assert code == 2 and out == "" and len(err.splitlines()) == 1
    assert "does not close the loop" in err and " mm and " in err and "dualarm-opt home" in err


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (None, "not found"),
        ("{not json", "not valid JSON"),
        ('{"q": [1, 2, 3]}', "shape (14)"),
        ('{"q": [NaN, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}', "NaN"),
        ('{"angles": []}', "key 'q'"),
    ],
)
def test_bad_configuration_file(capsys, tmp_path, content, message) -> None:
    path = tmp_path / "q.json"
    if content is not None:
        path.write_text(content)
    code, _, err = run(capsys, "schemes", "--configuration", str(path))
    assert code == 2
    assert message in err
    assert err.count("\n") == 1
    assert "Traceback" not in err


def test_unknown_configuration_name(capsys) -> None:
    code, _, err = run(capsys, "schemes", "--configuration", "upright")
    assert code == 2
    assert "unknown configuration 'upright'" in err
    assert "paper-initial" in err and "home" in err


def test_ik_json_and_csv(capsys, tmp_path) -> None:
    out_file = tmp_path / "q.csv"
    code, out, _ = run(capsys, "ik", "--trajectory", "z1000", "--solver", "ipopt", "--json",
                       "--out", str(out_file))
    assert code == 0
    summary = json.loads(out)
    assert summary["all_success"] and summary["points"] == 91
    assert summary["position_error_mm"]["max"] <= 1e-9
    q = np.loadtxt(out_file, delimiter=",", skiprows=1)
    assert q.shape == (91, 15)
    np.testing.assert_array_equal(q[:, 0], np.arange(91))
    header = out_file.read_text().splitlines()[0].split(",")
    assert header == ["point", *(f"arm{a}.t{j}_rad" for a in (1, 2) for j in range(1, 8))]


def test_ik_unreachable_file_exits_1(capsys, tmp_path) -> None:
    path = tmp_path / "far.csv"
    path.write_text("x,y,z\n3000,400,0\n5000,400,0\n7000,400,0\n")
    code, _, err = run(capsys, "ik", "--trajectory", str(path))
    assert code == 1
    assert "point 1 (limb 1 'arm1')" in err
    assert err.count("\n") == 1


def test_unknown_solver_is_one_line(capsys) -> None:
    with pytest.raises(SystemExit) as info:
        main(["ik", "--solver", "newton"])
    _, err = capsys.readouterr()
    assert info.value.code == 2
    assert err.count("\n") == 1 and "newton" in err and "ipopt" in err


REDUCED_PSO = ["--pso-particles", "30", "--pso-iterations", "10", "--pso-tolerance-mm", "1000"]


def test_select_json(capsys) -> None:
    code, out, _ = run(capsys, "select", "--trajectory", "z1000", "--solvers", "ipopt,qp",
                       "--json")
    assert code == 0
    data = json.loads(out)
    assert len(data["candidates"]) == 26
    assert data["best"]["ipopt"] == data["best"]["qp"]
    assert data["best_agree"] is True
    assert data["kendall_tau"]["ipopt-qp"] > 0.9


def test_select_table_and_bad_solver(capsys) -> None:
    code, out, _ = run(capsys, "select", "--solvers", "ipopt")
    assert code == 0
    assert "best under ipopt:" in out and "rank ipopt" in out
    code, _, err = run(capsys, "select", "--solvers", "ipopt,simplex")
    assert code == 2 and "unknown solver 'simplex'" in err


def test_select_on_physics_json_and_table(capsys) -> None:
    code, out, _ = run(capsys, "select", "--solvers", "ipopt", "--criteria",
                       "q_paper,peak_torque,singularity_margin", "--payload-kg", "50",
                       "--payload-com-mm", "0,0,100", "--json")
    assert code == 0
    multi = json.loads(out)["criteria"]["ipopt"]
    assert multi["criteria"] == ["q_paper", "peak_torque", "singularity_margin"]
    assert multi["maximised"] == {"q_paper": False, "peak_torque": False,
                                  "singularity_margin": True}
    pareto = [c["joints"] for c in multi["candidates"] if c["pareto"]]
    assert pareto == multi["pareto"] and multi["recommended"]["joints"] in pareto
    assert multi["recommended"]["joints"] in multi["best"]["q_paper"]  # lexicographic
    torques = [c["values"]["peak_torque"] for c in multi["candidates"]]
    assert all(t > 0 for t in torques)
    code, out, _ = run(capsys, "select", "--solvers", "ipopt", "--criteria",
                       "q_paper,peak_torque", "--payload-kg", "50", "--weights", "peak_torque=1")
    assert code == 0 and "recommended under ipopt (weighted" in out and "Pareto set" in out


@pytest.mark.parametrize(("argv", "message"), [
    (["--criteria", "q_paper,peak_torque"], "'peak_torque' needs a payload"),
    (["--criteria", "q_paper,torque"], "unknown criterion 'torque'"),
    (["--weights", "peak_power=1"], "'peak_power' is not one of the criteria"),
    (["--weights", "q_paper"], "NAME=WEIGHT"),
    (["--payload-com-mm", "1,2,3"], "--payload-com-mm needs --payload-kg"),
    (["--payload-kg", "-3"], "must be a mass from 0 to"),
])
def test_select_criteria_bad_input_is_one_line(capsys, argv, message) -> None:
    try:
        code, _, err = run(capsys, "select", "--solvers", "ipopt", *argv)
    except SystemExit as exit_:  # argparse's own errors
        code, err = exit_.code, capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1


def test_statics_json_matches_the_library(capsys) -> None:
    """The dual Panda at its home: 993 candidates (the Stewart platform's 44,868 took 25 s)."""
    from dualarm_opt.mechanism import get_mechanism
    from dualarm_opt.physics.statics import Payload, scheme_statics
    from dualarm_opt.schemes import enumerate_schemes

    code, out, _ = run(capsys, "statics", "--mechanism", "dual-panda", "--payload-kg", "50",
                       "--payload-com-mm", "10,0,0", "--json")
    assert code == 0
    data = json.loads(out)
    panda = get_mechanism("dual-panda")
    q = panda.configuration("home")
    schemes = enumerate_schemes(panda, q).candidates
    assert len(schemes) > 100
    centres, rotations = panda.platform_poses(q[None])
    expected = scheme_statics(panda, schemes, q[None], centres[:, 0], rotations[:, 0],
                              Payload(mass_kg=50.0, com_mm=(10.0, 0.0, 0.0)))
    assert [s["joints"] for s in data["schemes"]] == [list(s.joints) for s in schemes]
    for row, result in zip(data["schemes"], expected, strict=True):
        np.testing.assert_allclose(row["torques"], result.torques[0], rtol=1e-12)
        assert row["singularity_margin"] == pytest.approx(result.singularity_margin[0])
        assert row["transmission"] == pytest.approx(result.transmission[0])
        assert len(row["torques"]) == len(row["joints"])


def test_statics_of_the_paper_robot_at_the_start_of_its_trajectory(capsys) -> None:
    code, out, _ = run(capsys, "statics", "--payload-kg", "50", "--json")
    assert code == 0
    data = json.loads(out)
    np.testing.assert_allclose(data["platform_centre_mm"], [3000.0, 400.0, 0.0], atol=1e-6)
    assert len(data["schemes"]) == 26
    code, out, _ = run(capsys, "statics", "--payload-kg", "50")
    assert code == 0 and "start of trajectory z0" in out and "Actuator loads" in out


@pytest.mark.parametrize(("argv", "message"), [
    (["--payload-kg", "50", "--configuration", "home"], "does not close the loop"),
    (["--payload-kg", "50", "--payload-com-mm", "1,x,3"], "comma-separated numbers"),
    (["--payload-kg", "50", "--mechanism", "hexapod"], "unknown mechanism 'hexapod'"),
    (["--payload-kg", "nan"], "must be a mass from 0 to"),
    ([], "--payload-kg"),
])
def test_statics_bad_input_is_one_line(capsys, argv, message) -> None:
    try:
        code, _, err = run(capsys, "statics", *argv)
    except SystemExit as exit_:  # argparse's own errors
        code, err = exit_.code, capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1


PAPER_FILES = [
    "table1.csv", "table2.csv", "candidates.csv", "report.md",
    *[f"{t}_{kind}" for t in ("z0", "z1000") for kind in (
        "fig4_planned_vs_solved.png", "selection.csv", "q_per_scheme.png", "seeds_pso.csv",
        "physics.csv", "pareto.png",
        *[f"{what}_{s}.csv" for what in ("joints", "errors") for s in ("pso", "ipopt")],
        *[f"motion_{s}_arm{a}.png" for s in ("pso", "ipopt") for a in (1, 2)],
    )],
]


def test_paper_writes_every_file_deterministically(capsys, tmp_path) -> None:
    outputs = []
    for name in ("a", "b"):
        out_dir = tmp_path / name
        code, out, _ = run(capsys, "paper", "--out", str(out_dir), "--seeds", "2", *REDUCED_PSO)
        assert code == 0, out
        outputs.append(out_dir)
    for name in PAPER_FILES:
        assert (outputs[0] / name).is_file(), name
        assert (outputs[0] / name).stat().st_size > 0, name
    report = (outputs[0] / "report.md").read_text()
    for word in ("z0", "z1000", "pso", "ipopt", "158", "Deviations", "Run time", "casadi"):
        assert word in report
    table2 = (outputs[0] / "table2.csv").read_text().splitlines()
    assert len(table2) == 59
    assert "## Beyond the paper: actuator loads and singularity margin" in report
    dynamics = report[report.index("## Dynamics"):report.index("## The study pipeline")]
    assert report.index("## The study pipeline") < report.index("## Deviations")
    assert dynamics.count("### Trajectory") == 2 and dynamics.count("| S1") == 2 * 26
    taus = [float(t) for t in re.findall(r"Kendall's tau (-?[0-9.]+)", dynamics)]
    assert len(taus) == 2 and all(-1.0 <= t <= 1.0 for t in taus)
    assert "s^4" not in report and "rad2/s4" not in report and "rad²/s⁴" in report
    physics = list(csv.DictReader(io.StringIO((outputs[0] / "z0_physics.csv").read_text())))
    assert len(physics) == 26 and all(row["solver"] == "ipopt" for row in physics)
    values = np.array([[float(row[c]) for c in ("q_paper_rad2_s4", "peak_torque_N_m",
                                                "singularity_margin_1")] for row in physics])
    front = pareto_set(values, ("q_paper", "peak_torque", "singularity_margin"))
    assert [row["pareto"] == "True" for row in physics] == [i in front for i in range(26)]
    assert sum(row["recommended"] == "True" for row in physics) == 1
    per_actuator = [max(float(row[f"peak_torque_actuator{k}_N_m"]) for k in range(1, 9))
                    for row in physics]
    np.testing.assert_allclose(per_actuator, values[:, 1], rtol=1e-15)
    for csv_file in sorted(outputs[0].glob("*.csv")):
        assert csv_file.read_bytes() == (outputs[1] / csv_file.name).read_bytes(), csv_file.name


@pytest.mark.parametrize("command", ["schemes", "ik", "select", "statics", "paper"])
def test_help_starts_with_a_sentence_and_shows_an_example(capsys, command) -> None:
    with pytest.raises(SystemExit) as info:
        main([command, "--help"])
    out, _ = capsys.readouterr()
    assert info.value.code == 0
    first = out.splitlines()[0]
    assert first[0].isupper() and first.endswith(".") and not first.startswith("usage")
    assert f"example:\n  dualarm-opt {command}" in out


def test_bare_command_lists_commands_and_version(capsys) -> None:
    code, out, _ = run(capsys)
    assert code == 0
    for command in ("schemes", "ik", "select", "paper"):
        assert f"    {command}" in out
    with pytest.raises(SystemExit):
        main(["--version"])
    assert capsys.readouterr().out.strip() == "dualarm-opt 0.1.0"


def test_select_json_schemes_are_objects_with_explicit_ties(capsys) -> None:
    code, out, _ = run(capsys, "select", "--trajectory", "z0", "--solvers", "ipopt", "--json")
    assert code == 0
    data = json.loads(out)
    best = data["best"]["ipopt"][0]
    assert isinstance(best["joints"], list) and all(isinstance(j, int) for j in best["joints"])
    assert best["labels"][0].startswith("S1")
    by_joints = {tuple(c["joints"]): c for c in data["candidates"]}
    paper_z0 = by_joints[(2, 3, 4, 7, 8, 9, 10, 13)]["solvers"]["ipopt"]
    assert [2, 3, 4, 6, 8, 9, 10, 14] in paper_z0["tied_with"]  # the paper's two best tie
    other = by_joints[(2, 3, 4, 6, 8, 9, 10, 14)]["solvers"]["ipopt"]
    assert other["rank"] == paper_z0["rank"]


def test_ik_pso_never_claims_the_pose(capsys, tmp_path) -> None:
    out_file = tmp_path / "q.csv"
    out_file.write_text("old")
    code, out, _ = run(capsys, "ik", "--solver", "pso", "--out", str(out_file), "--force",
                       "--errors")
    assert code == 0
    assert "reach the pose at every point" not in out
    assert "does not enforce the orientation" in out and "closure gap" in out
    header = out_file.read_text().splitlines()[0].split(",")
    assert header[:3] == ["point", "arm1.t1_rad", "arm1.t2_rad"] and "closure_gap_mm" in header
    assert "pose_reached_arm2" in header
    rows = np.genfromtxt(out_file, delimiter=",", names=True, dtype=None, encoding="utf-8")
    assert rows.shape == (91,) and float(rows["closure_gap_mm"].max()) > 1.0


def test_closed_pipe_is_quiet() -> None:
    proc = subprocess.Popen([sys.executable, "-m", "dualarm_opt.cli", "schemes"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()  # like `| head -0`: the reader is gone before the output comes
    err = proc.stderr.read().decode()
    proc.wait(timeout=60)
    assert err == "" and proc.returncode == 141


def test_importing_the_package_leaves_the_heavy_libraries_unloaded() -> None:
    """Plots, statistics, QP, PSO, rotations and Dask load only where they are used."""
    code = ("import sys, dualarm_opt; heavy = ('matplotlib', 'scipy', 'cvxpy', 'pyswarms', "
            "'distributed', 'pyarrow', 'yourdfpy'); "
            "print(sorted({m.split('.')[0] for m in sys.modules} & set(heavy)))")
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True).stdout.strip()
    assert loaded == "[]"
    from dualarm_opt import run_paper_study  # the lazy name still imports

    assert run_paper_study.__module__ == "dualarm_opt.paper.study"


def test_schemes_lists_the_first_rows_and_all_with_all(capsys) -> None:
    """A mechanism with more balanced schemes than the 60 listed: the dual Panda's 993.

    (The Stewart platform's 44,868 say the same in 14 s, most of it a 53 MB JSON.)
    """
    code, out, _ = run(capsys, "schemes", "--mechanism", "dual-panda", "--json")
    balanced = len(json.loads(out)["balanced"])
    assert code == 0 and balanced > 60
    code, out, _ = run(capsys, "schemes", "--mechanism", "dual-panda")
    rows = [line for line in out.splitlines() if line[:3].strip().isdigit()]
    assert code == 0 and [int(r[:3]) for r in rows] == list(range(1, 61))
    assert f"... and {balanced - 60} more balanced schemes (--all" in out.splitlines()[-1]
    code, out, _ = run(capsys, "schemes", "--mechanism", "dual-panda", "--all")
    rows = [line for line in out.splitlines() if line.split()[:1] and line.split()[0].isdigit()]
    assert code == 0 and len(rows) == balanced and "more balanced" not in out
    _, out, _ = run(capsys, "schemes")  # the paper's 58 fit: Table 2 whole
    assert "more balanced" not in out and "\n 58  " in out


def _table_joints(out: str) -> list[list[int]]:
    """The joints of every row of the text tables (rows start with their 1-based number)."""
    rows = [line.split() for line in out.splitlines() if re.match(r"^ *\d+  +\d", line)]
    return [[int(j) for j in row[1:9]] for row in rows if len(row) > 9 and row[9].startswith("S")]


def test_top_keeps_the_best_rows(capsys) -> None:
    _, out, _ = run(capsys, "statics", "--payload-kg", "50", "--json")
    schemes = json.loads(out)["schemes"]
    peak = {tuple(s["joints"]): max(abs(t) for t in s["torques"]) for s in schemes}
    code, out, _ = run(capsys, "statics", "--payload-kg", "50", "--top", "4")
    shown = _table_joints(out)
    assert code == 0 and len(shown) == 4 and "... and 22 more schemes" in out
    assert [peak[tuple(j)] for j in shown] == sorted(peak.values())[:4]
    loads = [line for line in out.splitlines() if re.match(r"^  [1-4]  +-?\d+\.\d\d ", line)]
    assert len(loads) == 4

    criteria = ("--criteria", "peak_torque,q_paper", "--payload-kg", "50")
    _, out, _ = run(capsys, "select", "--solvers", "ipopt", *criteria, "--json")
    data = json.loads(out)
    rank = {tuple(s["joints"]): s["solvers"]["ipopt"]["rank"] for s in data["candidates"]}
    code, out, _ = run(capsys, "select", "--solvers", "ipopt", *criteria, "--top", "3")
    q_table, criteria_table = _table_joints(out)[:3], _table_joints(out)[3:]
    assert code == 0 and out.count("... and 23 more candidates") == 2
    assert [rank[tuple(j)] for j in q_table] == sorted(rank.values())[:3]
    recommended = data["criteria"]["ipopt"]["recommended"]["joints"]
    assert criteria_table[0] == recommended and len(criteria_table) == 3

    code, out, _ = run(capsys, "schemes", "--top", "5")
    assert code == 0 and len(_table_joints(out)) == 5 and "... and 53 more balanced" in out


def test_select_with_one_solver_says_only_what_applies(capsys) -> None:
    code, out, _ = run(capsys, "select", "--solvers", "ipopt")
    assert code == 0
    assert "seeds" not in out and "agree" not in out and "no solver" not in out
    assert "within 1e-06 of the larger value" in out and "rad²/s⁴" in out
    code, out, _ = run(capsys, "select", "--solvers", "pso,ipopt", *REDUCED_PSO)
    assert code == 0 and "averaged over the seeds for pso" in out and "agree" in out


def test_statics_prints_no_negative_zero(capsys) -> None:
    code, out, _ = run(capsys, "statics", "--payload-kg", "50")
    assert code == 0 and "-0.00" not in out and " 0.00" in out
    _, out, _ = run(capsys, "statics", "--payload-kg", "50", "--json")
    assert "-0.0," not in out and "-0.0\n" not in out


def test_a_sensitive_count_gets_one_warning_line(capsys, monkeypatch) -> None:
    from dualarm_opt.schemes import enumeration

    monkeypatch.setattr(enumeration, "SENSITIVE_GAP", 1e30)  # every gap is "narrow"
    code, out, err = run(capsys, "schemes")
    assert code == 0 and "balanced (4 per limb):  58" in out
    assert len(err.splitlines()) == 1 and err.startswith("dualarm-opt: warning: the counts are "
                                                         "sensitive to the tolerance")
    code, out, _ = run(capsys, "schemes", "--json")
    assert json.loads(out)["decision_gap"]["sensitive"] is True


def test_a_file_whose_home_does_not_close_is_refused_naming_the_home_command(
        capsys, tmp_path) -> None:
    from pathlib import Path

    import dualarm_opt

    data = Path(__file__).parent / "data"
    text = (data / "panda_and_six.toml").read_text()
    text = text.replace('"../../dualarm_opt/data/panda_arm.urdf"',
                        f'"{Path(dualarm_opt.__file__).parent / "data" / "panda_arm.urdf"}"')
    text = text.replace('"six_joint_arm.urdf"', f'"{data / "six_joint_arm.urdf"}"')
    text = text.replace("home = [0.6007187880281543", "home = [0.7007187880281543")
    path = tmp_path / "open.toml"
    path.write_text(text)  # absolute URDF paths, the six-joint arm's home 0.1 rad off
    for command in (["schemes"], ["statics", "--payload-kg", "5"],
                    ["select", "--solvers", "ipopt", "--trajectory", "panda-arc"]):
        code, out, err = run(capsys, *command, "--mechanism", str(path))
        assert code == 2 and out == "" and len(err.splitlines()) == 1, err
        assert "does not close the loop" in err and "dualarm-opt home" in err
        assert "--trajectory" not in err


def test_a_configuration_outside_the_joint_limits_is_refused(capsys, tmp_path) -> None:
    from dualarm_opt import get_mechanism

    q = get_mechanism("dual-panda").configuration("home").copy()
    q[0] += 2 * np.pi  # the same pose, the joint beyond its limit
    path = tmp_path / "q.json"
    path.write_text(json.dumps({"q": q.tolist()}))
    for command in (["schemes"], ["statics", "--payload-kg", "5"]):
        code, out, err = run(capsys, *command, "--mechanism", "dual-panda", "--configuration",
                             str(path))
        assert code == 2 and out == "" and len(err.splitlines()) == 1
        assert "joint panda_joint1 of limb left" in err and "outside its limits" in err


def test_ik_with_a_duration_writes_each_point_s_time(capsys, tmp_path) -> None:
    from dualarm_opt import paper_trajectory, retimed

    out_file = tmp_path / "q.csv"
    code, _, _ = run(capsys, "ik", "--trajectory", "z1000", "--solver", "ipopt",
                     "--duration-s", "60", "--out", str(out_file))
    assert code == 0
    rows = list(csv.DictReader(out_file.open()))
    assert list(rows[0])[:3] == ["point", "t_s", "arm1.t1_rad"]
    np.testing.assert_array_equal([float(r["t_s"]) for r in rows],
                                  retimed(paper_trajectory("z1000"), 60.0).times_s)
    assert float(rows[-1]["t_s"]) == 60.0


def test_a_file_s_times_reach_ik_and_duration_replaces_them(capsys, tmp_path) -> None:
    path = tmp_path / "dwell.csv"
    path.write_text("x,y,z,t_s\n3000,400,0,0\n2990,450,0,1\n2990,450,0,3\n2980,500,0,4\n")
    out_file = tmp_path / "q.csv"
    code, _, _ = run(capsys, "ik", "--trajectory", str(path), "--solver", "ipopt", "--out",
                     str(out_file))
    assert code == 0
    assert [float(r["t_s"]) for r in csv.DictReader(out_file.open())] == [0.0, 1.0, 3.0, 4.0]
    code, _, err = run(capsys, "ik", "--trajectory", str(path), "--duration-s", "5")
    assert code == 2 and err.count("\n") == 1
    assert "points 1 and 2 have the same centre" in err and "t_s column" in err


def test_select_with_a_duration_ranks_on_the_retimed_path(capsys) -> None:
    from dualarm_opt import (
        get_mechanism,
        get_study_defaults,
        paper_trajectory,
        retimed,
        select_scheme,
    )

    def q_values(argv):
        code, out, _ = run(capsys, "select", "--trajectory", "z0", "--solvers", "ipopt",
                           "--json", *argv)
        assert code == 0
        return [c["solvers"]["ipopt"]["Q_rad2_s4"] for c in json.loads(out)["candidates"]]

    timed = q_values(["--duration-s", "60"])
    result = select_scheme(get_mechanism("paper"), retimed(paper_trajectory("z0"), 60.0),
                           solvers=("ipopt",), study_defaults=get_study_defaults("paper"))
    selection = result.selections["ipopt"]
    assert timed == [selection.score_of(s).value for s in result.candidates]
    assert timed != q_values([])  # the constant speed gives other values


def test_examples_copies_working_files_and_keeps_the_users(capsys, tmp_path) -> None:
    from dualarm_opt.design.spec import load_design_spec
    from dualarm_opt.examples import EXAMPLE_FILES
    from dualarm_opt.mechanism import get_mechanism, load_mechanism
    from dualarm_opt.mechanism.tree import limbs_tree
    from dualarm_opt.mechanism.visuals import mechanism_visuals
    from dualarm_opt.sweep import load_sweep_spec

    out = tmp_path / "new" / "examples"
    code, printed, _ = run(capsys, "examples", str(out))
    assert code == 0 and sorted(p.name for p in out.iterdir()) == sorted(EXAMPLE_FILES)
    assert printed.count("\n") == len(EXAMPLE_FILES) + 2
    copied = load_mechanism(out / "dual_panda.toml")  # its URDF found beside it
    visuals = mechanism_visuals(limbs_tree(load_mechanism(out / "panda_ur5.toml")).visuals)
    assert visuals is not None and not visuals.missing  # the meshes found beside the URDFs
    assert sorted(m.file.relative_to(out).as_posix() for m in visuals.meshes) == sorted(
        f"meshes/{f.relative_to(out / 'meshes').as_posix()}" for f in out.glob("meshes/*/*.stl"))
    q = copied.configuration("home")
    np.testing.assert_allclose(copied.platform_poses(q[None])[0],
                               get_mechanism("dual-panda").platform_poses(q[None])[0], atol=1e-9)
    assert load_sweep_spec(out / "sweep_paper.toml").n_tasks == 9
    assert load_design_spec(out / "design_paper.toml").scheme == (1, 2, 3, 4, 9, 11, 13, 14)

    (out / "my_robot.toml").write_text("mine")
    (out / "paper.toml").write_text("edited")
    code, _, err = run(capsys, "examples", str(out))
    assert code == 2 and "already holds paper.toml" in err and len(err.splitlines()) == 1
    assert (out / "paper.toml").read_text() == "edited"
    code, _, _ = run(capsys, "examples", str(out), "--force")
    assert code == 0 and (out / "my_robot.toml").read_text() == "mine"
    for bad, message in (("", "folder name is empty"), (str(out / "paper.toml"), "it is a file"),
                         (str(out / "paper.toml" / "sub"), "cannot create")):
        code, _, err = run(capsys, "examples", bad)
        assert code == 2 and message in err and len(err.splitlines()) == 1
    assert "name = \"paper\"" in (out / "paper.toml").read_text()
