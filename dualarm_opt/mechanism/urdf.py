"""The joints of one limb read from a URDF file (with yourdfpy; meshes are never loaded).

A URDF may describe more than the limb (hands, fingers, other branches):
only the path of joints from ``base_link`` to ``tip_link`` counts. Lengths
are converted from the URDF's metres to mm.

Each link of that path after the base link may have an ``<inertial>``: it
becomes the ``inertia`` of the joint whose child the link is
(:class:`~dualarm_opt.mechanism.inertia.LinkInertia`, in the link frame:
the centre of mass is the ``<origin>``'s xyz in mm, the tensor ``R I R^T``
with ``R`` the ``<origin>``'s roll-pitch-yaw, in kg m^2). A link without
one is massless. The base link's inertial is ignored (it does not move),
and links beyond the tip link (a hand, fingers) are not part of the limb:
their mass belongs to the payload.
"""

from __future__ import annotations

import logging
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from xml.etree import ElementTree

import numpy as np

from dualarm_opt.exceptions import InvalidParameterError, MechanismFileError
from dualarm_opt.mechanism.inertia import LinkInertia
from dualarm_opt.mechanism.joint import KINDS, Joint, Mimic, transform_from
from dualarm_opt.mechanism.limb import MAX_LIMB_JOINTS
from dualarm_opt.rotations import matrix_from_rpy
from dualarm_opt.units import MM_PER_M

#: The numeric attributes of a joint's elements that the limb uses, and how many numbers each
#: holds; ``_check_numbers`` requires them to be finite.
JOINT_NUMBERS = {"origin": {"xyz": 3, "rpy": 3}, "axis": {"xyz": 3},
                 "limit": {"lower": 1, "upper": 1, "effort": 1, "velocity": 1},
                 "mimic": {"multiplier": 1, "offset": 1}}
#: The six attributes of an ``<inertia>`` element, all required (as urdfdom requires them).
INERTIA_ATTRIBUTES = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def _parse_xml(path: Path) -> ElementTree.Element:
    """The root element of a well-formed URDF file, or one line naming what is wrong.

    yourdfpy retries a file it cannot parse in lxml's *recover* mode, which
    silently drops what it cannot read (a half-written file loses its last
    joints) or fails with an unhelpful message; the strict parse here comes
    first, so only well-formed XML reaches it.
    """
    try:
        root = ElementTree.parse(path).getroot()
    except ElementTree.ParseError as exc:
        raise MechanismFileError(f"{path}: not a well-formed XML file ({exc}); a URDF file "
                                 "is XML with a <robot name=...> root element") from None
    if root.tag != "robot" or not root.get("name"):
        raise MechanismFileError(f"{path}: the root element is <{root.tag}"
                                 f"{' name=...' if root.get('name') else ''}>; a URDF file "
                                 "needs a <robot name=...> root element")
    return root


def _check_numbers(root: ElementTree.Element, path: Path) -> None:
    """Every numeric attribute of every joint (:data:`JOINT_NUMBERS`) holds finite numbers."""
    for joint in root.findall("joint"):  # as yourdfpy reads them: children of <robot>
        name = joint.get("name")
        if not name:
            raise MechanismFileError(f"{path}: a <joint> has no name attribute; every joint "
                                     "needs a unique name")
        for tag, attributes in JOINT_NUMBERS.items():
            element = joint.find(tag)
            if element is None:
                continue
            for attribute, count in attributes.items():
                _numbers(element, attribute, count, f"joint {name!r}", path)


def _numbers(element: ElementTree.Element, attribute: str, count: int, owner: str,
             path: Path) -> list[float] | None:
    """The ``count`` finite numbers of an element's attribute, None if it is absent.

    Anything else is one line naming the file, ``owner`` (the joint or link)
    and the attribute.
    """
    text = element.get(attribute)
    if text is None:
        return None
    try:
        values = [float(v) for v in text.split()]
    except ValueError:
        values = []
    if len(values) != count or not np.all(np.isfinite(values)):
        what = f"{count} finite numbers" if count > 1 else "a finite number"
        raise MechanismFileError(f"{path}: {owner}: <{element.tag} {attribute}={text!r}> must "
                                 f"be {what}")
    return values


def _inertia(link: ElementTree.Element | None, name: str, path: Path) -> LinkInertia | None:
    """The ``<inertial>`` of the link element ``link`` in its link frame, None without one.

    Its ``<mass value>`` and the six attributes of its ``<inertia>`` are
    required, its ``<origin>`` optional (default: the link frame). A link
    has at most one ``<inertial>`` (as in urdfdom): a second one would be
    silently ignored, so it is refused; so is a link of mass 0 with a
    nonzero tensor (no body has one).
    """
    inertials = [] if link is None else link.findall("inertial")
    owner = f"link {name!r}"
    if len(inertials) > 1:
        raise MechanismFileError(f"{path}: {owner} has {len(inertials)} <inertial> elements; "
                                 "a link has at most one (merge them into one body)")
    if not inertials:
        return None
    inertial = inertials[0]
    mass = inertial.find("mass")
    value = None if mass is None else _numbers(mass, "value", 1, owner, path)
    if value is None:
        raise MechanismFileError(f"{path}: {owner}: <inertial> needs <mass value=...> [kg]")
    tensor = inertial.find("inertia")
    entries = {a: None if tensor is None else _numbers(tensor, a, 1, owner, path)
               for a in INERTIA_ATTRIBUTES}
    if tensor is None or any(v is None for v in entries.values()):
        raise MechanismFileError(f"{path}: {owner}: <inertial> needs <inertia "
                                 f"{'=... '.join(INERTIA_ATTRIBUTES)}=...> [kg m^2]")
    ixx, ixy, ixz, iyy, iyz, izz = (v[0] for v in entries.values() if v is not None)
    origin = inertial.find("origin")
    xyz, rpy = ((None if origin is None else _numbers(origin, key, 3, owner, path))
                or [0.0, 0.0, 0.0] for key in ("xyz", "rpy"))
    frame = transform_from(np.array(xyz) * MM_PER_M, matrix_from_rpy(rpy))
    if value[0] == 0 and any(v != 0 for v in (ixx, ixy, ixz, iyy, iyz, izz)):
        raise MechanismFileError(f"{path}: {owner}: <inertial> has mass 0 but a nonzero "
                                 "<inertia>: a body without mass has no rotational inertia "
                                 "(give the link its mass, or zeros)")
    try:
        body = LinkInertia(value[0], (0.0, 0.0, 0.0),
                           ((ixx, ixy, ixz), (ixy, iyy, iyz), (ixz, iyz, izz)))
        return body.transformed(frame)
    except InvalidParameterError as exc:
        raise MechanismFileError(f"{path}: {owner}: <inertial>: {exc}") from None


def load_urdf(path: Path) -> tuple[Any, ElementTree.Element]:
    """The yourdfpy robot of a URDF file (no mesh loaded) and its XML root, both checked."""
    from yourdfpy import URDF  # imported here: only mechanism files need it

    if not path.is_file():
        raise MechanismFileError(f"URDF file not found: {path}")
    root = _parse_xml(path)
    _check_numbers(root, path)
    # yourdfpy logs its parse errors too; the one error raised below names the problem,
    # so its logger is quiet while it loads (and restored after).
    logger = logging.getLogger("yourdfpy")
    level = logger.level
    logger.setLevel(logging.CRITICAL + 1)
    try:
        with warnings.catch_warnings():  # the checks after loading name any bad number
            warnings.simplefilter("ignore", RuntimeWarning)
            robot = URDF.load(str(path), build_scene_graph=False,
                              build_collision_scene_graph=False, load_meshes=False,
                              load_collision_meshes=False)
    except Exception as exc:  # yourdfpy and lxml raise many kinds; each is a bad file
        message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise MechanismFileError(f"{path}: not a readable URDF file ({message})") from None
    finally:
        logger.setLevel(level)
    counts = (len(robot.robot.links), len(robot.robot.joints))
    if counts != (len(root.findall("link")), len(root.findall("joint"))):
        raise MechanismFileError(f"{path}: yourdfpy read {counts[0]} links and {counts[1]} "
                                 "joints, not those of the file")  # never seen: a safeguard
    return robot, root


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
    if len(chain) > MAX_LIMB_JOINTS:
        raise MechanismFileError(
            f"{path}: the chain from {base_link!r} to {tip_link!r} has {len(chain)} joints "
            f"(joint {chain[-1 - MAX_LIMB_JOINTS].name!r} is number {MAX_LIMB_JOINTS + 1} from "
            f"the base); a limb may have at most {MAX_LIMB_JOINTS} (MAX_LIMB_JOINTS)")
    return chain[::-1]


def _joint(urdf_joint: Any, path: Path, inertia: LinkInertia | None,
           unlimited: bool = False) -> Joint:
    """The joint of a URDF joint element; ``unlimited``: a joint may lack limits."""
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
        missing = limit is None or limit.lower is None or limit.upper is None
        if unlimited and not missing and float(limit.lower) >= float(limit.upper):
            missing = True  # Pinocchio writes 0 and 0 where a URDF gives no limits
        if missing and unlimited:
            kind = "continuous" if kind == "revolute" else kind
        elif missing:
            raise MechanismFileError(f"{path}: joint {urdf_joint.name!r} ({kind}) needs "
                                     "<limit lower=... upper=...>")
        else:
            lower, upper = float(limit.lower) * scale, float(limit.upper) * scale
    mimic = None
    if urdf_joint.mimic is not None:
        if not urdf_joint.mimic.joint:
            raise MechanismFileError(f"{path}: joint {urdf_joint.name!r}: <mimic> needs a joint "
                                     "attribute naming the independent joint it follows")
        mimic = Mimic(urdf_joint.mimic.joint,
                      1.0 if urdf_joint.mimic.multiplier is None else urdf_joint.mimic.multiplier,
                      0.0 if urdf_joint.mimic.offset is None else urdf_joint.mimic.offset * scale)
    try:
        return Joint(urdf_joint.name, kind, origin, axis, lower, upper, mimic, inertia)
    except InvalidParameterError as exc:
        raise MechanismFileError(f"{path}: {exc}") from None


def _check_mimics(joints: tuple[Joint, ...], names: set[str], path: Path, base_link: str,
                  tip_link: str) -> None:
    """Every mimic joint of the chain follows another, independent joint of the same chain."""
    chain = {joint.name: joint for joint in joints}
    allowed = (f"a mimic joint must follow another, independent (not fixed, not mimic) joint "
               f"of the chain from {base_link!r} to {tip_link!r}")
    for joint in joints:
        if joint.mimic is None:
            continue
        master = chain.get(joint.mimic.master)
        if joint.mimic.master == joint.name:
            problem = "mimics itself"
        elif master is None:
            where = "is not on that chain" if joint.mimic.master in names else "is not a joint"
            problem = f"mimics {joint.mimic.master!r}, which {where} of this URDF"
        elif not master.independent:
            kind = "a fixed joint" if master.kind == "fixed" else "itself a mimic joint"
            problem = f"mimics {joint.mimic.master!r}, which is {kind}"
        else:
            continue
        raise MechanismFileError(f"{path}: joint {joint.name!r} {problem}; {allowed}")


@dataclass(frozen=True)
class LimbChain:
    """The chain of a URDF file from a base link to a tip link.

    Attributes
    ----------
    joints
        Its joints from the base link, lengths in mm.
    links
        The child link of each joint.
    """

    joints: tuple[Joint, ...]
    links: tuple[str, ...]


def limb_chain(path: str | Path, base_link: str, tip_link: str) -> LimbChain:
    """The joints from ``base_link`` to ``tip_link`` of a URDF file and their child links.

    Each joint carries its child link's ``<inertial>`` (see the module
    docstring); the base link's and those beyond the tip link are not read.

    Raises :class:`~dualarm_opt.exceptions.MechanismFileError` naming the file
    and the element: a file that is not well-formed XML with a ``<robot>``
    root, a joint number that is not finite, links that do not form a tree (a
    loop of joints, a link with two parent joints, a joint to an unknown
    link, a name defined twice), an unknown link, no chain between the links,
    an unsupported joint type, a missing limit, a mimic joint that does not
    follow another, independent joint of the chain; an ``<inertial>`` of a
    chain link without its mass or one of the six inertia entries, with a
    number that is not finite, a negative mass, or a tensor that is not
    positive semi-definite or no rigid body's (the triangle inequalities);
    a value beyond the bounds of :class:`~dualarm_opt.mechanism.inertia.LinkInertia`
    (a mass above 1,000 t, a centre of mass beyond 1 km, an inertia entry
    above 1e12 kg m^2), a nonzero tensor on a link of mass 0, or a second
    ``<inertial>`` on one link.
    """
    file = Path(path)
    robot, root = load_urdf(file)
    links = {link.get("name", ""): link for link in root.findall("link")}
    chain = _chain(robot, file, base_link, tip_link)
    joints = tuple(_joint(j, file, _inertia(links.get(j.child), j.child, file)) for j in chain)
    _check_mimics(joints, {j.name for j in robot.robot.joints}, file, base_link, tip_link)
    return LimbChain(joints, tuple(j.child for j in chain))


#: Most joints (of every kind) a kinematic tree may have. Gepetto's largest robot of the
#: example-parallel-robots set, ``kangaroo_like_2legs``, has 196 joints with its fixed frames;
#: the bound refuses a runaway file before any symbolic work.
MAX_TREE_JOINTS = 1024


@dataclass(frozen=True)
class TreeJoint:
    """A joint of a kinematic tree: the joint itself and the links it joins.

    Attributes
    ----------
    joint
        The joint (origin in its parent link, axis, limits, mimic, inertial
        of its child link), lengths in mm.
    parent, child
        The names of its parent and child links.
    """

    joint: Joint
    parent: str
    child: str


@dataclass(frozen=True)
class UrdfTree:
    """Every joint of a URDF file whose links form one tree, parents before children.

    Attributes
    ----------
    root
        The root link (the fixed base): the one link without a parent joint.
    joints
        The joints in depth-first order from the root, each link's children
        in file order (Pinocchio's order).
    """

    root: str
    joints: tuple[TreeJoint, ...]


def urdf_tree(path: str | Path) -> UrdfTree:
    """Every joint of the URDF file ``path``, its links forming one tree, lengths in mm.

    Each joint carries its child link's ``<inertial>`` (see the module
    docstring). A revolute joint whose ``<limit>`` lacks ``lower`` and
    ``upper`` turns without limits (a continuous joint), a prismatic one
    slides without them: URDF's default of 0 for both would lock it, and the
    closed-loop robots of Gepetto's example-parallel-robots, whose spherical
    joints are three such revolute joints, are written for tools that ignore
    the limits; so does a joint whose lower limit is not below its upper one
    (0 and 0, as Pinocchio exports no limits). Raises
    :class:`~dualarm_opt.exceptions.MechanismFileError` for what
    :func:`limb_chain` refuses, for links that form several trees (more
    than one link without a parent joint) and for a tree of more than
    :data:`MAX_TREE_JOINTS` joints.
    """
    file = Path(path)
    robot, root = load_urdf(file)
    parents = _check_tree(robot, file)
    names = [link.name for link in robot.robot.links]
    roots = [name for name in names if name not in parents]
    if len(roots) != 1:
        raise MechanismFileError(f"{file}: the links form {len(roots)} trees (roots "
                                 f"{', '.join(map(repr, roots[:4]))}); a mechanism needs one "
                                 "tree, its root link the fixed base")
    if len(robot.robot.joints) > MAX_TREE_JOINTS:
        raise MechanismFileError(f"{file}: {len(robot.robot.joints)} joints; a tree may have at "
                                 f"most {MAX_TREE_JOINTS} (MAX_TREE_JOINTS)")
    children: dict[str, list[Any]] = {name: [] for name in names}
    for joint in robot.robot.joints:
        children[joint.parent].append(joint)
    links = {link.get("name", ""): link for link in root.findall("link")}
    ordered: list[TreeJoint] = []
    stack = list(reversed(children[roots[0]]))
    while stack:
        urdf_joint = stack.pop()
        inertia = _inertia(links.get(urdf_joint.child), urdf_joint.child, file)
        joint = _joint(urdf_joint, file, inertia, unlimited=True)
        ordered.append(TreeJoint(joint, urdf_joint.parent, urdf_joint.child))
        stack.extend(reversed(children[urdf_joint.child]))
    return UrdfTree(roots[0], tuple(ordered))
