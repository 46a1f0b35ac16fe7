"""CasADi functions compiled to machine code with the system's C compiler, cached on disk.

CasADi evaluates an SX function in its virtual machine; the same algorithm
written out as C (``CodeGenerator``) and compiled runs the same floating-point
operations in the same order, about 4.5 times faster for the swarm objective
of the paper arm. The compiler is ``$CC``, else ``cc``. The flags keep the
arithmetic exact: no ``-ffast-math`` and no fused multiply-adds
(``-ffp-contract=off``), so a compiled function returns the interpreted one's
bits, and every library is checked on a probe input each time it is loaded.

**The cache.** A compiled library is kept in the user's cache folder
(``$XDG_CACHE_HOME/dualarm_opt/compiled`` on Linux, by ``platformdirs``;
``DUALARM_OPT_CACHE_DIR`` moves it, and ``off`` or an empty value turns it
off), under a key that hashes the generated C source, the compiler's path and
version, and the flags, as numba's ``cache=True`` does. Libraries are written
under temporary names and renamed into place, so that concurrent processes
(a study's workers) never load a half-written one; one lock file a key lets
one process build while the others wait for its result. A truncated entry,
one that does not load or one whose outputs differ from the interpreted
function's (a foreign or corrupt file) is removed and built again, never
used. A build that fails leaves a ``.failed`` marker, so that the next run
does not try again; ``dualarm-opt cache --clear`` empties the folder.

**When to compile.** ``DUALARM_OPT_COMPILE`` says what a function that is not
in the cache gets:

- ``background`` (the default): compile where it pays, without waiting. A
  :class:`~dualarm_opt.kinematics.batch.BatchEvaluator` interprets until its calls
  have taken :data:`COMPILE_AFTER_S`, so that a command with little work never
  touches the compiler or the cache; then it loads the library from the cache
  or starts its build in a separate process, the interpreter serving until
  the library is ready (looked for at most every :data:`POLL_S`). The build
  fills the cache for the next run even when this one ends first. A compiler
  never makes a command slower than the interpreter, even on its first run.
- ``wait``: compiled at once, the build waited for (the test suite's mode).
- ``never``: the interpreter always (as with no compiler).

Without the cache (read-only folder, with one warning, or turned off) a
function is compiled in a temporary folder and reused for the rest of the
process, as before the cache existed. With no compiler, or one that fails,
the caller keeps the interpreted function.
"""

from __future__ import annotations

import functools
import hashlib
import itertools
import os
import shutil
import struct
import subprocess
import tempfile
import time
import warnings
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np
import platformdirs

from dualarm_opt.exceptions import InvalidParameterError

#: Compiler flags: optimised, position independent, exact IEEE arithmetic.
COMPILE_FLAGS = ("-O2", "-fPIC", "-shared", "-ffp-contract=off")
#: Longest a compilation may take [s]; a lock older than this is a dead build's.
COMPILE_TIMEOUT_S = 120.0
#: Shortest time between two looks for a library being built in the background [s].
POLL_S = 0.2
#: Evaluation time in the interpreter [s] after which an evaluator looks for its
#: compiled code (:class:`~dualarm_opt.kinematics.batch.BatchEvaluator`): a command that
#: evaluates a function for less never generates, loads or builds its library.
COMPILE_AFTER_S = 0.1
#: Environment variable that moves the cache folder (``off`` or empty: no cache).
CACHE_DIR_VARIABLE = "DUALARM_OPT_CACHE_DIR"
#: Environment variable that says when to compile (see the module docstring).
COMPILE_VARIABLE = "DUALARM_OPT_COMPILE"
#: Its values.
COMPILE_MODES = ("background", "wait", "never")

# The build, run by ``sh``: compile under a temporary name, rename into place,
# or leave the failure marker; remove the source and the lock either way.
_BUILD_SCRIPT = """
cc=$1 src=$2 tmp=$3 entry=$4 lock=$5 failed=$6; shift 6
if "$cc" "$@" "$src" -o "$tmp" -lm >/dev/null 2>&1; then mv -f "$tmp" "$entry"
else : > "$failed"; rm -f "$tmp"; fi
rm -f "$src" "$lock"
"""

#: Numbers for the copies libraries are loaded from (see :func:`_load`).
_COPIES = itertools.count()
#: Libraries loaded by this process, by key.
_LOADED: dict[str, ca.Function] = {}
#: Builds this process knows of, by key (shared by every evaluator of a function).
_BUILDS: dict[str, Build] = {}


def c_compiler() -> str | None:
    """Path of the C compiler (``$CC``, else ``cc``), or None when there is none."""
    return shutil.which(os.environ.get("CC") or "cc")


def compile_mode() -> str:
    """``$DUALARM_OPT_COMPILE``: ``background`` (the default), ``wait`` or ``never``."""
    mode = os.environ.get(COMPILE_VARIABLE, "").strip().lower() or "background"
    if mode not in COMPILE_MODES:
        raise InvalidParameterError(f"{COMPILE_VARIABLE} is {mode!r}; "
                                    f"use one of {', '.join(COMPILE_MODES)}")
    return mode


def cache_folder() -> Path | None:
    """The cache folder (see the module docstring), or None when the cache is off."""
    value = os.environ.get(CACHE_DIR_VARIABLE)
    if value is None:
        return Path(platformdirs.user_cache_dir("dualarm_opt")) / "compiled"
    value = value.strip()
    return None if value.lower() in ("", "off") else Path(value).expanduser()


@functools.cache
def _compiler_identity(compiler: str) -> str:
    """The compiler's real path and the first line of its ``--version`` (once a process)."""
    try:
        done = subprocess.run([compiler, "--version"], capture_output=True, text=True,
                              timeout=30, check=False)
        version = done.stdout.partition("\n")[0]
    except (OSError, subprocess.TimeoutExpired):
        version = "unknown"
    return f"{os.path.realpath(compiler)}\n{version}"


def _c_source(function: ca.Function) -> str | None:
    """``function`` written out as C, or None for a function CasADi cannot write."""
    with tempfile.TemporaryDirectory(prefix="dualarm_opt-", ignore_cleanup_errors=True) as folder:
        generator = ca.CodeGenerator(f"{function.name()}.c", {"with_header": False})
        try:
            generator.add(function)
            generator.generate(f"{folder}{os.sep}")
        except RuntimeError:  # an external function, say
            return None
        return (Path(folder) / f"{function.name()}.c").read_text(encoding="utf-8")


def _same_outputs(function: ca.Function, loaded: ca.Function) -> bool:
    """Whether both functions give identical outputs on a fixed pseudo-random input."""
    rng = np.random.default_rng(0)
    inputs = [rng.uniform(-1.0, 1.0, function.size_in(i)) for i in range(function.n_in())]
    try:
        got = loaded.call(inputs)
    except (RuntimeError, NotImplementedError, TypeError, ValueError):  # another signature
        return False
    expected = function.call(inputs)
    return len(got) == len(expected) and all(
        np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True)
        for a, b in zip(expected, got, strict=True))


def _whole_elf(path: Path) -> bool:
    """Whether an ELF library is as long as its header says (a truncated one is not).

    ``dlopen`` of a truncated library can fault while it maps it; the section
    header table ends the files the compiler writes. Other formats pass.
    """
    try:
        with path.open("rb") as file:
            header = file.read(64)
            size = os.fstat(file.fileno()).st_size
    except OSError:
        return False
    if not header.startswith(b"\x7fELF"):  # another format, or a file cut inside the magic
        return len(header) >= 4
    if len(header) < 64:  # an ELF header cut short
        return False
    if header[4] != 2:  # a 32-bit library: not checked
        return True
    order = "<" if header[5] == 1 else ">"
    section_offset = struct.unpack_from(f"{order}Q", header, 0x28)[0]
    entry_size, count = struct.unpack_from(f"{order}HH", header, 0x3A)
    return bool(size >= section_offset + entry_size * count)


def _load(function: ca.Function, library: Path) -> ca.Function | None:
    """The library's function, if it is whole, loads and gives the interpreted bits.

    It is loaded from a private copy, removed at once (the loaded code stays
    mapped): ``dlopen`` hands back the library it loaded before under a
    path, so a rebuilt entry is never mistaken for the bad one it replaced,
    and damage to the entry while it is in use cannot reach the mapped code.
    """
    if not _whole_elf(library):
        return None
    copy = library.with_name(f".{library.stem}.{os.getpid()}.{next(_COPIES)}.so")
    try:
        shutil.copyfile(library, copy)
        loaded = ca.external(function.name(), str(copy))
    except (OSError, RuntimeError):
        return None
    finally:
        copy.unlink(missing_ok=True)
    return loaded if _same_outputs(function, loaded) else None


def _compile_in_temporary_folder(function: ca.Function, source: str,
                                 compiler: str) -> ca.Function | None:
    """Compile and load ``source`` in a folder removed at once (the code stays mapped)."""
    with tempfile.TemporaryDirectory(prefix="dualarm_opt-", ignore_cleanup_errors=True) as folder:
        path = Path(folder) / f"{function.name()}.c"
        path.write_text(source, encoding="utf-8")
        library = path.with_suffix(".so")
        try:
            done = subprocess.run([compiler, *COMPILE_FLAGS, str(path), "-o", str(library),
                                   "-lm"], capture_output=True, timeout=COMPILE_TIMEOUT_S,
                                  check=False)
        except (OSError, subprocess.TimeoutExpired):
            return None
        return _load(function, library) if done.returncode == 0 else None


@functools.cache
def _unwritable_warning(folder: str, reason: str) -> None:
    """One warning a process for a cache folder it cannot write."""
    warnings.warn(f"cannot write the compiled-code cache {folder} ({reason}); compiling in a "
                  f"temporary folder (set {CACHE_DIR_VARIABLE} to move the cache)",
                  UserWarning, stacklevel=4)


def _writable_folder(folder: Path) -> bool:
    """Whether ``folder`` exists (created if need be) and takes new files."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        _unwritable_warning(str(folder), exc.strerror or type(exc).__name__)
        return False
    return True


class Build:
    """One function's machine code: loaded, being built, or not to be had.

    :meth:`poll` answers at once; :meth:`wait` blocks until the build ends.
    Made by :func:`build`.
    """

    def __init__(self, function: ca.Function, folder: Path | None = None, key: str = "",
                 loaded: ca.Function | None = None) -> None:
        self.function = function
        self.key = key
        self._folder = folder
        self._loaded = loaded
        #: Whether a library may still arrive (a build runs, here or in another process).
        self.pending = folder is not None and loaded is None

    def path(self, suffix: str) -> Path:
        """The cache file of this key with ``suffix`` (``.so``, ``.lock``, ``.failed``)."""
        if self._folder is None:
            raise InvalidParameterError("a build without a cache folder has no files")
        return self._folder / f"{self.key}{suffix}"

    def poll(self) -> ca.Function | None:
        """The machine code if it is ready (loaded and checked now if it just arrived).

        A library that a build just wrote and that fails its checks marks the
        key failed (the compiler does not give the interpreted bits).
        """
        if not self.pending:
            return self._loaded
        entry = self.path(".so")
        if entry.exists():
            loaded = _load(self.function, entry)
            if loaded is None:
                entry.unlink(missing_ok=True)
                self.path(".failed").touch()
            self.settle(loaded)
        elif not self.path(".lock").exists():
            self.settle(None)  # the build ended without a library (it failed or died)
        return self._loaded

    def wait(self, timeout_s: float = COMPILE_TIMEOUT_S) -> ca.Function | None:
        """Block until the build ends (or ``timeout_s`` passes); the machine code or None."""
        deadline = time.monotonic() + timeout_s
        while self.poll() is None and self.pending and time.monotonic() < deadline:
            time.sleep(0.02)
        return self._loaded

    def settle(self, loaded: ca.Function | None) -> None:
        """End the build with ``loaded`` (None: the interpreter serves)."""
        self._loaded, self.pending = loaded, False
        if loaded is not None:
            _LOADED[self.key] = loaded

    def start(self, compiler: str, source: str, *, background: bool) -> None:
        """Take the key's lock and build, unless another process builds it already."""
        lock = self.path(".lock")
        try:
            if time.time() - lock.stat().st_mtime > COMPILE_TIMEOUT_S:
                lock.unlink(missing_ok=True)  # a dead build's lock
        except OSError:
            pass
        try:
            os.close(os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644))
        except FileExistsError:
            return  # another process builds it: poll for its result
        except OSError:
            self.settle(None)
            return
        tag = self.path(f".{os.getpid()}")
        temporary = tag.with_name(f".{tag.name}")
        source_file = temporary.with_suffix(".c")
        source_file.write_text(source, encoding="utf-8")
        arguments = ["sh", "-c", _BUILD_SCRIPT, "sh", compiler, str(source_file),
                     str(temporary.with_suffix(".so.tmp")), str(self.path(".so")), str(lock),
                     str(self.path(".failed")), *COMPILE_FLAGS]
        if background:  # the shell puts the build in the background and returns at once
            subprocess.run(["sh", "-c", '"$@" </dev/null >/dev/null 2>&1 &', "sh", *arguments],
                           check=False, start_new_session=True)
        else:
            subprocess.run(arguments, check=False, timeout=COMPILE_TIMEOUT_S,
                           stdin=subprocess.DEVNULL)


def build(function: ca.Function) -> Build:
    """The machine code of ``function``: from this process, the cache, or a build.

    See the module docstring for where it comes from and when a build runs.
    """
    mode = compile_mode()
    compiler = c_compiler()
    if mode == "never" or compiler is None:
        return Build(function)
    source = _c_source(function)
    if source is None:
        return Build(function)
    identity = "\n".join((source, _compiler_identity(compiler), *COMPILE_FLAGS))
    key = f"{function.name()}-{hashlib.sha256(identity.encode()).hexdigest()[:32]}"
    if key in _LOADED:
        return Build(function, key=key, loaded=_LOADED[key])
    if key in _BUILDS and _BUILDS[key].pending:
        return _BUILDS[key]
    folder = cache_folder()
    if folder is None or not _writable_folder(folder):
        loaded = _compile_in_temporary_folder(function, source, compiler)
        if loaded is not None:
            _LOADED[key] = loaded
        return Build(function, key=key, loaded=loaded)
    result = _BUILDS[key] = Build(function, folder, key)
    _from_cache_or_started(result, compiler, source, background=mode == "background")
    if mode == "wait":
        result.wait()
    return result


def _from_cache_or_started(result: Build, compiler: str, source: str, *,
                           background: bool) -> None:
    """Load the cache entry of ``result``'s key, or start its build.

    An entry that fails its checks (truncated, foreign, corrupt) is removed
    and built again; a key whose last build failed keeps the interpreter.
    """
    entry = result.path(".so")
    if entry.exists():
        loaded = _load(result.function, entry)
        if loaded is not None:
            result.settle(loaded)
            return
        entry.unlink(missing_ok=True)
    if result.path(".failed").exists():
        result.settle(None)
    else:
        result.start(compiler, source, background=background)


@dataclass(frozen=True)
class CacheSummary:
    """What the cache folder holds (``dualarm-opt cache``)."""

    #: The folder, or None when the cache is off.
    folder: Path | None
    #: Compiled libraries, one a function, compiler and source.
    libraries: int
    #: Keys whose build failed (kept on the interpreter until the cache is cleared).
    failed: int
    #: Bytes of every file in the folder.
    size_bytes: int


def _cache_files(folder: Path | None) -> list[Path]:
    """The files in the cache folder (none when it is off or absent)."""
    if folder is None or not folder.is_dir():
        return []
    return [path for path in folder.iterdir() if path.is_file()]


def cache_summary() -> CacheSummary:
    """Count the cache folder's libraries, failure markers and bytes."""
    folder = cache_folder()
    files = _cache_files(folder)
    visible = [path for path in files if not path.name.startswith(".")]
    return CacheSummary(folder, sum(p.suffix == ".so" for p in visible),
                        sum(p.suffix == ".failed" for p in visible),
                        sum(p.stat().st_size for p in files))


def clear_cache() -> int:
    """Remove every file of the cache folder; return how many were removed.

    A process that loaded a library keeps it (the code stays mapped); the
    next one builds it again.
    """
    removed = 0
    for path in _cache_files(cache_folder()):
        path.unlink(missing_ok=True)
        removed += 1
    return removed


def compiled(function: ca.Function) -> ca.Function | None:
    """``function``'s machine code if it is ready now, else None (the interpreter serves).

    The result takes the same inputs and gives the same outputs, bit for bit
    (checked on one deterministic probe input each time a library is loaded).
    A function not yet in the cache starts a build (see the module docstring).
    """
    return build(function).poll()
