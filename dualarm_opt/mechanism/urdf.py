"""The joints of one limb read from a URDF file (with yourdfpy; meshes are never loaded).

A URDF may describe more than the limb (hands, fingers, other branches):
only the path of joints from ``base_link`` to ``tip_link`` counts. Lengths
are converted from the URDF's metres to mm.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

import numpy as np

from dualarm_opt.exceptions import InvalidParameterError, MechanismFileError
from dualarm_opt.mechanism.joint import KINDS, Joint, Mimic

#: Metres to millimetres.
MM_PER_M = 1000.0


def _load(path: Path) -> Any:
    from yourdfpy import URDF  # imported here: only mechanism files need it

    if not path.is_file():
        raise MechanismFileError(f"URDF file not found: {path}")
    # yourdfpy logs its parse errors too; the one error raised below names the problem,
    # so its logger is quiet while it loads (and restored after).
    logger = logging.getLogger("yourdfpy")
    level = logger.level
    logger.setLevel(logging.CRITICAL + 1)
    try:
        return URDF.load(str(path), build_scene_graph=False, build_collision_scene_graph=False,
                         load_meshes=False, load_collision_meshes=False)
    except Exception as exc:  # yourdfpy and lxml raise many kinds; each is a bad file
        message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise MechanismFileError(f"{path}: not a readable URDF file ({message})") from None
    finally:
        logger.setLevel(level)


def _check_tree(robot: Any, path: Path) -> dict[str, Any]:
    """Check that the links of ``robot`` form a tree; return each link's parent joint.

    Link and joint names are unique, every joint joins two links of the file,
    no link has two parent joints and no link is its own ancestor (a loop of
    joints). Several roots (separate trees) are allowed: the limb uses only
    the path from its base link to its tip link.
    """
    links: set[str] = set()
    for link in robot.robot.links:
        if link.name in links:
            raise MechanismFileError(f"{path}: link {link.name!r} is defined twice; link names "
                                     "must be unique")
        links.add(link.name)
    names: set[str] = set()
    parents: dict[str, Any] = {}
    for joint in robot.robot.joints:
        if joint.name in names:
            raise MechanismFileError(f"{path}: joint {joint.name!r} is defined twice; joint "
                                     "names must be unique")
        names.add(joint.name)
        for role in ("parent", "child"):
            if getattr(joint, role) not in links:
                raise MechanismFileError(
                    f"{path}: joint {joint.name!r}: {role} link {getattr(joint, role)!r} is not "
                    "a link of this URDF")
        if joint.child in parents:
            raise MechanismFileError(
                f"{path}: joint {joint.name!r} gives link {joint.child!r} a second parent joint "
                f"(the first is {parents[joint.child].name!r}); the links of a URDF must form a "
                "tree, each link with at most one parent joint")
        parents[joint.child] = joint
    order = {joint.name: k for k, joint in enumerate(robot.robot.joints)}
    done: set[str] = set()  # links known to lead up to a root
    for start in (link.name for link in robot.robot.links):  # in file order: deterministic
        trail: list[str] = []
        on_trail: set[str] = set()
        link = start
        while link in parents and link not in done:
            if link in on_trail:  # the parents lead back to a link already met: a loop
                loop = [parents[link]]
                while loop[-1].parent != link:
                    loop.append(parents[loop[-1].parent])
                closing = max(loop, key=lambda j: order[j.name])  # the last one in the file
                joints = f"{len(loop)} joint" + ("s" if len(loop) > 1 else "")
                raise MechanismFileError(
                    f"{path}: joint {closing.name!r} (parent {closing.parent!r}, child "
                    f"{closing.child!r}) closes a loop of {joints}; the links of a URDF must "
                    "form a tree (no link may be its own ancestor)")
            trail.append(link)
            on_trail.add(link)
            link = parents[link].parent
        done.update(trail)
    return parents


def _chain(robot: Any, path: Path, base_link: str, tip_link: str) -> list[Any]:
    parents = _check_tree(robot, path)
    links = {link.name for link in robot.robot.links}
    for key, link in (("base_link", base_link), ("tip_link", tip_link)):
        if link not in links:
            raise MechanismFileError(f"{path}: {key} {link!r} is not a link of this URDF")
    chain, link = [], tip_link
    while link != base_link:  # ends: the links form a tree (checked above)
        joint = parents.get(link)
        if joint is None:
            raise MechanismFileError(f"{path}: no chain of joints leads from {base_link!r} to "
                                     f"{tip_link!r}")
        chain.append(joint)
        link = joint.parent
    return chain[::-1]


def _joint(urdf_joint: Any, path: Path) -> Joint:
    kind = urdf_joint.type
    if kind not in KINDS:
        raise MechanismFileError(
            f"{path}: joint {urdf_joint.name!r} has type {kind!r}; supported: {', '.join(KINDS)}")
    origin = np.eye(4) if urdf_joint.origin is None else np.array(urdf_joint.origin, dtype=float)
    origin[:3, 3] *= MM_PER_M
    axis = np.array([1.0, 0.0, 0.0] if urdf_joint.axis is None else urdf_joint.axis, dtype=float)
    scale = MM_PER_M if kind == "prismatic" else 1.0
    lower, upper = -np.inf, np.inf
    if kind in ("revolute", "prismatic"):
        limit = urdf_joint.limit
        if limit is None or limit.lower is None or limit.upper is None:
            raise MechanismFileError(f"{path}: joint {urdf_joint.name!r} ({kind}) needs "
                                     "<limit lower=... upper=...>")
        lower, upper = float(limit.lower) * scale, float(limit.upper) * scale
    mimic = None
    if urdf_joint.mimic is not None:
        mimic = Mimic(urdf_joint.mimic.joint,
                      1.0 if urdf_joint.mimic.multiplier is None else urdf_joint.mimic.multiplier,
                      0.0 if urdf_joint.mimic.offset is None else urdf_joint.mimic.offset * scale)
    try:
        return Joint(urdf_joint.name, kind, origin, axis, lower, upper, mimic)
    except InvalidParameterError as exc:
        raise MechanismFileError(f"{path}: {exc}") from None


def limb_joints(path: str | Path, base_link: str, tip_link: str) -> tuple[Joint, ...]:
    """The joints from ``base_link`` to ``tip_link`` of a URDF file, lengths in mm.

    Raises :class:`~dualarm_opt.exceptions.MechanismFileError` naming the file
    and the element: an unreadable file, links that do not form a tree (a
    loop of joints, a link with two parent joints, a joint to an unknown
    link, a name defined twice), an unknown link, no chain between the links,
    an unsupported joint type, a missing limit.
    """
    file = Path(path)
    return tuple(_joint(j, file) for j in _chain(_load(file), file, base_link, tip_link))
