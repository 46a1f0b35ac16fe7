"""Mechanism files (TOML): limbs from URDF files, their placement, grasps, homes and scores.

All lengths in a mechanism file are in metres, as in URDF; the library works
in mm and rad. The format (every key; see the documentation for an example)::

    name = "dual-panda"

    [[limbs]]
    name = "left"
    urdf = "panda.urdf"              # path relative to this file
    base_link = "panda_link0"
    tip_link = "panda_link8"
    base_xyz = [0.0, 0.35, 0.0]      # pose of base_link in the world frame [m]
    base_rpy = [0.0, 0.0, 0.0]       # URDF convention (fixed-axis roll, pitch, yaw) [rad]
    grasp_xyz = [0.0, 0.2, 0.0]      # pose of tip_link in the platform frame [m]
    grasp_rpy = [3.141592653589793, 0.0, 0.0]
    home = [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8]   # optional; default mid-range
    scores = [10, 8, 6, 4, 2, 2, 2]                 # optional

    [selection]                      # optional: the study defaults (load_study_defaults)
    per_limb = 4                     # or [4, 3], one per limb; default: mobility / limbs
    min_score = 44                   # default: no threshold

    [platform]                       # optional: the platform's pose at home
    home_xyz = [0.5, 0.0, 0.4]       # [m], world frame
    home_rpy = [0.0, 0.0, 0.0]       # URDF convention [rad] (default 0)

Every ``*_rpy`` angle is at most 2 pi (:data:`MAX_RPY_RAD`) in magnitude.

The ``[selection]`` table states no part of the mechanism: it holds study
defaults (:class:`~dualarm_opt.mechanism.study_defaults.StudyDefaults`), which
:func:`load_study_defaults` reads; :func:`load_mechanism` checks it with the
rest of the file.

With a ``[platform]`` table and no limb ``home``, a home configuration
reaching that pose can be found (:func:`dualarm_opt.home.search.find_home`; the
command line does it); the limbs then give a ``home`` each or none.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from dualarm_opt.exceptions import InvalidParameterError, MechanismFileError, UnknownNameError
from dualarm_opt.files import read_toml
from dualarm_opt.mechanism.joint import transform_from
from dualarm_opt.mechanism.limb import Limb
from dualarm_opt.mechanism.mechanism import MAX_LIMBS, Mechanism
from dualarm_opt.mechanism.study_defaults import StudyDefaults
from dualarm_opt.mechanism.urdf import LimbChain, limb_chain
from dualarm_opt.mechanism.visual_source import VisualSource
from dualarm_opt.rotations import matrix_from_rpy
from dualarm_opt.units import MAX_DISTANCE_MM, MM_PER_M

LIMB_KEYS = {"name", "urdf", "base_link", "tip_link", "base_xyz", "base_rpy", "grasp_xyz",
             "grasp_rpy", "home", "scores"}
REQUIRED_LIMB_KEYS = ("name", "urdf", "base_link", "tip_link")
SELECTION_KEYS = {"per_limb", "min_score"}
PLATFORM_KEYS = {"home_xyz", "home_rpy"}


def _numbers(value: Any, where: str, n: int | None) -> np.ndarray:
    ok = isinstance(value, list) and all(
        isinstance(v, int | float) and not isinstance(v, bool) for v in value)
    if not ok or (n is not None and len(value) != n) or not np.all(np.isfinite(value)):
        size = f"{n} " if n is not None else ""
        raise MechanismFileError(f"{where} must be a list of {size}finite numbers")
    return np.array(value, dtype=float)


#: Largest magnitude of a roll, pitch or yaw angle (``*_rpy``) [rad]: a full turn.
MAX_RPY_RAD = 2 * np.pi


def _angles(value: Any, where: str) -> np.ndarray:
    """Roll, pitch and yaw [rad]: 3 finite numbers within +-:data:`MAX_RPY_RAD`."""
    rpy = _numbers(value, where, 3)
    wide = np.flatnonzero(np.abs(rpy) > MAX_RPY_RAD)
    if wide.size:
        raise MechanismFileError(f"{where}[{wide[0]}] is {rpy[wide[0]]:g} rad; roll, pitch and "
                                 f"yaw lie within +-2 pi ({MAX_RPY_RAD:.4f}) rad")
    return rpy


def _pose(table: dict[str, Any], prefix: str, where: str) -> np.ndarray:
    xyz = _numbers(table.get(f"{prefix}_xyz", [0.0, 0.0, 0.0]), f"{where}.{prefix}_xyz", 3)
    rpy = _angles(table.get(f"{prefix}_rpy", [0.0, 0.0, 0.0]), f"{where}.{prefix}_rpy")
    return transform_from(xyz * MM_PER_M, matrix_from_rpy(rpy))


def _checked_table(value: Any, keys: set[str], where: str) -> dict[str, Any]:
    """``value`` if it is a table of only ``keys``, else an error naming ``where`` and the keys."""
    if not isinstance(value, dict):
        raise MechanismFileError(f"{where} must be a table")
    unknown = sorted(set(value) - keys)
    if unknown:
        raise MechanismFileError(f"{where}: unknown key {unknown[0]!r}; keys: "
                                 f"{', '.join(sorted(keys))}")
    return value


def _limb(table: Any, folder: Path, where: str) -> Limb:
    table = _checked_table(table, LIMB_KEYS, where)
    for key in REQUIRED_LIMB_KEYS:
        if not isinstance(table.get(key), str):
            raise MechanismFileError(f"{where}.{key} is missing (a string is needed)")
    urdf = folder / table["urdf"]
    chain = limb_chain(urdf, table["base_link"], table["tip_link"])
    joints = chain.joints
    home = None
    if "home" in table:
        independent = [j for j in joints if j.independent]
        values = _numbers(table["home"], f"{where}.home", len(independent))
        home = values * np.array([MM_PER_M if j.kind == "prismatic" else 1.0 for j in independent])
    scores = None
    if "scores" in table:
        raw = table["scores"]
        if not (isinstance(raw, list)
                and all(isinstance(v, int) and not isinstance(v, bool) for v in raw)):
            raise MechanismFileError(f"{where}.scores must be a list of integers, one per "
                                     "independent joint")  # 2.5 was once truncated to 2
        scores = tuple(raw)
    try:
        return Limb(table["name"], joints, _pose(table, "base", where),
                    _pose(table, "grasp", where), home, scores, _visuals(urdf, table, chain))
    except InvalidParameterError as exc:
        raise MechanismFileError(f"{where}: {exc}") from None


def _visuals(urdf: Path, table: dict[str, Any], chain: LimbChain) -> VisualSource:
    """The limb's links in its URDF: its base link, and each joint's child link."""
    names = ("base_link", *(joint.name for joint in chain.joints))
    return VisualSource(urdf, tuple(zip((table["base_link"], *chain.links), names, strict=True)))


#: The positions a mechanism-file parameter may override, per limb [mm].
POSITION_PARAMETERS = {f"{pose}_{axis}_mm": (f"{pose}_xyz", k)
                       for pose in ("base", "grasp") for k, axis in enumerate("xyz")}


def _read(file: Path) -> dict[str, Any]:
    data = read_toml(file, "mechanism", MechanismFileError)
    unknown = sorted(set(data) - {"name", "limbs", "selection", "platform"})
    if unknown:
        raise MechanismFileError(f"{file}: unknown key {unknown[0]!r}; keys: name, limbs, "
                                 "selection, platform")
    if not isinstance(data.get("name"), str):
        raise MechanismFileError(f"{file}: name is missing (a string is needed)")
    limbs = data.get("limbs")
    if not isinstance(limbs, list) or not 2 <= len(limbs) <= MAX_LIMBS:
        got = f", got {len(limbs)}" if isinstance(limbs, list) else ""
        raise MechanismFileError(f"{file}: [[limbs]] needs at least two limb tables and at "
                                 f"most {MAX_LIMBS} (MAX_LIMBS){got}")
    return data


def file_parameters(path: str | Path) -> dict[str, float]:
    """The numeric parameters of a mechanism file and their values in it [mm].

    For each limb ``NAME``: ``NAME.base_x_mm``, ``NAME.base_y_mm``,
    ``NAME.base_z_mm`` (its base position in the world) and ``NAME.grasp_x_mm``
    ... (its grasp position in the platform frame).
    """
    file = Path(path)
    return _parameters(_read(file), file)


def _parameters(data: dict[str, Any], file: Path) -> dict[str, float]:
    """:func:`file_parameters` of a file's parsed ``data``."""
    values: dict[str, float] = {}
    for k, limb in enumerate(data["limbs"]):
        if not isinstance(limb, dict) or not isinstance(limb.get("name"), str):
            raise MechanismFileError(f"{file}: limbs[{k}].name is missing (a string is needed)")
        for name, (key, axis) in POSITION_PARAMETERS.items():
            xyz = _numbers(limb.get(key, [0.0, 0.0, 0.0]), f"{file}: limbs[{k}].{key}", 3)
            values[f"{limb['name']}.{name}"] = float(xyz[axis] * MM_PER_M)
    return values


def _override(data: dict[str, Any], overrides: Mapping[str, float], file: Path) -> None:
    """Set the positions named in ``overrides`` (see :func:`file_parameters`) in ``data``."""
    known = _parameters(data, file)
    by_name = {limb["name"]: limb for limb in data["limbs"]}
    for name, value in overrides.items():
        if name not in known:
            raise UnknownNameError(f"parameter of mechanism file {file}", name, known)
        limb_name, _, parameter = name.rpartition(".")
        key, axis = POSITION_PARAMETERS[parameter]
        limb = by_name[limb_name]
        xyz = list(limb.get(key, [0.0, 0.0, 0.0]))
        xyz[axis] = float(value) / MM_PER_M
        limb[key] = xyz


def _platform_home(data: dict[str, Any], file: Path) -> np.ndarray | None:
    """The ``[platform]`` table's home pose (4, 4) [mm], or None without the table."""
    if "platform" not in data:
        return None
    table = _checked_table(data["platform"], PLATFORM_KEYS, f"{file}: platform")
    if "home_xyz" not in table:
        raise MechanismFileError(f"{file}: platform.home_xyz is missing (3 numbers, m)")
    _check_home_xyz(table["home_xyz"], f"{file}: platform.home_xyz")
    return _pose(table, "home", f"{file}: platform")


def _check_home_xyz(value: Any, where: str) -> None:
    """The platform's home centre [m]: 3 finite numbers, each within 1 km of the origin.

    The bound is every distance's (:data:`~dualarm_opt.units.MAX_DISTANCE_MM`);
    1e306 m overflowed to an infinite pose.
    """
    xyz = _numbers(value, where, 3)
    bound_m = MAX_DISTANCE_MM / MM_PER_M
    far = np.flatnonzero(np.abs(xyz) > bound_m)
    if far.size:
        raise MechanismFileError(f"{where}[{far[0]}] is {xyz[far[0]]:g} m; the platform's "
                                 f"centre lies within +-{bound_m:,.0f} m (1 km) of the origin")


def load_mechanism(path: str | Path, overrides: Mapping[str, float] | None = None) -> Mechanism:
    """Read a mechanism file (TOML, see the module docstring).

    ``overrides`` sets limb positions by parameter name (see
    :func:`file_parameters`), for example ``{"left.base_y_mm": 400.0}``.

    Raises :class:`~dualarm_opt.exceptions.MechanismFileError` with one line
    naming the file and the key or URDF element at fault.
    """
    file = Path(path)
    data = _read(file)
    if overrides:
        _override(data, overrides, file)
    built = [_limb(t, file.parent, f"{file}: limbs[{k}]") for k, t in enumerate(data["limbs"])]
    _study_defaults(data, file)  # the file is checked whole, its study defaults too
    platform_home = _platform_home(data, file)
    with_home = [isinstance(t, dict) and "home" in t for t in data["limbs"]]
    if platform_home is not None and any(with_home) and not all(with_home):
        raise MechanismFileError(f"{file}: with a [platform] table, give every limb a home "
                                 "or none (then one is found for every limb)")
    try:
        return Mechanism(data["name"], built, platform_home=platform_home,
                         limb_homes_given=all(with_home))
    except InvalidParameterError as exc:
        raise MechanismFileError(f"{file}: {exc}") from None


def load_study_defaults(path: str | Path) -> StudyDefaults:
    """The study defaults a mechanism file states: its ``[selection]`` table.

    ``per_limb`` and ``min_score`` as the file gives them (by default the
    equal split and no threshold); the other defaults are the generic ones
    (no trajectory, ``home`` as the reference configuration, no solver of
    its own).

    Raises :class:`~dualarm_opt.exceptions.MechanismFileError` naming the
    file and the key at fault.
    """
    file = Path(path)
    return _study_defaults(_read(file), file)


def _study_defaults(data: dict[str, Any], file: Path) -> StudyDefaults:
    """The ``[selection]`` table of a file's parsed ``data``, checked."""
    selection = data.get("selection", {})
    if not isinstance(selection, dict) or set(selection) - SELECTION_KEYS:
        raise MechanismFileError(f"{file}: [selection] takes only per_limb and min_score")
    for key in SELECTION_KEYS & set(selection):
        value = selection[key]
        values = value if key == "per_limb" and isinstance(value, list) and value else [value]
        if not all(isinstance(v, int) and not isinstance(v, bool) for v in values):
            raise MechanismFileError(
                f"{file}: selection.{key} must be an integer"
                + (" or a list of integers, one per limb" if key == "per_limb" else ""))
    return StudyDefaults(per_limb=selection.get("per_limb"),
                         min_score=selection.get("min_score", 0))
