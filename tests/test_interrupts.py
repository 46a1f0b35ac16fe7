"""Ctrl-C and SIGTERM are honoured at any moment, even where a library catches them.

The unit tests swallow a signal the way CasADi does (the handler's exception
caught and dropped) and check that the run still stops before it writes. The
process tests send real signals at many moments of real commands, repeated,
and check the exit code, the one line on stderr and the files.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import pytest

from dualarm_opt import cli
from dualarm_opt.app import home_run
from dualarm_opt.interrupts import (
    Terminated,
    check,
    deferred,
    handling_signals,
    held_during_import,
)
from dualarm_opt.outputs import ResultFolder, write_all_atomic, write_atomic

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")


def _swallow(signum: int) -> None:
    """Deliver ``signum`` and drop the exception its handler raises, as CasADi does."""
    with contextlib.suppress(KeyboardInterrupt, Terminated):
        signal.raise_signal(signum)


@pytest.mark.parametrize(("signum", "exception"),
                         [(signal.SIGINT, KeyboardInterrupt), (signal.SIGTERM, Terminated)])
def test_a_swallowed_signal_is_raised_at_the_next_check(signum: int,
                                                        exception: type[BaseException]) -> None:
    with pytest.raises(exception), handling_signals():
        _swallow(signum)
        check()
    check()  # the record ends with the block: no longer raises


def test_handlers_are_restored_and_an_ignored_signal_stays_ignored() -> None:
    before = signal.getsignal(signal.SIGTERM)
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with handling_signals():
            assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
            assert signal.getsignal(signal.SIGTERM) is not before
        assert signal.getsignal(signal.SIGTERM) is before
    finally:
        signal.signal(signal.SIGINT, previous)
    assert signal.getsignal(signal.SIGINT) is previous


def test_a_signal_during_the_import_is_raised_after_it() -> None:
    reached_end = False
    with pytest.raises(KeyboardInterrupt), held_during_import():
        signal.raise_signal(signal.SIGINT)  # recorded only: the block goes on
        reached_end = True
    assert reached_end
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_write_atomic_after_a_swallowed_signal_leaves_the_old_file(tmp_path: Path) -> None:
    file = tmp_path / "q.csv"
    file.write_text("old\n")
    with pytest.raises(KeyboardInterrupt), handling_signals():
        _swallow(signal.SIGINT)
        write_atomic(file, "new\n")
    assert file.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["q.csv"]


def test_write_all_atomic_renames_every_file_or_none(tmp_path: Path) -> None:
    files = {tmp_path / "a.csv": "new a", tmp_path / "b.png": b"new b"}
    for file in files:
        file.write_text("old")
    with pytest.raises(Terminated), handling_signals():
        _swallow(signal.SIGTERM)
        write_all_atomic(files)
    assert [f.read_text() for f in files] == ["old", "old"]
    write_all_atomic(files)
    assert [f.read_bytes() for f in files] == [b"new a", b"new b"]
    assert len(list(tmp_path.iterdir())) == 2  # no temporary file left


def test_a_signal_during_the_renames_is_held_until_they_end(tmp_path: Path) -> None:
    with pytest.raises(KeyboardInterrupt), handling_signals(), deferred():
        signal.raise_signal(signal.SIGINT)
        (tmp_path / "renamed").write_text("done")  # reached: the signal is held
    assert (tmp_path / "renamed").read_text() == "done"


def test_a_result_folder_is_not_swapped_after_a_swallowed_signal(tmp_path: Path) -> None:
    out = tmp_path / "results"
    with ResultFolder(out, ["a.txt"]) as folder:
        folder.path("a.txt").write_text("old")
    with pytest.raises(KeyboardInterrupt), handling_signals(), ResultFolder(out, ["a.txt"]) as f:
        f.path("a.txt").write_text("new")
        _swallow(signal.SIGINT)
    assert (out / "a.txt").read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["results"]


def test_cli_exits_130_when_a_solver_swallowed_ctrl_c(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """The home search 'catches' Ctrl-C and returns normally; the file is not replaced."""
    real_find_home = home_run.find_home

    def find_home_swallowing(*args: Any, **kwargs: Any) -> Any:
        _swallow(signal.SIGINT)
        return real_find_home(*args, **kwargs)

    monkeypatch.setattr(home_run, "find_home", find_home_swallowing)
    out = tmp_path / "h.json"
    out.write_text("old")
    code = cli.main(["home", "--mechanism", "dual-panda", "--out", str(out), "--force"])
    captured = capsys.readouterr()
    assert code == 130
    assert captured.err == "dualarm-opt: interrupted\n"
    assert captured.out == ""
    assert out.read_text() == "old"


def test_cli_maps_an_error_that_a_signal_caused_to_the_signal(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    """Dask stopped while it starts raises its own error (an AssertionError): exit 143."""

    def failing_start(*args: Any, **kwargs: Any) -> Any:
        _swallow(signal.SIGTERM)
        raise AssertionError("Status.init")

    monkeypatch.setattr(home_run, "get_mechanism", failing_start)
    assert cli.main(["home", "--mechanism", "dual-panda"]) == 143
    assert capsys.readouterr().err == "dualarm-opt: terminated\n"


# --- real signals sent to real processes ------------------------------------------------


def _environment(tmp_path: Path) -> dict[str, str]:
    env = dict(os.environ, MPLBACKEND="Agg", DASK_TEMPORARY_DIRECTORY=str(tmp_path))
    env.pop("COLUMNS", None)
    return env


def _interpreter_start_s(tmp_path: Path) -> float:
    """Seconds until a new interpreter reaches the package's first line (median of 3).

    Before that moment Python's own handler holds: no code of the package runs.
    """
    times = []
    for _ in range(3):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", "import dualarm_opt.interrupts"], check=True,
                       cwd=tmp_path, env=_environment(tmp_path))
        times.append(time.perf_counter() - start)
    return sorted(times)[1]


def _run_time_s(command: Sequence[str], files: Sequence[Path], tmp_path: Path,
                complete: Callable[[Path], bool]) -> float:
    """Seconds one whole run of ``command`` takes (its files checked complete)."""
    start = time.perf_counter()
    subprocess.run([str(Path(sys.executable).with_name("dualarm-opt")), *command], check=True,
                   cwd=tmp_path, env=_environment(tmp_path), capture_output=True)
    elapsed = time.perf_counter() - start
    assert all(complete(file) for file in files)
    return elapsed


def _signal_runs(command: Sequence[str], files: Sequence[Path], delays_s: Sequence[float],
                 tmp_path: Path, complete: Callable[[Path], bool]) -> dict[int, int]:
    """Run ``command`` once per delay, signalled after it; check each outcome.

    The delays count from the moment the interpreter reaches the package.
    SIGINT and SIGTERM alternate. A run stopped by the signal exits 130 or 143
    with one line on stderr and leaves every file as it was (or, when the
    signal came after its last rename, every file complete, never a mix); a
    run that ended first exits 0 with every file complete. Returns how many runs ended each way.
    """
    script = Path(sys.executable).with_name("dualarm-opt")
    start_s = _interpreter_start_s(tmp_path)
    outcomes: dict[int, int] = {}
    for index, delay in enumerate(start_s + d for d in delays_s):
        for file in files:
            file.write_text("old")
        signum = (signal.SIGINT, signal.SIGTERM)[index % 2]
        process = subprocess.Popen([str(script), *command], cwd=tmp_path, text=True,
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                   env=_environment(tmp_path))
        try:
            process.wait(timeout=delay)  # a run that ends first gets no signal
        except subprocess.TimeoutExpired:
            process.send_signal(signum)
        _stdout, stderr = process.communicate(timeout=300)
        code = process.returncode
        outcomes[code] = outcomes.get(code, 0) + 1
        where = f"{signum!r} after {delay:.2f} s: exit {code}, stderr {stderr[-400:]!r}"
        if code == 0:
            assert all(complete(file) for file in files), where
        else:
            expected = {signal.SIGINT: (130, "interrupted"), signal.SIGTERM: (143, "terminated")}
            assert (code, stderr) == (expected[signum][0],
                                      f"dualarm-opt: {expected[signum][1]}\n"), where
            # All or none: every file as it was, or (a signal after the last rename,
            # while the command ends) every file complete; never a mix.
            kept = [file.read_bytes() == b"old" for file in files]
            assert all(kept) or (not any(kept) and all(complete(f) for f in files)), where
        leftovers = [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]
        assert leftovers == [], where
    return outcomes


def _json_complete(file: Path) -> bool:
    return isinstance(json.loads(file.read_text()).get("q"), list)


#: Where the signals land, as fractions of a whole run after the interpreter's start.
FRACTIONS = (0.0, 0.2, 0.45, 0.7, 0.9)


def _spread_signals(command: Sequence[str], files: Sequence[Path], tmp_path: Path,
                    complete: Callable[[Path], bool]) -> None:
    """Signal ``command`` at :data:`FRACTIONS` of one whole run; most runs must stop."""
    span_s = _run_time_s(command, files, tmp_path, complete) - _interpreter_start_s(tmp_path)
    outcomes = _signal_runs(command, files, [f * span_s for f in FRACTIONS], tmp_path, complete)
    assert sum(outcomes.get(c, 0) for c in (130, 143)) >= len(FRACTIONS) // 2, outcomes


def test_home_stops_at_any_moment_and_keeps_its_output(tmp_path: Path) -> None:
    """From the imports through the home search's CasADi calls to its end."""
    _spread_signals(["home", "--mechanism", "dual-panda", "--out", "h.json", "--force"],
                    [tmp_path / "h.json"], tmp_path, _json_complete)


def _dynamics_complete(file: Path) -> bool:
    data = file.read_bytes()
    if file.suffix == ".png":
        return data.startswith(b"\x89PNG")
    return data.startswith(b"point") or data.count(b"\n") > 10


def test_dynamics_writes_both_files_or_neither(tmp_path: Path) -> None:
    _spread_signals(["dynamics", "--payload-kg", "5", "--scheme", "1 2 3 4 9 10 11 14",
                     "--out", "tau.csv", "--plot", "tau.png", "--force"],
                    [tmp_path / "tau.csv", tmp_path / "tau.png"], tmp_path, _dynamics_complete)


def test_design_stops_while_dask_starts_and_keeps_the_previous_folder(tmp_path: Path) -> None:
    """Signals from the imports through Dask's start-up to the first design starts."""
    from dualarm_opt.examples import copy_examples

    copy_examples(tmp_path / "examples")
    previous = tmp_path / "best" / "design.json"
    previous.parent.mkdir()
    previous.write_text("old")
    outcomes = _signal_runs(["design", "examples/design_paper.toml", "--out", "best"],
                            [previous], [0.0, 0.5, 1.0, 1.6], tmp_path,
                            lambda file: False)  # no run may end before its signal
    assert 0 not in outcomes
