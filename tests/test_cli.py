"""The command-line interface: output and clean errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dualarm_opt.cli import main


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
    assert data["rank6_count"] >= 58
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
    path = tmp_path / "q.json"
    path.write_text(json.dumps({"q": [0, 0.5, -0.5, 0.5, 0, 1, 0] * 2}))
    code, out, _ = run(capsys, "schemes", "--configuration", str(path), "--json")
    assert code == 0
    assert json.loads(out)["configuration_rad"][1] == 0.5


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
    code, _, err = run(capsys, "schemes", "--configuration", "home")
    assert code == 2
    assert "unknown configuration 'home'" in err
    assert "paper-initial" in err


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


def test_ik_unreachable_file_exits_1(capsys, tmp_path) -> None:
    path = tmp_path / "far.csv"
    path.write_text("x,y,z\n3000,400,0\n5000,400,0\n7000,400,0\n")
    code, _, err = run(capsys, "ik", "--trajectory", str(path))
    assert code == 1
    assert "point 1 (arm 1)" in err
    assert err.count("\n") == 1


def test_ik_output_folder_checked_first(capsys, tmp_path) -> None:
    code, out, err = run(capsys, "ik", "--out", str(tmp_path / "missing" / "q.csv"))
    assert code == 2 and out == ""
    assert "folder does not exist" in err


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


PAPER_FILES = [
    "table1.csv", "table2.csv", "candidates.csv", "report.md",
    *[f"{t}_{kind}" for t in ("z0", "z1000") for kind in (
        "fig4_planned_vs_solved.png", "selection.csv", "q_per_scheme.png", "seeds_pso.csv",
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
    for csv_file in sorted(outputs[0].glob("*.csv")):
        assert csv_file.read_bytes() == (outputs[1] / csv_file.name).read_bytes(), csv_file.name
