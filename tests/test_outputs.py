"""Outputs are complete or absent: atomic files and result folders swapped into place."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from dualarm_opt.exceptions import OutputPathError
from dualarm_opt.outputs import INCOMPLETE, MARKER, ResultFolder, check_output_file, write_atomic


def test_result_folder_appears_whole(tmp_path) -> None:
    out = tmp_path / "results"
    folder = ResultFolder(out, ["a.csv", "b.csv"])
    with folder:
        folder.path("a.csv").write_text("1")
        assert not out.exists()  # nothing at the final place while the run writes
        partial = [p for p in tmp_path.iterdir() if p.name.startswith(".results.incomplete-")]
        assert len(partial) == 1 and (partial[0] / INCOMPLETE).is_file()
        folder.path("b.csv").write_text("2")
    assert sorted(p.name for p in out.iterdir()) == sorted(["a.csv", "b.csv", MARKER])
    assert [p.name for p in tmp_path.iterdir()] == ["results"]
    assert folder.final_path("a.csv").read_text() == "1"


@pytest.mark.parametrize("stop", [KeyboardInterrupt, RuntimeError])
def test_stopped_run_keeps_previous_results(tmp_path, stop) -> None:
    out = tmp_path / "results"
    with ResultFolder(out, ["a.csv"]) as first:
        first.path("a.csv").write_text("old")
    with pytest.raises(stop), ResultFolder(out, ["a.csv"]) as second:
        second.path("a.csv").write_text("new, half")
        raise stop
    assert (out / "a.csv").read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["results"]


def test_rerun_replaces_previous_results(tmp_path) -> None:
    out = tmp_path / "results"
    for text, names in (("old", ["a.csv", "b.csv"]), ("new", ["a.csv"])):
        with ResultFolder(out, names) as folder:
            for name in names:
                folder.path(name).write_text(text)
    assert sorted(p.name for p in out.iterdir()) == sorted(["a.csv", MARKER])
    assert (out / "a.csv").read_text() == "new"
    assert [p.name for p in tmp_path.iterdir()] == ["results"]


def test_folder_of_expected_files_is_accepted_but_not_a_foreign_one(tmp_path) -> None:
    (tmp_path / "ours").mkdir()
    (tmp_path / "ours" / "a.csv").write_text("from an older version")
    ResultFolder(tmp_path / "ours", ["a.csv"])
    (tmp_path / "ours" / "thesis.tex").write_text("precious")
    with pytest.raises(OutputPathError, match=r"thesis\.tex"):
        ResultFolder(tmp_path / "ours", ["a.csv"])


def test_killed_run_leaves_a_folder_that_says_incomplete(tmp_path) -> None:
    script = (
        "import sys, time\n"
        "from dualarm_opt.outputs import ResultFolder\n"
        "with ResultFolder(sys.argv[1], ['a.csv']) as f:\n"
        "    f.path('a.csv').write_text('half')\n"
        "    print('ready', flush=True)\n"
        "    time.sleep(30)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", script, str(tmp_path / "r")],
                            stdout=subprocess.PIPE, text=True)
    assert proc.stdout is not None and proc.stdout.readline() == "ready\n"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    left = list(tmp_path.iterdir())
    assert len(left) == 1 and left[0].name.startswith(".r.incomplete-")
    assert "incomplete" in (left[0] / "INCOMPLETE.txt").read_text()


def test_write_atomic_and_output_file_checks(tmp_path) -> None:
    target = tmp_path / "q.csv"
    assert check_output_file(target) == target
    write_atomic(target, "a,b\n")
    assert target.read_text() == "a,b\n"
    with pytest.raises(OutputPathError, match="exists; pass force=True to overwrite it") as info:
        check_output_file(target)
    assert info.value.parameter == "force"
    assert check_output_file(target, force=True) == target
    write_atomic(target, b"c\n")
    assert target.read_bytes() == b"c\n"
    assert [p.name for p in tmp_path.iterdir()] == ["q.csv"]


@pytest.mark.parametrize(("sig", "code", "line"), [
    (signal.SIGINT, 130, "dualarm-opt: interrupted"),  # Ctrl-C: the whole process group
    (signal.SIGTERM, 143, "dualarm-opt: terminated"),
])
def test_stop_signal_exits_quickly_and_writes_nothing(tmp_path, sig, code, line) -> None:
    proc = subprocess.Popen(
        [sys.executable, "-m", "dualarm_opt.cli", "paper", "--out", str(tmp_path / "r"),
         "--workers", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True)
    time.sleep(3)  # imports, enumeration and the first solves in the workers are under way
    start = time.perf_counter()
    if sig == signal.SIGINT:
        os.killpg(proc.pid, sig)
    else:
        proc.send_signal(sig)
    _, err = proc.communicate(timeout=20)
    assert time.perf_counter() - start < 2.0
    assert proc.returncode == code
    assert err == f"{line}\n"  # one line, nothing from the stopped workers
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_written_files_get_the_mode_of_the_umask(tmp_path, umask) -> None:
    previous = os.umask(umask)
    try:
        path = write_atomic(tmp_path / "q.csv", "a,b\n")
        with ResultFolder(tmp_path / "r", ["x.csv"]) as folder:
            write_atomic(folder.path("x.csv"), "1\n")
    finally:
        os.umask(previous)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask
    assert (tmp_path / "r" / "x.csv").stat().st_mode & 0o777 == 0o666 & ~umask
    assert (tmp_path / "r").stat().st_mode & 0o777 == 0o777 & ~umask
