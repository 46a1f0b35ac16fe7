"""Library errors name the library's parameters; the command line names its own options.

Below the command line (the ``cli`` package and the ``arguments`` package) no message
names an option such as ``--force``: a library error names the parameter as
the caller writes it (``force=True``) and records it
(:attr:`~dualarm_opt.exceptions.DualArmOptError.parameter`), and the command
line writes its option instead (:func:`~dualarm_opt.cli.option_message`).
The report modules print the commands' own texts, whose hints name the
commands' options; only their errors are held to the rule.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest
from cli_run import cli

from dualarm_opt.cli import OPTIONS, option_message
from dualarm_opt.exceptions import InvalidInputError, InvalidParameterError, OutputPathError

ROOT = Path(__file__).resolve().parents[1]
#: An option of a command line: two dashes and a lower-case word, not inside a word.
OPTION = re.compile(r"(?<![\w-])--[a-z][a-z0-9-]*")
#: The command line's modules: they name their own options.
COMMAND_LINE = ("dualarm_opt/cli/", "dualarm_opt/arguments/")
#: The commands' texts: every string may name an option, but no error's.
REPORTS = "dualarm_opt/report/"
#: Strings that are another program's arguments, not messages: (module, string).
OTHER_PROGRAMS = {("dualarm_opt/compiled.py", "--version")}  # the C compiler's


def option_strings(source: str, errors_only: bool = False) -> list[tuple[int, str]]:
    """Each string of ``source`` naming an option, with its line; docstrings aside.

    ``errors_only``: only the strings of ``raise`` statements.
    """
    tree = ast.parse(source)
    docstrings = {id(node.body[0].value) for node in ast.walk(tree)
                  if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef
                                | ast.AsyncFunctionDef)
                  and node.body and isinstance(node.body[0], ast.Expr)
                  and isinstance(node.body[0].value, ast.Constant)}
    roots = [node for node in ast.walk(tree) if isinstance(node, ast.Raise)] if errors_only \
        else [tree]
    return sorted({(node.lineno, node.value) for root in roots for node in ast.walk(root)
                   if isinstance(node, ast.Constant) and isinstance(node.value, str)
                   and id(node) not in docstrings and OPTION.search(node.value)})


def test_no_library_message_names_a_command_line_option() -> None:
    found = {}
    for path in sorted((ROOT / "dualarm_opt").rglob("*.py")):
        module = path.relative_to(ROOT).as_posix()
        if module.startswith(COMMAND_LINE):
            continue
        strings = [(line, text) for line, text in option_strings(
            path.read_text(), errors_only=module.startswith(REPORTS))
            if (module, text) not in OTHER_PROGRAMS]
        if strings:
            found[module] = strings
    assert found == {}


def test_the_scan_finds_an_option_in_a_message_and_not_in_a_docstring() -> None:
    source = ('def f(x):\n    """Pass --force to overwrite."""\n'
              '    message = "see --top"\n    raise ValueError(f"{x} exists; pass --force")\n')
    assert option_strings(source) == [(3, "see --top"), (4, " exists; pass --force")]
    assert option_strings(source, errors_only=True) == [(4, " exists; pass --force")]
    assert option_strings('x = "a - b -- c, e--f"\n') == []


@pytest.mark.parametrize(("error", "message"), [
    (OutputPathError("q.csv exists; pass force=True to overwrite it", parameter="force"),
     "q.csv exists; pass --force to overwrite it"),
    (InvalidInputError("mechanism 'm' has no default trajectory; give trajectory=...",
                       parameter="trajectory"),
     "mechanism 'm' has no default trajectory; give --trajectory"),
    (InvalidParameterError("duration_s: a duration of 0.0001 s is too short",
                           parameter="duration_s"),
     "--duration-s: a duration of 0.0001 s is too short"),
    (OutputPathError("o already holds a sweep; resume it (resume=True) or choose another "
                     "folder", parameter="resume"),
     "o already holds a sweep; resume it (--resume) or choose another folder"),
    # Another parameter's words, no parameter, a parameter the command line does not set:
    (InvalidParameterError("duration_s: out of range, force=True", parameter="force"),
     "duration_s: out of range, --force"),
    (InvalidParameterError("trajectories[0]: duration_s: too short"),
     "trajectories[0]: duration_s: too short"),
    (InvalidParameterError("tie_rtol: above 1", parameter="tie_rtol"), "tie_rtol: above 1"),
])
def test_the_command_line_names_its_option_for_the_parameter(error, message) -> None:
    assert option_message(error) == message


def test_every_mapped_option_is_one_of_the_command_line() -> None:
    from dualarm_opt.arguments import build_parser

    parser = build_parser()
    commands = next(a for a in parser._actions if a.dest == "command").choices
    options = {o for sub in commands.values() for a in sub._actions for o in a.option_strings}
    assert set(OPTIONS.values()) <= options


def test_the_command_line_says_its_options_where_the_library_says_its_parameters(
        capsys, tmp_path) -> None:
    out = tmp_path / "q.json"
    out.write_text("{}")
    code, _, err = cli(capsys, ["home", "--mechanism", "dual-panda", "--out", str(out)])
    assert (code, err) == (2, f"dualarm-opt: error: {out} exists; pass --force to overwrite it\n")
    (tmp_path / "r").mkdir()
    (tmp_path / "r" / "notes.txt").write_text("mine")
    code, _, err = cli(capsys, ["paper", "--out", str(tmp_path / "r")])
    assert code == 2 and err.endswith("choose another folder (--out) or empty this one\n")
    mechanism = tmp_path / "m.toml"
    mechanism.write_text((ROOT / "dualarm_opt" / "data" / "paper.toml").read_text()
                         .replace('"paper_arm.urdf"', f'"{ROOT}/dualarm_opt/data/paper_arm.urdf"'))
    code, _, err = cli(capsys, ["ik", "--mechanism", str(mechanism)])
    assert (code, err) == (2, "dualarm-opt: error: mechanism 'paper' has no default trajectory; "
                              "give --trajectory\n")
