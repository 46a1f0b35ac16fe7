"""The example files shipped with the package, copied into a folder (``dualarm-opt examples``).

A pip-installed package keeps its files in ``site-packages``; this copies the
built-in mechanisms' files, their URDFs and an example spec of each study
into a folder of the user's, where they can be read, run and edited. Each
file is written whole (:func:`~dualarm_opt.outputs.write_atomic`); other
files in the folder are left alone, and an existing example file is only
replaced with ``force``.
"""

from __future__ import annotations

import contextlib
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING

from dualarm_opt.exceptions import OutputPathError
from dualarm_opt.outputs import check_output_file, write_atomic

if TYPE_CHECKING:  # importlib.resources.abc is Python 3.11's
    from importlib.abc import Traversable

#: Every example file, by name, with what it is.
EXAMPLE_FILES: dict[str, str] = {
    "paper.toml": "the paper's dual-arm robot as a mechanism file (two paper_arm.urdf limbs)",
    "paper_arm.urdf": "one arm of the paper's robot, its parallelograms as mimic joints",
    "dual_panda.toml": "two Franka Emika Panda arms holding a box (the built-in dual-panda)",
    "panda_arm.urdf": "the Panda arm: published joint origins and limits, link inertials",
    "LICENSE-franka_ros": "the licence of panda_arm.urdf's inertials and meshes (franka_ros)",
    "NOTICE-franka_ros": "where panda_arm.urdf's inertials come from (meshes/NOTICE: its meshes)",
    "panda_ur5.toml": "a Panda and a UR5 holding a box: two different arms, a found home",
    "ur5_arm.urdf": "the UR5 arm: example-robot-data's joint origins, limits and inertials",
    "LICENSE-example-robot-data": "the licence of ur5_arm.urdf and its meshes (BSD 3-Clause)",
    "meshes": "the Panda's and the UR5's link shapes (example-robot-data's collision STLs)",
    "study_panda_ur5.toml": "the whole study of the Panda + UR5 pair (dualarm-opt study)",
    "study_paper.toml": "the paper's robot through the study pipeline (as dualarm-opt paper)",
    "sweep_paper.toml": "a 3 x 3 design sweep of the paper's robot (dualarm-opt sweep)",
    "design_paper.toml": "l2 and l3 of the paper's robot by optimisation (dualarm-opt design)",
}


def copy_examples(out: str | Path, *, force: bool = False) -> list[Path]:
    """Copy every file and folder of :data:`EXAMPLE_FILES` into ``out``; return their paths.

    The folder is created if needed. Every check is made before the first
    copy, and a folder created for a copy that then cannot be made is
    removed again: a refused call leaves nothing behind.

    Raises
    ------
    ~dualarm_opt.exceptions.OutputPathError
        When ``out`` cannot be created or written (a name too long for the
        file system, say), or already holds an example file and ``force``
        is not given.
    """
    if not str(out).strip():
        raise OutputPathError("the examples folder name is empty")
    folder = Path(out)
    targets = [folder / name for name in EXAMPLE_FILES]
    try:
        _check_folder(folder, targets, force)
    except OSError as exc:  # a name too long for the file system, say
        raise OutputPathError(f"cannot copy into {_shown(folder)}: {exc.strerror}") from None
    data = resources.files("dualarm_opt") / "data"
    files = [(folder / name, source) for name in EXAMPLE_FILES
             for name, source in _files(name, data / name)]
    created = _make_folder(folder)
    try:
        for target, _ in files:
            created += _make_folder(target.parent)
            check_output_file(target, force=True)
    except OutputPathError:
        _remove(created)
        raise
    for target, source in files:
        write_atomic(target, source.read_bytes())
    return targets


def _files(name: str, source: Traversable) -> list[tuple[str, Traversable]]:
    """The file ``name``, or every file under the folder ``name``, with where it is read."""
    if source.is_file():
        return [(name, source)]
    return [found for child in sorted(source.iterdir(), key=lambda c: c.name)
            for found in _files(f"{name}/{child.name}", child)]


def _shown(path: Path) -> str:
    """``path`` for a message: at most 80 characters (a refused name can be very long)."""
    text = str(path)
    return text if len(text) <= 80 else f"{text[:77]}..."


def _check_folder(folder: Path, targets: list[Path], force: bool) -> None:
    """Refuse a folder that is a file, or holds example files without ``force``.

    Raises :class:`OSError` where the file system cannot even look the names up.
    """
    if folder.exists() and not folder.is_dir():
        raise OutputPathError(f"cannot copy into {_shown(folder)}: it is a file")
    existing = [t.name for t in targets if t.exists()]
    if existing and not force:
        raise OutputPathError(f"{_shown(folder)} already holds {', '.join(existing)}; "
                              "give force=True to replace them", parameter="force")


def _make_folder(folder: Path) -> list[Path]:
    """Create ``folder`` and its missing parents; return those created, outermost first.

    On failure the ones already created are removed again and
    :class:`.OutputPathError` names the folder.
    """
    missing = [p for p in (folder, *folder.parents) if not p.exists()][::-1]
    created: list[Path] = []
    for path in missing:
        try:
            path.mkdir()
        except FileExistsError:
            continue
        except OSError as exc:
            _remove(created)
            raise OutputPathError(f"cannot create {_shown(folder)}: {exc.strerror}") from None
        created.append(path)
    return created


def _remove(created: list[Path]) -> None:
    """Remove the (empty) folders ``created``, innermost first."""
    for path in reversed(created):
        with contextlib.suppress(OSError):
            path.rmdir()
