"""Mapped CasADi functions: built once per column count, evaluated on numpy buffers."""

from __future__ import annotations

import time

import casadi as ca
import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.compiled import COMPILE_AFTER_S, POLL_S, Build, build, compile_mode


class MappedFunctions:
    """CasADi functions mapped over ``n`` columns, built once per (function, n) and cached."""

    def __init__(self) -> None:
        self._maps: dict[tuple[str, int], ca.Function] = {}

    def __call__(self, function: ca.Function, n: int) -> ca.Function:
        """``function.map(n)``, from the cache when it was built before."""
        key = (function.name(), n)
        if key not in self._maps:
            self._maps[key] = function.map(n)
        return self._maps[key]


class BatchEvaluator:
    """Evaluate a CasADi function on ``n`` columns at once, with no copies.

    The function is mapped over ``n`` columns of its first input; the other
    inputs are shared by all columns. Inputs and the first output live in
    numpy buffers that CasADi reads and writes in place (``Function.buffer``),
    which avoids converting arrays to ``DM`` on every call.

    Parameters
    ----------
    function
        A function whose first input is a column and whose first output is a
        column (a scalar, for example); the call returns the output columns
        one after the other.
    n
        Number of columns (for example the swarm size).
    compile
        Evaluate the mapped function as compiled C when a C compiler is
        present (:mod:`dualarm_opt.compiled`; the same bits, faster), once
        the work pays for it: after :data:`~dualarm_opt.compiled.COMPILE_AFTER_S`
        of evaluation in CasADi's interpreter the library is taken from the
        cache, or built in the background while the interpreter goes on
        (``DUALARM_OPT_COMPILE=wait``: at once, the build waited for).
        :attr:`compiled` tells which runs now.
    """

    def __init__(self, function: ca.Function, n: int, *, compile: bool = False) -> None:
        shared = list(range(1, function.n_in()))
        self._interpreted = function.map(f"{function.name()}_batch", "serial", n, shared, [])
        self._inputs = [np.zeros(self._interpreted.nnz_in(i)) for i in range(function.n_in())]
        self._output = np.zeros(self._interpreted.nnz_out(0))
        #: Interpreted evaluation time [s] left before the compiled code is looked for
        #: (None: not wanted, or looked for already).
        self._until_build_s: float | None = COMPILE_AFTER_S if compile else None
        self._build: Build | None = None
        self._next_poll_s = 0.0
        self._use(None)
        if compile and compile_mode() == "wait":
            self._start_build()

    @property
    def compiled(self) -> bool:
        """Whether the evaluation runs compiled C rather than CasADi's interpreter."""
        return self._mapped is not self._interpreted

    def _use(self, machine_code: ca.Function | None) -> None:
        """Evaluate with ``machine_code`` (None: the interpreter), on the same buffers."""
        self._mapped = self._interpreted if machine_code is None else machine_code
        self._buffer, self._evaluate = self._mapped.buffer()
        # The SWIG typemap takes (buffer, size) from one memoryview; the stubs list both.
        for i, array in enumerate(self._inputs):
            self._buffer.set_arg(i, memoryview(array))  # type: ignore[call-arg, arg-type]
        self._buffer.set_res(0, memoryview(self._output))  # type: ignore[call-arg, arg-type]

    def _start_build(self) -> None:
        """Look for the compiled code: loaded from the cache, or a build started."""
        self._until_build_s = None
        self._build = build(self._interpreted)
        self._look_for_machine_code()

    def _look_for_machine_code(self) -> None:
        """Switch to the library once it is ready (at most every ``POLL_S``)."""
        if self._build is None:
            return
        self._next_poll_s = time.monotonic() + POLL_S
        machine_code = self._build.poll()
        if machine_code is not None:
            self._use(machine_code)

    def __call__(self, columns: FloatArray, *shared: FloatArray) -> FloatArray:
        """Evaluate on ``columns`` (shape (n, k), one row per column) and the shared inputs."""
        if (self._build is not None and self._build.pending
                and time.monotonic() >= self._next_poll_s):
            self._look_for_machine_code()
        self._inputs[0][:] = np.ravel(columns)  # row-major (n, k) == column-major (k, n)
        for array, value in zip(self._inputs[1:], shared, strict=True):
            array[:] = np.ravel(value)
        if self._until_build_s is None:
            self._evaluate()
        else:
            start = time.perf_counter()
            self._evaluate()
            self._until_build_s -= time.perf_counter() - start
            if self._until_build_s <= 0.0:
                self._start_build()
        return np.array(self._output, dtype=float)
