"""What defines one design problem: the mechanism, its parameters' bounds, the paths, the scheme."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from dualarm_opt.physics.statics import Payload
from dualarm_opt.trajectory import Trajectory


@dataclass(frozen=True)
class DesignSetup:
    """Everything that defines one design problem (picklable: it travels to workers).

    Attributes
    ----------
    mechanism
        A built-in mechanism's name or a mechanism file.
    bounds
        Per design parameter, ``(lower, upper)`` in its unit, in order.
    trajectories
        The planned trajectories.
    scheme
        The actuated joints, 1-based across the mechanism.
    objective
        A name in :data:`~dualarm_opt.design.objectives.DESIGN_OBJECTIVES`.
    min_margin
        Least singularity margin at every point, or None.
    limit_margin
        Distance kept from every joint limit [rad] or [mm].
    payload
        What the platform carries (the load objectives).
    difference
        The difference method of ``q_paper``.
    """

    mechanism: str | Path
    bounds: tuple[tuple[str, tuple[float, float]], ...]
    trajectories: tuple[Trajectory, ...]
    scheme: tuple[int, ...]
    objective: str = "q_paper"
    min_margin: float | None = None
    limit_margin: float = 0.0
    payload: Payload = field(default_factory=Payload)
    difference: str = "forward"
