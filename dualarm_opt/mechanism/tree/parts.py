"""The parts of a tree with loops besides its joints: loop closures and named frames."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from dualarm_opt.arrays import FloatArray
from dualarm_opt.exceptions import InvalidParameterError

#: The kinds of loop closure: a placement (6 constraints) or a position (3).
LOOP_KINDS = ("6d", "3d")


@dataclass(frozen=True)
class LoopClosure:
    """Two frames of the tree held together.

    Attributes
    ----------
    frame_a, frame_b
        The frames' names (links, joints or named frames of the tree).
    kind
        ``"6d"``: the placements coincide; ``"3d"``: the origins coincide.
    """

    frame_a: str
    frame_b: str
    kind: Literal["6d", "3d"] = "6d"

    def __post_init__(self) -> None:
        """Check the kind and that the two frames differ."""
        if self.kind not in LOOP_KINDS:
            raise InvalidParameterError(f"loop {self.frame_a!r}-{self.frame_b!r}: type "
                                        f"{self.kind!r} is not one of {', '.join(LOOP_KINDS)}")
        if self.frame_a == self.frame_b:
            raise InvalidParameterError(f"loop {self.frame_a!r}: a loop holds two different "
                                        "frames together")

    @property
    def n_rows(self) -> int:
        """Constraints of the closure: 6 or 3."""
        return 6 if self.kind == "6d" else 3

    @property
    def name(self) -> str:
        """``"A-B"``, the frames it holds together."""
        return f"{self.frame_a}-{self.frame_b}"


@dataclass(frozen=True)
class TreeFrame:
    """A named frame fixed to a link: ``link``'s frame composed with ``offset``.

    Attributes
    ----------
    link
        The link it is fixed to.
    offset
        Its pose (4, 4) in the link frame [mm].
    """

    link: str
    offset: FloatArray = field(default_factory=lambda: np.eye(4))
