"""The command-line interface: output and clean errors."""

from __future__ import annotations

import json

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
    assert data["candidates"][-1] == {"joints": [1, 2, 3, 4, 9, 10, 11, 14], "score": 48}


def test_schemes_table_and_thresholds(capsys) -> None:
    code, out, _ = run(capsys, "schemes", "--min-score", "48")
    assert code == 0
    assert "candidates (>= 48):   2" in out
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
        ("{not json", "cannot read"),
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
