"""Where a mechanism's visual meshes come from: a URDF file, and its links' names in the mechanism.

A drawing reads the meshes (:func:`~dualarm_opt.mechanism.visuals.mechanism_visuals`);
the kinematics never do. A link's meshes are drawn in the mechanism link's
frame, which is the URDF link's own frame: a tree read from a URDF keeps its
link names, and a limb's links are renamed (its base link ``base_link``,
each joint's child link the joint's name, as
:func:`~dualarm_opt.mechanism.tree.from_limbs.limbs_tree` names them).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class VisualSource:
    """A URDF file whose ``<visual>`` meshes belong to a mechanism's links.

    Attributes
    ----------
    urdf
        The URDF file.
    links
        Each URDF link drawn and the mechanism's link it is, as pairs; None:
        every link, under its URDF name. A URDF link not listed (beyond a
        limb's tip link, say) is not part of the mechanism and not drawn.
    """

    urdf: Path
    links: tuple[tuple[str, str], ...] | None = None

