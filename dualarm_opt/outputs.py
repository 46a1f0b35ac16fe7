"""Output files and folders that are complete or absent, never half-written.

A single file is written to a temporary file beside it and renamed into place
(:func:`write_atomic`); several files of one run are all renamed into place
or none is (:func:`write_all_atomic`). A results folder (:class:`.ResultFolder`) is filled in
a hidden temporary folder beside it, ``.NAME.incomplete-XXXX`` holding an
``INCOMPLETE.txt``, and swapped into place when everything is written. A run
stopped by Ctrl-C, SIGTERM or an error removes that folder and leaves the
previous results untouched; a run killed outright leaves a folder whose name
and contents say it is incomplete. A Ctrl-C that a library caught earlier
(:mod:`dualarm_opt.interrupts`) stops the run before anything is renamed into
place, and signals are held while the renames run. Every check that can fail
is made before any work starts.
"""

from __future__ import annotations

import csv
import io
import os
import shutil
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from types import TracebackType
from typing import Any

from dualarm_opt.exceptions import OutputPathError
from dualarm_opt.interrupts import check, deferred

#: File that marks a folder as written by this library (so it may be replaced).
MARKER = ".dualarm-opt-results"
#: File inside a folder that is still being written.
INCOMPLETE = "INCOMPLETE.txt"


def _probe_folder(folder: Path) -> None:
    """Raise :class:`.OutputPathError` unless a file can be created in ``folder``."""
    if not folder.is_dir():
        what = "it is a file" if folder.exists() else "the folder does not exist"
        raise OutputPathError(f"cannot write into {folder}: {what}")
    try:
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        raise OutputPathError(f"cannot write into {folder}: {exc.strerror}") from None


def check_output_file(path: str | Path, *, force: bool = False) -> Path:
    """Check, before any work, that ``path`` can be written; return it.

    The folder must exist and be writable, ``path`` must not be a folder, and
    an existing file is only replaced with ``force``.
    """
    if not str(path).strip():
        raise OutputPathError("the output file name is empty")
    file = Path(path)
    try:
        _probe_folder(file.parent if str(file.parent) else Path("."))
        if file.is_dir():
            raise OutputPathError(f"cannot write {file}: it is a folder")
        exists = file.exists()
    except OSError as exc:  # a name too long for the file system, say
        raise OutputPathError(f"cannot write {str(file)[:80]}: {exc.strerror}") from None
    if exists and not force:
        raise OutputPathError(f"{file} exists; pass force=True to overwrite it",
                              parameter="force")
    return file


def csv_text(rows: Iterable[Mapping[str, Any]], columns: Sequence[str] | None = None, *,
             header: bool = True) -> str:
    """CSV text of rows; floats written with 17 significant digits (they read back exactly).

    ``columns`` default to the first row's keys; ``header=False`` leaves the
    header line out (for appending to a file that has one).
    """
    rows = list(rows)
    buffer = io.StringIO()
    fields = list(columns) if columns is not None else list(rows[0])
    writer = csv.DictWriter(buffer, fieldnames=fields, lineterminator="\n")
    if header:
        writer.writeheader()
    for row in rows:
        writer.writerow({k: (f"{v:.17g}" if isinstance(v, float) else v) for k, v in row.items()})
    return buffer.getvalue()


def _umask() -> int:
    """The process's umask (read by setting it and setting it back)."""
    umask = os.umask(0)
    os.umask(umask)
    return umask


def _write_temporary(file: Path, data: str | bytes) -> Path:
    """Write ``data`` to a temporary file beside ``file``; return the temporary's path.

    The file gets the mode the umask gives any new file (0644 under the
    usual 022), not the private 0600 of a temporary file.
    """
    fd, temp = tempfile.mkstemp(dir=file.parent, prefix=f".{file.name}.", suffix=".tmp")
    try:
        os.fchmod(fd, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as f:
            f.write(data.encode() if isinstance(data, str) else data)
    except BaseException:
        Path(temp).unlink(missing_ok=True)
        raise
    return Path(temp)


def write_all_atomic(files: Mapping[Path, str | bytes]) -> None:
    """Write every file through a temporary file; rename them all into place, or none.

    The renames run after the last temporary file is complete, with signals
    held (:func:`~dualarm_opt.interrupts.deferred`), so that a run stopped at
    any moment leaves either every new file or every old one.
    """
    temps: dict[Path, Path] = {}
    try:
        for file, data in files.items():
            temps[file] = _write_temporary(file, data)
        check()
        with deferred():
            for file, temp in temps.items():
                os.replace(temp, file)
    except BaseException:
        for temp in temps.values():
            temp.unlink(missing_ok=True)
        raise


def write_atomic(path: str | Path, data: str | bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file and a rename (see above)."""
    file = Path(path)
    write_all_atomic({file: data})
    return file


class ResultFolder:
    """A results folder written all at once (see the module docstring).

    Parameters
    ----------
    out
        The folder to (re)place. It may not exist yet, be empty, carry the
        library's marker, or hold only files named in ``names``; anything else
        is refused rather than overwritten.
    names
        The files this run writes.

    Raises
    ------
    ~dualarm_opt.exceptions.OutputPathError
        When the folder cannot be created or replaced; raised by the
        constructor, before any work.
    """

    def __init__(self, out: str | Path, names: Iterable[str]) -> None:
        self.out = Path(out)
        self.names = frozenset(names)
        self._check()
        self._temp: Path | None = None

    def _check(self) -> None:
        out = self.out
        try:
            out.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutputPathError(f"cannot create {out.parent}: {exc.strerror}") from None
        _probe_folder(out.parent)
        if not out.exists():
            return
        if not out.is_dir():
            raise OutputPathError(f"cannot write the folder {out}: a file of that name exists")
        entries = list(out.iterdir())
        if any(e.name == MARKER for e in entries):
            return
        for entry in entries:
            if entry.name not in self.names:
                raise OutputPathError(
                    f"{out} holds {entry.name}, which this command does not write; "
                    "choose another folder (out=...) or empty this one", parameter="out")
            if not entry.is_file():
                raise OutputPathError(f"cannot write {entry}: it is a folder")

    def __enter__(self) -> ResultFolder:
        temp = Path(tempfile.mkdtemp(dir=self.out.parent, prefix=f".{self.out.name}.incomplete-"))
        temp.chmod(0o777 & ~_umask())  # mkdtemp makes it private; results are ordinary files
        (temp / INCOMPLETE).write_text(
            f"This folder is incomplete: a run writing {self.out} was stopped before it ended.\n"
        )
        self._temp = temp
        return self

    def path(self, name: str) -> Path:
        """Where to write the file ``name`` during the run."""
        if self._temp is None:
            raise OutputPathError("ResultFolder.path used outside its with-block")
        return self._temp / name

    def final_path(self, name: str) -> Path:
        """Where the file ``name`` is once the run is complete."""
        return self.out / name

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        temp, self._temp = self._temp, None
        if temp is None:
            return
        if exc_type is not None:
            shutil.rmtree(temp, ignore_errors=True)
            return
        try:
            check()
        except BaseException:
            shutil.rmtree(temp, ignore_errors=True)
            raise
        (temp / INCOMPLETE).unlink()
        (temp / MARKER).write_text("Written by dualarm-opt; the next run may replace it.\n")
        with deferred():
            self._swap(temp)

    def _swap(self, temp: Path) -> None:
        if not self.out.exists():
            os.replace(temp, self.out)
            return
        old = Path(tempfile.mkdtemp(dir=self.out.parent, prefix=f".{self.out.name}.old-"))
        os.replace(self.out, old / "previous")
        os.replace(temp, self.out)
        shutil.rmtree(old, ignore_errors=True)
