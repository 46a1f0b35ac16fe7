"""Compiled CasADi functions: the interpreted function's bits, or no compiled function at all."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from dualarm_opt.compiled import c_compiler, compiled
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
def test_compiled_function_returns_the_interpreted_bits() -> None:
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
def test_no_working_compiler_keeps_the_interpreter(monkeypatch, compiler) -> None:
    monkeypatch.setenv("CC", compiler)
    v = ca.SX.sym("v")
    function = ca.Function("probe_other", [v], [ca.sin(v) * 2.0])
    assert compiled(function) is None
    evaluator = BatchEvaluator(function, 3, compile=True)
    assert not evaluator.compiled
    np.testing.assert_array_equal(evaluator(np.array([0.1, 0.2, 0.3])),
                                  2.0 * np.sin([0.1, 0.2, 0.3]))


@needs_compiler
def test_batch_evaluator_compiled_equals_interpreted() -> None:
    function = _function()
    fast, slow = BatchEvaluator(function, 50, compile=True), BatchEvaluator(function, 50)
    assert fast.compiled and not slow.compiled
    rng = np.random.default_rng(4)
    columns, shared = rng.uniform(-2.0, 2.0, (50, 4)), rng.uniform(-1.0, 1.0, 2)
    np.testing.assert_array_equal(fast(columns, shared), slow(columns, shared))


@needs_compiler
def test_a_function_casadi_cannot_write_as_c_keeps_the_interpreter(monkeypatch) -> None:
    def refuse(self: ca.CodeGenerator, function: ca.Function) -> None:
        raise RuntimeError(f"cannot generate code for {function.name()}")

    monkeypatch.setattr(ca.CodeGenerator, "add", refuse)
    v = ca.SX.sym("v")
    assert compiled(ca.Function("probe_refused", [v], [ca.cos(v)])) is None
