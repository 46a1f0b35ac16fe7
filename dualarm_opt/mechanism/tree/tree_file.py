"""A tree with loops described in our TOML format: a URDF plus ``[[loops]]``.

The keys (lengths in the URDF, in metres as always)::

    name = "delta"                   # optional; default the file's stem
    urdf = "robot.urdf"              # relative to this file
    output_frame = "eff_frame"       # optional: the frame the mechanism moves
    motors = ["mot1_rod1", "mot1_rod2"]   # optional: the designers' motors (patterns)

    [[loops]]                        # every loop closure
    frames = ["closedloop1_A", "closedloop1_B"]
    type = "6d"                      # or "3d"; default "6d"

    [joint_types]                    # optional: joints re-typed, as robot.yaml's joint_type
    free1 = "SPHERICAL"

    [selection]                      # optional
    actuatable = ["^mot", "^free1_"] # where motors may go (names or regular expressions)

It reads as the robot folder of the same URDF with a ``robot.yaml`` holding
the same loops, motors and re-typed joints
(:mod:`~dualarm_opt.mechanism.tree.robot_folder`). A mechanism file with
``[[limbs]]`` is the other format (:mod:`~dualarm_opt.mechanism.file`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from dualarm_opt.exceptions import MechanismFileError
from dualarm_opt.files import read_toml
from dualarm_opt.mechanism.tree.model import TreeMechanism
from dualarm_opt.mechanism.tree.robot_folder import (
    is_robot_folder,
    load_robot_folder,
    tree_from_convention,
)

#: The keys of a tree file, and of its ``[[loops]]`` and ``[selection]`` tables.
KEYS = ("name", "urdf", "output_frame", "motors", "loops", "joint_types", "selection")
LOOP_KEYS = ("frames", "type")
SELECTION_KEYS = ("actuatable",)


def is_tree_file(path: str | Path) -> bool:
    """Whether ``path`` is a TOML file of this format (it has ``[[loops]]`` or ``urdf``)."""
    file = Path(path)
    if file.suffix != ".toml" or not file.is_file():
        return False
    try:
        data = read_toml(file, "mechanism", MechanismFileError)
    except MechanismFileError:
        return False  # the mechanism-file reader names the error
    return "loops" in data or "urdf" in data


def _checked(value: Any, keys: tuple[str, ...], where: str) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise MechanismFileError(f"{where} must be a table")
    unknown = sorted(set(value) - set(keys))
    if unknown:
        raise MechanismFileError(f"{where}: unknown key {unknown[0]!r}; keys: {', '.join(keys)}")
    return value


def load_tree_file(path: str | Path, output_frame: str | None = None,
                   actuatable: list[str] | None = None) -> TreeMechanism:
    """The mechanism of a tree file (module docstring).

    ``output_frame`` and ``actuatable`` override the file's. Raises
    :class:`~dualarm_opt.exceptions.MechanismFileError` naming the file and
    the problem, as :func:`~dualarm_opt.mechanism.tree.robot_folder.load_robot_folder`.
    """
    file = Path(path)
    data = _checked(read_toml(file, "mechanism", MechanismFileError), KEYS, str(file))
    if not isinstance(data.get("urdf"), str):
        raise MechanismFileError(f"{file}: urdf is missing (the URDF file's path, a string)")
    loops = data.get("loops", [])
    if not isinstance(loops, list):
        raise MechanismFileError(f"{file}: loops must be [[loops]] tables")
    tables = [_checked(t, LOOP_KEYS, f"{file}: [[loops]] {k + 1}") for k, t in enumerate(loops)]
    retyped = data.get("joint_types", {})
    if not isinstance(retyped, dict) or not all(isinstance(v, str) for v in retyped.values()):
        raise MechanismFileError(f"{file}: [joint_types] must be a table of joint = \"TYPE\"")
    output = data.get("output_frame")
    if output is not None and not isinstance(output, str):
        raise MechanismFileError(f"{file}: output_frame must be a frame's name (a string)")
    selection = _checked(data.get("selection", {}), SELECTION_KEYS, f"{file}: [selection]")
    convention = {"closed_loop": [t.get("frames") for t in tables],
                  "type": [t.get("type", "6d") for t in tables],
                  "name_mot": data.get("motors", []),
                  "joint_name": list(retyped), "joint_type": list(retyped.values())}
    chosen = actuatable if actuatable is not None else selection.get("actuatable")
    if chosen is not None and not (isinstance(chosen, list)
                                   and all(isinstance(p, str) for p in chosen)):
        raise MechanismFileError(f"{file}: [selection] actuatable must be a list of names")
    return tree_from_convention(str(data.get("name", file.stem)), file.parent / data["urdf"],
                                convention, file, output_frame or output, chosen)


def is_tree_spec(spec: str | Path) -> bool:
    """Whether ``spec`` names a tree: a robot folder, its ``robot.yaml``, or a tree file."""
    return is_robot_folder(spec) or is_tree_file(spec)


def load_tree(spec: str | Path, output_frame: str | None = None,
              actuatable: list[str] | None = None) -> TreeMechanism:
    """The tree ``spec`` names: a robot folder (or its ``robot.yaml``) or a tree file."""
    if is_robot_folder(spec):
        return load_robot_folder(spec, output_frame, actuatable)
    return load_tree_file(spec, output_frame, actuatable)
