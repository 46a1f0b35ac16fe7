"""CasADi functions compiled to machine code with the system's C compiler, when it has one.

CasADi evaluates an SX function in its virtual machine; the same algorithm
written out as C (``CodeGenerator``) and compiled runs the same floating-point
operations in the same order, about 4.5 times faster for the swarm objective
of the paper arm. The compiler is ``$CC``, else ``cc``. The flags keep the
arithmetic exact: no ``-ffast-math`` and no fused multiply-adds
(``-ffp-contract=off``), so a compiled function returns the interpreted one's
bits, and :func:`compiled` refuses a build whose outputs differ on a probe.

When there is no compiler, or it fails, :func:`compiled` returns None and the
caller keeps the interpreted function. The library is loaded from a temporary
folder that is removed at once (the loaded code stays mapped), and a function
compiled once is reused for the rest of the process.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import casadi as ca
import numpy as np

#: Compiler flags: optimised, position independent, exact IEEE arithmetic.
COMPILE_FLAGS = ("-O2", "-fPIC", "-shared", "-ffp-contract=off")
#: Longest a compilation may take [s] before the interpreted function is kept.
COMPILE_TIMEOUT_S = 120.0

_LOADED: dict[str, ca.Function] = {}


def c_compiler() -> str | None:
    """Path of the C compiler (``$CC``, else ``cc``), or None when there is none."""
    return shutil.which(os.environ.get("CC") or "cc")


def compiled(function: ca.Function) -> ca.Function | None:
    """``function`` compiled to C and loaded, or None when it cannot be.

    The result takes the same inputs and gives the same outputs, bit for bit
    (checked on one deterministic probe input before it is returned).
    """
    compiler = c_compiler()
    if compiler is None:
        return None
    name = function.name()
    with tempfile.TemporaryDirectory(prefix="dualarm_opt-", ignore_cleanup_errors=True) as folder:
        source = Path(folder) / f"{name}.c"
        generator = ca.CodeGenerator(source.name, {"with_header": False})
        try:
            generator.add(function)
            generator.generate(f"{folder}{os.sep}")
        except RuntimeError:  # a function CasADi cannot write as C (an external one, say)
            return None
        code = source.read_text(encoding="utf-8")
        key = hashlib.sha256(code.encode()).hexdigest()
        if key not in _LOADED:
            loaded = _build(compiler, source, name)
            if loaded is None or not _same_outputs(function, loaded):
                return None
            _LOADED[key] = loaded
    return _LOADED[key]


def _build(compiler: str, source: Path, name: str) -> ca.Function | None:
    """Compile ``source`` into a shared library beside it and load ``name`` from it."""
    library = source.with_suffix(".so")
    try:
        done = subprocess.run([compiler, *COMPILE_FLAGS, str(source), "-o", str(library), "-lm"],
                              capture_output=True, timeout=COMPILE_TIMEOUT_S, check=False)
    except (OSError, subprocess.TimeoutExpired):
        return None
    if done.returncode != 0:
        return None
    try:
        return ca.external(name, str(library))
    except RuntimeError:
        return None


def _same_outputs(function: ca.Function, loaded: ca.Function) -> bool:
    """Whether both functions give identical outputs on a fixed pseudo-random input."""
    rng = np.random.default_rng(0)
    inputs = [rng.uniform(-1.0, 1.0, function.size_in(i)) for i in range(function.n_in())]
    expected = function.call(inputs)
    got = loaded.call(inputs)
    return all(np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True)
               for a, b in zip(expected, got, strict=True))
