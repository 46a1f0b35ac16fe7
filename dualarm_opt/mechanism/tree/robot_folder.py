"""A robot folder of the Pinocchio ecosystem: ``robot.urdf`` plus ``robot.yaml``.

The convention of Gepetto's example-parallel-robots (read by its
``completeRobotLoader``): the URDF is one kinematic tree, and the YAML file
names what the tree alone cannot say:

- ``closed_loop``: pairs of frames held together (link or joint names), and
  ``type``: per pair ``6d`` (placement) or ``3d`` (position), any case,
  ``6d`` where absent;
- ``name_mot``: the designers' motors, each a pattern searched in the joint
  names (a plain name matches the joints whose names contain it, as the
  set's ``ActuationModel`` matches them; a regular expression works too);
- ``joint_name`` and ``joint_type``: joints re-typed: ``SPHERICAL`` (three
  revolute joints about the joint frame's x, y and z axes, named
  ``NAME_X``, ``NAME_Y``, ``NAME_Z``), ``UJOINT_AB`` with A, B among X, Y, Z
  (two revolute joints about its A then its B axis, ``NAME_A`` and
  ``NAME_B``, as that loader names them), ``FIXED``; the joint's name stays
  the name of its child link's frame. Three revolute joints stand for a
  spherical one away from the middle axis at a right angle to the others
  (at the file's pose they are orthogonal). A ``joint_name`` the URDF
  lacks is skipped with a warning, as that loader skips it.

The output frames are ``output_frame`` when given (names separated by
commas), else the URDF's frames that :data:`OUTPUT_FRAMES` names (the set's
names for a foot or an effector: both feet of a biped), else none. The URDF's meshes are never read.
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from dualarm_opt.exceptions import InvalidParameterError, MechanismFileError, UnknownNameError
from dualarm_opt.mechanism.joint import Joint
from dualarm_opt.mechanism.tree.model import TreeMechanism
from dualarm_opt.mechanism.tree.parts import LoopClosure, TreeFrame
from dualarm_opt.mechanism.urdf import TreeJoint, urdf_tree
from dualarm_opt.mechanism.visual_source import VisualSource

#: The URDF and YAML file names of a robot folder.
URDF_NAME, YAML_NAME = "robot.urdf", "robot.yaml"
#: The frames taken as the outputs: the set's feet and effectors, ``foot_frame``,
#: ``effector_frame``, ``eff_frame``, and a second foot's ``foot_left_frame``.
OUTPUT_FRAMES = r"(foot|effector|eff)(_\w+)?_frame"
#: The keys a robot.yaml may have.
YAML_KEYS = ("closed_loop", "type", "name_mot", "joint_name", "joint_type")
_AXES = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


def is_robot_folder(spec: str | Path) -> bool:
    """Whether ``spec`` names a robot folder (or its ``robot.yaml``) rather than a built-in."""
    path = Path(spec)
    return path.is_dir() or path.name == YAML_NAME


def _files(spec: str | Path) -> tuple[Path, Path]:
    path = Path(spec)
    folder = path.parent if path.name == YAML_NAME else path
    urdf, yaml_file = folder / URDF_NAME, folder / YAML_NAME
    for file in (urdf, yaml_file):
        if not file.is_file():
            raise MechanismFileError(f"{folder}: a robot folder needs {URDF_NAME} and "
                                     f"{YAML_NAME}; {file.name} is missing")
    return urdf, yaml_file


def _read_yaml(file: Path) -> dict[str, Any]:
    import yaml  # type: ignore[import-untyped]  # only robot folders need it

    try:
        data = yaml.safe_load(file.read_text(encoding="utf-8"))
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise MechanismFileError(f"{file}: not a readable YAML file ({first})") from None
    if not isinstance(data, dict):
        raise MechanismFileError(f"{file}: a mapping of {', '.join(YAML_KEYS)} is needed")
    unknown = sorted(set(data) - set(YAML_KEYS))
    if unknown:
        raise MechanismFileError(f"{file}: unknown key {unknown[0]!r}; the keys are "
                                 f"{', '.join(YAML_KEYS)}")
    return data


def _strings(data: dict[str, Any], key: str, file: Path) -> list[str]:
    value = data.get(key, [])
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise MechanismFileError(f"{file}: {key} must be a list of names")
    return list(value)


def _loops(data: dict[str, Any], file: Path) -> list[LoopClosure]:
    pairs = data.get("closed_loop", [])
    kinds = data.get("type", ["6d"] * len(pairs) if isinstance(pairs, list) else [])
    if not isinstance(pairs, list) or not all(
            isinstance(p, list) and len(p) == 2 and all(isinstance(f, str) for f in p)
            for p in pairs):
        raise MechanismFileError(f"{file}: closed_loop must be a list of pairs of frame names")
    if not isinstance(kinds, list) or len(kinds) != len(pairs):
        raise MechanismFileError(f"{file}: type needs one of 6d, 3d per closed_loop pair "
                                 f"({len(pairs)})")
    loops = []
    for (a, b), kind in zip(pairs, kinds, strict=True):
        try:
            loops.append(LoopClosure(a, b, str(kind).lower()))  # type: ignore[arg-type]
        except InvalidParameterError as exc:
            raise MechanismFileError(f"{file}: {exc}") from None
    return loops


def _split(tj: TreeJoint, axes: str) -> list[TreeJoint]:
    """A joint re-typed as revolute joints about its frame's ``axes``, its child link last."""
    joint = tj.joint
    out, parent = [], tj.parent
    for k, axis in enumerate(axes):
        name = f"{joint.name}_{axis}"
        last = k == len(axes) - 1
        child = tj.child if last else name
        origin = joint.origin if k == 0 else np.eye(4)
        out.append(TreeJoint(Joint(name, "continuous", origin, np.array(_AXES[axis]),
                                   inertia=joint.inertia if last else None), parent, child))
        parent = child
    return out


def _wanted_types(joints: tuple[TreeJoint, ...], data: dict[str, Any],
                  file: Path) -> dict[str, str]:
    """The re-typed joints by name; those the URDF lacks or fixes are skipped, as upstream."""
    names = _strings(data, "joint_name", file)
    kinds = _strings(data, "joint_type", file)
    if len(names) != len(kinds):
        raise MechanismFileError(f"{file}: joint_type needs one type per joint_name "
                                 f"({len(names)}), got {len(kinds)}")
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise MechanismFileError(f"{file}: joint_name {twice[0]!r} is re-typed twice")
    movable = {tj.joint.name for tj in joints if tj.joint.kind != "fixed"}
    skipped = [name for name in names if name not in movable]
    if skipped:  # completeRobotLoader skips them too (disney_robot names one)
        warnings.warn(f"{file}: joint_name {', '.join(map(repr, skipped))} not a moving joint "
                      "of the URDF: not re-typed", UserWarning, stacklevel=4)
    return {n: k for n, k in zip(names, kinds, strict=True) if n in movable}


def _retyped(joints: tuple[TreeJoint, ...], data: dict[str, Any],
             file: Path) -> tuple[list[TreeJoint], dict[str, TreeFrame]]:
    """The joints with ``joint_name``'s re-typed, and the frames their names keep."""
    wanted = _wanted_types(joints, data, file)
    taken = {tj.child for tj in joints} | {tj.joint.name for tj in joints}
    out: list[TreeJoint] = []
    frames: dict[str, TreeFrame] = {}
    for tj in joints:
        kind = wanted.get(tj.joint.name)
        ujoint = re.fullmatch(r"UJOINT_?([XYZ])([XYZ])", kind or "")
        if kind is None:
            out.append(tj)
        elif kind == "FIXED":
            j = tj.joint
            out.append(TreeJoint(Joint(j.name, "fixed", j.origin, j.axis, inertia=j.inertia),
                                 tj.parent, tj.child))
        elif kind == "SPHERICAL" or (ujoint and ujoint[1] != ujoint[2]):
            parts = _split(tj, "XYZ" if ujoint is None else ujoint[1] + ujoint[2])
            clash = sorted({n for p in parts for n in (p.joint.name, p.child)
                            if n != tj.child} & taken)
            if clash:
                raise MechanismFileError(f"{file}: re-typing {tj.joint.name!r} as {kind} names "
                                         f"a joint {clash[0]!r}, but the URDF has a link or "
                                         "joint of that name")
            out.extend(parts)
            frames[tj.joint.name] = TreeFrame(tj.child)
        else:
            raise MechanismFileError(f"{file}: joint {tj.joint.name!r}: joint_type {kind!r} is "
                                     "not one of SPHERICAL, FIXED, UJOINT_AB (A, B two of X, Y, "
                                     "Z)")
    return out, frames


def motor_joints(patterns: list[str], names: tuple[str, ...], where: str,
                 required: bool = False) -> list[str]:
    """The joints ``patterns`` name (each searched in the names); one matching none is an error.

    ``required``: at least one pattern is needed (``actuatable``; the
    designers' motors may be none).
    """
    if required and not patterns:
        raise MechanismFileError(f"{where}: no joint pattern given: no motor could go anywhere")
    found: list[str] = []
    for pattern in patterns:
        if not pattern:
            raise MechanismFileError(f"{where}: an empty motor pattern matches every joint; "
                                     "name the joints")
        try:
            matches = [n for n in names if re.search(pattern, n)]
        except re.error as exc:
            raise MechanismFileError(f"{where}: motor pattern {pattern!r} is not a regular "
                                     f"expression ({exc})") from None
        if not matches:
            raise MechanismFileError(f"{where}: motor pattern {pattern!r} matches no "
                                     "independent joint")
        found += [m for m in matches if m not in found]
    return found


def load_robot_folder(spec: str | Path, output_frame: str | None = None,
                      actuatable: list[str] | None = None) -> TreeMechanism:
    """The closed-loop mechanism of a robot folder (module docstring).

    Parameters
    ----------
    spec
        The folder, or its ``robot.yaml``.
    output_frame
        The frames the mechanism moves, separated by commas; default the
        frames that :data:`OUTPUT_FRAMES` names.
    actuatable
        Patterns of the joints a motor may go on (as ``name_mot``'s); default all.

    Raises
    ------
    ~dualarm_opt.exceptions.MechanismFileError
        Naming the file and the problem: a missing file, unreadable YAML, an
        unknown key, an unknown joint type, a pattern that matches no joint,
        a loop or output frame the URDF lacks; and what
        :func:`~dualarm_opt.mechanism.urdf.urdf_tree` refuses.
    """
    urdf, yaml_file = _files(spec)
    return tree_from_convention(urdf.parent.name, urdf, _read_yaml(yaml_file), yaml_file,
                                output_frame, actuatable)


def tree_from_convention(name: str, urdf: Path, data: dict[str, Any], where: Path,
                         output_frame: str | None,
                         actuatable: list[str] | None) -> TreeMechanism:
    """The mechanism of a URDF and the keys of a robot.yaml in ``data`` (read from ``where``)."""
    tree = urdf_tree(urdf)
    joints, frames = _retyped(tree.joints, data, where)
    loops = _loops(data, where)
    names = tuple(tj.joint.name for tj in joints if tj.joint.independent)
    motors = motor_joints(_strings(data, "name_mot", where), names, str(where))
    allowed = None if actuatable is None else motor_joints(actuatable, names, "actuatable",
                                                           required=True)
    if output_frame is not None:
        outputs = [f for f in str(output_frame).split(",") if f]
        if not outputs:
            raise MechanismFileError(f"{where}: output_frame {output_frame!r} names no frame")
    else:
        named = dict.fromkeys(n for tj in joints for n in (tj.joint.name, tj.child))
        outputs = [n for n in named if re.fullmatch(OUTPUT_FRAMES, n)]
    try:
        return TreeMechanism(name, tree.root, joints, loops, output_frames=outputs,
                             motors=motors, actuatable=allowed, frames=frames,
                             visuals=(VisualSource(urdf),))
    except UnknownNameError as exc:
        raise MechanismFileError(f"{where}: {exc}; frames are the URDF's link and joint "
                                 "names") from None
