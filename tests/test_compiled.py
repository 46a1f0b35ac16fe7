"""Compiled CasADi functions: the interpreted function's bits, or no compiled function at all.

The cache tests run in folders of their own with the builds waited for
(``DUALARM_OPT_COMPILE=wait``); one runs a build in the background.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from dualarm_opt import compiled as compiled_module
from dualarm_opt.compiled import (
    CACHE_DIR_VARIABLE,
    COMPILE_VARIABLE,
    c_compiler,
    cache_folder,
    compiled,
)
from dualarm_opt.exceptions import InvalidParameterError
from dualarm_opt.kinematics import BatchEvaluator

needs_compiler = pytest.mark.skipif(c_compiler() is None, reason="no C compiler")


def _function() -> ca.Function:
    """A function with the operations of a forward kinematics: trig, products, norms."""
    q = ca.SX.sym("q", 4)
    t = ca.SX.sym("t", 2)
    x = ca.cos(q[0]) * ca.sin(q[1]) + ca.atan2(q[2], q[3]) * t[0]
    y = ca.sqrt(q[0] ** 2 + q[3] ** 2) - ca.exp(-q[1]) * t[1]
    return ca.Function("probe_fk", [q, t], [ca.norm_2(ca.vertcat(x, y, q[2] * q[3])), x])


@needs_compiler
def test_compiled_function_returns_the_interpreted_bits(cache: Path) -> None:
    function = _function().map("probe_fk_batch", "serial", 64, [1], [])
    machine_code = compiled(function)
    assert machine_code is not None
    rng = np.random.default_rng(3)
    for _ in range(5):
        q, t = rng.uniform(-3.0, 3.0, (4, 64)), rng.uniform(-1.0, 1.0, 2)
        for want, got in zip(function.call([q, t]), machine_code.call([q, t]), strict=True):
            np.testing.assert_array_equal(np.asarray(got), np.asarray(want))
    assert compiled(function) is machine_code  # compiled once per process


@pytest.mark.parametrize("compiler", ["/nonexistent/cc", "false"])
def test_no_working_compiler_keeps_the_interpreter(cache, monkeypatch, compiler) -> None:
    monkeypatch.setenv("CC", compiler)
    v = ca.SX.sym("v")
    function = ca.Function("probe_other", [v], [ca.sin(v) * 2.0])
    assert compiled(function) is None
    evaluator = BatchEvaluator(function, 3, compile=True)
    assert not evaluator.compiled
    np.testing.assert_array_equal(evaluator(np.array([0.1, 0.2, 0.3])),
                                  2.0 * np.sin([0.1, 0.2, 0.3]))


@needs_compiler
def test_batch_evaluator_compiled_equals_interpreted(cache: Path) -> None:
    function = _function()
    fast, slow = BatchEvaluator(function, 50, compile=True), BatchEvaluator(function, 50)
    assert fast.compiled and not slow.compiled
    rng = np.random.default_rng(4)
    columns, shared = rng.uniform(-2.0, 2.0, (50, 4)), rng.uniform(-1.0, 1.0, 2)
    np.testing.assert_array_equal(fast(columns, shared), slow(columns, shared))


@needs_compiler
def test_a_function_casadi_cannot_write_as_c_keeps_the_interpreter(cache, monkeypatch) -> None:
    def refuse(self: ca.CodeGenerator, function: ca.Function) -> None:
        raise RuntimeError(f"cannot generate code for {function.name()}")

    monkeypatch.setattr(ca.CodeGenerator, "add", refuse)
    v = ca.SX.sym("v")
    assert compiled(ca.Function("probe_refused", [v], [ca.cos(v)])) is None


# --- the cache on disk ------------------------------------------------------------------


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """An empty cache folder of this test's, builds waited for, nothing loaded yet."""
    folder = tmp_path / "cache"
    monkeypatch.setenv(CACHE_DIR_VARIABLE, str(folder))
    monkeypatch.setenv(COMPILE_VARIABLE, "wait")
    _forget(monkeypatch)
    return folder


def _forget(monkeypatch: pytest.MonkeyPatch) -> None:
    """Make this process forget the libraries it loaded (as a new process would)."""
    monkeypatch.setattr(compiled_module, "_LOADED", {})
    monkeypatch.setattr(compiled_module, "_BUILDS", {})


def _assert_interpreted_bits(function: ca.Function, machine_code: ca.Function | None) -> None:
    assert machine_code is not None
    rng = np.random.default_rng(11)
    inputs = [rng.uniform(-2.0, 2.0, function.size_in(i)) for i in range(function.n_in())]
    for want, got in zip(function.call(inputs), machine_code.call(inputs), strict=True):
        np.testing.assert_array_equal(np.asarray(got), np.asarray(want))


def _entries(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


@needs_compiler
def test_a_second_process_loads_the_library_and_leaves_one_entry(
        cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    function = _function()
    _assert_interpreted_bits(function, compiled(function))
    entries = _entries(cache)
    assert len(entries) == 1 and entries[0].endswith(".so")
    _forget(monkeypatch)
    monkeypatch.setattr(compiled_module.Build, "start",
                        lambda *args, **kwargs: pytest.fail("a cached library was built again"))
    _assert_interpreted_bits(function, compiled(function))
    assert _entries(cache) == entries


_TWO_PROCESSES = """
import sys
import numpy as np
from test_compiled import _function
from dualarm_opt.compiled import compiled
function = _function()
machine_code = compiled(function)
inputs = [np.linspace(-1.0, 1.0, function.nnz_in(i)) for i in range(function.n_in())]
same = all(np.array_equal(np.asarray(a), np.asarray(b))
           for a, b in zip(function.call(inputs), machine_code.call(inputs)))
print("bit-equal" if same else "different")
"""


@needs_compiler
def test_two_processes_at_once_on_an_empty_cache(cache: Path) -> None:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(Path(__file__).parent),
                                                       os.environ.get("PYTHONPATH", "")]))
    processes = [subprocess.Popen([sys.executable, "-c", _TWO_PROCESSES], env=env, text=True,
                                  stdout=subprocess.PIPE) for _ in range(2)]
    outputs = [p.communicate(timeout=300)[0].strip() for p in processes]
    assert outputs == ["bit-equal", "bit-equal"]
    entries = _entries(cache)
    assert len(entries) == 1 and entries[0].endswith(".so"), entries  # no lock, no temporary


@needs_compiler
@pytest.mark.parametrize("kept", [0, 3, 4, 10, 0.5])
def test_a_truncated_entry_is_built_again(cache: Path, monkeypatch: pytest.MonkeyPatch,
                                          kept: float) -> None:
    """Cut anywhere: in the ELF magic, just after it, inside the header, half-way."""
    function = _function()
    compiled(function)
    [entry] = cache.iterdir()
    whole = entry.read_bytes()
    entry.write_bytes(whole[: int(len(whole) * kept) if kept < 1 else int(kept)])
    _forget(monkeypatch)
    _assert_interpreted_bits(function, compiled(function))
    assert entry.stat().st_size == len(whole)


@needs_compiler
def test_an_entry_of_another_source_is_built_again(cache: Path,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    function = _function()
    v = ca.SX.sym("v", 4)
    t = ca.SX.sym("t", 2)
    other = ca.Function(function.name(), [v, t], [ca.sum1(v) * t[0], t[1] - v[0]])
    compiled(function)
    [entry] = cache.iterdir()
    compiled(other)
    [other_entry] = (p for p in cache.iterdir() if p != entry)
    other_bytes = other_entry.read_bytes()
    entry.write_bytes(other_bytes)  # same name and signature, other outputs
    _forget(monkeypatch)
    _assert_interpreted_bits(function, compiled(function))
    assert entry.read_bytes() != other_bytes


@needs_compiler
def test_an_unwritable_cache_compiles_in_a_temporary_folder_with_one_warning(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    monkeypatch.setenv(CACHE_DIR_VARIABLE, str(blocker / "cache"))
    _forget(monkeypatch)
    compiled_module._unwritable_warning.cache_clear()
    v = ca.SX.sym("v")
    with pytest.warns(UserWarning, match="cannot write the compiled-code cache") as caught:
        first = compiled(ca.Function("probe_unwritable_a", [v], [ca.sin(v)]))
        second = compiled(ca.Function("probe_unwritable_b", [v], [ca.cos(v)]))
    assert len(caught) == 1
    assert first is not None and second is not None
    assert float(first(0.5)) == float(np.sin(0.5))


def test_the_cache_folder_follows_xdg_and_the_override(tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(CACHE_DIR_VARIABLE, raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache_folder() == tmp_path / "xdg" / "dualarm_opt" / "compiled"
    monkeypatch.setenv(CACHE_DIR_VARIABLE, str(tmp_path / "moved"))
    assert cache_folder() == tmp_path / "moved"
    for off in ("off", "", "  OFF "):
        monkeypatch.setenv(CACHE_DIR_VARIABLE, off)
        assert cache_folder() is None


@needs_compiler
def test_the_cache_turned_off_compiles_as_before(tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(CACHE_DIR_VARIABLE, "off")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv(COMPILE_VARIABLE, "background")  # no cache: compiled at once anyway
    _forget(monkeypatch)
    function = _function()
    _assert_interpreted_bits(function, compiled(function))
    assert list(tmp_path.iterdir()) == []


@needs_compiler
def test_in_the_background_the_interpreter_serves_until_the_library_is_ready(
        cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(COMPILE_VARIABLE, "background")
    monkeypatch.setattr("dualarm_opt.kinematics.batch.COMPILE_AFTER_S", 0.0)  # the first call pays
    function = _function()
    evaluator = BatchEvaluator(function, 20, compile=True)
    rng = np.random.default_rng(5)
    columns, shared = rng.uniform(-2.0, 2.0, (20, 4)), rng.uniform(-1.0, 1.0, 2)
    before = evaluator(columns, shared)
    assert not evaluator.compiled  # the build runs in another process
    deadline = time.monotonic() + 120.0
    while not evaluator.compiled and time.monotonic() < deadline:
        time.sleep(0.05)
        after = evaluator(columns, shared)
    assert evaluator.compiled
    np.testing.assert_array_equal(after, before)
    assert [p.suffix for p in cache.iterdir()] == [".so"]


def test_a_failed_build_is_not_tried_again(cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("CC", "false")
    v = ca.SX.sym("v")
    function = ca.Function("probe_failing", [v], [ca.tan(v)])
    assert compiled(function) is None
    [marker] = cache.iterdir()
    assert marker.suffix == ".failed"
    _forget(monkeypatch)
    monkeypatch.setattr(compiled_module.Build, "start",
                        lambda *args, **kwargs: pytest.fail("a failed key was built again"))
    assert compiled(function) is None


def test_an_unknown_compile_mode_is_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(COMPILE_VARIABLE, "sometimes")
    with pytest.raises(InvalidParameterError, match="DUALARM_OPT_COMPILE"):
        compiled(_function())


@needs_compiler
def test_the_cache_command_shows_and_clears_the_cache(
        cache: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from dualarm_opt.cli import main

    compiled(_function())
    assert main(["cache", "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)
    size = sum(p.stat().st_size for p in cache.iterdir())
    assert shown == {"folder": str(cache), "libraries": 1, "failed": 0, "size_bytes": size,
                     "removed": None}
    assert main(["cache", "--clear"]) == 0
    text = capsys.readouterr().out
    assert f"removed 1 files from {cache}" in text and "0 libraries" in text
    assert list(cache.iterdir()) == []


def test_little_work_never_touches_the_compiler_or_the_cache(
        cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Below COMPILE_AFTER_S of interpreted evaluation no C is written, loaded or built."""
    monkeypatch.setenv(COMPILE_VARIABLE, "background")
    monkeypatch.setattr(compiled_module, "_c_source",
                        lambda function: pytest.fail("C generated for a few cheap calls"))
    evaluator = BatchEvaluator(_function(), 20, compile=True)
    rng = np.random.default_rng(6)
    for _ in range(50):
        evaluator(rng.uniform(-2.0, 2.0, (20, 4)), rng.uniform(-1.0, 1.0, 2))
    assert not evaluator.compiled and not cache.exists()
