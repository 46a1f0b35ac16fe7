"""A URDF's visual meshes, for drawing: each ``<visual>`` mesh as triangles in its link's frame.

The meshes are read by trimesh (the mesh library yourdfpy uses), only when a
drawing asks for them: a mechanism's kinematics never need them. A mesh
file is found as URDF tools find it: ``package://PKG/PATH`` and
``package:///PATH`` beside the URDF file (its folder standing for the
package, as the Pinocchio ecosystem's robot folders ship them), then
``file://`` and plain paths, relative to the URDF's folder. A file that is
missing or that trimesh cannot read is listed in :attr:`Visuals.missing`,
not an error: the links are drawn as segments anyway. Lengths in mm (the
URDF's metres times its mesh ``scale``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.mechanism.urdf import load_urdf
from dualarm_opt.mechanism.visual_source import VisualSource
from dualarm_opt.units import MM_PER_M

#: The most triangles a drawing keeps per mesh (evenly sampled beyond it).
MAX_TRIANGLES = 2000


@dataclass(frozen=True)
class VisualMesh:
    """One visual mesh of a link.

    Attributes
    ----------
    link
        The mechanism's link it belongs to.
    file
        The mesh file read.
    triangles_mm
        Its triangles (t, 3, 3) in the link's frame [mm].
    """

    link: str
    file: Path
    triangles_mm: FloatArray


@dataclass(frozen=True)
class Visuals:
    """Every visual mesh of a URDF that could be read, and the files not found or unreadable.

    Attributes
    ----------
    meshes
        The meshes read, in the URDF's order of links.
    missing
        The ``<mesh filename>`` of each mesh not found or not readable.
    """

    meshes: tuple[VisualMesh, ...]
    missing: tuple[str, ...]


def mesh_path(filename: str, folder: Path) -> Path:
    """Where a ``<mesh filename>`` points, with the URDF's ``folder`` standing for its package."""
    for prefix in ("package://", "file://"):
        if filename.startswith(prefix):
            rest = filename[len(prefix):]
            if prefix == "package://":
                rest = rest[1:] if rest.startswith("/") else rest.split("/", 1)[-1]
            return Path(rest) if Path(rest).is_absolute() and prefix == "file://" else (
                folder / rest)
    return Path(filename) if Path(filename).is_absolute() else folder / filename


def _triangles(path: Path, scale: FloatArray, origin_m: FloatArray) -> FloatArray | None:
    """The mesh file's triangles in the link frame [mm], or None if trimesh cannot read it."""
    import trimesh  # only drawings read meshes

    try:
        mesh: Any = trimesh.load(str(path), force="mesh")
        triangles = np.asarray(mesh.triangles, dtype=float)  # (t, 3, 3) in the mesh frame [m]
    except Exception:  # trimesh raises many kinds for a bad file; each is a missing mesh
        return None
    if triangles.ndim != 3 or not len(triangles) or not np.all(np.isfinite(triangles)):
        return None
    if len(triangles) > MAX_TRIANGLES:
        triangles = triangles[np.linspace(0, len(triangles) - 1, MAX_TRIANGLES).astype(int)]
    placed = (triangles * scale[None, None, :]) @ origin_m[:3, :3].T + origin_m[:3, 3]
    return np.asarray(placed * MM_PER_M)


def load_visuals(urdf: Path, links: Mapping[str, str] | None = None) -> Visuals:
    """The visual meshes of the URDF file ``urdf`` (module docstring).

    ``links``: the URDF links to read, each with its name in the mechanism;
    by default every link, under its own name.
    """
    robot, _ = load_urdf(urdf)
    meshes, missing = [], []
    for link in robot.robot.links:
        name = link.name if links is None else links.get(link.name)
        if name is None:
            continue
        for visual in link.visuals:
            mesh = visual.geometry.mesh if visual.geometry is not None else None
            if mesh is None:
                continue
            path = mesh_path(mesh.filename, urdf.parent)
            origin = np.eye(4) if visual.origin is None else np.asarray(visual.origin, float)
            scale = np.ones(3) if mesh.scale is None else np.array(np.broadcast_to(
                np.asarray(mesh.scale, dtype=float), (3,)))
            found = _triangles(path, scale, origin) if path.is_file() else None
            if found is None:
                missing.append(mesh.filename)
            else:
                meshes.append(VisualMesh(name, path, found))
    return Visuals(tuple(meshes), tuple(missing))


def mechanism_visuals(sources: Sequence[VisualSource]) -> Visuals | None:
    """The visual meshes of a mechanism's URDF files (:func:`load_visuals`), or None without one."""
    if not sources:
        return None
    read = [load_visuals(s.urdf, None if s.links is None else dict(s.links)) for s in sources]
    return Visuals(tuple(m for v in read for m in v.meshes),
                   tuple(f for v in read for f in v.missing))
